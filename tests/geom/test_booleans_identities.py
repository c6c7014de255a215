"""Booleans through manifold3d: volume identities, closed results, provenance, errors."""
import math

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import booleans as boo
from irilike.geom import polyops
from irilike.geom import primitives as prim
from irilike.model import transform as tf
from irilike.model.geom import PolyObj

U, ISECT, D = boo.UNION, boo.INTERSECTION, boo.DIFFERENCE


def vol(o):
    return polyops.volume(o)


def watertight(o):
    if o.n_records == 0:
        return True
    m = trimesh.Trimesh(o.verts, o.index.reshape(-1, 3))
    return bool(m.is_watertight and m.is_winding_consistent)


def moved(o, m):
    return tf.transform(o, m)


PAIRS = {
    "box-sphere": (prim.box((-0.5, -0.4, -0.3), 1.1, 0.9, 0.8), prim.sphere((0.4, 0.3, 0.2), 0.6, 24)),
    "sphere-cylinder": (prim.sphere((0.1, 0.0, 0.0), 0.8, 32),
                        moved(prim.cylin((0, 0, -1), (0, 0, 2), 0.35, 3, 20), tf.rot_axis(0, 23) @ tf.rot_axis(1, 11))),
    "box-cylinder": (moved(prim.box((0, 0, 0), 1, 1, 1), tf.rot_vec((1, 2, 3), 17)),
                     prim.cylin((0.3, -0.2, -1), (0.1, 0.2, 3), 0.4, 3, 16)),
    "sphere-sphere": (prim.sphere((0, 0, 0), 1, 20), prim.sphere((0.7, 0.3, 0.1), 0.8, 20)),
}


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_volume_identities(name):
    a, b = PAIRS[name]
    va, vb = vol(a), vol(b)
    union, inter, diff = boo.boolean(a, b, U), boo.boolean(a, b, ISECT), boo.boolean(a, b, D)
    vu, vi, vd = vol(union), vol(inter), vol(diff)
    assert vi > 0.01  # the pair really overlaps
    assert vu == pytest.approx(va + vb - vi, rel=1e-9)
    assert vd == pytest.approx(va - vi, rel=1e-9)
    assert vol(boo.boolean(b, a, D)) == pytest.approx(vb - vi, rel=1e-9)
    for r in (union, inter, diff):
        assert watertight(r)
        assert r.planes.shape == (r.n_records, 4)


def test_coplanar_shared_face():
    a = prim.box((0, 0, 0), 1, 1, 1)
    b = prim.box((1, 0, 0), 1, 1, 1)
    u = boo.boolean(a, b, U)
    assert vol(u) == pytest.approx(2.0, abs=1e-12) and watertight(u)
    lo, hi = polyops.bbox(u)
    assert np.allclose(lo, 0) and np.allclose(hi, [2, 1, 1])
    inter = boo.boolean(a, b, ISECT)
    assert vol(inter) == pytest.approx(0.0, abs=1e-12)
    d = boo.boolean(a, b, D)
    assert vol(d) == pytest.approx(1.0, abs=1e-12) and watertight(d)


def test_coplanar_shared_face_rotated_a_micro_degree():
    a = prim.box((0, 0, 0), 1, 1, 1)
    for axis in range(3):
        b = moved(prim.box((1, 0, 0), 1, 1, 1), tf.rot_axis(axis, 1e-6))
        vi = vol(boo.boolean(a, b, ISECT))
        u, d = boo.boolean(a, b, U), boo.boolean(a, b, D)
        assert vi == pytest.approx(0.0, abs=1e-7)
        assert vol(u) == pytest.approx(vol(a) + vol(b) - vi, abs=1e-9)
        assert vol(d) == pytest.approx(vol(a) - vi, abs=1e-9)
        assert watertight(u) and watertight(d)


def test_irit_csg_demo_box_and_truncated_cone():
    n = 64
    box = prim.box((-1, -0.6, -0.25), 2, 1.2, 0.5)
    cone = prim.con2((0, 0, -1.5), (0, 0, 3), 0.7, 0.3, 3, n)

    def ngon(r):
        return 0.5 * n * r * r * math.sin(2 * math.pi / n)

    def frustum(h, r1, r2):
        a1, a2 = ngon(r1), ngon(r2)
        return h / 3 * (a1 + a2 + math.sqrt(a1 * a2))

    def radius(z):
        return 0.7 + (0.3 - 0.7) * (z + 1.5) / 3

    v_box, v_cone = 1.2, frustum(3, 0.7, 0.3)
    v_in = frustum(0.5, radius(-0.25), radius(0.25))  # the cone piece inside the slab
    want = {("box", D): v_box - v_in, ("cone", D): v_cone - v_in, ("box", U): v_box + v_cone - v_in,
            ("box", ISECT): v_in}
    for (first, op), v in want.items():
        a, b = (box, cone) if first == "box" else (cone, box)
        r = boo.boolean(a, b, op)
        assert vol(r) == pytest.approx(v, rel=1e-9), (first, op)
        assert watertight(r)
        assert polyops.edge_stats(polyops.weld(r)) == (0, 0)


def test_disjoint_operands():
    a = prim.box((0, 0, 0), 1, 1, 1)
    b = prim.sphere((5, 0, 0), 1, 12)
    inter = boo.boolean(a, b, ISECT)
    assert inter.n_records == 0 and inter.kind == "polygons"
    u = boo.boolean(a, b, U)
    assert vol(u) == pytest.approx(1 + vol(b), rel=1e-12) and watertight(u)
    d = boo.boolean(a, b, D)
    assert vol(d) == pytest.approx(1.0, rel=1e-12)


def test_result_keeps_first_attributes_and_face_sources():
    a = prim.box((0, 0, 0), 1, 1, 1)
    a.set_attr("color", 4.0)
    a.name = "base"
    b = prim.sphere((1, 1, 1), 0.5, 16)
    b.set_attr("color", 1.0)
    u = boo.boolean(a, b, U)
    assert u.get_attr("color") == 4.0 and u.name == "base"
    assert set(np.unique(u.source)) == {0, 1}
    # Faces from the box lie on the box's planes; faces from the sphere on its sphere.
    box_faces = u.source == 0
    c = polyops.polygon_centroids(u)
    on_box_plane = np.isclose(c, 0, atol=1e-12) | np.isclose(c, 1, atol=1e-12)
    assert np.all(on_box_plane[box_faces].any(axis=1))
    sph_v = u.verts[u.index.reshape(-1, 3)[~box_faces]]
    assert np.allclose(np.linalg.norm(sph_v - 1, axis=2), 0.5, atol=1e-9)
    # Three operands in a row keep counting: 0, 1, 2.
    c3 = boo.boolean(u, prim.sphere((0, 0, 1), 0.3, 12), U)
    assert set(np.unique(c3.source)) == {0, 1, 2}


def test_internal_edges_mark_split_polygons():
    a = prim.box((0, 0, 0), 1, 1, 1)
    b = prim.box((0.5, 0.5, 0.5), 1, 1, 1)
    u = boo.boolean(a, b, U)
    # Every triangle edge is either a real crease (between different input faces) or internal.
    n = polyops.newell_vectors(u)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    tris = u.index.reshape(-1, 3)
    owner = np.repeat(np.arange(len(tris)), 3)
    a_, b_ = tris.reshape(-1), np.roll(tris, -1, axis=1).reshape(-1)
    key = {(int(x), int(y)): t for x, y, t in zip(a_, b_, owner)}
    for x, y, t, internal in zip(a_, b_, owner, u.internal):
        other = key[(int(y), int(x))]
        coplanar = np.dot(n[t], n[other]) > 1 - 1e-9
        if internal:
            assert coplanar
        elif coplanar:
            # Coplanar but not internal: the two triangles come from different input faces.
            assert u.source[t] != u.source[other]


def test_inside_out_operand_is_a_complement():
    a = prim.box((0, 0, 0), 2, 2, 2)
    b = prim.sphere((1, 1, 1), 0.5, 16)
    nb = boo.inside_out(b)
    assert vol(nb) == pytest.approx(-vol(b))
    assert vol(boo.boolean(a, nb, ISECT)) == pytest.approx(vol(a) - vol(b), rel=1e-9)
    assert vol(boo.boolean(a, nb, D)) == pytest.approx(vol(b), rel=1e-9)
    # a + ~b is the complement of b - a (empty here): an inside-out result.
    na = boo.inside_out(a)
    r = boo.boolean(na, nb, ISECT)   # ~a * ~b = ~(a + b)
    assert vol(r) == pytest.approx(-vol(a), rel=1e-9)


def test_union_all_batch_matches_pairwise():
    balls = [prim.sphere((0.6 * i, 0.1 * i, 0), 0.5, 16) for i in range(5)]
    batch = boo.union_all(balls)
    pair = balls[0]
    for s in balls[1:]:
        pair = boo.boolean(pair, s, U)
    assert vol(batch) == pytest.approx(vol(pair), rel=1e-9)
    assert watertight(batch)
    assert set(np.unique(batch.source)) == set(range(5))


# -- bad operands ------------------------------------------------------------------

def test_open_operand_whose_boundary_crosses_the_other_names_it():
    # A square sheet with two edges inside the box: the curves where it meets the box
    # are not closed; IRIT's Boolean fails there too ("Failed to find vertex").
    a = prim.box((-1, -1, -1), 2, 2, 2)
    sheet = prim.poly([(-0.5, -0.5, 0), (2, -0.5, 0), (2, 2, 0), (-0.5, 2, 0)], False)
    with pytest.raises(boo.BooleanError, match="open right operand are not closed") as e:
        boo.boolean(a, sheet, D)
    assert e.value.operand == 1


def test_open_operand_on_the_others_faces():
    # an uncapped-top cylinder standing in the box's corner, its ends on the box's faces:
    # what is left is its part outside the box (the top still open) and the box's two
    # faces inside it, as in IRIT
    a = prim.box((0, 0, 0), 1, 1, 1)
    cup = prim.cylin((0, 0, 0), (0, 0, 1), 0.3, 1, 6)
    rest = boo.boolean(cup, a, D)
    lo, hi = polyops.bbox(rest)
    assert hi[2] == pytest.approx(1.0) and lo[2] == pytest.approx(0.0)
    assert polyops.area(rest) == pytest.approx(2.1436, abs=1e-4)  # IRIT: 2.1436
    _, inner = polyops.bbox(boo.boolean(cup, a, ISECT))
    assert rest.n_records and inner[0] <= 0.3 + 1e-12


def test_polyline_points_and_empty_operands():
    a = prim.box((0, 0, 0), 1, 1, 1)
    line = prim.poly([(0, 0, 0), (1, 1, 1)], True)
    with pytest.raises(boo.BooleanError, match="right operand is a polyline object"):
        boo.boolean(a, line, ISECT)
    pts = PolyObj("points", [[0, 0, 0]], [0, 1], [0])
    with pytest.raises(boo.BooleanError, match="left operand is a point list"):
        boo.boolean(pts, a, U)
    empty = PolyObj("polygons", np.zeros((0, 3)), [0], [])
    with pytest.raises(boo.BooleanError, match="left operand is empty"):
        boo.boolean(empty, a, U)
    with pytest.raises(boo.BooleanError, match="right operand is a number"):
        boo.boolean(a, 3.0, U)


def test_non_manifold_and_inconsistent_operands():
    a = prim.box((0, 0, 0), 1, 1, 1)
    edge_touch = polyops.merge([a, prim.box((1, 1, 0), 1, 1, 1)])
    with pytest.raises(boo.BooleanError, match="right operand is not a 2-manifold"):
        boo.boolean(prim.sphere((0, 0, 0), 3, 8), edge_touch, U)
    flipped = a.copy()
    idx = a.index.copy()
    idx[0:4] = idx[0:4][::-1]
    flipped.index = idx
    with pytest.raises(boo.BooleanError, match="inconsistent orientation"):
        boo.boolean(flipped, prim.sphere((0, 0, 0), 3, 8), U)


def test_non_finite_vertex():
    a = prim.box((0, 0, 0), 1, 1, 1)
    bad = a.copy()
    v = a.verts.copy()
    v[0, 0] = np.nan
    bad.verts = v
    with pytest.raises(boo.BooleanError, match="non-finite"):
        boo.boolean(a, bad, U)


def test_rounding_differences_are_welded():
    # The same cube built from two vertex sets that differ by 1e-13: still closed.
    a = prim.box((0, 0, 0), 1, 1, 1)
    recs = [a.record(i) + (1e-13 if i % 2 else 0.0) for i in range(a.n_records)]
    soup = PolyObj.from_records("polygons", recs)
    r = boo.boolean(soup, prim.sphere((1, 1, 1), 0.5, 12), U)
    assert vol(r) > 1.0 and watertight(r)


def test_surface_operands_are_tessellated():
    tess = pytest.importorskip("irilike.geom.tessellate")
    ff = pytest.importorskip("irilike.geom.freeform")
    from irilike.model.geom import Surface
    # an open patch through a box splits it as IRIT does: the union is the box's half
    # on the patch's outer side and the patch around it (an open result)
    open_patch = Surface((2, 2), "E3", np.array([[[-1, -1, 0], [2, -1, 0]], [[-1, 2, 0], [2, 2, 0]]], float))
    half = boo.boolean(prim.box((0, 0, -1), 1, 1, 2), open_patch, U)
    assert polyops.area(half) == pytest.approx(5 + 8, rel=1e-9)
    lo, hi = polyops.bbox(half)
    assert np.ptp([lo[2], hi[2]]) == pytest.approx(1.0) and lo[0] == pytest.approx(-1.0)
    assert vol(boo.boolean(prim.box((0, 0, -1), 1, 1, 2), open_patch, ISECT)) == pytest.approx(1.0)
    # A unit sphere surface of revolution against a box holding one octant of it.
    half_circle = moved(ff.arc360(np.zeros(3), 1.0, -90, 90), tf.rot_axis(0, 90))
    ball = ff.surfrev(half_circle)
    ball.set_attr("color", 5.0)
    mesh_volume = vol(tess.surface_triangles(ball, 20))
    box = prim.box((0, 0, 0), 2, 2, 2)
    octant = boo.boolean(box, ball, ISECT, 20)
    assert vol(octant) == pytest.approx(mesh_volume / 8, rel=0.02)
    rest = boo.boolean(ball, box, D, 20)
    assert vol(rest) == pytest.approx(mesh_volume - vol(octant), rel=1e-9)
    assert rest.get_attr("color") == 5.0 and set(np.unique(rest.source)) == {0, 1}
    assert watertight(rest)


@settings(max_examples=15, deadline=None)
@given(st.floats(-1.2, 1.2), st.floats(-1.2, 1.2), st.floats(-1.2, 1.2), st.floats(0.2, 1.0),
       st.floats(0, 90))
def test_identities_hold_for_random_placements(x, y, z, r, angle):
    a = moved(prim.box((-0.5, -0.5, -0.5), 1, 1, 1), tf.rot_vec((1, 1, 0), angle))
    b = prim.sphere((x, y, z), r, 12)
    vi = vol(boo.boolean(a, b, ISECT))
    assert vol(boo.boolean(a, b, U)) == pytest.approx(vol(a) + vol(b) - vi, rel=1e-9, abs=1e-12)
    assert vol(boo.boolean(a, b, D)) == pytest.approx(vol(a) - vi, rel=1e-9, abs=1e-12)
    assert -1e-12 <= vi <= min(vol(a), vol(b)) + 1e-12


def test_union_all_with_a_complement_folds_pairwise():
    a = prim.box((0, 0, 0), 1, 1, 1)
    b = prim.sphere((1, 0.5, 0.5), 0.4, 16)          # half inside a
    c = prim.sphere((5, 0, 0), 0.5, 12)              # far from both
    r = boo.union_all([a, boo.inside_out(b), c])
    # a + ~b + c = ~(b - a) + c = ~((b - a) - c) = ~(b - a): an inside-out solid.
    outside = vol(boo.boolean(b, a, D))
    assert vol(r) == pytest.approx(-outside, rel=1e-9)
    assert watertight(r)


def test_coordinates_keep_double_precision():
    a = prim.box((0.1, 0.2, 0.3), 1.0 / 3.0, 0.7, 0.9)
    b = prim.box((0.3, 0.25, 0.35), 1.0, 1.0, 1.0)
    r = boo.boolean(a, b, D)
    xs = set(np.unique(r.verts[:, 0]))
    # float32 would turn 0.1 into 0.10000000149...: the exact doubles must survive.
    assert 0.1 in xs and 0.3 in xs
    assert np.any(r.verts[:, 1] == 0.25) and np.any(r.verts[:, 2] == 0.35)


def test_a_running_union_stays_in_manifold3d_and_gives_the_solid_of_the_eager_one():
    from irilike.geom.booleans import LazySolid
    pieces = [prim.sphere((0.3 * k, 0.1 * k, 0), 0.4, 16) for k in range(6)]
    lazy = pieces[0]
    eager = pieces[0]
    for p in pieces[1:]:
        lazy = boo.boolean(lazy, p, U)
        # reading back at every step, as before: a plain PolyObj each time
        step = boo.boolean(eager, p, U)
        eager = polyops.merge([step])
    assert isinstance(lazy, LazySolid) and lazy.live() is not None and not lazy._filled
    batch = boo.union_all(pieces)
    for r in (lazy, batch):
        assert polyops.volume(r) == pytest.approx(polyops.volume(eager), rel=1e-9)
        assert polyops.edge_stats(polyops.weld(r)) == (0, 0)
    # every leaf keeps its own source number, left to right, as the batch numbers them
    assert sorted(set(lazy.source.tolist())) == sorted(set(batch.source.tolist())) == list(range(6))
    assert len(np.unique(polyops.internal_face_groups(lazy))) == len(np.unique(polyops.internal_face_groups(batch)))


def test_a_lazy_result_reads_back_once_and_a_changed_array_cuts_it_loose():
    from irilike.geom.booleans import LazySolid
    a = boo.boolean(prim.box((0, 0, 0), 1, 1, 1), prim.box((0.5, 0.5, 0.5), 1, 1, 1), U)
    b = a.copy()
    b.set_attr("color", 3.0)                 # attributes need no polygons
    assert not a._filled and not b._filled and b.get_attr("color") == 3.0 and a.get_attr("color") is None
    n = a.n_records                          # reads back: b shares what a read
    assert b._lazy.poly is not None and b.n_records == n
    assert isinstance(b, LazySolid) and b.live() is not None
    b.verts = b.verts * 2.0                  # a new array: no longer manifold3d's solid
    assert b.live() is None and a.live() is not None
    c = boo.boolean(b, prim.box((0, 0, 0), 0.1, 0.1, 0.1), D)
    assert polyops.volume(c) == pytest.approx(8 * polyops.volume(a) - 0.001)
