"""The freeform built-ins through the interpreter: constructors, queries, errors, the teapot."""
from __future__ import annotations

import math

import numpy as np
import pytest

from irilike.lang.errors import IritError
from irilike.lang.state import State
from irilike.library.setup import new_interpreter


@pytest.fixture(scope="module")
def interp():
    """One interpreter for the module (start-up runs init.irs once)."""
    return new_interpreter(State())


def ev(interp, src: str, name: str = "r"):
    interp.run_text(src, "<test>")
    return interp.state.get(name)


def nums(lst) -> list[float]:
    return [float(x) for x in lst.items]


def test_ctlpt_and_constants(interp) -> None:
    p = ev(interp, "r = ctlpt(P2, 2, 4, 6);")
    assert p.ptype == "P2" and p.coords.tolist() == [2, 4, 6]
    with pytest.raises(IritError, match="needs 4 numbers"):
        ev(interp, "r = ctlpt(P3, 1, 2);")
    with pytest.raises(IritError) as e:
        ev(interp, "r = ctlpt(7, 1, 2);")
    assert e.value.arg == 0


def test_cbspline_and_queries(interp) -> None:
    ev(interp, "c = cbspline(3, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1), ctlpt(E2, 2, 0), "
               "ctlpt(E2, 3, 1)), list(KV_OPEN)); r = 0;")
    # as IRIT's: a uniform open knot vector spans [0, 1]
    assert nums(ev(interp, "r = pdomain(c);")) == [0, 1]
    assert nums(ev(interp, "r = ffmsize(c);")) == [4]
    assert nums(ev(interp, "r = fforder(c);")) == [3]
    assert nums(ev(interp, "r = nth(ffkntvec(c), 1);")) == [0, 0, 0, 0.5, 1, 1, 1]
    assert ev(interp, "r = ffpttype(c) == E2;") == 1.0
    assert ev(interp, "r = ffgtype(c) == BSPLINE_TYPE;") == 1.0
    pt = ev(interp, "r = ceval(c, 0.5);")
    assert pt.ptype == "E2" and np.allclose(pt.coords, [1.5, 0.5])
    t = ev(interp, "r = ctangent(c, 0.5, 1);")
    assert np.allclose(t.xyz, [math.sqrt(0.5), -math.sqrt(0.5), 0])   # along ctlpt 2 - ctlpt 1
    n = ev(interp, "r = cnormal(c, 0.25);")
    assert abs(np.linalg.norm(n.xyz) - 1) < 1e-12 and n.xyz[1] < 0
    halves = ev(interp, "r = cdivide(c, 0.25);")
    assert len(halves.items) == 2
    assert nums(ev(interp, "r = pdomain(creparam(c, 5, 9));")) == [5, 9]
    assert ev(interp, "r = fforder(craise(c, 5));").items[0] == 5
    assert ev(interp, "r = ffmsize(crefine(c, false, list(0.25, 0.75)));").items[0] == 6
    e = ev(interp, "r = ceditpt(c, ctlpt(E3, 9, 9, 9), 0);")
    assert e.ptype == "E3" and e.ctlpts[0].tolist() == [9, 9, 9]


def test_explicit_and_periodic_knots(interp) -> None:
    c = ev(interp, "r = cbspline(2, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0), ctlpt(E2, 1, 1)), "
                   "list(0, 0, 1, 2, 2));")
    assert c.knots.tolist() == [0, 0, 1, 2, 2]
    p = ev(interp, "r = cbspline(3, list(ctlpt(E2, 1, 0), ctlpt(E2, 0, 1), ctlpt(E2, -1, 0), "
                   "ctlpt(E2, 0, -1)), list(KV_PERIODIC));")
    assert p.periodic and len(p.knots) == 4 + 2 * 3 - 1


@pytest.mark.parametrize("src,arg,msg", [
    ("r = cbspline(4, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1)), list(KV_OPEN));", 0, "larger than"),
    ("r = cbspline(2, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1)), list(0, 1, 2));", 2, "expected 4"),
    ("r = ceval(circle(point(0, 0, 0), 1), 4.5);", 1, "outside"),
    ("r = ceval(sbezier(list(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0)), "
     "list(ctlpt(E2, 0, 1), ctlpt(E2, 1, 1)))), 0.5);", 0, "must be curve"),
    ("r = seval(sbezier(list(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0)), "
     "list(ctlpt(E2, 0, 1), ctlpt(E2, 1, 1)))), 0.5, 2);", 2, "outside"),
    ("r = csurface(circle(point(0, 0, 0), 1), ROW, 0.5);", 0, "must be surface"),
    ("r = cbezier(list(ctlpt(E2, 0, 0), 5));", 0, "control points"),
    ("r = sregion(surfrev(circle(point(1, 0, 0), 0.1)), 77, 0, 1);", 1, "ROW or COL"),
])
def test_errors_name_the_argument(interp, src: str, arg: int, msg: str) -> None:
    with pytest.raises(IritError) as e:
        ev(interp, src)
    assert e.value.arg == arg
    assert msg in e.value.message


def test_surface_builtins(interp) -> None:
    ev(interp, "s = surfrev(ctlpt(E3, 2, 0, 0) + ctlpt(E3, 2, 0, 3)); r = 0;")
    d = nums(ev(interp, "r = pdomain(s);"))
    assert d == [0, 4, 0, 1]
    p = ev(interp, "r = seval(s, 1, 0.5);")
    assert p.ptype == "P3" and np.allclose(p.coords[1:] / p.coords[0], [0, 2, 1.5])
    n = ev(interp, "r = snormal(s, 0.5, 0.5);")
    su = ev(interp, "r = stangent(s, COL, 0.5, 0.5, 1);").xyz
    sv = ev(interp, "r = stangent(s, ROW, 0.5, 0.5, 1);").xyz
    assert abs(np.linalg.norm(n.xyz) - 1) < 1e-12
    assert abs(n.xyz @ su) < 1e-12 and abs(n.xyz @ sv) < 1e-12
    # u = 0.5 is the middle of the first (symmetric) 90 degree arc; IRIT's snormal is
    # dS/dv x dS/du, inward here (IRIT prints -0.7071 -0.7071 0)
    assert np.allclose(n.xyz, [-math.sqrt(0.5), -math.sqrt(0.5), 0], atol=1e-12)
    iso = ev(interp, "r = csurface(s, ROW, 0.5);")
    assert iso.order == 3 and iso.n == 9
    row = ev(interp, "r = cmesh(s, ROW, 1);")
    assert row.n == 9
    assert nums(ev(interp, "r = ffmsize(sraise(s, ROW, 4));")) == [9, 4]
    parts = ev(interp, "r = sdivide(s, COL, 2);")
    assert nums(ev(interp, "r = pdomain(nth(sdivide(s, COL, 2), 2));")) == [2, 4, 0, 1]
    assert len(parts.items) == 2
    assert nums(ev(interp, "r = pdomain(sreparam(s, ROW, 2, 3));"))[2:] == [2, 3]
    assert len(ev(interp, "r = ffctlpts(s);").items) == 18
    assert ev(interp, "r = sderive(s, ROW);").ptype == "P3"


def test_other_constructors(interp) -> None:
    assert ev(interp, "r = arc(point(1, 0, 0), point(0, 0, 0), point(0, 1, 0));").order == 3
    assert ev(interp, "r = arc360(point(0, 0, 0), 1, 0, 270);").n == 7
    assert ev(interp, "r = pcircle(point(0, 0, 0), 1);").ptype == "E3"
    s = ev(interp, "r = ruledsrf(circle(point(0, 0, 0), 1), circle(point(0, 0, 1), 2));")
    assert s.orders == (3, 2)
    e = ev(interp, "r = extrude(circle(point(0, 0, 0), 1), vector(0, 0, 1), 0);")
    assert e.orders == (3, 2)
    sw = ev(interp, "r = sweepsrf(circle(point(0, 0, 0), 0.1), "
                    "ctlpt(E3, 0, 0, 0) + ctlpt(E3, 0, 0, 1), off);")
    assert sw.orders[0] == 3
    sv = ev(interp, "r = sweepsrf(circle(point(0, 0, 0), 0.1), "
                    "ctlpt(E3, 0, 0, 0) + ctlpt(E3, 0, 0, 1), vector(1, 0, 0));")
    assert sv.ctlpts.shape == sw.ctlpts.shape
    sf = ev(interp, "r = sfromcrvs(list(circle(point(0, 0, 0), 1), circle(point(0, 0, 1), 2), "
                    "circle(point(0, 0, 2), 1)), 3, KV_OPEN);")
    assert sf.orders == (3, 3)
    sp = ev(interp, "r = surfprev(ctlpt(E3, 1, 0, 0) + ctlpt(E3, 1, 0, 1));")
    assert sp.ptype == "E3"


def test_operators(interp) -> None:
    c = ev(interp, "r = ctlpt(E2, 0, 0) + ctlpt(E2, 1, 0) + ctlpt(E2, 1, 1);")
    assert c.order == 2 and c.n == 3
    j = ev(interp, "r = circle(point(0, 0, 0), 1) + ctlpt(E3, 2, 0, 0);")
    assert j.ptype == "P3" and j.n == 9 + 2   # a raised straight bridge from (1, 0, 0)
    rv = ev(interp, "r = -(ctlpt(E2, 0, 0) + ctlpt(E2, 1, 0));")
    assert rv.ctlpts[0].tolist() == [1, 0]
    sr = ev(interp, "r = -surfrev(ctlpt(E3, 1, 0, 0) + ctlpt(E3, 1, 0, 1));")
    assert sr.ctlpts.shape == (2, 9, 4)


def test_gpolygon_gpolyline_and_booleans(interp) -> None:
    import trimesh
    interp.run_text("resolution = 20;", "<test>")
    p = ev(interp, "r = gpolygon(surfrev(ctlpt(E3, 0, 0, 0) + ctlpt(E3, 1, 0, 0) + "
                   "ctlpt(E3, 1, 0, 1) + ctlpt(E3, 0, 0, 1)), on);")
    m = trimesh.Trimesh(p.verts, p.index.reshape(-1, 3), process=False)
    assert m.is_watertight and m.volume == pytest.approx(math.pi, rel=0.03)
    assert p.normals is not None and p.normals.shape == (len(p.index), 3)
    pl = ev(interp, "r = gpolyline(list(circle(point(0, 0, 0), 1), "
                    "surfrev(ctlpt(E3, 1, 0, 0) + ctlpt(E3, 1, 0, 1))), 0);")
    # the circle, and the cylinder's 10 + 10 isocurves placed as IRIT does: around, the
    # rational circle's breaks first and the seam once (9), along the line 10 evenly
    assert pl.kind == "polylines" and pl.n_records == 1 + 19
    opt = ev(interp, "r = gpolyline(circle(point(0, 0, 0), 1), 1);")
    assert opt.n_records == 1 and np.abs(np.linalg.norm(opt.verts, axis=1) - 1).max() < 1e-12
    vol = ev(interp, "r = volume(surfrev(ctlpt(E3, 0, 0, -1) + ctlpt(E3, 1, 0, -1) + "
                     "ctlpt(E3, 1, 0, 1) + ctlpt(E3, 0, 0, 1)) - "
                     "cylin(point(0, 0, -2), vector(0, 0, 4), 0.3, 3));")
    assert vol == pytest.approx(2 * math.pi * (1 - 0.09), rel=0.03)


def test_teapot_include(interp) -> None:
    from irilike.geom import nurbs as nb
    tp = ev(interp, 'include("teapot.irs"); r = teapot;')
    assert len(tp.items) == 32
    assert all(s.is_bezier and s.orders == (4, 4) for s in tp.items)
    g = np.linspace(0, 1, 41)
    pts = np.concatenate([nb.surface_grid(s, g, g).reshape(-1, 3) for s in tp.items])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    assert lo == pytest.approx([-3.0, -2.0, 0.0], abs=1e-3)
    assert hi == pytest.approx([3.434, 2.0, 3.15], abs=2e-3)


def test_coerce(interp) -> None:
    p = ev(interp, "r = coerce(ctlpt(P3, 2, 2, 4, 6), POINT_TYPE);")
    assert p.TYPE_NAME == "point" and p.xyz.tolist() == [1, 2, 3]
    c = ev(interp, "r = coerce(point(1, 2, 3), P2);")
    assert c.ptype == "P2" and c.coords.tolist() == [1, 1, 2]
    e = ev(interp, "r = coerce(circle(point(0, 0, 0), 1), E2);")
    assert e.ptype == "E2" and e.n == 9
    b = ev(interp, "r = coerce(cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1))), BSPLINE_TYPE);")
    assert b.knots.tolist() == [0, 0, 1, 1]
    o = ev(interp, "r = coerce(cbspline(3, list(ctlpt(E2, 1, 0), ctlpt(E2, 0, 1), ctlpt(E2, -1, 0), "
                   "ctlpt(E2, 0, -1)), list(KV_PERIODIC)), KV_OPEN);")
    assert not o.periodic and o.knots[0] == o.knots[2]
    z = ev(interp, "r = coerce(cbspline(2, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1)), list(KV_OPEN)), "
                   "BEZIER_TYPE);")
    assert z.is_bezier
    with pytest.raises(IritError) as err:
        ev(interp, "r = coerce(circle(point(0, 0, 0), 1), BEZIER_TYPE);")
    assert err.value.arg == 0
    with pytest.raises(IritError) as err:
        ev(interp, 'r = coerce("abc", E2);')
    assert err.value.arg == 0


def test_offset_cmorph_ffcompat_builtins(interp) -> None:
    o = ev(interp, "r = offset(circle(point(0, 0, 0), 1), 0.5, 0.001, 0);")
    assert o.order == 4
    with pytest.raises(IritError, match="non-rational") as e:
        ev(interp, "r = cmorph(circle(point(0, 0, 0), 1), circle(point(0, 0, 0), 2), 1, 0.25);")
    steps = ev(interp, "r = cmorph(ctlpt(E2, 0, 0) + ctlpt(E2, 1, 1) + ctlpt(E2, 2, 0), "
                       "ctlpt(E2, 0, 0) + ctlpt(E2, 1, -1) + ctlpt(E2, 2, 0), 1, 0.05);")
    assert len(steps.items) > 3
    ev(interp, "a = circle(point(0, 0, 0), 1); b = ctlpt(E2, 0, 0) + ctlpt(E2, 1, 0); "
               "ffcompat(a, b); r = 0;")
    a, b = interp.state.get("a"), interp.state.get("b")
    assert a.n == b.n == 9 and np.array_equal(a.knots, b.knots)
    with pytest.raises(IritError) as e:
        ev(interp, "r = cmorph(a, b, 5, 0.5);")
    assert e.value.arg == 2 and "method 5" in e.value.message


def test_cinterp_builtin(interp) -> None:
    c = ev(interp, "r = cinterp(list(point(0, 0, 0), point(1, 1, 0), point(2, 0, 0), point(3, 1, 0)), "
                   "3, 4, PARAM_UNIFORM, 0);")
    assert c.order == 3 and c.n == 4
    p = nb_eval(c, [0.0, 1 / 3, 2 / 3, 1.0])
    assert np.abs(p - [[0, 0, 0], [1, 1, 0], [2, 0, 0], [3, 1, 0]]).max() < 1e-12
    with pytest.raises(IritError) as e:
        ev(interp, "r = cinterp(list(point(0, 0, 0), point(1, 1, 0), point(2, 0, 0)), 3, 3, 77, 0);")
    assert e.value.arg == 3


def nb_eval(c, t):
    from irilike.geom import nurbs as nb
    return nb.curve_eval(c, t)
