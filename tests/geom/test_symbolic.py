"""Symbolic arithmetic of curves and surfaces: the results evaluate to the sums and
products of the operands' values, live in the smallest space (IRIT's knots), and
handle rationals, different domains and discontinuities."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import nurbs as nb
from irilike.geom.freeform import FreeformError
from irilike.geom.freeform import symbolic as sy
from irilike.model.geom import Curve, Surface


def _vals(c: Curve, t: np.ndarray) -> np.ndarray:
    return nb.curve_eval(c, t)


def _apply(op: str, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = max(a.shape[1], b.shape[1], 3 if op == sy.CROSS else 1)
    a = np.pad(a, ((0, 0), (0, d - a.shape[1])))
    b = np.pad(b, ((0, 0), (0, d - b.shape[1])))
    if op == sy.SUM:
        return a + b
    if op == sy.DIFF:
        return a - b
    if op == sy.PROD:
        return a * b
    if op == sy.DOT:
        return np.einsum("ij,ij->i", a, b)[:, None]
    return np.cross(a, b)


_C1 = Curve(3, "E2", np.array([[0, 0], [1, 2], [2, 0], [3, 1]], float),
            np.array([0, 0, 0, 0.5, 1, 1, 1]))
_C2 = Curve(2, "E2", np.array([[1, 1], [2, 3], [0, 1]], float), np.array([0, 0, 0.5, 1, 1]))


def test_product_space_is_irit_s():
    # IRIT: order 4, knots 0^4 0.5^3 1^4 (C1 quadratic times C0 linear is C0 cubic)
    p = sy.curve_op(_C1, _C2, sy.PROD)
    assert p.order == 4 and np.allclose(p.knots, [0, 0, 0, 0, .5, .5, .5, 1, 1, 1, 1])
    # IRIT printed these control points for the same product
    assert np.allclose(p.ctlpts[2], [1.8333333333333, 4.3333333333333])
    s = sy.curve_op(_C1, _C2, sy.SUM)
    assert s.order == 3 and np.allclose(s.knots, [0, 0, 0, .5, .5, 1, 1, 1])


@settings(max_examples=40, deadline=None)
@given(st.sampled_from([sy.SUM, sy.DIFF, sy.PROD, sy.DOT, sy.CROSS]),
       st.integers(1, 4), st.integers(1, 4), st.integers(0, 3), st.integers(0, 3),
       st.booleans(), st.integers(0, 10_000))
def test_curve_ops_evaluate_to_the_operation(op, k1, k2, extra1, extra2, rational, seed):
    rng = np.random.default_rng(seed)

    def rnd(k: int, extra: int, dim: int, rat: bool) -> Curve:
        n = k + extra
        inner = np.sort(rng.uniform(0.05, 0.95, n - k))
        kn = np.concatenate([np.zeros(k), inner, np.ones(k)])
        pts = rng.uniform(-2, 2, (n, dim))
        if rat:
            w = rng.uniform(0.5, 2.0, (n, 1))
            return Curve(k, f"P{dim}", np.hstack([w, w * pts]), kn)
        return Curve(k, f"E{dim}", pts, kn)

    a = rnd(k1, extra1, 3, rational)
    b = rnd(k2, extra2, 2, False)
    r = sy.curve_op(a, b, op)
    t = np.linspace(0, 1, 37)
    want = _apply(op, _vals(a, t), _vals(b, t))
    got = _vals(r, t)
    assert np.allclose(got[:, :want.shape[1]], want, atol=1e-8 * (1 + np.abs(want).max()))


def test_domains_meet_on_their_common_part():
    # c4 is c1 over [0, 2]: the product is c1(t) c4(t) on [0, 1], as IRIT does it
    c4 = Curve(3, "E2", _C1.ctlpts, _C1.knots * 2)
    r = sy.curve_op(_C1, c4, sy.PROD)
    assert nb.curve_domain(r) == (0.0, 1.0)
    assert np.allclose(nb.curve_eval(r, [1.0])[0], [4.5, 1.0])
    far = Curve(2, "E2", _C2.ctlpts, _C2.knots + 5)
    with pytest.raises(FreeformError, match="do not overlap"):
        sy.curve_op(_C1, far, sy.SUM)


def test_discontinuous_curve_is_done_by_pieces():
    jump = Curve(2, "E1", np.array([[0.0], [1.0], [3.0], [4.0]]), np.array([0, 0, .5, .5, 1, 1]))
    r = sy.curve_op(jump, _C1, sy.PROD)
    t = np.array([0.1, 0.3, 0.49, 0.51, 0.8, 1.0])
    want = _apply(sy.PROD, _vals(jump, t), _vals(_C1, t))
    assert np.allclose(_vals(r, t), want)


def test_vector_constant_dot():
    v = sy.constant_curve(np.array([1.0, 2.0, 3.0]), _C1)
    r = sy.curve_op(_C1, v, sy.DOT)
    assert r.order == _C1.order and r.ptype == "E1"
    t = np.linspace(0, 1, 9)
    assert np.allclose(_vals(r, t)[:, 0], _vals(_C1, t) @ [1.0, 2.0])


def _surface(rng: np.random.Generator, ku: int, kv: int, rational: bool) -> Surface:
    nu, nv = ku + 2, kv + 1
    tu = np.concatenate([np.zeros(ku), [0.3, 0.6], np.ones(ku)])
    tv = np.concatenate([np.zeros(kv), [0.5], np.ones(kv)])
    pts = rng.uniform(-1, 1, (nv, nu, 3))
    if rational:
        w = rng.uniform(0.5, 2.0, (nv, nu, 1))
        return Surface((ku, kv), "P3", np.concatenate([w, w * pts], axis=2), tu, tv)
    return Surface((ku, kv), "E3", pts, tu, tv)


@pytest.mark.parametrize("op", [sy.SUM, sy.PROD, sy.DOT, sy.CROSS])
def test_surface_ops_evaluate_to_the_operation(op):
    rng = np.random.default_rng(7)
    a, b = _surface(rng, 3, 2, True), _surface(rng, 2, 3, False)
    r = sy.surface_op(a, b, op)
    u, v = np.linspace(0, 1, 7), np.linspace(0, 1, 5)
    ga, gb = nb.surface_grid(a, u, v).reshape(-1, 3), nb.surface_grid(b, u, v).reshape(-1, 3)
    gr = nb.surface_grid(r, u, v).reshape(len(u) * len(v), -1)
    want = _apply(op, ga, gb)
    assert np.allclose(gr, want, atol=1e-8)


def test_normal_surface_of_a_rational_surface_of_revolution():
    # a quarter-circle cylinder patch (C0 knots of a rational: the derivative jumps)
    w = np.sqrt(0.5)
    ring = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0]], float)
    wt = np.array([1, w, 1, w, 1])
    rows = [np.column_stack([wt, wt * ring[:, 0], wt * ring[:, 1], wt * z]) for z in (0.0, 2.0)]
    s = Surface((3, 2), "P3", np.stack(rows), np.array([0, 0, 0, 1, 1, 2, 2, 2], float),
                np.array([0, 0, 1, 1], float))
    from irilike.geom.freeform import DIR_U, DIR_V, sderive
    n = sy.surface_op(sderive(s, DIR_U), sderive(s, DIR_V), sy.CROSS)
    u = np.array([0.2, 0.5, 1.5, 1.9])
    v = np.array([0.3])
    nn = nb.surface_grid(n, u, v)[0]
    p = nb.surface_grid(s, u, v)[0]
    # the normal of a cylinder about z is radial
    radial = np.column_stack([p[:, 0], p[:, 1], np.zeros(len(u))])
    cos = np.einsum("ij,ij->i", nn, radial) / np.linalg.norm(nn, axis=1) / np.linalg.norm(radial, axis=1)
    assert np.allclose(np.abs(cos), 1.0, atol=1e-9)


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 5), st.integers(0, 4), st.integers(0, 10_000))
def test_blossom_gives_control_points_and_curve_points(k, extra, seed):
    rng = np.random.default_rng(seed)
    n = k + extra
    # a floating (unclamped) knot vector with a repeated knot now and then
    kn = np.sort(np.round(rng.uniform(0, 10, n + k), 1))
    kn += np.arange(n + k) * 1e-3 * (np.diff(kn, prepend=-1) == 0)   # no k-fold knots
    pts = rng.uniform(-1, 1, (n, 2))
    lo, hi = kn[k - 1], kn[n]
    if not hi > lo:
        return
    for i in range(n):
        nbhd = kn[i + 1:i + k]
        # the pieces a control point belongs to: spans i .. i + k - 1 within the domain
        mean = nbhd.mean() if k > 1 else lo
        span = int(nb.find_spans(kn, k, n, np.array([mean]))[0])
        if i <= span <= i + k - 1:
            assert np.allclose(sy.blossom_curve(kn, k, pts, nbhd), pts[i])
    t = rng.uniform(lo, hi, 5)
    c = Curve(k, "E2", pts, kn)
    for x in t:
        assert np.allclose(sy.blossom_curve(kn, k, pts, np.full(k - 1, x)), nb.curve_eval(c, [x])[0])
    if k > 2:
        u = rng.uniform(lo, hi, k - 1)
        assert np.allclose(sy.blossom_curve(kn, k, pts, u), sy.blossom_curve(kn, k, pts, u[::-1]))


def _circle(r: float, c=(0.0, 0.0)) -> Curve:
    w = np.sqrt(0.5)
    sq = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]], float)
    wt = np.array([1, w, 1, w, 1, w, 1, w, 1])
    p = np.column_stack([wt, wt * (c[0] + r * sq[:, 0]), wt * (c[1] + r * sq[:, 1])])
    return Curve(3, "P2", p, np.array([0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4], float))


@pytest.mark.parametrize("r", [0.5, 1.1, 3.0])
def test_dual_of_a_circle_is_the_circle_of_inverse_radius(r):
    d = sy.dual_curve(_circle(r))
    # IRIT's order and C0 joins at the quarters: order 6, interior knots 5 times
    assert d.order == 6 and list(np.unique(d.knots[6:-6], return_counts=True)[1]) == [5, 5, 5]
    pts = nb.curve_eval(d, np.linspace(0, 4, 41))
    assert np.allclose(np.linalg.norm(pts, axis=1), 1.0 / r)


def test_dual_of_a_polyline_jumps_at_its_corners_and_maps_lines_to_points():
    poly = Curve(2, "E2", np.array([[0, 0], [1, 0.2], [1, 1]], float), np.array([0, 0, .5, 1, 1]))
    d = sy.dual_curve(poly)
    assert d.order == 2 and list(d.knots) == [0, 0, .5, .5, 1, 1]
    # the line through (0, 0) and (1, 0.2) has no finite dual (it meets the origin): w = 0;
    # the line x = 1 is the point (-1, 0) (n = (-1, 0), c = 1)
    assert np.allclose(d.ctlpts[:2, 0], 0)
    assert np.allclose(nb.curve_eval(d, [0.75])[0], [-1, 0])


def test_dual_of_a_sphere_is_the_sphere_of_inverse_radius():
    w = np.sqrt(0.5)
    # an octant of the sphere of radius 2: the product of two rational quarter arcs
    ring = np.array([[1, 0], [1, 1], [0, 1]], float)        # (x, y), round z
    prof = np.array([[0, 1], [1, 1], [1, 0]], float)        # (radius, z), pole down
    wt = np.array([1, w, 1])
    pts = np.zeros((3, 3, 4))
    for j in range(3):
        for i in range(3):
            x = 2 * np.array([ring[i, 0] * prof[j, 0], ring[i, 1] * prof[j, 0], prof[j, 1]])
            pts[j, i] = wt[i] * wt[j] * np.array([1.0, *x])
    s = Surface((3, 3), "P3", pts)
    grid = np.linspace(0, 1, 5)
    assert np.allclose(np.linalg.norm(nb.surface_grid(s, grid, grid), axis=2), 2)
    d = sy.dual_surface(s)
    assert d.orders == (11, 11)           # IRIT's orders for a rational biquadratic
    g = nb.surface_grid(d, np.linspace(0.05, 0.95, 5), np.linspace(0.05, 0.95, 5))
    assert np.allclose(np.linalg.norm(g, axis=2), 0.5, atol=1e-8)


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 5), st.integers(0, 4), st.integers(0, 10_000))
def test_the_integral_s_derivative_is_the_curve(k, extra, seed):
    rng = np.random.default_rng(seed)
    n = k + extra
    kn = np.concatenate([np.zeros(k), np.sort(rng.uniform(0.1, 0.9, n - k)), np.ones(k)])
    pts = rng.uniform(-1, 1, (n, 2))
    ikn, q = sy.integral(kn, k, pts)
    c, i = Curve(k, "E2", pts, kn), Curve(k + 1, "E2", q, ikn)
    t = np.linspace(0, 1, 23)
    assert np.allclose(nb.curve_derivs(i, t, 1)[1], nb.curve_eval(c, t), atol=1e-9)
    assert np.allclose(nb.curve_eval(i, [0.0]), 0)
