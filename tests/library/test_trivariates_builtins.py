"""The trivariate built-ins through the language: IRIT's mesh order and directions,
and clear errors for bad input."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.lang.errors import IritError
from irilike.model.geom import Surface, Trivar
from irilike.model.values import CtlPt, IritList

# value 100 w + 10 v + u at the control point (u, v, w) of a 3 x 2 x 2 mesh
TV = ("tv = tbezier(list(list(list(ctlpt(E1, 0), ctlpt(E1, 1), ctlpt(E1, 2)),"
      " list(ctlpt(E1, 10), ctlpt(E1, 11), ctlpt(E1, 12))),"
      " list(list(ctlpt(E1, 100), ctlpt(E1, 101), ctlpt(E1, 102)),"
      " list(ctlpt(E1, 110), ctlpt(E1, 111), ctlpt(E1, 112)))));")


def test_directions_are_col_u_row_v_depth_w(run):
    # figures from IRIT: teval(tv, .3, .6, .2) = 26.6; tderive(tv, ROW) is the constant 10
    st = run(TV + " a = teval(tv, 0.3, 0.6, 0.2); du = tderive(tv, COL); dv = tderive(tv, ROW);"
                  " dw = tderive(tv, DEPTH); s = strivar(tv, COL, 0.5); m = ffmsize(tv);"
                  " o = fforder(dv); d = pdomain(tv); c = coord(tv, 4);")
    assert isinstance(st.get("a"), CtlPt) and st.get("a").coords[0] == pytest.approx(26.6)
    assert st.get("du").orders == (2, 2, 2) and np.allclose(st.get("du").ctlpts, 2)
    assert st.get("dv").orders == (3, 1, 2) and np.allclose(st.get("dv").ctlpts, 10)
    assert st.get("dw").orders == (3, 2, 1) and np.allclose(st.get("dw").ctlpts, 100)
    s = st.get("s")
    assert isinstance(s, Surface) and s.orders == (2, 2)
    assert np.allclose(s.ctlpts[..., 0], [[1, 11], [101, 111]])
    assert [x for x in st.get("m").items] == [3, 2, 2]
    assert [x for x in st.get("o").items] == [3, 1, 2]
    assert st.get("d").items == [0, 1, 0, 1, 0, 1]
    assert st.get("c").coords[0] == 11


def test_bspline_knots_and_operations(run):
    st = run("p = list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0), ctlpt(E2, 2, 1));"
             " q = list(ctlpt(E2, 0, 1), ctlpt(E2, 1, 1), ctlpt(E2, 2, 2));"
             " tb = tbspline(2, 2, 2, list(list(p, q), list(p, q)),"
             " list(list(KV_OPEN), list(KV_FLOAT), list(KV_OPEN)));"
             " k = ffkntvec(tb); r = treparam(tb, COL, 0, 10); g = tregion(tb, COL, 0.25, 0.75);"
             " dd = tdivide(tb, DEPTH, 0.5); f = trefine(tb, ROW, false, list(0.5));"
             " x = traise(tb, COL, 3);")
    k = st.get("k").items
    # as IRIT: open 0 0 .5 1 1, floating -1 0 1 2
    assert [t for t in k[0].items] == [0, 0, 0.5, 1, 1] and [t for t in k[1].items] == [-1, 0, 1, 2]
    assert np.allclose(st.get("r").knots[0], [0, 0, 5, 10, 10])
    assert isinstance(st.get("g"), Trivar) and np.allclose(st.get("g").knots[0], [.25, .25, .5, .75, .75])
    dd = st.get("dd")
    assert isinstance(dd, IritList) and len(dd.items) == 2
    assert st.get("f").size == (3, 3, 2) and st.get("x").orders == (3, 2, 2)


def test_tfromsrfs_builds_from_surfaces(run):
    st = run("s1 = sbezier(list(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0)), list(ctlpt(E2, 0, 1), ctlpt(E2, 1, 1))));"
             " t = tfromsrfs(list(s1, s1 * trans(vector(1, 0, 0)), s1 * trans(vector(3, 0, 0)),"
             " s1 * trans(vector(4, 0, 0))), 3, kv_float);")
    t = st.get("t")
    # IRIT: E3 (the moved surfaces are E3), floating knots -1 -0.5 .. 2 across
    assert t.ptype == "E3" and t.size == (2, 2, 4) and np.allclose(t.knots[2], np.arange(7) / 2 - 1)


@pytest.mark.parametrize("src,msg", [
    ("a = teval(tv, 1.5, 0, 0);", "outside the trivariate's u domain"),
    ("a = strivar(tv, 7, 0.5);", "ROW, COL or DEPTH"),
    ("a = tbezier(list(1, 2));", "list of planes"),
    ("a = tregion(tv, ROW, 0.5, 0.5);", "empty"),
    ("a = tdivide(tv, ROW, 1);", "inside"),
    ("a = traise(tv, ROW, 1);", "lower than"),
    ("a = tfromsrfs(list(tv), 2, kv_open);", "list of surfaces"),
    ("a = tfromsrfs(list(), 2, 5);", "KV_OPEN"),
    ("a = trefine(tv, ROW, true, list(0, 1));", "knot vector has 2 knots"),
    ("a = tbspline(2, 2, 5, list(list(list(ctlpt(E1, 0), ctlpt(E1, 1)), list(ctlpt(E1, 0), ctlpt(E1, 1))),"
     " list(list(ctlpt(E1, 0), ctlpt(E1, 1)), list(ctlpt(E1, 0), ctlpt(E1, 1)))),"
     " list(list(KV_OPEN), list(KV_OPEN), list(KV_OPEN)));", "w order 5 is larger"),
])
def test_bad_input_is_a_clear_error(run, src, msg):
    with pytest.raises(IritError, match=msg):
        run(TV + src)


def test_teditpt_replaces_one_control_point(run):
    # IRIT: teditpt(tv, ctlpt(E1, -5), 2, 1, 0) replaces the point of value 12 (u 2, v 1, w 0)
    st = run(TV + " a = teditpt(tv, ctlpt(E1, -5), 2, 1, 0); b = teditpt(tv, ctlpt(P2, 2, 4, 6), 0, 0, 1);")
    a, tv = st.get("a"), st.get("tv")
    assert a.ctlpts[0, 1, 2, 0] == -5 and tv.ctlpts[0, 1, 2, 0] == 12
    assert np.sum(a.ctlpts != tv.ctlpts) == 1
    b = st.get("b")
    assert b.ptype == "P2" and np.allclose(b.ctlpts[1, 0, 0], [2, 4, 6])
    with pytest.raises(IritError, match="w index 2 out of range"):
        run(TV + " c = teditpt(tv, ctlpt(E1, 0), 0, 0, 2);")


def test_ffcompat_and_tmorph(run):
    # a Bezier and a B-spline trivariate made compatible in place (IRIT's knots and points
    # agreed on this pair), then blended; a trivariate keeps its point type when moved
    st = run(TV + " p = list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0), ctlpt(E2, 2, 1), ctlpt(E2, 3, 1));"
                  " tb = tbspline(3, 2, 2, list(list(p, p), list(p, p)),"
                  " list(list(KV_OPEN), list(KV_OPEN), list(KV_OPEN)));"
                  " a = tv; b = tb; ffcompat(a, b); m = tmorph(a, b, 0.25);"
                  " s = tv * trans(vector(1, 2, 3));")
    a, b, m = st.get("a"), st.get("b"), st.get("m")
    assert a.orders == b.orders == (3, 2, 2) and a.ptype == b.ptype == "E2"
    assert all(np.allclose(x, y) for x, y in zip(a.knots, b.knots))
    assert np.allclose(m.ctlpts, 0.75 * a.ctlpts + 0.25 * b.ctlpts)
    s = st.get("s")
    assert s.ptype == "E1" and np.allclose(s.ctlpts, st.get("tv").ctlpts + 1)
    with pytest.raises(IritError, match="not compatible"):
        run("c = tmorph(tv, tb, 0.5);")
