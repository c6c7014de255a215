"""Polygon utilities: measures, triangulation, convex split, merge, weld, sizeof/coord."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import polyops
from irilike.geom import primitives as prim
from irilike.geom.polyops import GeometryError
from irilike.model.geom import PolyObj
from irilike.model.values import Point

L_SHAPE = [(0, 0, 0), (2, 0, 0), (2, 1, 0), (1, 1, 0), (1, 2, 0), (0, 2, 0)]


def test_newell_area_and_plane_of_a_tilted_polygon():
    sq = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], float)
    rot = np.array([[1, 0, 0], [0, math.cos(0.3), math.sin(0.3)], [0, -math.sin(0.3), math.cos(0.3)]])
    p = prim.poly(sq @ rot + [5, 5, 5], False)
    assert polyops.area(p) == pytest.approx(1.0)
    n = p.planes[0, :3]
    # poly takes IRIT's order (right-hand normal pointing inside): our outward plane is its reverse
    assert np.allclose(n, np.array([0, 0, -1]) @ rot)
    assert np.allclose(p.verts @ n + p.planes[0, 3], 0)


def test_volume_sign_follows_orientation():
    b = prim.box((0, 0, 0), 1, 2, 3)
    assert polyops.volume(b) == pytest.approx(6)
    assert polyops.volume(polyops.reverse_records(b)) == pytest.approx(-6)
    assert polyops.area(prim.poly([(0, 0, 0), (1, 1, 1)], True)) == 0.0


def test_convex_mask_and_triangulation_of_non_convex():
    obj = polyops.merge([prim.poly(L_SHAPE, False), prim.box((5, 0, 0), 1, 1, 1)], track=False)
    mask = polyops.convex_mask(obj)
    assert list(mask) == [False] + [True] * 6
    tri = polyops.triangulate(obj)
    assert tri.is_triangles()
    assert tri.n_records == 4 + 6 * 2
    assert polyops.area(tri) == pytest.approx(polyops.area(obj))
    # Every triangle keeps its polygon's orientation.
    assert np.all(np.einsum("ij,ij->i", polyops.newell_vectors(tri), tri.planes[:, :3]) > 0)
    # Diagonals are internal: 3 in the L (6 corners), 1 per square.
    assert tri.internal.sum() == 2 * 3 + 2 * 6
    assert polyops.volume(polyops.triangulate(prim.box((0, 0, 0), 1, 2, 3))) == pytest.approx(6)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.3, 2.0), min_size=5, max_size=14))
def test_star_polygon_triangulation_keeps_area(radii):
    n = len(radii)
    t = np.arange(n) * 2 * math.pi / n
    pts = np.stack([np.array(radii) * np.cos(t), np.array(radii) * np.sin(t), np.zeros(n)], axis=1)
    p = prim.poly(pts, False)
    tri = polyops.triangulate(p)
    assert tri.n_records == n - 2
    assert polyops.area(tri) == pytest.approx(polyops.area(p), rel=1e-9)
    assert np.all(polyops.newell_vectors(tri)[:, 2] < 1e-12)  # IRIT's order given: faces -z


def test_convex_splits_only_the_non_convex_polygons():
    obj = polyops.merge([prim.poly(L_SHAPE, False), prim.poly([(0, 0, 1), (1, 0, 1), (1, 1, 1)], False)],
                        track=False)
    c = polyops.convex(obj)
    assert polyops.convex_mask(c).all()
    assert c.n_records == 1 + 2          # the L becomes two quadrilaterals
    assert sorted(np.diff(c.offsets)) == [3, 4, 4]
    assert polyops.area(c) == pytest.approx(polyops.area(obj))
    assert c.internal.sum() == 2         # the one new diagonal, seen from both pieces
    b = prim.box((0, 0, 0), 1, 1, 1)
    assert polyops.convex(b).n_records == 6


def test_merge_records_sources_and_attributes():
    a, b = prim.box((0, 0, 0), 1, 1, 1), prim.box((3, 0, 0), 1, 1, 1)
    a.set_attr("color", 2.0)
    m = polyops.merge([a, b])
    assert m.n_records == 12 and len(m.verts) == 16
    assert list(m.source) == [0] * 6 + [1] * 6
    assert m.get_attr("color") == 2.0
    assert polyops.volume(m) == pytest.approx(2.0)
    with pytest.raises(GeometryError, match="cannot merge"):
        polyops.merge([a, prim.poly([(0, 0, 0), (1, 0, 0)], True)])


def test_weld_exact_and_with_tolerance():
    b = prim.box((0, 0, 0), 1, 1, 1)
    soup = PolyObj.from_records("polygons", b.records())
    assert len(soup.verts) == 24 and polyops.edge_stats(soup)[0] == 24
    w = polyops.weld(soup)
    assert len(w.verts) == 8 and polyops.edge_stats(w) == (0, 0)
    jitter = PolyObj.from_records("polygons", [r + 1e-10 * (i % 3) for i, r in enumerate(b.records())])
    assert polyops.edge_stats(polyops.weld(jitter))[0] > 0
    wt = polyops.weld(jitter, 1e-8)
    assert len(wt.verts) == 8 and polyops.edge_stats(wt) == (0, 0)


def _brute_components(v: np.ndarray, tol: float) -> np.ndarray:
    """Per point: the smallest point joined to it by a chain of steps of at most tol."""
    d = np.linalg.norm(v[:, None] - v[None], axis=2) <= tol
    label = np.arange(len(v))
    for _ in range(len(v)):
        label = np.array([label[row].min() for row in d])
    return label


coords = st.floats(-2, 2, allow_nan=False).map(lambda x: round(x, 2))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(coords, coords, coords), min_size=1, max_size=40),
       st.lists(st.tuples(st.integers(0, 39), st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)), max_size=30),
       st.sampled_from([1e-9, 1e-3, 0.015, 0.3]))
def test_close_pairs_join_what_a_brute_force_search_joins(pts, jitter, tol):
    v = np.array(pts, float)
    # near copies of some points, a fraction of tol away (some beyond it)
    extra = [v[i % len(v)] + 0.9 * tol * np.array([a, b, c]) for i, a, b, c in jitter]
    v = np.concatenate([v, np.array(extra).reshape(-1, 3)])
    a, b = polyops.close_pairs(v, tol)
    assert np.all(np.linalg.norm(v[a] - v[b], axis=1) <= tol)
    got = polyops.component_labels(len(v), a, b)
    assert np.array_equal(got, _brute_components(v, tol))


def test_weld_drops_collapsed_polygons():
    p = PolyObj("polygons", [[0, 0, 0], [1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0], [1, 0, 0]],
                [0, 4, 6], [0, 1, 2, 3, 4, 5])
    w = polyops.weld(p)
    assert w.n_records == 1 and list(np.diff(w.offsets)) == [3]


def test_edge_stats_counts():
    assert polyops.edge_stats(prim.cylin((0, 0, 0), (0, 0, 1), 1, 0, 10)) == (20, 0)
    two = polyops.merge([prim.box((0, 0, 0), 1, 1, 1), prim.box((1, 1, 0), 1, 1, 1)])
    assert polyops.edge_stats(polyops.weld(two)) == (0, 1)


def test_bbox_and_irit_sizeof_coord():
    b = prim.box((-1, 0, 2), 2, 3, 1)
    lo, hi = polyops.bbox(b)
    assert list(lo) == [-1, 0, 2] and list(hi) == [1, 3, 3]
    assert polyops.poly_sizeof(b) == 6
    face = polyops.poly_coord(b, 2)
    assert isinstance(face, PolyObj) and face.n_records == 1 and len(face.verts) == 4
    assert polyops.poly_sizeof(face) == 4
    v = polyops.poly_coord(face, 1)
    assert isinstance(v, Point)
    assert np.allclose(v.xyz, face.verts[face.index[1]])
    with pytest.raises(IndexError):
        polyops.poly_coord(b, 6)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.2, 2.0), min_size=4, max_size=16))
def test_convex_pieces_of_star_polygons(radii):
    n = len(radii)
    t = np.arange(n) * 2 * math.pi / n
    pts = np.stack([np.array(radii) * np.cos(t), np.array(radii) * np.sin(t), np.full(n, 0.5)], axis=1)
    p = prim.poly(pts, False)
    c = polyops.convex(p)
    assert polyops.convex_mask(c).all()
    assert polyops.area(c) == pytest.approx(polyops.area(p), rel=1e-9)
    assert c.n_records <= n - 2
    assert np.allclose(c.planes, p.planes[0])
    used = {tuple(v) for v in c.verts[c.index]}
    assert used <= {tuple(v) for v in p.verts}   # no new vertices


def test_convex_keeps_a_solid_closed():
    prism = prim.extrude_polygon(L_SHAPE, (0, 0, 1), 3)
    assert not polyops.convex_mask(prism).all()
    c = polyops.convex(prism)
    assert polyops.convex_mask(c).all()
    assert c.n_records == 6 + 2 * 2
    assert polyops.edge_stats(c) == (0, 0)          # one shared vertex array, still closed
    assert polyops.volume(c) == pytest.approx(3.0)


def test_merge_fills_missing_normals_with_polygon_normals():
    s = prim.sphere((0, 0, 0), 1, 8)
    b = prim.box((3, 0, 0), 1, 1, 1)
    b.normals = None
    m = polyops.merge([s, b])
    assert m.normals.shape == (len(m.index), 3)
    box_part = m.normals[len(s.index):]
    assert np.allclose(box_part, np.repeat(b.planes[:, :3], 4, axis=0))
    t = polyops.triangulate(m)
    assert t.normals.shape == (len(t.index), 3)
    assert np.allclose(np.linalg.norm(t.normals, axis=1), 1.0)
