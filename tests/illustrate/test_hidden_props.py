"""Hidden-line classification: agreement with a brute-force reference, and structure."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hst

from hidden_helpers import brute_hidden, piece_lengths
from irilike.illustrate.hidden import Visibility, apply_to_set, classify_visibility
from irilike.illustrate.occluders import fan_triangles, mesh_edge_owner
from irilike.illustrate.polylines import FLAG_TRIM_END, FLAG_TRIM_START, PolylineSet


def _piece_at(vis: Visibility, rec: np.ndarray, u: np.ndarray, offsets: np.ndarray,
              pts: np.ndarray) -> np.ndarray:
    """Hidden flag of the piece holding parameter u (segment index + t) of each record,
    found geometrically: the piece containing the sample point."""
    out = np.zeros(len(rec), dtype=bool)
    for k, (r, uu) in enumerate(zip(rec, u)):
        i = int(np.floor(uu))
        p = pts[offsets[r] + i] * (1 - (uu - i)) + pts[offsets[r] + i + 1] * (uu - i)
        best, hid = np.inf, False
        for j in np.flatnonzero(vis.record == r):
            q = vis.points[vis.offsets[j]:vis.offsets[j + 1]]
            a, b = q[:-1], q[1:]
            d = b - a
            tt = np.clip(np.einsum("ij,ij->i", p - a, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300), 0, 1)
            dist = np.linalg.norm(a + tt[:, None] * d - p, axis=1).min()
            if dist < best:
                best, hid = dist, bool(vis.hidden[j])
        out[k] = hid
    return out


def _margins(p: np.ndarray, tris: np.ndarray) -> np.ndarray:
    """Per sample: the smallest xy distance to a triangle edge line and |depth gap| over
    the triangles covering it (samples near either are ambiguous in floating point)."""
    m = np.full(len(p), np.inf)
    for t in tris:
        for i in range(3):
            a, b = t[i, :2], t[(i + 1) % 3, :2]
            d = b - a
            ln = np.hypot(*d)
            if ln > 0:
                m = np.minimum(m, np.abs(d[0] * (p[:, 1] - a[1]) - d[1] * (p[:, 0] - a[0])) / ln)
        e1, e2 = t[1] - t[0], t[2] - t[0]
        n = np.cross(e1, e2)
        if abs(n[2]) > 1e-12:
            z = t[0, 2] - (n[0] * (p[:, 0] - t[0, 0]) + n[1] * (p[:, 1] - t[0, 1])) / n[2]
            m = np.minimum(m, np.abs(z - p[:, 2]))
    return m


@settings(max_examples=40, deadline=None)
@given(hst.integers(0, 2 ** 31 - 1), hst.integers(1, 6), hst.integers(1, 12))
def test_random_segments_against_brute_force(seed, n_tri, n_rec):
    rng = np.random.default_rng(seed)
    tris = rng.uniform(-1, 1, (n_tri, 3, 3))
    counts = rng.integers(2, 5, n_rec)
    off = np.concatenate([[0], np.cumsum(counts)])
    pts = rng.uniform(-1, 1, (off[-1], 3))
    vis = classify_visibility(pts, off, tris, tol=0.0)
    # samples at random parameters of random records
    rec = rng.integers(0, n_rec, 30)
    u = rng.uniform(0, 1, 30) * (counts[rec] - 1)
    i = np.floor(u).astype(int)
    f = u - i
    p = pts[off[rec] + i] * (1 - f)[:, None] + pts[off[rec] + i + 1] * f[:, None]
    ok = _margins(p, tris) > 1e-6
    ref = brute_hidden(p[ok], tris, 0.0)
    got = _piece_at(vis, rec[ok], u[ok], off, pts)
    assert np.array_equal(got, ref)


@settings(max_examples=30, deadline=None)
@given(hst.integers(0, 2 ** 31 - 1))
def test_pieces_rebuild_the_input(seed):
    rng = np.random.default_rng(seed)
    tris = rng.uniform(-1, 1, (8, 3, 3))
    counts = rng.integers(1, 6, 10)                # one-point records included
    off = np.concatenate([[0], np.cumsum(counts)])
    pts = rng.uniform(-1, 1, (off[-1], 3))
    vis = classify_visibility(pts, off, tris)
    assert np.array_equal(np.unique(vis.record), np.arange(10))
    assert np.all(np.diff(vis.record) >= 0)
    for r in range(10):
        js = np.flatnonzero(vis.record == r)
        first = vis.points[vis.offsets[js[0]]]
        last = vis.points[vis.offsets[js[-1] + 1] - 1]
        assert np.array_equal(first, pts[off[r]]) and np.array_equal(last, pts[off[r + 1] - 1])
        assert vis.first[js[0]] and vis.last[js[-1]]
        assert not vis.first[js[1:]].any() and not vis.last[js[:-1]].any()
        # consecutive pieces meet, alternate in state, and the length adds up
        for a, b in zip(js[:-1], js[1:]):
            assert np.array_equal(vis.points[vis.offsets[a + 1] - 1], vis.points[vis.offsets[b]])
            assert vis.hidden[a] != vis.hidden[b]
        if counts[r] >= 2:
            total = piece_lengths(vis.points, vis.offsets)[js].sum()
            want = piece_lengths(pts, off)[r]
            assert abs(total - want) < 1e-9


def test_points_are_classified():
    tris = np.array([[[-1, -1, 1.0], [1, -1, 1.0], [0, 1, 1.0]]])
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 2.0], [5.0, 5.0, 0.0]])
    vis = classify_visibility(pts, np.arange(4), tris)
    assert vis.n_pieces == 3 and list(vis.hidden) == [True, False, False]
    assert np.array_equal(vis.points, pts)


def test_no_triangles_everything_visible():
    pts = np.array([[0.0, 0, 0], [1, 1, 1], [2, 0, 1]])
    vis = classify_visibility(pts, np.array([0, 3]), np.zeros((0, 3, 3)))
    assert vis.n_pieces == 1 and not vis.hidden.any()
    assert np.array_equal(vis.points, pts)


def test_line_on_its_own_face_is_not_hidden():
    # a diagonal of a quad lying on it (not an edge: only the depth tolerance saves it)
    quad = np.array([[0, 0, 0.0], [1, 0, 0.3], [1, 1, 0.6], [0, 1, 0.3]])
    tris, _ = fan_triangles(quad, np.array([0, 4]), np.arange(4))
    line = np.array([[0.1, 0.9, 0.3], [0.9, 0.1, 0.3]])
    vis = classify_visibility(line, np.array([0, 2]), tris)
    assert vis.n_pieces == 1 and not vis.hidden[0]
    # but the same line 0.2 below is hidden where the quad covers it
    low = line - [0, 0, 0.2]
    vis = classify_visibility(low, np.array([0, 2]), tris)
    assert vis.n_pieces == 1 and vis.hidden[0]


def test_segment_cut_exactly_at_a_triangle_edge():
    tri = np.array([[[0.0, -1, 1], [2, -1, 1], [0, 1, 1]]])     # hypotenuse x + y = 1
    line = np.array([[-1.0, 0.0, 0.0], [3.0, 0.0, 0.0]])
    vis = classify_visibility(line, np.array([0, 2]), tri)
    assert list(vis.hidden) == [False, True, False]
    h = vis.points[vis.offsets[1]:vis.offsets[2]]
    assert abs(h[0, 0] - 0.0) < 1e-10 and abs(h[-1, 0] - 1.0) < 1e-10
    # partly in front: only the part behind the sloping triangle is hidden
    slope = np.array([[[0.0, -1, -1], [2, -1, 1], [0, 1, 0]]])
    vis = classify_visibility(line, np.array([0, 2]), slope, tol=0.0)
    hid = [vis.points[vis.offsets[j]:vis.offsets[j + 1]] for j in np.flatnonzero(vis.hidden)]
    assert len(hid) == 1
    # analytic: the plane through the corners is z = x + y / 2 - 1 / 2 (check it), so on
    # y = 0 it is in front of z = 0 for x > 1/2, and the hypotenuse ends cover at x = 1
    assert np.allclose(slope[0, :, 0] + slope[0, :, 1] / 2 - 0.5, slope[0, :, 2])
    assert abs(hid[0][0, 0] - 0.5) < 1e-9 and abs(hid[0][-1, 0] - 1.0) < 1e-10


def test_edge_owner_validation_and_shapes():
    tris = np.array([[[-1, -1, 1.0], [1, -1, 1.0], [0, 1, 1.0]]])
    pts = np.array([[-1, -1, 1.0], [1, -1, 1.0], [0, 0, 0.0], [0.1, 0.1, 0.0]])
    off = np.array([0, 2, 4])
    with pytest.raises(ValueError):
        classify_visibility(pts, off, tris, edge_owner=np.zeros((5, 2), int))
    a = classify_visibility(pts, off, tris, edge_owner=np.array([0, -1]))
    b = classify_visibility(pts, off, tris, edge_owner=np.array([[0, -1], [-1, -1]]))
    assert list(a.hidden) == list(b.hidden) == [False, True]
    eo = mesh_edge_owner(pts, off, tris)
    assert eo.tolist() == [[0, -1], [-1, -1]]
    with pytest.raises(ValueError):
        classify_visibility(pts, np.array([0, 5]), tris)


def test_apply_to_set_keeps_styles_and_clears_inner_trim_flags():
    tri = np.array([[[0.0, -1, 1], [2, -1, 1], [0, 1, 1]]])
    ps = PolylineSet.from_records([[[-1.0, 0.0, 0.0], [3.0, 0.0, 0.0]]], obj=7,
                                  flags=FLAG_TRIM_START | FLAG_TRIM_END)
    vis = classify_visibility(ps.points, ps.offsets, tri)
    out = apply_to_set(ps, vis)
    assert out.n_records == 3 and np.all(out.obj == 7)
    assert list(out.flags) == [FLAG_TRIM_START, 0, FLAG_TRIM_END]


def test_classify_set_keeps_order_and_passes_fills():
    from irilike.illustrate.hidden import classify_set
    from irilike.illustrate.polylines import FLAG_FILL
    tri = np.array([[[0.0, -1, 1], [2, -1, 1], [0, 1, 1]]])
    line = [[-1.0, 0.0, 0.0], [3.0, 0.0, 0.0]]
    ps = PolylineSet.from_records([line, [[0.5, 0.0, 0.0]], line, [[0.2, 0.0, 0.0]]],
                                  obj=[0, 1, 2, 3], flags=[0, 0, FLAG_FILL, 0])
    out, hid = classify_set(ps, tri)
    assert list(out.obj) == [0, 0, 0, 1, 2, 3]
    assert list(hid) == [False, True, False, True, False, True]
    assert out.flags[4] == FLAG_FILL and np.array_equal(out.record(4), ps.record(2))


def test_scene_occluders_from_a_value_tree():
    from hidden_helpers import IRIT_VIEW
    from irilike.geom.primitives import box, sphere
    from irilike.illustrate.hidden import classify_set
    from irilike.illustrate.occluders import leaf_triangles, scene_occluders
    from irilike.model.values import IritList
    b = box([0.0, 0.0, 0.0], 1.0, 1.0, 1.0)
    s = sphere([3.0, 0, 0], 0.5, 8)
    n_sphere = len(leaf_triangles(s, 8)[0])
    occ = scene_occluders(IritList([b, s]), IRIT_VIEW)
    tris, closed, leaf = occ.tris, occ.closed, occ.leaf
    # flat facets stand for themselves; the sphere's, whose corner normals describe a
    # round surface, for one bulging about an edge's sagitta (l * angle / 8) off them
    assert np.allclose(occ.deviation[:12], 0.0, atol=1e-12)
    assert np.all(occ.deviation[12:] > 0.01) and np.all(occ.deviation[12:] < 0.2 * 0.5)
    assert n_sphere > 0 and len(tris) == 12 + n_sphere and closed.all()
    assert (leaf[:12] == 0).all() and (leaf[12:] == 1).all()
    assert np.allclose(tris[:12].reshape(-1, 3), leaf_triangles(b, 8)[0].reshape(-1, 3) @ IRIT_VIEW[:3, :3])
    # the box's own edges against its own triangles: 9 visible, 3 hidden
    from hidden_helpers import cube_mesh
    v, _, edges = cube_mesh()
    w = v @ IRIT_VIEW[:3, :3]
    ps = PolylineSet.from_csr(w[edges.reshape(-1)], np.arange(0, 25, 2))
    out, hid = classify_set(ps, tris, closed=closed)
    assert out.n_records == 12 and int(hid.sum()) == 3
