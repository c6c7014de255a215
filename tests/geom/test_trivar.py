"""Trivariate kernels: evaluation, iso surfaces and the per-direction operations keep
the volume's shape (checked by evaluating at corresponding parameters)."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import nurbs as nb
from irilike.geom import trivar as tvk
from irilike.geom.freeform import FreeformError
from irilike.model.geom import Surface, Trivar
from irilike.model.values import CtlPt

RNG = np.random.default_rng(7)
# a B-spline trivariate: u order 3 (5 points, open), v order 2 (3, open), w order 3 (4, floating)
PTS = RNG.normal(size=(4, 3, 5, 3))
TB = Trivar((3, 2, 3), "E3", PTS,
            (np.array([0, 0, 0, 0.3, 0.7, 1, 1, 1.0]), np.array([0, 0, 0.4, 1, 1.0]),
             np.array([-1, -0.5, 0, 0.5, 1, 1.5, 2.0])))
# a rational one, periodic in v
PR = np.concatenate([RNG.uniform(0.5, 2, size=(3, 4, 3, 1)), RNG.normal(size=(3, 4, 3, 2))], axis=3)
PR[..., 1:] *= PR[..., :1]
TP = Trivar((2, 3, 2), "P2", PR, (np.array([0, 0, 0.5, 1, 1.0]),
                                  np.arange(9.0) / 4 - 0.5, np.array([0, 0, 1, 2, 2.0])),
            (False, True, False))
TBZ = Trivar((3, 2, 4), "E2", RNG.normal(size=(4, 2, 3, 2)))

unit = st.floats(0.0, 1.0)


def _ev(tv: Trivar, u, v, w) -> np.ndarray:
    raw = tvk.eval_raw(tv, u, v, w)
    return nb.project(raw, tv.ptype[0] == "P")


def _param(tv: Trivar, d: int, s: float) -> float:
    dom = tvk.trivar_domain(tv)
    return dom[2 * d] + s * (dom[2 * d + 1] - dom[2 * d])


def test_a_trilinear_bezier_interpolates_its_corners():
    c = np.arange(8.0).reshape(2, 2, 2, 1)           # value at (u, v, w) = c[w, v, u]
    tv = Trivar((2, 2, 2), "E1", c)
    u, v, w = 0.3, 0.6, 0.2
    want = sum(c[k, j, i, 0] * (u if i else 1 - u) * (v if j else 1 - v) * (w if k else 1 - w)
               for i in (0, 1) for j in (0, 1) for k in (0, 1))
    assert tvk.teval(tv, u, v, w)[0] == pytest.approx(want)
    assert tvk.teval(tv, 1, 0, 0)[0] == 1 and tvk.teval(tv, 0, 1, 0)[0] == 2 and tvk.teval(tv, 0, 0, 1)[0] == 4


def test_domains_follow_the_knots():
    assert tvk.trivar_domain(TB) == [0, 1, 0, 1, 0, 1]
    assert tvk.trivar_domain(TP) == pytest.approx([0, 1, 0, 1, 0, 2])
    with pytest.raises(FreeformError, match="outside"):
        tvk.teval(TB, 1.5, 0, 0)


@settings(max_examples=25, deadline=None)
@given(unit, unit, unit, st.integers(0, 2))
def test_iso_surfaces_lie_in_the_trivariate(a, b, c, d):
    for tv in (TB, TP, TBZ):
        s = (a, b, c)
        t = [_param(tv, e, s[e]) for e in range(3)]
        srf = tvk.strivar(tv, d, t[d])
        rest = [t[e] for e in range(3) if e != d]
        got = nb.surface_eval(srf, [rest[0]], [rest[1]])
        assert np.allclose(got, _ev(tv, *t), atol=1e-9)


@settings(max_examples=20, deadline=None)
@given(unit, unit, unit, st.integers(0, 2))
def test_refine_raise_and_reparam_keep_the_shape(a, b, c, d):
    for tv in (TB, TP, TBZ):
        s = (a, b, c)
        t = [_param(tv, e, s[e]) for e in range(3)]
        p = _ev(tv, *t)
        lo, hi = tvk.trivar_domain(tv)[2 * d:2 * d + 2]
        r = tvk.trefine(tv, d, False, [lo + 0.25 * (hi - lo), lo + 0.25 * (hi - lo), lo + 0.6 * (hi - lo)])
        assert np.allclose(_ev(r, *t), p, atol=1e-9)
        r = tvk.traise(tv, d, tv.orders[d] + 2)
        assert r.orders[d] == tv.orders[d] + 2 and np.allclose(_ev(r, *t), p, atol=1e-9)
        r = tvk.treparam(tv, d, 2.0, 5.0)
        t2 = list(t)
        t2[d] = 2 + 3 * s[d]
        assert tvk.trivar_domain(r)[2 * d:2 * d + 2] == pytest.approx([2, 5])
        assert np.allclose(_ev(r, *t2), p, atol=1e-9)


@settings(max_examples=20, deadline=None)
@given(unit, unit, unit, st.integers(0, 2), st.floats(0.1, 0.9))
def test_divide_and_region_are_pieces_of_the_same_volume(a, b, c, d, cut):
    for tv in (TB, TP, TBZ):
        s = (a, b, c)
        t = [_param(tv, e, s[e]) for e in range(3)]
        p = _ev(tv, *t)
        tc = _param(tv, d, cut)
        left, right = tvk.tdivide(tv, d, tc)
        piece = left if t[d] <= tc else right
        if tv.is_bezier:  # Bezier pieces are Bezier again, over [0, 1]
            assert piece.is_bezier
            t2 = list(t)
            t2[d] = t[d] / tc if t[d] <= tc else (t[d] - tc) / (1 - tc)
            assert np.allclose(_ev(piece, *t2), p, atol=1e-9)
        else:
            assert np.allclose(_ev(piece, *t), p, atol=1e-9)


def test_derivatives_match_finite_differences():
    t = [0.37, 0.52, 0.61]
    for tv in (TB, TBZ):
        for d in range(3):
            der = tvk.tderive(tv, d)
            assert der.orders[d] == tv.orders[d] - 1
            h = 1e-6
            t1, t0 = list(t), list(t)
            t1[d] += h
            t0[d] -= h
            fd = (_ev(tv, *t1) - _ev(tv, *t0)) / (2 * h)
            assert np.allclose(_ev(der, *t), fd, atol=1e-5)
    with pytest.raises(FreeformError, match="rational"):
        tvk.tderive(TP, 0)


def test_bezier_stays_bezier_where_irit_keeps_it():
    assert tvk.tregion(TBZ, 0, 0.2, 0.7).is_bezier
    assert tvk.traise(TBZ, 1, 4).is_bezier
    assert tvk.tderive(TBZ, 2).is_bezier
    assert not tvk.trefine(TBZ, 0, False, [0.5]).is_bezier
    assert not tvk.treparam(TBZ, 0, 0, 2).is_bezier


def test_mesh_order_u_along_rows_v_across_rows_w_across_planes():
    pts = [[[CtlPt("E1", [100 * k + 10 * j + i]) for i in range(3)] for j in range(2)] for k in range(2)]
    tv = tvk.tbezier(pts)
    assert tv.orders == (3, 2, 2) and tv.size == (3, 2, 2)
    assert tvk.teval(tv, 1, 0, 0)[0] == 2 and tvk.teval(tv, 0, 1, 0)[0] == 10
    with pytest.raises(FreeformError, match="different lengths"):
        tvk.tbezier([[pts[0][0], pts[0][1][:2]], pts[1]])


def test_tfromsrfs_stacks_compatible_surfaces():
    # IRIT: a B-spline u order 3 on [1, 2], v refined at 0.3, 0.6 and one raised to v order 4
    # give a 3 x 8 x 2 trivariate with v knots 0 0 0 0 .3 .3 .6 .6 1 1 1 1 (from IRIT's run)
    mesh = RNG.normal(size=(3, 3, 3))
    s = Surface((3, 3), "E3", mesh, np.array([1, 1, 1, 2, 2, 2.0]), nb.bezier_knots(3))
    from irilike.geom import freeform as ff
    a = ff.srefine(s, "v", False, [0.3, 0.6])
    b = ff.sraise(s, "v", 4)
    tv = tvk.tfromsrfs([a, b], 2, nb.KV_OPEN)
    assert tv.size == (3, 8, 2) and tv.orders == (3, 4, 2)
    assert np.allclose(tv.knots[1], [0, 0, 0, 0, .3, .3, .6, .6, 1, 1, 1, 1])
    u, v = 1.3, 0.45
    assert np.allclose(_ev(tv, u, v, 0), nb.surface_eval(s, [u], [v]))
    # three Bezier planes of order 3 with open ends: a Bezier trivariate interpolating the ends
    bz = [Surface((2, 2), "E2", RNG.normal(size=(2, 2, 2))) for _ in range(3)]
    tz = tvk.tfromsrfs(bz, 3, nb.KV_OPEN)
    assert tz.is_bezier and np.allclose(_ev(tz, 0.2, 0.7, 1.0), nb.surface_eval(bz[2], [0.2], [0.7]))
    # periodic ends: IRIT spaces the knots 1 / (n - k + 1) apart, domain [0, n - k + 1]
    tp = tvk.tfromsrfs(bz + bz[:1], 3, nb.KV_PERIODIC)
    assert tp.periodic[2] and np.allclose(tp.knots[2], (np.arange(9) - 2) / 2)
    with pytest.raises(FreeformError, match="larger than the number"):
        tvk.tfromsrfs(bz, 4, nb.KV_OPEN)
