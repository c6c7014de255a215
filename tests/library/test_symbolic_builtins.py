"""symbsum, symbdiff, symbprod, symbdprod, symbcprod and snrmlsrf through the language."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom import nurbs as nb
from irilike.lang.errors import IritError

C = ("c1 = cbspline(3, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 2), ctlpt(E2, 2, 0), ctlpt(E2, 3, 1)),"
     " list(KV_OPEN));"
     " d = cbspline(3, list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 2, 1), ctlpt(E3, 2, 0, 3),"
     " ctlpt(E3, 3, 1, 0)), list(KV_OPEN));")


def test_speed_squared_of_a_curve(run):
    st = run(C + " dc = cderive(d); s = symbdprod(dc, dc); x = symbdiff(d, d); v = symbdprod(d, vector(1, 2, 3));")
    s, d = st.get("s"), st.get("d")
    t = np.linspace(0, 1, 11)
    speed = nb.curve_derivs(d, t, 1)[1]
    assert s.ptype == "E1" and np.allclose(nb.curve_eval(s, t)[:, 0], (speed ** 2).sum(axis=1))
    assert np.allclose(st.get("x").ctlpts, 0)
    assert np.allclose(nb.curve_eval(st.get("v"), t)[:, 0], nb.curve_eval(d, t) @ [1, 2, 3])


def test_cross_and_sum_types(run):
    st = run(C + " x = symbcprod(d, d * rotx(30)); s = symbsum(c1, d);")
    assert st.get("x").ptype == "E3" and st.get("x").order == 5
    assert st.get("s").ptype == "E3" and st.get("s").order == 3


def test_normal_surface_points_as_snormal(run):
    st = run("s = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 1, 1)),"
             " list(ctlpt(E3, 1, 0, 1), ctlpt(E3, 1, 1, 0))));"
             " n = snrmlsrf(s); a = seval(n, 0.2, 0.7); b = snormal(s, 0.2, 0.7);")
    # IRIT prints these two for the same surface: CTLPT E3 -0.6 0.4 1 and
    # VECTOR -0.48666426339229 0.32444284226153 0.81110710565381
    assert np.allclose(st.get("a").coords, [-0.6, 0.4, 1.0])
    assert np.allclose(st.get("b").xyz, [-0.48666426339229, 0.32444284226153, 0.81110710565381])


@pytest.mark.parametrize("src,msg", [
    ("r = symbsum(c1, sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 1, 1)),"
     " list(ctlpt(E3, 1, 0, 1), ctlpt(E3, 1, 1, 0)))));", "argument 2 must be a curve"),
    ("r = symbprod(c1, 3);", "symbprod"),
    ("r = symbsum(c1, c1 * trans(vector(0, 0, 0)) ); r = symbsum(c1, creparam(c1, 2, 3));",
     "do not overlap"),
    ("r = snrmlsrf(sbspline(1, 2, list(list(ctlpt(E3, 0, 0, 0)), list(ctlpt(E3, 0, 1, 0))),"
     " list(list(KV_OPEN), list(KV_OPEN))));", "order 1"),
])
def test_errors(run, src, msg):
    with pytest.raises(IritError, match=msg):
        run(C + src)


def test_blossom_of_curves_and_surfaces(run):
    st = run("c = cbezier(list(ctlpt(E2, 1.7, 0), ctlpt(E2, 0.7, 0.7), ctlpt(E2, 1.7, 0.3)));"
             " a = blossom(c, list(0, 1)) == coord(c, 1); b = blossom(c, list(0.3, 0.3)) == ceval(c, 0.3);"
             " s = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 1, 1)),"
             " list(ctlpt(E3, 1, 0, 1), ctlpt(E3, 1, 1, 0))));"
             " p = blossom(s, list(list(0.2), list(0.7))); q = seval(s, 0.2, 0.7);")
    assert st.get("a") == 1.0 and st.get("b") == 1.0
    assert np.allclose(st.get("p").coords, st.get("q").coords)
    with pytest.raises(IritError, match="blossom of 2 values"):
        run("r = blossom(c, list(0, 1, 1));")
    with pytest.raises(IritError, match="list of numbers"):
        run("r = blossom(c, list(0, c));")


def test_moebius_keeps_the_shape_and_rebalances_the_weights(run):
    st = run("c = cbezier(list(ctlpt(P2, 1, 0, 0), ctlpt(P2, 2, 2, 2), ctlpt(P2, 4, 4, 0)));"
             " a = cmoebius(c, 0); b = cmoebius(c, 2);"
             " s = sbezier(list(list(ctlpt(P3, 1, 0, 0, 0), ctlpt(P3, 2, 0, 2, 2)),"
             " list(ctlpt(P3, 3, 3, 0, 3), ctlpt(P3, 1, 1, 1, 0)))); r = smoebius(s, 0, ROW);")
    a, b, c = st.get("a"), st.get("b"), st.get("c")
    # IRIT: weights 1 1 1 and 0.0625 0.25 1, the same Euclidean control points
    assert np.allclose(a.ctlpts[:, 0], [1, 1, 1]) and np.allclose(b.ctlpts[:, 0], [0.0625, 0.25, 1])
    e = c.ctlpts[:, 1:] / c.ctlpts[:, :1]
    assert np.allclose(a.ctlpts[:, 1:] / a.ctlpts[:, :1], e) and np.allclose(b.ctlpts[:, 1:] / b.ctlpts[:, :1], e)
    # the same points, other parameters: the traces agree
    t = np.linspace(0, 1, 50)
    pa, pc = nb.curve_eval(a, t), nb.curve_eval(c, t)
    dense = nb.curve_eval(c, np.linspace(0, 1, 4001))
    assert np.linalg.norm(pa[:, None, :] - dense[None], axis=2).min(axis=1).max() < 2e-3
    assert not np.allclose(pa, pc)
    # IRIT printed these weights for ROW: 0.5 1 / 0.5 0.1667
    assert np.allclose(st.get("r").ctlpts[..., 0], [[0.5, 1], [0.5, 1 / 6]])


def test_poles_follow_irit_s_weight_test(run):
    st = run("a = ffpoles(cbezier(list(ctlpt(P2, 1, 0, 0), ctlpt(P2, -0.1, 2, 2), ctlpt(P2, 1, 4, 0))));"
             " b = ffpoles(cbezier(list(ctlpt(P2, -1, 0, 0), ctlpt(P2, -0.1, 2, 2), ctlpt(P2, -1, 4, 0))));"
             " c = ffpoles(cbezier(list(ctlpt(E2, 1, 0), ctlpt(E2, 1, 1))));")
    assert (st.get("a"), st.get("b"), st.get("c")) == (1.0, 0.0, 0.0)


def test_integrals(run):
    st = run(C + " i = cinteg(c1); s = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 1, 1)),"
                 " list(ctlpt(E3, 1, 0, 1), ctlpt(E3, 1, 1, 0)))); su = sinteg(s, COL); sv = sinteg(s, ROW);")
    i = st.get("i")
    # IRIT's cinteg of c1: order 4, knots 0 0 0 0 0.5 1 1 1 1, last point (1.5, 0.8333)
    assert i.order == 4 and np.allclose(i.knots, [0, 0, 0, 0, .5, 1, 1, 1, 1])
    assert np.allclose(i.ctlpts[-1], [1.5, 0.8333333333333333])
    su, sv, s = st.get("su"), st.get("sv"), st.get("s")
    assert su.orders == (3, 2) and sv.orders == (2, 3)
    h = 1e-6
    u, v = 0.3, 0.6
    d = (nb.surface_eval(su, u + h, v) - nb.surface_eval(su, u - h, v)) / (2 * h)
    assert np.allclose(d, nb.surface_eval(s, u, v), atol=1e-6)
    with pytest.raises(IritError, match="rational"):
        run("r = cinteg(cbezier(list(ctlpt(P2, 1, 0, 0), ctlpt(P2, 2, 2, 2))));")
