"""Shape-preserving operations: refine, raise, divide, region, reparam, derive, reverse."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.model.geom import Curve, Surface
from irilike.model.values import CtlPt


def _knots(rng: np.random.Generator, n: int, k: int) -> np.ndarray:
    inner = np.sort(rng.random(n - k))
    if n - k >= 2:
        inner[1] = inner[0]          # a double knot somewhere
    return np.concatenate([np.zeros(k), inner, np.ones(k)])


def rational_curve(rng: np.random.Generator, k: int, n: int) -> Curve:
    w = rng.uniform(0.3, 2.0, n)
    raw = np.concatenate([w[:, None], rng.uniform(-2, 2, (n, 3)) * w[:, None]], axis=1)
    return Curve(k, "P3", raw, _knots(rng, n, k))


def rational_surface(rng: np.random.Generator, ku: int, kv: int, nu: int, nv: int) -> Surface:
    w = rng.uniform(0.3, 2.0, (nv, nu))
    raw = np.concatenate([w[..., None], rng.uniform(-2, 2, (nv, nu, 3)) * w[..., None]], axis=2)
    return Surface((ku, kv), "P3", raw, _knots(rng, nu, ku), _knots(rng, nv, kv))


def dense(crv: Curve, t0: float | None = None, t1: float | None = None, n: int = 301) -> np.ndarray:
    a, b = nb.curve_domain(crv)
    return nb.curve_eval(crv, np.linspace(a if t0 is None else t0, b if t1 is None else t1, n))


def curve_at(crv: Curve, other: Curve, n: int = 301) -> float:
    """Largest distance between two parametrizations over the same domain."""
    return float(np.abs(dense(crv, n=n) - dense(other, n=n)).max())


CURVES = [lambda r, k: rational_curve(r, k, k + 4),
          lambda r, k: Curve(k, "E2", r.uniform(-1, 1, (k + 3, 2)), nb.knots_open(k + 3, k)),
          lambda r, k: Curve(k, "E3", r.uniform(-1, 1, (k, 3)))]          # Bezier


@pytest.mark.parametrize("make", CURVES)
@pytest.mark.parametrize("k", [2, 3, 4, 5])
def test_crefine_craise_keep_shape(make, k: int) -> None:
    rng = np.random.default_rng(k)
    c = make(rng, k)
    t0, t1 = nb.curve_domain(c)
    r = ff.crefine(c, False, t0 + (t1 - t0) * np.array([0.2, 0.2, 0.55, 0.9]))
    assert r.n == c.n + 4
    assert curve_at(c, r) < 1e-12
    for new_k in (k + 1, k + 3):
        e = ff.craise(c, new_k)
        assert e.order == new_k
        assert curve_at(c, e) < 1e-12


@pytest.mark.parametrize("make", CURVES)
def test_cdivide_and_cregion_keep_shape(make) -> None:
    rng = np.random.default_rng(5)
    c = make(rng, 4)
    t0, t1 = nb.curve_domain(c)
    tm = t0 + 0.37 * (t1 - t0)
    left, right = ff.cdivide(c, tm)
    if c.is_bezier:
        assert left.is_bezier and right.is_bezier
        assert np.abs(dense(left) - dense(c, t0, tm)).max() < 1e-12
    else:
        assert nb.curve_domain(left) == pytest.approx((t0, tm))
        assert np.abs(dense(left) - dense(c, t0, tm)).max() < 1e-12
        assert np.abs(dense(right) - dense(c, tm, t1)).max() < 1e-12
    a, b = t0 + 0.1 * (t1 - t0), t0 + 0.8 * (t1 - t0)
    reg = ff.cregion(c, a, b)
    if not c.is_bezier:
        assert np.abs(dense(reg) - dense(c, a, b)).max() < 1e-12


def test_creparam_changes_only_the_domain() -> None:
    c = rational_curve(np.random.default_rng(2), 4, 7)
    r = ff.creparam(c, 3.0, 7.0)
    assert nb.curve_domain(r) == pytest.approx((3.0, 7.0))
    assert np.array_equal(r.ctlpts, c.ctlpts)
    assert curve_at(c, r) < 1e-12


@settings(max_examples=30, deadline=None)
@given(k=hs.integers(2, 6), seed=hs.integers(0, 10 ** 6), f=hs.floats(0.01, 0.99))
def test_divide_anywhere_keeps_shape(k: int, seed: int, f: float) -> None:
    c = rational_curve(np.random.default_rng(seed), k, k + 3)
    t = f
    left, right = ff.cdivide(c, t)
    assert np.abs(dense(left, n=50) - dense(c, 0.0, t, n=50)).max() < 1e-11
    assert np.abs(dense(right, n=50) - dense(c, t, 1.0, n=50)).max() < 1e-11


def test_reverse_curve() -> None:
    c = rational_curve(np.random.default_rng(9), 3, 6)
    r = ff.reverse_curve(c)
    assert np.abs(dense(r) - dense(c)[::-1]).max() < 1e-12


def test_cderive_rational_matches_the_evaluator() -> None:
    c = rational_curve(np.random.default_rng(11), 3, 6)
    d = ff.cderive(c)
    assert d.order == 5 and d.ptype == "P3"
    t = np.linspace(0, 1, 77)
    assert np.abs(nb.curve_eval(d, t) - nb.curve_derivs(c, t, 1)[1]).max() < 1e-9 * np.abs(
        nb.curve_derivs(c, t, 1)[1]).max()
    circ = ff.circle((0, 0, 0), 2.0)
    dc = ff.cderive(circ)
    t = np.linspace(0, 4, 101)
    # the tangent of a circle is perpendicular to the radius
    assert np.abs(np.einsum("ij,ij->i", nb.curve_eval(dc, t), nb.curve_eval(circ, t))).max() < 1e-12


def test_cderive_polynomial_is_the_hodograph() -> None:
    c = Curve(4, "E3", np.random.default_rng(1).random((6, 3)), nb.knots_open(6, 4))
    d = ff.cderive(c)
    assert d.order == 3 and d.n == 5
    t = np.linspace(0, 3, 50)
    assert np.abs(nb.curve_eval(d, t) - nb.curve_derivs(c, t, 1)[1]).max() < 1e-12


def grid(s: Surface, n: int = 23) -> np.ndarray:
    u0, u1, v0, v1 = nb.surface_domain(s)
    return nb.surface_grid(s, np.linspace(u0, u1, n), np.linspace(v0, v1, n))


@pytest.mark.parametrize("direction", [ff.DIR_U, ff.DIR_V])
def test_surface_refine_raise_keep_shape(direction: str) -> None:
    s = rational_surface(np.random.default_rng(4), 3, 4, 5, 6)
    r = ff.srefine(s, direction, False, [0.3, 0.6, 0.6])
    assert np.abs(grid(r) - grid(s)).max() < 1e-12
    e = ff.sraise(s, direction, 6)
    assert e.orders[0 if direction == ff.DIR_U else 1] == 6
    assert np.abs(grid(e) - grid(s)).max() < 1e-12
    bez = Surface((3, 4), "E3", np.random.default_rng(5).random((4, 3, 3)))
    eb = ff.sraise(bez, direction, 5)
    assert eb.is_bezier and np.abs(grid(eb) - grid(bez)).max() < 1e-12


@pytest.mark.parametrize("direction", [ff.DIR_U, ff.DIR_V])
def test_surface_divide_region_reparam(direction: str) -> None:
    s = rational_surface(np.random.default_rng(6), 4, 3, 6, 5)
    a, b = ff.sdivide(s, direction, 0.4)
    g = np.linspace(0, 1, 17)
    full_a = nb.surface_grid(s, g * 0.4, g) if direction == ff.DIR_U else nb.surface_grid(s, g, g * 0.4)
    assert np.abs(grid(a, 17) - full_a).max() < 1e-12
    reg = ff.sregion(s, direction, 0.2, 0.7)
    d = nb.surface_domain(reg)
    assert (d[0], d[1]) == pytest.approx((0.2, 0.7)) if direction == ff.DIR_U else \
        (d[2], d[3]) == pytest.approx((0.2, 0.7))
    rp = ff.sreparam(s, direction, 2.0, 5.0)
    assert np.array_equal(rp.ctlpts, s.ctlpts)
    assert np.abs(grid(rp) - grid(s)).max() < 1e-12


def test_isocurve_matches_the_surface() -> None:
    s = rational_surface(np.random.default_rng(8), 4, 3, 6, 5)
    t = np.linspace(0, 1, 31)
    cu = ff.isocurve(s, ff.DIR_U, 0.3)
    assert np.abs(nb.curve_eval(cu, t) - nb.surface_eval(s, np.full(31, 0.3), t)).max() < 1e-12
    cv = ff.isocurve(s, ff.DIR_V, 0.8)
    assert np.abs(nb.curve_eval(cv, t) - nb.surface_eval(s, t, np.full(31, 0.8))).max() < 1e-12


@pytest.mark.parametrize("direction", [ff.DIR_U, ff.DIR_V])
def test_sderive_rational(direction: str) -> None:
    s = rational_surface(np.random.default_rng(12), 3, 3, 4, 5)
    d = ff.sderive(s, direction)
    u = np.array([0.1, 0.35, 0.77])
    v = np.array([0.6, 0.2, 0.95])
    _, su, sv = nb.surface_partials(s, u, v)
    want = su if direction == ff.DIR_U else sv
    assert np.abs(nb.surface_eval(d, u, v) - want).max() < 1e-8 * np.abs(want).max()


def test_compatibility_errors() -> None:
    c = ff.cbspline(3, [CtlPt("E2", [0, 0]), CtlPt("E2", [1, 0]), CtlPt("E2", [1, 1])], "open")
    with pytest.raises(ff.FreeformError) as e:
        ff.cregion(c, 0.0, 3.0)
    assert e.value.arg == 2
    with pytest.raises(ff.FreeformError) as e:
        ff.craise(c, 2)
    assert e.value.arg == 1
    with pytest.raises(ff.FreeformError) as e:
        ff.crefine(c, True, [0, 1, 2])
    assert e.value.arg == 2


def periodic_curve() -> Curve:
    a = np.linspace(0, 2 * np.pi, 7)[:-1]
    pts = [CtlPt("E3", [2 + 0.5 * np.cos(x), 0, 0.5 * np.sin(x)]) for x in a]
    return ff.cbspline(4, pts, nb.KV_PERIODIC)


def test_periodic_curve_operations_keep_shape() -> None:
    c = periodic_curve()
    t0, t1 = nb.curve_domain(c)
    assert (t0, t1) == (0.0, 1.0)  # as IRIT's periodic knot vectors
    t = np.linspace(t0, t1, 97)
    ref = nb.curve_eval(c, t)
    for out in (ff.crefine(c, False, [0.25, 0.7]), ff.craise(c, 6), ff.to_bspline(c)):
        assert not out.periodic
        assert np.abs(nb.curve_eval(out, t) - ref).max() < 1e-12
    assert np.abs(nb.curve_eval(ff.reverse_curve(c), t) - ref[::-1]).max() < 1e-12
    reg = ff.cregion(c, 0.1, 0.7)
    tr = np.linspace(0.1, 0.7, 40)
    assert np.abs(nb.curve_eval(reg, tr) - nb.curve_eval(c, tr)).max() < 1e-12
    d = ff.cderive(c)
    assert np.abs(nb.curve_eval(d, t) - nb.curve_derivs(c, t, 1)[1]).max() < 1e-12


def test_periodic_surface_isocurve_and_to_bezier() -> None:
    s = ff.surfrev(periodic_curve())
    assert s.periodic_v
    iso = ff.isocurve(s, ff.DIR_U, 1.3)
    assert iso.periodic and iso.n == 6
    t = np.linspace(0, 1, 25)
    assert np.abs(nb.curve_eval(iso, t) - nb.surface_eval(s, np.full(25, 1.3), t)).max() < 1e-12
    quarter = ff.cregion(ff.circle((0, 0, 0), 1), 0.0, 1.0)
    bz = ff.to_bezier(quarter)
    assert bz.is_bezier and np.abs(np.linalg.norm(nb.curve_eval(bz, np.linspace(0, 1, 20)), axis=1) - 1).max() < 1e-12
    with pytest.raises(ff.FreeformError, match="spans"):
        ff.to_bezier(ff.circle((0, 0, 0), 1))


@pytest.mark.parametrize("d,tol", [(0.5, 1e-3), (-0.3, 1e-5)])
def test_offset_of_a_circle(d: float, tol: float) -> None:
    o = ff.offset_curve(ff.circle((0, 0, 0), 1.0), d, tol)
    t0, t1 = nb.curve_domain(o)
    p = nb.curve_eval(o, np.linspace(t0, t1, 3000))
    assert np.abs(np.linalg.norm(p[:, :2], axis=1) - (1 + d)).max() < tol


def test_offset_of_a_polyline_is_exact_with_bridges() -> None:
    pts = [CtlPt("E2", p) for p in ([0, 0], [1, 0], [1, 1], [0, 1], [0, 0])]
    sq = ff.cbspline(2, pts, nb.KV_OPEN)
    o = ff.offset_curve(sq, -0.1, 1e-6)          # counter-clockwise: negative goes inside
    corners = nb.euclidean_ctlpts(o.ptype, o.ctlpts)[:, :2]
    assert o.order == 2 and len(corners) == 8
    assert np.all(np.isclose(corners, 0.1) | np.isclose(corners, 0.9) | np.isclose(corners, 0.0)
                  | np.isclose(corners, 1.0))


def test_offset_surface_of_a_cylinder() -> None:
    s = ff.surfrev(ff.join_ctlpt(CtlPt("E3", [1, 0, 0]), CtlPt("E3", [1, 0, 1])))
    o = ff.offset_surface(s, 0.25, 1e-4)
    g = nb.surface_grid(o, np.linspace(0, 4, 90), np.linspace(0, 1, 7))
    assert np.abs(np.linalg.norm(g[..., :2], axis=-1) - 1.25).max() < 1e-4


def test_cmorph_and_ffcompat() -> None:
    a, b = ff.circle((0, 0, 0), 1.0), ff.circle((0, 0, 0), 3.0)
    m = ff.cmorph(a, b, 0.25)
    p = nb.curve_eval(m, np.linspace(0, 1, 11))
    assert np.allclose(np.linalg.norm(p, axis=1), 1.5)
    line = ff.join_ctlpt(CtlPt("E2", [0, 0]), CtlPt("E2", [2, 0]))
    x, y = ff.ffcompat(a, line)
    assert x.order == y.order == 3 and x.ptype == y.ptype == "P3"
    assert np.array_equal(x.knots, y.knots)
    t = np.linspace(0, 1, 33)
    assert np.abs(nb.curve_eval(y, t)[:, :2] - np.stack([2 * t, 0 * t], 1)).max() < 1e-12
    s1 = ff.surfrev(ff.join_ctlpt(CtlPt("E3", [1, 0, 0]), CtlPt("E3", [1, 0, 1])))
    s2 = ff.sbezier([[CtlPt("E3", [0, 0, 0]), CtlPt("E3", [1, 0, 0]), CtlPt("E3", [2, 0, 1])],
                     [CtlPt("E3", [0, 1, 0]), CtlPt("E3", [1, 1, 0]), CtlPt("E3", [2, 1, 0])]])
    u, v = ff.ffcompat(s1, s2)
    assert u.orders == v.orders and u.ctlpts.shape == v.ctlpts.shape
    assert np.array_equal(u.knots_u, v.knots_u) and np.array_equal(u.knots_v, v.knots_v)
    g = np.linspace(0, 1, 9)
    assert np.abs(nb.surface_grid(v, g, g) - nb.surface_grid(s2, g, g)).max() < 1e-12


@pytest.mark.parametrize("param", ["uniform", "chord", "centripetal"])
def test_cinterp_interpolates_and_fits(param: str) -> None:
    a = np.linspace(0, np.pi, 9)
    pts = np.stack([np.cos(a), np.sin(a), 0 * a], axis=1)
    c = ff.cinterp(pts, 4, 9, param)
    t = nb.chord_params(pts, param)
    assert np.abs(nb.curve_eval(c, t) - pts).max() < 1e-12
    fit = ff.cinterp(pts, 3, 5, param)
    assert fit.n == 5
    q = nb.curve_eval(fit, np.linspace(0, 1, 50))
    assert np.abs(np.linalg.norm(q[:, :2], axis=1) - 1).max() < 0.02
    with pytest.raises(ff.FreeformError) as e:
        ff.cinterp(pts, 4, 12, param)
    assert e.value.arg == 2
