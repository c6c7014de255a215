"""Tessellation contract: sampled curves, isocurves, welded triangle meshes."""
from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.geom import tessellate as ts
from irilike.model.geom import Surface
from irilike.model.transform import rot_axis, transform, translate
from irilike.model.values import CtlPt


def E3(x: float, y: float, z: float) -> CtlPt:
    return CtlPt("E3", [x, y, z])


def torus(R: float = 2.0, r: float = 0.5) -> Surface:
    c = transform(transform(ff.circle((0, 0, 0), r), rot_axis(0, 90)), translate([R, 0, 0]))
    return ff.surfrev(c)


def as_trimesh(p) -> trimesh.Trimesh:
    assert p.kind == "polygons" and p.is_triangles()
    return trimesh.Trimesh(p.verts, p.index.reshape(-1, 3), process=False)


@pytest.mark.parametrize("res", [8, 20, 33])
def test_torus_is_watertight_and_outward(res: int) -> None:
    m = as_trimesh(ts.surface_triangles(torus(), res))
    assert m.is_watertight and m.is_winding_consistent
    exact = 2 * math.pi ** 2 * 2.0 * 0.25
    assert m.volume > 0 and abs(m.volume - exact) / exact < (0.08 if res == 8 else 0.02)
    assert m.euler_number == 0


def test_closed_surfrev_with_poles_is_watertight() -> None:
    profile = ff.join_ctlpt(ff.join_ctlpt(ff.join_ctlpt(E3(0, 0, -1), E3(1, 0, -1)), E3(1, 0, 1)),
                            E3(0, 0, 1))
    m = as_trimesh(ts.surface_triangles(ff.surfrev(profile), 20))
    assert m.is_watertight and m.euler_number == 2
    assert m.volume == pytest.approx(2 * math.pi, rel=0.03)
    # a sphere from a half circle: poles on the axis
    half = transform(ff.arc360((0, 0, 0), 1.0, -90, 90), rot_axis(0, 90))
    s = as_trimesh(ts.surface_triangles(ff.surfrev(half), 20))
    assert s.is_watertight and s.volume == pytest.approx(4 / 3 * math.pi, rel=0.02)


def test_exact_normals_on_a_sphere() -> None:
    half = transform(ff.arc360((0, 0, 0), 1.0, -90, 90), rot_axis(0, 90))
    p = ts.surface_triangles(ff.surfrev(half), 16, normals=True)
    corners = p.verts[p.index]
    assert p.normals.shape == corners.shape
    assert np.allclose(np.linalg.norm(p.normals, axis=1), 1, atol=1e-9)
    # outward unit normal of the unit sphere is the position itself (poles included)
    assert np.abs(p.normals - corners).max() < 1e-6


def test_open_patch_triangles() -> None:
    rng = np.random.default_rng(0)
    s = Surface((4, 4), "E3", rng.random((4, 4, 3)))
    p = ts.surface_triangles(s, 10)
    per = 5
    assert len(p.verts) == (per + 1) ** 2 and p.n_records == 2 * per * per
    m = as_trimesh(p)
    assert not m.is_watertight and m.is_winding_consistent


def test_isocurve_counts_and_seams() -> None:
    rng = np.random.default_rng(1)
    patch = Surface((3, 3), "E3", rng.random((3, 3, 3)))
    pts, off = ts.surface_isocurves(patch, 5, 5, 16)
    assert len(off) == 11 and pts.shape == (10 * 16, 3) and off.dtype == np.int64
    # the first constant-u curve is the u = 0 boundary, the last the u = 1 boundary
    assert np.abs(pts[:16] - nb.surface_grid(patch, [0.0], np.linspace(0, 1, 16))[:, 0]).max() < 1e-12
    assert np.abs(pts[4 * 16:5 * 16] - nb.surface_grid(patch, [1.0], np.linspace(0, 1, 16))[:, 0]).max() < 1e-12
    # a torus is closed both ways: IRIT's placement puts u at 0, 1, 1, 4 and v at 0, 1, 4
    # (the breaks of the rational circles first); coincident curves and the seam once
    pts, off = ts.surface_isocurves(torus(), 4, 3, 12)
    curves = [pts[off[i]:off[i + 1]] for i in range(len(off) - 1)]
    assert len(curves) == 4
    firsts = np.array([c[0] for c in curves[:2]])
    assert len(np.unique(np.round(firsts, 9), axis=0)) == 2
    pts, off = ts.surface_isocurves(torus(), 8, 8, 12)
    assert len(off) - 1 == 14      # 0, 0.5, 1, 1.5, 2, 2.5, 3 and the seam (4) once: 7 a way


def test_sample_curve_pads_to_3d() -> None:
    c = ff.cbspline(3, [CtlPt("E2", [0, 0]), CtlPt("E2", [1, 1]), CtlPt("E2", [2, 0])], nb.KV_OPEN)
    p = ts.sample_curve(c, 7)
    assert p.shape == (7, 3) and np.all(p[:, 2] == 0)
    assert np.allclose(p[0], [0, 0, 0]) and np.allclose(p[-1], [2, 0, 0])


@pytest.mark.parametrize("tol", [1e-2, 1e-4])
def test_adaptive_polyline_meets_the_tolerance(tol: float) -> None:
    c = ff.circle((0, 0, 0), 1.0)
    p = ts.curve_polyline_adaptive(c, tol)
    # chord sagitta of a unit circle: 1 - cos(half angle)
    ang = np.arctan2(p[:, 1], p[:, 0])
    step = np.abs(np.diff(np.unwrap(ang)))
    assert np.all(1 - np.cos(step / 2) <= tol * 1.01)
    assert np.abs(np.linalg.norm(p, axis=1) - 1).max() < 1e-12
    assert len(p) < 4 * math.pi / math.sqrt(8 * tol) + 20   # not wastefully dense


def test_polyline_keeps_corners() -> None:
    c = ff.join_ctlpt(ff.join_ctlpt(E3(0, 0, 0), E3(1, 0, 0)), E3(1, 1, 0))
    p = ts.curve_polyline_adaptive(c, 1e-3)
    assert any(np.allclose(q, [1, 0, 0]) for q in p)
    f = ts.freeform_polylines(c, 10)
    assert f.kind == "polylines" and f.n_records == 1
    assert any(np.allclose(q, [1, 0, 0]) for q in f.verts)
    s = ts.freeform_polylines(torus(), 20)
    assert s.n_records == 18     # 10 a way, placed as IRIT does: 9 distinct, the seam once


def test_million_points_under_a_second() -> None:
    import time
    rng = np.random.default_rng(2)
    patches = [Surface((4, 4), "E3", rng.random((4, 4, 3))) for _ in range(32)]
    g = np.linspace(0, 1, 180)
    t = time.perf_counter()
    total = sum(nb.surface_grid(s, g, g).shape[0] * 180 for s in patches)
    dt = time.perf_counter() - t
    assert total == 32 * 180 * 180
    assert dt < 1.5   # about 0.1 s measured; generous for slow CI machines


def test_isocurve_params_name_every_isocurve_point() -> None:
    for srf in (torus(), Surface((3, 4), "E3", np.random.default_rng(2).random((4, 3, 3)))):
        pts, off = ts.surface_isocurves(srf, 4, 3, 9)
        uv = ts.isocurve_params(srf, 4, 3, 9)
        assert uv.shape == (len(pts), 2)
        assert np.abs(nb.pad3(nb.surface_eval(srf, uv[:, 0], uv[:, 1])) - pts).max() < 1e-12


def test_orientation_of_closed_and_open_surfaces() -> None:
    closed, sign = ts.surface_orientation(torus())
    assert closed
    # the sign turns du x dv outward: the same as the tessellation does
    m = ts.surface_triangles(torus(), 12, normals=True)
    p = np.array([[2.5, 0.0, 0.0]])
    uv = np.array([[0.0, 0.0]])
    n = ts.surface_normals(torus(), uv[:, 0], uv[:, 1]) * sign
    at = nb.pad3(nb.surface_eval(torus(), uv[:, 0], uv[:, 1]))
    assert np.allclose(at, p, atol=1e-9) and n[0, 0] > 0.99         # outward at the outer rim
    corners = m.verts[m.index]
    k = np.argmin(np.linalg.norm(corners - p, axis=1))
    assert np.dot(m.normals[k], n[0]) > 0.99                          # the tessellation's too
    assert ts.surface_orientation(Surface((4, 4), "E3", np.random.default_rng(0).random((4, 4, 3)))) \
        == (False, 1)


def test_facets_follow_bending_and_contours() -> None:
    t = torus()
    plain, mids, closed = ts.surface_facets(t, 8)
    assert closed and mids.shape == (len(plain), 3)
    # the centre points lie on the torus; the facets stray from it
    rho = np.hypot(mids[:, 0], mids[:, 1])
    assert np.allclose((rho - 2.0) ** 2 + mids[:, 2] ** 2, 0.25, atol=1e-9)
    n = np.cross(plain[:, 1] - plain[:, 0], plain[:, 2] - plain[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    dev = np.abs(np.einsum("ij,ij->i", mids - plain[:, 0], n))
    flat, fmids, _ = ts.surface_facets(t, 8, flatness=0.25 * dev.max())
    fn = np.cross(flat[:, 1] - flat[:, 0], flat[:, 2] - flat[:, 0])
    fn /= np.linalg.norm(fn, axis=1)[:, None]
    assert len(flat) > len(plain)
    assert np.abs(np.einsum("ij,ij->i", fmids - flat[:, 0], fn)).max() < 0.5 * dev.max()
    # seen along z, the contours are the circles rho = 1.5 and 2.5: only the grid cells
    # across them are added again, four times finer
    look = ts.surface_facets(t, 8, facing=lambda p, nn: nn[:, 2], refine=4)[0]
    extra = look[len(plain):]
    assert len(extra) > 0 and len(extra) % 32 == 0
    assert np.all(np.abs(extra[..., 2]).min(axis=1) < 0.2)          # all at the contours


def test_open_boundaries_get_caps_out_to_the_true_curve() -> None:
    # a flat quarter annulus, radii 0.5 and 1: its outer arc bulges out of its chords
    # (capped), its inner arc into the facets (left alone)
    w = np.sqrt(0.5)
    arc = np.array([[1.0, 1.0, 0.0, 0.0], [w, w, w, 0.0], [1.0, 0.0, 1.0, 0.0]])
    net = np.stack([arc * [1, 0.5, 0.5, 0.5], arc])                  # rows v = 0, v = 1
    srf = Surface((3, 2), "P3", net)
    tris, mids, closed = ts.surface_facets(srf, 8)
    plain = ts.surface_triangles(srf, 8)
    caps = tris[plain.n_records:]
    assert not closed and len(caps) > 0
    assert np.allclose(np.linalg.norm(caps[:, 2, :2], axis=1), 1.0)      # tips on the arc
    n = np.cross(caps[:, 1] - caps[:, 0], caps[:, 2] - caps[:, 0])
    base = tris[:plain.n_records]
    nb_ = np.cross(base[:, 1] - base[:, 0], base[:, 2] - base[:, 0])
    assert np.all(np.sign(n[:, 2]) == np.sign(nb_[0, 2]))               # wound alike
    # just inside the true arc, between two grid points: only a cap covers it
    tip = caps[0, 2]
    probe = tip * (1 - 1e-4)

    def covers(t: np.ndarray, p: np.ndarray) -> np.ndarray:
        a, b, c = t[:, 0, :2], t[:, 1, :2], t[:, 2, :2]
        def d(u, v, q):
            return (v[:, 0] - u[:, 0]) * (q[1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (q[0] - u[:, 0])
        s1, s2, s3 = d(a, b, p), d(b, c, p), d(c, a, p)
        return ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))

    assert not covers(base, probe[:2]).any() and covers(caps, probe[:2]).any()
