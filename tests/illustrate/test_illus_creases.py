"""Edges that carry shape: creases by angle, smooth outlines of faceted solids, and
tessellation diagonals left out (the clean look of -C / the crease attribute)."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom import freeform as ff
from irilike.geom import polyops
from irilike.geom import primitives as prim
from irilike.geom import tessellate as ts
from irilike.geom.booleans import DIFFERENCE, boolean
from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.pipeline import illustrt_stage
from irilike.illustrate.polylines import FLAG_SILHOUETTE
from irilike.illustrate.silhouette import smooth_silhouette
from irilike.model.transform import rot_axis, transform, translate
from irilike.model.values import IritList, Matrix

VIEW = rot_axis(2, -35.0) @ rot_axis(0, -62.0)


def _scene(*objs, view=VIEW):
    m = Matrix(view)
    m.name = "VIEW_MAT"
    return IritList([m, *objs])


def _lengths(ps):
    st, rec = ps.segment_starts(), ps.segment_records()
    ln = np.hypot(*(ps.points[st + 1, :2] - ps.points[st, :2]).T)
    return ln, rec


def test_smooth_edges_of_primitives_and_by_angle():
    cyl = prim.cylin((0, 0, 0), (0, 0, 1), 0.5, 3, 20)
    s = polyops.smooth_edges(cyl, 10.0)
    assert s.sum() == 2 * 20                        # the 20 side-to-side edges, both corners
    assert polyops.smooth_edges(prim.box((0, 0, 0), 1, 1, 1), 89.0).sum() == 0
    assert polyops.smooth_edges(prim.box((0, 0, 0), 1, 1, 1), 91.0).sum() == 24
    # a Boolean result has no normals: the angle decides (18 degrees between side facets)
    cup = boolean(prim.cylin((0, 0, 0), (0, 0, 1), 0.5, 3, 20),
                  prim.cylin((0, 0, 0.2), (0, 0, 1), 0.4, 3, 20), DIFFERENCE)
    assert cup.normals is None
    vid = np.unique(np.round(cup.verts, 9), axis=0, return_inverse=True)[1].reshape(-1)
    few, many = polyops.smooth_edges(cup, 10.0, vid).sum(), polyops.smooth_edges(cup, 30.0, vid).sum()
    assert few < many


def test_smooth_outline_of_a_faceted_sphere_lies_on_the_contour():
    sph = prim.sphere((0, 0, 0), 1.0, 24)
    d = np.array([0.3, -0.8, 0.5])
    d /= np.linalg.norm(d)
    pts, off = smooth_silhouette(sph, d)
    assert len(off) == 2 and np.all(pts[0] == pts[-1])        # one closed loop
    assert np.abs(pts @ d).max() < 0.03                        # on the great circle facing away
    assert np.linalg.norm(pts, axis=1).min() > 0.98            # on the facets, near the sphere
    # a cylinder's outline: two straight lines along its side
    pts, off = smooth_silhouette(prim.cylin((0, 0, 0), (0, 0, 1), 0.5, 3, 20), d)
    assert list(np.diff(off)) == [3, 3]
    for r in range(2):
        p = pts[off[r]:off[r + 1]]
        assert np.allclose(np.cross(p[1] - p[0], p[2] - p[0]), 0, atol=1e-12)


def test_crease_flag_draws_a_cylinder_as_caps_and_outline():
    cyl = prim.cylin((0, 0, 0), (0, 0, 1), 0.4, 3, 24)
    every = illustrt_stage(_scene(cyl), IllustrtOptions(trim=0)).ps
    clean = illustrt_stage(_scene(cyl), IllustrtOptions(trim=0, crease=30.0)).ps
    ln_e, _ = _lengths(every)
    ln_c, rec = _lengths(clean)
    sil = (clean.flags[rec] & FLAG_SILHOUETTE) != 0
    # every edge: 24 side edges of height 1 too; clean: the two cap circles and two outlines
    assert ln_e.sum() > ln_c.sum() + 10
    assert int(np.sum((clean.flags & FLAG_SILHOUETTE) != 0)) == 2
    assert ln_c[sil].sum() == pytest.approx(2 * 1.0 * np.linalg.norm(VIEW[2, :2]), rel=0.05)


def test_crease_attribute_per_object_and_off():
    a = prim.cylin((0, 0, 0), (0, 0, 1), 0.4, 3, 24)
    b = prim.cylin((1, 0, 0), (0, 0, 1), 0.4, 3, 24)
    a.set_attr("crease", 30.0)
    ps = illustrt_stage(_scene(a, b), IllustrtOptions(trim=0)).ps
    ln, rec = _lengths(ps)
    la, lb = ln[ps.obj[rec] == 0].sum(), ln[ps.obj[rec] == 1].sum()
    assert lb > la + 10                                  # only a is drawn clean
    b.set_attr("crease", -1.0)                          # every edge, whatever -C says
    ps = illustrt_stage(_scene(a, b), IllustrtOptions(trim=0, crease=30.0)).ps
    ln, rec = _lengths(ps)
    assert ln[ps.obj[rec] == 1].sum() == pytest.approx(lb)


def test_tessellation_diagonals_are_internal():
    prof = transform(ff.circle(np.zeros(3), 0.4), rot_axis(0, 90.0) @ translate([1.0, 0.0, 0.0]))
    tor = ts.surface_triangles(ff.surfrev(prof), 8)
    assert tor.internal is not None and tor.internal.sum() == len(tor.index) // 3   # one per triangle
    # drawn, only the grid's own edges remain: as many as the quads' (every quad edge once)
    ps = illustrt_stage(_scene(tor), IllustrtOptions(trim=0)).ps
    inside = illustrt_stage(_scene(tor), IllustrtOptions(trim=0, show_internal=True)).ps
    assert _lengths(inside)[0].sum() > 1.3 * _lengths(ps)[0].sum()
