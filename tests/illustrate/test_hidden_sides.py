"""classify_visibility with lines that know which side of their surface they show."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.illustrate.hidden import classify_visibility


def _quad(x0, x1, y0, y1, z0, z1=None, ccw=True):
    """Two triangles over [x0, x1] x [y0, y1], z from z0 (at x0) to z1 (at x1)."""
    z1 = z0 if z1 is None else z1
    a, b, c, d = [x0, y0, z0], [x1, y0, z1], [x1, y1, z1], [x0, y1, z0]
    t = np.array([[a, b, c], [a, c, d]], dtype=np.float64)
    return t if ccw else t[:, [0, 2, 1]]


def _line(x0, x1, z, y=0.5, n=11):
    x = np.linspace(x0, x1, n)
    return np.stack([x, np.full(n, y), np.full(n, z)], axis=1)


def test_behind_hides_whole_records_whatever_the_occluders():
    pts = np.concatenate([_line(0, 1, 0.0), _line(0, 1, 0.0, y=0.2)])
    off = np.array([0, 11, 22])
    far_away = _quad(5, 6, 5, 6, 10.0)                 # covers nothing
    vis = classify_visibility(pts, off, far_away, tol=1e-3, facing=np.array([-1, -1]),
                              behind=np.array([True, False]))
    assert vis.hidden.tolist() == [True, False]


def test_a_facet_of_the_other_side_hides_by_the_plain_gap():
    # a steep facet (slope 10) just above a line: the slope-scaled tolerance keeps the
    # line visible, but a facet facing the other way is no facet the line lies on
    pts, off = _line(0.2, 0.8, 0.0), np.array([0, 11])
    tris = _quad(0.0, 1.0, 0.0, 1.0, 0.0)
    tris[:, :, 2] = 0.02 + 10.0 * (tris[:, :, 1] - 0.5)   # 0.02 above the line, slope 10
    tol = 0.01
    plain = classify_visibility(pts, off, tris, tol=tol)
    assert not plain.hidden.any()                          # 0.02 < tol x 4 (the cap)
    same = classify_visibility(pts, off, tris, tol=tol, facing=np.array([1]))
    assert not same.hidden.any()
    other = classify_visibility(pts, off, tris, tol=tol, facing=np.array([-1]))
    assert other.hidden.all()


def test_own_object_facets_never_hide_a_line_on_their_side_other_objects_do():
    pts, off = _line(0.2, 0.8, 0.0), np.array([0, 11])
    tris = _quad(0.0, 1.0, 0.0, 1.0, 0.0)
    tris[:, :, 2] = 0.1 + 10.0 * (tris[:, :, 1] - 0.5)    # steep, 0.1 above the line
    tol = 0.02
    kw = dict(tol=tol, facing=np.array([1]), tri_obj=np.array([7, 7]))
    assert not classify_visibility(pts, off, tris, line_obj=np.array([7]), **kw).hidden.any()
    assert classify_visibility(pts, off, tris, line_obj=np.array([3]), **kw).hidden.all()


def test_the_piece_past_a_contour_is_hidden_up_to_where_the_occluders_begin():
    # an isocurve reaching a contour at x = 0.5 (z = 0) and going on behind (z falling);
    # the near sheet's facets cover the far piece only from x = 0.6 on
    near = _line(0.0, 0.5, 0.0)
    near[:, 2] = 0.5 - near[:, 0]
    far = _line(0.5, 1.0, 0.0)
    far[:, 2] = -(far[:, 0] - 0.5)
    pts = np.concatenate([near, far])
    off = np.array([0, 11, 22])
    cover = _quad(0.6, 1.0, 0.0, 1.0, 0.5)
    vis = classify_visibility(pts, off, cover, tol=1e-3, facing=np.array([1, -1]))
    hid = vis.points[vis.offsets[np.flatnonzero(vis.hidden)[0]]]
    assert hid[0] == pytest.approx(0.5)                    # from the contour point
    # the gap is more than twice the facets' size: left alone
    small = _quad(0.9, 1.0, 0.0, 0.1, 0.5) + [0, 0.45, 0]
    vis = classify_visibility(pts, off, small, tol=1e-3, facing=np.array([1, -1]))
    hid = vis.points[vis.offsets[np.flatnonzero(vis.hidden)[0]]]
    assert hid[0] == pytest.approx(0.9)
    # without sides, nothing is filled
    vis = classify_visibility(pts, off, cover, tol=1e-3)
    hid = vis.points[vis.offsets[np.flatnonzero(vis.hidden)[0]]]
    assert hid[0] == pytest.approx(0.6)


def test_side_arguments_are_checked():
    pts, off = _line(0, 1, 0.0), np.array([0, 11])
    tris = _quad(0, 1, 0, 1, 1.0)
    with pytest.raises(ValueError, match="facing"):
        classify_visibility(pts, off, tris, facing=np.array([1, 1]))
    with pytest.raises(ValueError, match="behind"):
        classify_visibility(pts, off, tris, facing=np.array([1]), behind=np.array([True, True]))
    with pytest.raises(ValueError, match="tri_dev"):
        classify_visibility(pts, off, tris, facing=np.array([1]), tri_dev=np.zeros(5))
    with pytest.raises(ValueError, match="line_obj"):
        classify_visibility(pts, off, tris, facing=np.array([1]), line_obj=np.zeros(3),
                            tri_obj=np.zeros(2))
