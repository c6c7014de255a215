"""Bisector surfaces: every point of the fitted surface is equidistant from its two
feet and lies where the definition puts it (normal planes, surface normal)."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import bisector as bis
from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.model.geom import Curve, Surface
from irilike.model.values import CtlPt

unit = st.floats(0.02, 0.98)
P = np.array([0.2, -0.1, 1.3])


def _curve(pts, order=None, knots=None) -> Curve:
    a = np.asarray(pts, dtype=np.float64)
    return Curve(order or len(a), "E3", a, knots)


QUAD = _curve([[-1, 0, 0], [0, 1, 0], [1, 0, 0.5]])
LINE = _curve([[-1, 0, 1], [1, 0, -1]])
SPL = _curve([[-1, 0, 0], [0, 1, 0], [1, 0, 0.5], [1, 1, 1.5]], 3, nb.knots_open(4, 3) / 2)
CIRC = ff.circle((0, 0, 0), 1.0)                       # rational, four spans


# the bisectors the property tests probe, made once
CC = [(c1, c2, bis.cbisector3d_curves(c1, c2)) for c1, c2 in ((QUAD, LINE), (CIRC, LINE), (SPL, QUAD))]
CP = [(c, bis.cbisector3d_point(c, P)) for c in (QUAD, SPL, CIRC)]
SRFS = [ff.sbezier([[CtlPt("E3", [x, y, 0.3 * x * y]) for x in (-1, 0, 1)] for y in (-1, 0.2, 1)]),
        ff.surfrev(QUAD)]                              # rational, several spans
SP = [(s, bis.sbisector(s, P)) for s in SRFS]


def _pt(c: Curve, s: float) -> np.ndarray:
    return nb.pad3(nb.curve_eval(c, [s]))[0]


def _tan(c: Curve, s: float) -> np.ndarray:
    return nb.pad3(nb.curve_derivs(c, [s], 1)[1])[0]


def _srf_pt(s: Surface, u: float, v: float) -> np.ndarray:
    return nb.pad3(nb.surface_eval(s, [u], [v]))[0]


def _at(s: Surface, a: float, b: float) -> tuple[float, float]:
    u0, u1, v0, v1 = nb.surface_domain(s)
    return u0 + a * (u1 - u0), v0 + b * (v1 - v0)


@settings(max_examples=20, deadline=None)
@given(unit, unit)
def test_surface_point_bisector(a, b):
    for s, b_ in SP:
        u, v = _at(s, a, b)
        x = _srf_pt(b_, u, v)
        foot = _srf_pt(s, u, v)
        su, sv = nb.surface_partials(s, [u], [v])[1:]
        n = np.cross(nb.pad3(su)[0], nb.pad3(sv)[0])
        d1, d2 = np.linalg.norm(x - foot), np.linalg.norm(x - P)
        if d1 > 1e3:                                   # near a pole
            continue
        assert d1 == pytest.approx(d2, rel=1e-7, abs=1e-9)
        assert np.linalg.norm(np.cross(x - foot, n)) <= 1e-7 * max(1.0, d1 * np.linalg.norm(n))


@settings(max_examples=20, deadline=None)
@given(unit, unit)
def test_curve_curve_bisector(a, b):
    for c1, c2, srf in CC:
        s, t = _at(srf, a, b)
        x = _srf_pt(srf, s, t)
        p1, p2 = _pt(c1, s), _pt(c2, t)
        if np.linalg.norm(x) > 1e3:
            continue
        scale = max(1.0, np.linalg.norm(x))
        assert np.linalg.norm(x - p1) == pytest.approx(np.linalg.norm(x - p2), rel=1e-7, abs=1e-9)
        assert abs(np.dot(x - p1, _tan(c1, s))) <= 1e-7 * scale * np.linalg.norm(_tan(c1, s))
        assert abs(np.dot(x - p2, _tan(c2, t))) <= 1e-7 * scale * np.linalg.norm(_tan(c2, t))


@settings(max_examples=20, deadline=None)
@given(unit, st.floats(0.0, 1.0))
def test_curve_point_bisector(a, v):
    for c, srf in CP:
        s, _ = _at(srf, a, 0.5)
        x, foot = _srf_pt(srf, s, v), _pt(c, s)
        assert np.linalg.norm(x - foot) == pytest.approx(np.linalg.norm(x - P), rel=1e-7)
        assert abs(np.dot(x - foot, _tan(c, s))) <= 1e-7 * max(1.0, np.linalg.norm(x)) * np.linalg.norm(_tan(c, s))
        if c is not CIRC:
            # a polynomial curve's ruling is (v - 1/2) C' x (P - C) about the foot's nearest point
            d = np.cross(_tan(c, s), P - foot)
            assert np.allclose(_srf_pt(srf, s, 1) - _srf_pt(srf, s, 0), d, atol=1e-8)


def test_figures_seen_in_irit():
    # IRIT: the line (-1,0,0)-(1,0,0) and the point (0,0,1): rulings from (x, 1, (x^2+1)/2)
    # to (x, -1, (x^2+1)/2); a Bezier surface of orders 4 x 2 here (IRIT's degree is higher)
    line = _curve([[-1, 0, 0], [1, 0, 0]])
    srf = bis.cbisector3d_point(line, np.array([0, 0, 1.0]))
    assert srf.is_bezier and srf.ptype == "P3"
    assert np.allclose(_srf_pt(srf, 0, 0), [-1, 1, 1]) and np.allclose(_srf_pt(srf, 0, 1), [-1, -1, 1])
    # IRIT: the bisector of a circle and (0, 0, 1) at s = 0.5, v = 0 (its rational ruling)
    circ = bis.cbisector3d_point(CIRC, np.array([0, 0, 1.0]))
    assert np.allclose(_srf_pt(circ, 0.5, 0), [-0.0625, -0.0625, -0.08838835], atol=1e-7)
    # the plane z = 0 and the point (0, 0, 1): the paraboloid z = (x^2 + y^2 + 1) / 2
    plane = ff.sbezier([[CtlPt("E3", [x, y, 0]) for x in (-1, 1)] for y in (-1, 1)])
    par = bis.sbisector(plane, np.array([0, 0, 1.0]))
    assert par.orders == (4, 4)
    q = _srf_pt(par, 0.3, 0.8)
    assert q[2] == pytest.approx((q[0] ** 2 + q[1] ** 2 + 1) / 2)


def test_bspline_inputs_give_patches_at_their_breaks():
    srf = bis.cbisector3d_curves(SPL, CIRC)
    assert not srf.is_bezier and set(np.unique(srf.knots_u)) == {0, 0.5, 1.0}
    assert set(np.unique(srf.knots_v)) == {0, 1, 2, 3, 4}


def test_bad_input():
    with pytest.raises(ff.FreeformError, match="order 1"):
        bis.cbisector3d_point(Curve(1, "E3", [[0, 0, 0]]), P)
    with pytest.raises(ff.FreeformError, match="order 2 or more"):
        bis.sbisector(Surface((1, 2), "E3", np.zeros((2, 1, 3))), P)
