"""Primitives: exact volumes/areas of their faceted shapes, closedness, orientation."""
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from irilike.geom import polyops
from irilike.geom import primitives as prim
from irilike.geom.polyops import GeometryError


def ngon_area(r, n):
    return 0.5 * n * r * r * math.sin(2 * math.pi / n)


def frustum(h, a1, a2):
    return h / 3.0 * (a1 + a2 + math.sqrt(a1 * a2))


def closed(obj):
    return polyops.edge_stats(obj) == (0, 0)


def outward(obj):
    """Every polygon normal points away from the centroid of the vertices (convex solids)."""
    c = obj.verts.mean(axis=0)
    n = polyops.newell_vectors(obj)
    return bool(np.all(np.einsum("ij,ij->i", n, polyops.polygon_centroids(obj) - c) > 0))


def test_box_exact_and_closed():
    b = prim.box((1, 2, 3), 2, 3, 4)
    assert b.n_records == 6 and len(b.verts) == 8
    assert polyops.volume(b) == pytest.approx(24.0, abs=1e-12)
    assert polyops.area(b) == pytest.approx(2 * (6 + 8 + 12), abs=1e-12)
    assert closed(b) and outward(b)
    lo, hi = polyops.bbox(b)
    assert np.allclose(lo, [1, 2, 3]) and np.allclose(hi, [3, 5, 7])


def test_box_negative_sizes_still_outward():
    b = prim.box((0, 0, 0), -1, 2, 3)
    assert polyops.volume(b) == pytest.approx(6.0)
    assert outward(b)
    assert np.allclose(b.planes[:, :3], polyops.compute_planes(b)[:, :3])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-3, 3, allow_nan=False), min_size=9, max_size=9))
def test_gbox_volume_is_abs_determinant(vals):
    e = np.array(vals).reshape(3, 3)
    det = np.linalg.det(e)
    assume(abs(det) > 1e-3)
    g = prim.gbox((0.5, -1, 2), *e)
    assert polyops.volume(g) == pytest.approx(abs(det), rel=1e-9)
    assert closed(g) and outward(g)


def test_gbox_flat_is_an_error():
    with pytest.raises(GeometryError, match="coplanar"):
        prim.gbox((0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0))


@pytest.mark.parametrize("n", [4, 7, 20, 64])
def test_cylinder_faceted_exact(n):
    c = prim.cylin((1, 1, 1), (0, 0, 2.5), 0.8, 3, n)
    a = ngon_area(0.8, n)
    assert polyops.volume(c) == pytest.approx(a * 2.5, rel=1e-12)
    side = n * 2 * 0.8 * math.sin(math.pi / n) * 2.5
    assert polyops.area(c) == pytest.approx(2 * a + side, rel=1e-12)
    assert c.n_records == n + 2 and len(c.verts) == 2 * n
    assert closed(c) and outward(c)


def test_cylinder_along_a_slanted_axis_keeps_volume():
    d = np.array([1.0, -2.0, 0.5])
    c = prim.cylin((0, 0, 0), d, 0.3, 3, 16)
    assert polyops.volume(c) == pytest.approx(ngon_area(0.3, 16) * np.linalg.norm(d), rel=1e-12)
    assert outward(c)


def test_cylinder_caps_variants():
    n = 12
    for caps, nrec, boundary in [(0, n, 2 * n), (1, n + 1, n), (2, n + 1, n), (3, n + 2, 0)]:
        c = prim.cylin((0, 0, 0), (0, 0, 1), 1, caps, n)
        assert c.n_records == nrec
        assert polyops.edge_stats(c)[0] == boundary
    bottom = prim.cylin((0, 0, 0), (0, 0, 1), 1, 1, n)
    cap_plane = bottom.planes[-1]
    assert np.allclose(cap_plane, [0, 0, -1, 0])   # faces down, through z = 0
    top = prim.cylin((0, 0, 0), (0, 0, 1), 1, 2, n)
    assert np.allclose(top.planes[-1], [0, 0, 1, -1])


def test_cone_faceted_exact():
    n = 64
    c = prim.cone((0, 0, 0), (0, 0, 3), 1.5, 1, n)
    assert polyops.volume(c) == pytest.approx(ngon_area(1.5, n) * 3 / 3, rel=1e-12)
    slant = math.hypot(3, 1.5 * math.cos(math.pi / n))
    lateral = n * 0.5 * (2 * 1.5 * math.sin(math.pi / n)) * slant
    assert polyops.area(c) == pytest.approx(ngon_area(1.5, n) + lateral, rel=1e-12)
    assert len(c.verts) == n + 1 and closed(c) and outward(c)
    smooth = math.pi * 1.5 ** 2
    assert abs(polyops.volume(c) - smooth) / smooth < 0.005
    open_cone = prim.cone((0, 0, 0), (0, 0, 3), 1.5, 0, n)
    assert polyops.edge_stats(open_cone)[0] == n


def test_con2_frustum_exact_and_within_half_percent():
    n = 64
    c = prim.con2((0, 0, -1), (0, 0, 4), 2, 1, 3, n)
    want = frustum(4, ngon_area(2, n), ngon_area(1, n))
    assert polyops.volume(c) == pytest.approx(want, rel=1e-12)
    smooth = math.pi * 4 / 3 * (4 + 2 + 1)
    assert abs(polyops.volume(c) - smooth) / smooth < 0.005
    assert closed(c) and outward(c)


def test_con2_zero_radius_collapses_to_an_apex():
    c = prim.con2((0, 0, 0), (0, 0, 1), 0, 1, 3, 10)
    assert len(c.verts) == 11 and closed(c) and outward(c)
    assert polyops.volume(c) == pytest.approx(ngon_area(1, 10) / 3, rel=1e-12)


def sphere_faceted_volume(r, n):
    m = max(2, n // 2)
    lat = -math.pi / 2 + np.arange(m + 1) * math.pi / m
    rho, z = r * np.cos(lat), r * np.sin(lat)
    a = 0.5 * n * rho ** 2 * math.sin(2 * math.pi / n)
    return float(np.sum(np.diff(z) / 3 * (a[:-1] + a[1:] + np.sqrt(a[:-1] * a[1:]))))


@pytest.mark.parametrize("n", [4, 9, 32, 64])
def test_sphere_faceted_exact(n):
    s = prim.sphere((1, -2, 0.5), 1.3, n)
    assert polyops.volume(s) == pytest.approx(sphere_faceted_volume(1.3, n), rel=1e-10)
    assert closed(s) and outward(s)
    assert len(s.verts) == (max(2, n // 2) - 1) * n + 2
    assert np.allclose(np.linalg.norm(s.verts - [1, -2, 0.5], axis=1), 1.3)


def test_sphere_converges_to_the_smooth_solid():
    errs = []
    for n in (16, 32, 64):
        s = prim.sphere((0, 0, 0), 1, n)
        errs.append(abs(polyops.volume(s) - 4 * math.pi / 3) / (4 * math.pi / 3))
        a_err = abs(polyops.area(s) - 4 * math.pi) / (4 * math.pi)
    assert errs[0] > errs[1] > errs[2] and errs[2] < 0.005 and a_err < 0.005


def test_torus_faceted_exact():
    n = 64
    t = prim.torus((0, 0, 1), (0, 0, 1), 2.0, 0.5, n)
    want = n * math.sin(2 * math.pi / n) * 2.0 * ngon_area(0.5, n)
    assert polyops.volume(t) == pytest.approx(want, rel=1e-10)
    smooth = 2 * math.pi ** 2 * 2.0 * 0.25
    assert abs(polyops.volume(t) - smooth) / smooth < 0.005
    assert closed(t) and t.n_records == n * n


def test_torus_tilted_axis():
    t = prim.torus((0, 0, 0), (1, 1, 0), 1.0, 0.25, 16)
    w = np.array([1, 1, 0]) / math.sqrt(2)
    # Every vertex is at distance 0.25 from the major circle in the plane normal to w.
    h = t.verts @ w
    rad = np.linalg.norm(t.verts - np.outer(h, w), axis=1)
    assert np.allclose(np.hypot(rad - 1.0, h), 0.25)
    assert polyops.volume(t) > 0 and closed(t)


def test_poly_and_circpoly():
    p = prim.poly([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], False)
    # IRIT's vertex order: the right-hand normal (+z) points inside, our plane outside
    assert p.kind == "polygons" and np.allclose(p.planes[0], [0, 0, -1, 0])
    assert np.allclose(p.verts[p.index], [(0, 1, 0), (1, 1, 0), (1, 0, 0), (0, 0, 0)])
    assert polyops.area(p) == pytest.approx(1.0)
    pl = prim.poly([(0, 0, 0), (1, 1, 1)], True)
    assert pl.kind == "polylines" and pl.planes is None
    c = prim.circpoly((0, 0, 2), (1, 1, 1), 0.5, 24)
    assert c.n_records == 1 and len(c.verts) == 24
    # as IRIT makes it: counter-clockwise about the normal in IRIT's order (its plane +z,
    # checked against IRIT), so our (outward) plane faces -z: the solid lies above
    assert np.allclose(c.planes[0], [0, 0, -1, 1])
    assert polyops.area(c) == pytest.approx(ngon_area(0.5, 24))
    with pytest.raises(GeometryError, match="at least 3"):
        prim.poly([(0, 0, 0), (1, 0, 0)], False)


def test_bad_arguments():
    with pytest.raises(GeometryError, match="zero vector"):
        prim.cylin((0, 0, 0), (0, 0, 0), 1, 3, 8)
    with pytest.raises(GeometryError, match="caps"):
        prim.cylin((0, 0, 0), (0, 0, 1), 1, 5, 8)
    with pytest.raises(GeometryError, match="positive"):
        prim.sphere((0, 0, 0), -1, 8)
    with pytest.raises(GeometryError, match="major radius"):
        prim.torus((0, 0, 0), (0, 0, 1), 1, 2, 8)


def test_extrude_polygon_is_a_closed_prism():
    tri = [(0, 0, 0), (2, 0, 0), (0, 1, 0)]
    for d in [(0, 0, 3), (0, 0, -3), (1, 1, 3)]:
        e = prim.extrude_polygon(tri, d, 3)
        assert polyops.volume(e) == pytest.approx(1.0 * 3, rel=1e-12)
        assert closed(e)
    cw = prim.extrude_polygon(tri[::-1], (0, 0, 3), 3)
    assert polyops.volume(cw) == pytest.approx(3.0)
    sides = prim.extrude_polygon(tri, (0, 0, 1), 0)
    assert sides.n_records == 3 and polyops.edge_stats(sides)[0] == 6
    with pytest.raises(GeometryError, match="plane"):
        prim.extrude_polygon(tri, (1, 0, 0), 3)


def test_revolve_profile_volume_is_pappus_of_the_facets():
    n = 24
    sq = [(2, 0, -0.5), (3, 0, -0.5), (3, 0, 0.5), (2, 0, 0.5)]
    for prof in (sq, sq[::-1]):
        r = prim.revolve_profile(prof, True, n)
        assert polyops.volume(r) == pytest.approx(n * math.sin(2 * math.pi / n) * 1.0 * 2.5, rel=1e-12)
        assert closed(r)
    # A polyline from axis to axis closes up into a solid (one vertex per pole).
    t = np.linspace(-math.pi / 2, math.pi / 2, 9)
    arc = np.stack([np.cos(t), 0 * t, np.sin(t)], axis=1)
    s = prim.revolve_profile(arc, False, 16)
    assert closed(s) and len(s.verts) == 7 * 16 + 2
    assert polyops.volume(s) == pytest.approx(sphere_faceted_volume(1.0, 16), rel=1e-10)


def test_round_primitives_carry_smooth_corner_normals():
    s = prim.sphere((1, 2, 3), 2.0, 12)
    assert s.normals.shape == (len(s.index), 3)
    assert np.allclose(s.normals, (s.verts[s.index] - [1, 2, 3]) / 2.0)
    c = prim.cylin((0, 0, 0), (0, 0, 2), 1.0, 3, 8)
    side = np.diff(c.offsets) == 4
    side_corners = np.repeat(side, np.diff(c.offsets))
    radial = c.verts[c.index] * [1, 1, 0]
    assert np.allclose(c.normals[side_corners], radial[side_corners])
    assert np.allclose(c.normals[~side_corners], np.repeat(c.planes[~side, :3], 8, axis=0))
    k = prim.cone((0, 0, 0), (0, 0, 1), 1.0, 1, 6)
    apex = k.index == len(k.verts) - 1
    rec = np.repeat(np.arange(k.n_records), np.diff(k.offsets))
    assert np.allclose(k.normals[apex], k.planes[rec[apex], :3])  # no smooth normal at the apex
    base_side = (~apex) & (rec < 6)
    want = k.verts[k.index[base_side]] * [1, 1, 0] + [0, 0, 1]      # h * radial + (r1 - r2) * w
    assert np.allclose(k.normals[base_side], want / np.linalg.norm(want, axis=1, keepdims=True))
    t = prim.torus((0, 0, 0), (0, 0, 1), 2.0, 0.5, 10)
    assert np.allclose(np.linalg.norm(t.normals, axis=1), 1.0)
    # Every smooth normal leans the same way as its polygon (outward).
    for o in (s, c, k, t):
        rec = np.repeat(np.arange(o.n_records), np.diff(o.offsets))
        assert np.all(np.einsum("ij,ij->i", o.normals, o.planes[rec, :3]) > 0)
