"""Sides of surfaces as seen from a view, and isocurves cut at contours."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.illustrate.facing import EDGE_ON, split_at_contour, view_facing
from irilike.model.transform import rot_axis, scale


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_orthographic_facing_is_the_cosine_to_the_viewer_at_any_scale():
    rng = np.random.default_rng(3)
    n = _unit(rng.normal(size=(50, 3)))
    p = rng.normal(size=(50, 3))
    m = rot_axis(2, 30.0) @ rot_axis(0, -50.0) @ scale([0.3, 0.3, 0.3])
    toward = np.linalg.inv(m[:3, :3])[2]
    toward /= np.linalg.norm(toward)
    assert np.allclose(view_facing(p, n, m), n @ toward, atol=1e-6)


def test_facing_agrees_with_the_winding_of_triangles_even_in_a_mirror():
    # a triangle wound around n: counter-clockwise in view xy exactly when facing > 0
    rng = np.random.default_rng(4)
    n = _unit(rng.normal(size=(40, 3)))
    t1 = _unit(np.cross(n, rng.normal(size=(40, 3))))
    t2 = np.cross(n, t1)
    p = rng.normal(size=(40, 3))
    for m in (rot_axis(1, 40.0), rot_axis(1, 40.0) @ scale([-1.0, 1.0, 1.0])):
        a, b, c = p @ m[:3, :3], (p + 0.1 * t1) @ m[:3, :3], (p + 0.1 * t2) @ m[:3, :3]
        area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        f = view_facing(p, n, m)
        keep = np.abs(f) > 1e-6
        assert np.array_equal(np.sign(f[keep]), np.sign(area[keep]))


def test_perspective_facing_looks_from_the_eye():
    dist = 4.0
    prsp = np.eye(4)
    prsp[2, 3] = -1.0 / dist                       # the eye at z = dist
    p = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    # both normals point along +x: side-on from infinity, but the eye sees the second
    # one's back (it lies right of the eye's axis) and the first one edge-on
    n = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    f = view_facing(p, n, prsp)
    assert abs(f[0]) < 1e-6 and f[1] > 0.1


def test_split_cuts_at_the_interpolated_zero_and_marks_sides():
    p = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    off = np.array([0, 4])
    out, o, side = split_at_contour(p, off, np.array([1.0, 3.0, -1.0, -2.0]))
    assert o.tolist() == [0, 3, 6]
    assert side.tolist() == [1, -1]
    assert np.allclose(out[2], [1.75, 0, 0]) and np.allclose(out[3], out[2])


def test_split_keeps_edge_on_runs_apart():
    p = np.arange(15.0).reshape(5, 3)
    f = np.array([1.0, 0.0, 0.0, 0.0, -1.0]) * [1, EDGE_ON / 10, -EDGE_ON / 10, 0, 1]
    out, o, side = split_at_contour(p, np.array([0, 5]), f)
    assert side.tolist() == [1, 0, -1]
    # cuts at vertices repeat them: 1 -> 1, 3 -> 3
    assert o.tolist() == [0, 2, 5, 7] and np.array_equal(out[1], out[2])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(st.floats(-1, 1, allow_nan=False), min_size=1, max_size=12),
                min_size=1, max_size=5))
def test_split_keeps_every_point_and_the_sides_are_right(recs):
    counts = [len(r) for r in recs]
    off = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    f = np.concatenate([np.asarray(r) for r in recs])
    x = np.arange(len(f), dtype=np.float64)
    p = np.stack([x, f, np.zeros_like(x)], axis=1)       # y carries the facing: easy to check
    out, o, side = split_at_contour(p, off, f)
    assert o[0] == 0 and o[-1] == len(out) and np.all(np.diff(o) >= 1)
    assert len(side) == len(o) - 1
    # the input points all appear, in order (cut points only add)
    assert np.all(np.isin(x, out[:, 0]))
    assert np.all(np.diff(out[:, 0]) >= 0)
    for k in range(len(side)):
        y = out[o[k]:o[k + 1], 1]
        if side[k] > 0:
            assert np.all(y >= -EDGE_ON)
        elif side[k] < 0:
            assert np.all(y <= EDGE_ON)
        else:
            assert np.all(np.abs(y) <= EDGE_ON)


def test_split_of_nothing_is_nothing():
    for off in ([0], [0, 0]):
        out, o, side = split_at_contour(np.zeros((0, 3)), np.array(off), np.zeros(0))
        assert out.shape == (0, 3) and o.tolist() == [0] and len(side) == 0
