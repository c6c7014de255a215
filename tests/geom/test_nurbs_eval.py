"""Evaluation kernels: against geomdl, derivatives against finite differences, basis invariants."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import nurbs as nb
from irilike.model.geom import Curve, Surface


def random_knots(rng: np.random.Generator, n: int, k: int) -> np.ndarray:
    inner = np.sort(rng.random(n - k))
    if n - k >= 2:
        inner[1] = inner[0]          # a double knot somewhere
    return np.concatenate([np.zeros(k), inner, np.ones(k)])


def rational_curve(rng: np.random.Generator, k: int, n: int) -> Curve:
    P = rng.uniform(-2, 2, (n, 3))
    w = rng.uniform(0.3, 2.0, n)
    raw = np.concatenate([w[:, None], P * w[:, None]], axis=1)
    return Curve(k, "P3", raw, random_knots(rng, n, k))


def rational_surface(rng: np.random.Generator, ku: int, kv: int, nu: int, nv: int) -> Surface:
    P = rng.uniform(-2, 2, (nv, nu, 3))
    w = rng.uniform(0.3, 2.0, (nv, nu))
    raw = np.concatenate([w[..., None], P * w[..., None]], axis=2)
    return Surface((ku, kv), "P3", raw, random_knots(rng, nu, ku), random_knots(rng, nv, kv))


@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5])
def test_curve_matches_geomdl(degree: int) -> None:
    from geomdl import NURBS
    rng = np.random.default_rng(degree)
    k, n = degree + 1, degree + 5
    crv = rational_curve(rng, k, n)
    w = crv.ctlpts[:, 0]
    ref = NURBS.Curve()
    ref.degree = degree
    ref.ctrlpts = (crv.ctlpts[:, 1:] / w[:, None]).tolist()
    ref.weights = w.tolist()
    ref.knotvector = crv.knots.tolist()
    t = np.linspace(0, 1, 101)
    want = np.array(ref.evaluate_list(t.tolist()))
    assert np.abs(nb.curve_eval(crv, t) - want).max() < 1e-9


@pytest.mark.parametrize("du,dv", [(1, 1), (1, 3), (2, 2), (3, 3), (4, 2), (5, 5)])
def test_surface_matches_geomdl(du: int, dv: int) -> None:
    from geomdl import NURBS
    rng = np.random.default_rng(10 * du + dv)
    ku, kv, nu, nv = du + 1, dv + 1, du + 4, dv + 3
    srf = rational_surface(rng, ku, kv, nu, nv)
    w = srf.ctlpts[..., 0]
    P = srf.ctlpts[..., 1:] / w[..., None]
    ref = NURBS.Surface()
    ref.degree_u, ref.degree_v = du, dv
    ref.ctrlpts_size_u, ref.ctrlpts_size_v = nu, nv
    # geomdl orders control points with v varying fastest
    ref.ctrlpts = P.transpose(1, 0, 2).reshape(-1, 3).tolist()
    ref.weights = w.T.reshape(-1).tolist()
    ref.knotvector_u = srf.knots_u.tolist()
    ref.knotvector_v = srf.knots_v.tolist()
    u = rng.random(40)
    v = rng.random(40)
    want = np.array(ref.evaluate_list(list(zip(u.tolist(), v.tolist()))))
    assert np.abs(nb.surface_eval(srf, u, v) - want).max() < 1e-9
    grid = nb.surface_grid(srf, u[:7], v[:5])
    assert np.abs(grid - nb.surface_eval(srf, np.tile(u[:7], 5), np.repeat(v[:5], 7)).reshape(5, 7, 3)).max() < 1e-12


@pytest.mark.parametrize("k", [2, 3, 4, 5])
def test_rational_curve_derivatives_by_finite_differences(k: int) -> None:
    rng = np.random.default_rng(k + 40)
    crv = rational_curve(rng, k, k + 4)
    knots = np.unique(crv.knots)
    # stay away from knots where higher derivatives jump
    t = np.array([0.5 * (a + b) for a, b in zip(knots[:-1], knots[1:]) if b - a > 1e-3])
    h = 1e-5
    c, d1, d2 = nb.curve_derivs(crv, t, 2)
    fd1 = (nb.curve_eval(crv, t + h) - nb.curve_eval(crv, t - h)) / (2 * h)
    fd2 = (nb.curve_eval(crv, t + h) - 2 * c + nb.curve_eval(crv, t - h)) / h ** 2
    assert np.abs(d1 - fd1).max() < 1e-5 * max(1.0, np.abs(d1).max())
    assert np.abs(d2 - fd2).max() < 1e-3 * max(1.0, np.abs(d2).max())


def test_rational_surface_partials_and_normal() -> None:
    from irilike.geom.tessellate import surface_normals
    rng = np.random.default_rng(7)
    srf = rational_surface(rng, 4, 3, 6, 5)
    u = np.array([0.13, 0.37, 0.61, 0.83])
    v = np.array([0.21, 0.45, 0.72, 0.9])
    s, su, sv = nb.surface_partials(srf, u, v)
    h = 1e-6
    fu = (nb.surface_eval(srf, u + h, v) - nb.surface_eval(srf, u - h, v)) / (2 * h)
    fv = (nb.surface_eval(srf, u, v + h) - nb.surface_eval(srf, u, v - h)) / (2 * h)
    assert np.abs(su - fu).max() < 1e-5 * np.abs(su).max()
    assert np.abs(sv - fv).max() < 1e-5 * np.abs(sv).max()
    n = surface_normals(srf, u, v)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    assert np.abs(np.einsum("ij,ij->i", n, su)).max() < 1e-10 * np.abs(su).max()
    assert np.abs(np.einsum("ij,ij->i", n, sv)).max() < 1e-10 * np.abs(sv).max()


@settings(max_examples=40, deadline=None)
@given(k=hs.integers(1, 6), extra=hs.integers(0, 6), seed=hs.integers(0, 10 ** 6))
def test_basis_is_a_partition_of_unity(k: int, extra: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = k + extra
    kn = random_knots(rng, n, k) if k > 1 else np.concatenate([[0.0], np.sort(rng.random(n - 1)), [1.0]])
    t = np.concatenate([rng.random(30), [0.0, 1.0]])
    B = nb.basis_matrix(kn, k, n, t)
    assert np.all(B >= -1e-15)
    assert np.allclose(B.sum(axis=1), 1.0, atol=1e-12)


def test_periodic_curve_wraps_and_closes() -> None:
    pts = np.array([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], dtype=float)
    crv = Curve(3, "E3", pts, nb.knots_periodic(4, 3), periodic=True)
    t0, t1 = nb.curve_domain(crv)
    assert (t0, t1) == (2.0, 6.0)
    a, b = nb.curve_eval(crv, [t0, t1])
    assert np.allclose(a, b, atol=1e-14)
    d0, d1 = nb.curve_derivs(crv, [t0, t1], 1)[1]
    assert np.allclose(d0, d1, atol=1e-14)     # closed with a continuous tangent


def test_validate_knots_errors() -> None:
    with pytest.raises(nb.NurbsError, match="expected 7"):
        nb.validate_knots(np.arange(6.0), 4, 3)
    with pytest.raises(nb.NurbsError, match="larger than the number"):
        nb.validate_knots(np.arange(9.0), 4, 5)
    with pytest.raises(nb.NurbsError, match="non-decreasing"):
        nb.validate_knots(np.array([0, 0, 0, 2, 1, 3, 3, 3.0]), 5, 3)
    with pytest.raises(nb.NurbsError, match="empty parameter domain"):
        nb.validate_knots(np.zeros(7), 4, 3)
    nb.validate_knots(nb.knots_periodic(4, 3), 4, 3, periodic=True)


def test_grid_evaluation_is_fast_enough() -> None:
    # a 64 x 64 grid of a rational bicubic surface is one numpy computation
    import time
    rng = np.random.default_rng(3)
    srf = rational_surface(rng, 4, 4, 8, 8)
    g = np.linspace(0, 1, 64)
    nb.surface_grid(srf, g, g)
    t = time.perf_counter()
    for _ in range(10):
        nb.surface_grid(srf, g, g)
    assert (time.perf_counter() - t) / 10 < 0.01


@pytest.mark.parametrize("order", [1, 2, 3, 4, 6])
def test_basis_derivatives_match_finite_differences(order: int) -> None:
    rng = np.random.default_rng(order)
    n = 9
    kn = np.concatenate([np.zeros(order), np.sort(rng.random(n - order)), np.ones(order)])
    t = rng.uniform(0.01, 0.99, 200)
    span, vals, ders = nb.basis_funs_d1(kn, order, n, t)
    s0, v0 = nb.basis_funs(kn, order, n, t)
    assert np.array_equal(span, s0) and np.array_equal(vals, v0)
    h = 1e-7
    fd = (nb.basis_matrix(kn, order, n, t + h) - nb.basis_matrix(kn, order, n, t - h)) / (2 * h)
    got = np.zeros((len(t), n))
    np.put_along_axis(got, span[:, None] - order + 1 + np.arange(order), ders, axis=1)
    near_knot = np.min(np.abs(t[:, None] - kn[None, :]), axis=1) < 1e-5
    assert np.abs(got - fd)[~near_knot].max() < 1e-5 * max(1.0, np.abs(fd).max())


def test_paired_partials_agree_with_the_hodograph_grid() -> None:
    # a rational, closed torus and a multi-span open patch: two independent derivative paths
    from irilike.geom import freeform as ff
    from irilike.model.transform import rot_axis, transform, translate
    from irilike.model.values import ptype_rational
    rng = np.random.default_rng(7)
    tor = ff.surfrev(transform(ff.circle(np.zeros(3), 0.4), rot_axis(0, 90.0) @ translate([1, 0, 0])))
    ku, kv = nb.knots_open(5, 3), nb.knots_open(6, 4)
    patch = Surface((3, 4), "E3", rng.normal(size=(6, 5, 3)), knots_u=ku, knots_v=kv)
    for srf in (tor, patch):
        u0, u1, v0, v1 = nb.surface_domain(srf)
        u, v = np.linspace(u0, u1, 7), np.linspace(v0, v1, 5)
        uu, vv = np.meshgrid(u, v)
        _, su, sv = nb.surface_partials(srf, uu.reshape(-1), vv.reshape(-1))
        raw = [nb.surface_grid_raw(srf, u, v, a, b) for a, b in ((0, 0), (1, 0), (0, 1))]
        if ptype_rational(srf.ptype):
            w = raw[0][..., :1]
            pt = raw[0][..., 1:] / w
            gu, gv = ((r[..., 1:] - r[..., :1] * pt) / w for r in raw[1:])
        else:
            gu, gv = raw[1], raw[2]
        assert np.allclose(su, gu.reshape(su.shape), atol=1e-9)
        assert np.allclose(sv, gv.reshape(sv.shape), atol=1e-9)


def test_bezier_knots_take_the_closed_form_basis_and_agree_with_cox_de_boor():
    from irilike.geom import nurbs as nb
    for k in range(1, 8):
        kn = np.array([0.3] * k + [1.7] * k)
        t = np.linspace(0.3, 1.7, 41)
        fast = nb.basis_matrix(kn, k, k, t)
        span, vals = nb.basis_funs(kn, k, k, t)
        slow = np.zeros((len(t), k))
        np.put_along_axis(slow, span[:, None] - k + 1 + np.arange(k)[None, :], vals, axis=1)
        assert np.allclose(fast, slow, atol=1e-14, rtol=0) and np.allclose(fast.sum(axis=1), 1.0)
