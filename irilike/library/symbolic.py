"""Built-ins of symbolic freeform arithmetic (IRIT's names): sums, differences,
products, dot and cross products of curves or surfaces, and the normal surface."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..geom import nurbs as nb
from ..geom.freeform import DIR_U, DIR_V, sderive, to_bspline_any
from ..geom.freeform import symbolic as sy
from ..lang.builtins import P, builtin
from ..lang.errors import IritError
from ..model.geom import Curve, Surface
from ..model.values import CtlPt, IritList, Point, Vector, make_ptype, ptype_dim, ptype_rational
from .freeform import _direction, freeform_errors

_FF = (Curve, Surface)


def _apply(name: str, a: Any, b: Any, op: str) -> Curve | Surface:
    if isinstance(b, (Vector, Point)):
        b = sy.constant_curve(b.xyz, a) if isinstance(a, Curve) else sy.constant_surface(b.xyz, a)
    if isinstance(a, Curve) != isinstance(b, Curve):
        what = "curve" if isinstance(a, Curve) else "surface"
        raise IritError(f"{name}: argument 2 must be a {what} like argument 1, got a "
                        f"{b.TYPE_NAME}", arg=1)
    return sy.curve_op(a, b, op) if isinstance(a, Curve) else sy.surface_op(a, b, op)


@builtin("symbsum", P("ff1", _FF), P("ff2", _FF), group="freeform",
         help="symbsum(a, b): the sum of two curves or two surfaces, coordinate by "
              "coordinate, as an exact curve or surface over the common part of their domains.")
@freeform_errors("symbsum")
def _symbsum(st: Any, a: Any, b: Any) -> Curve | Surface:
    return _apply("symbsum", a, b, sy.SUM)


@builtin("symbdiff", P("ff1", _FF), P("ff2", _FF), group="freeform",
         help="symbdiff(a, b): the difference a - b of two curves or two surfaces as an "
              "exact curve or surface.")
@freeform_errors("symbdiff")
def _symbdiff(st: Any, a: Any, b: Any) -> Curve | Surface:
    return _apply("symbdiff", a, b, sy.DIFF)


@builtin("symbprod", P("ff1", _FF), P("ff2", _FF), group="freeform",
         help="symbprod(a, b): the product of two curves or two surfaces, coordinate by "
              "coordinate (an E1 operand scales x and clears the rest), exact: the "
              "degrees add.")
@freeform_errors("symbprod")
def _symbprod(st: Any, a: Any, b: Any) -> Curve | Surface:
    return _apply("symbprod", a, b, sy.PROD)


@builtin("symbdprod", P("ff1", _FF), P("ff2", _FF + (Vector, Point)), group="freeform",
         help="symbdprod(a, b): the dot product of two curves or two surfaces, or of one and "
              "a constant vector, as a scalar (E1, or P1 when rational) curve or surface; "
              "symbdprod(c, c) of a derivative is its squared speed.")
@freeform_errors("symbdprod")
def _symbdprod(st: Any, a: Any, b: Any) -> Curve | Surface:
    return _apply("symbdprod", a, b, sy.DOT)


@builtin("symbcprod", P("ff1", _FF), P("ff2", _FF), group="freeform",
         help="symbcprod(a, b): the cross product of two curves or two surfaces as an E3 "
              "(P3 when rational) curve or surface.")
@freeform_errors("symbcprod")
def _symbcprod(st: Any, a: Any, b: Any) -> Curve | Surface:
    return _apply("symbcprod", a, b, sy.CROSS)


@builtin("snrmlsrf", P("surface", Surface), group="freeform",
         help="snrmlsrf(srf): the surface of srf's unnormalised normals, the cross product of "
              "its partial derivatives along u and v.")
@freeform_errors("snrmlsrf")
def _snrmlsrf(st: Any, s: Surface) -> Surface:
    if min(s.orders) < 2:
        raise IritError(f"snrmlsrf: the surface has order {min(s.orders)} in one direction: "
                        "no derivative there, no normal", arg=0)
    # IRIT's normal is dS/dv x dS/du (ROW derivative first): snormal's direction
    return sy.surface_op(sderive(s, DIR_V), sderive(s, DIR_U), sy.CROSS)



def _values(v: Any, what: str) -> list[float]:
    items = v.items if isinstance(v, IritList) else None
    if items is None or not all(type(x) is float for x in items):
        raise IritError(f"blossom: {what} must be a list of numbers", arg=1)
    return list(items)


@builtin("blossom", P("ff", _FF), P("values", IritList), group="freeform",
         help="blossom(crv, list(u1, .., u[k-1])): the blossom (polar form) of a curve of order k "
              "at k - 1 values, a control point: at a control point's knots it is that point, "
              "at k - 1 equal values t the curve's point at t. blossom(srf, list(list(u..), "
              "list(v..))) likewise for a surface, u then v.")
@freeform_errors("blossom")
def _blossom(st: Any, ff: Any, vals: IritList) -> CtlPt:
    if isinstance(ff, Curve):
        b = to_bspline_any(ff)
        assert b.knots is not None
        raw = sy.blossom_curve(b.knots, b.order, nb.curve_arrays(b)[2], np.array(_values(vals, "argument 2")))
    else:
        if len(vals.items) != 2 or not all(isinstance(x, IritList) for x in vals.items):
            raise IritError("blossom: for a surface, argument 2 must be list(u values, v values)", arg=1)
        (ku, kv), tu, tv, p = nb.surface_arrays(to_bspline_any(ff))
        uu = np.array(_values(vals.items[0], "the u values"))
        vv = np.array(_values(vals.items[1], "the v values"))
        # u along each row first (rows are v), then v down the column that leaves
        col = sy.blossom_curve(tu, ku, np.moveaxis(p, 1, 0), uu)
        raw = sy.blossom_curve(tv, kv, col, vv)
    return CtlPt(ff.ptype, raw)


@builtin("duality", P("ff", _FF), group="freeform",
         help="duality(crv): the dual of a planar curve, each tangent line n . X + c = 0 "
              "(n = (-y', x')) as the point n / c, a rational curve; duality(srf): the "
              "dual of a surface, each tangent plane as a point likewise.")
@freeform_errors("duality")
def _duality(st: Any, ff: Any) -> Curve | Surface:
    return sy.dual_curve(ff) if isinstance(ff, Curve) else sy.dual_surface(ff)


@builtin("cmoebius", P("curve", Curve), P("ratio", float), group="freeform",
         help="cmoebius(crv, ratio): the same curve with its weights rebalanced by a Moebius "
              "reparametrisation (weight i times ratio^i, the largest made 1): the shape stays, "
              "the speed changes; ratio 0 makes the first and last weights equal.")
@freeform_errors("cmoebius")
def _cmoebius(st: Any, c: Curve, ratio: float) -> Curve:
    return _reweighted(c, ratio, 0)


def _reweighted(ff: Any, ratio: float, axis: int) -> Any:
    """A copy of the curve or surface, rational, its weights rebalanced along ``axis``."""
    out = ff.copy()
    out.ctlpts = sy.moebius(ff.ctlpts, ptype_rational(ff.ptype), ratio, axis)
    out.ptype = make_ptype(ptype_dim(ff.ptype), True)
    return out


@builtin("smoebius", P("surface", Surface), P("ratio", float), P("dir", float), group="freeform",
         help="smoebius(srf, ratio, dir): cmoebius along COL (u) or ROW (v) of a surface; ratio 0 "
              "makes the first and last weights of the first row or column equal.")
@freeform_errors("smoebius")
def _smoebius(st: Any, s: Surface, ratio: float, d: float) -> Surface:
    # control points are (v, u, w): u is axis 1
    return _reweighted(s, ratio, 1 if _direction(d, "smoebius", 2) == DIR_U else 0)


@builtin("ffpoles", P("ff", _FF), group="freeform",
         help="ffpoles(ff): 1 if the curve or surface may have poles (zeros of its weight): "
              "its control weights are not all of one strict sign (IRIT's test), else 0.")
@freeform_errors("ffpoles")
def _ffpoles(st: Any, ff: Any) -> float:
    return 1.0 if sy.has_poles(ff) else 0.0


@builtin("cinteg", P("curve", Curve), group="freeform",
         help="cinteg(crv): the integral curve of a polynomial curve (its derivative is crv), "
              "zero at the domain's start: one order more.")
@freeform_errors("cinteg")
def _cinteg(st: Any, c: Curve) -> Curve:
    if ptype_rational(c.ptype):
        raise IritError("cinteg: the integral of a rational curve is not supported yet", arg=0)
    b = to_bspline_any(c)
    assert b.knots is not None
    kn, q = sy.integral(b.knots, b.order, b.ctlpts)
    out = Curve(b.order + 1, c.ptype, q, None if c.is_bezier else kn)
    out.attrs = dict(c.attrs)
    return out


@builtin("sinteg", P("surface", Surface), P("dir", float), group="freeform",
         help="sinteg(srf, dir): the integral surface of a polynomial surface along COL (u) or "
              "ROW (v), zero at the domain's start in that direction.")
@freeform_errors("sinteg")
def _sinteg(st: Any, s: Surface, d: float) -> Surface:
    along_u = _direction(d, "sinteg", 1) == DIR_U
    if ptype_rational(s.ptype):
        raise IritError("sinteg: the integral of a rational surface is not supported yet", arg=0)
    b = to_bspline_any(s)
    (ku, kv), tu, tv, p = nb.surface_arrays(b)
    if along_u:
        tu, p = sy.integral(tu, ku, p, axis=1)
        ku += 1
    else:
        tv, p = sy.integral(tv, kv, p, axis=0)
        kv += 1
    out = Surface((ku, kv), s.ptype, p, None if s.is_bezier else tu, None if s.is_bezier else tv)
    out.attrs = dict(s.attrs)
    return out
