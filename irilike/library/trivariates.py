"""Built-ins of trivariates (tensor-product volumes): tbezier and tbspline make one,
tfromsrfs stacks surfaces into one, teval evaluates, strivar extracts an iso
surface, teditpt replaces a control point, tmorph blends two, and tregion,
tdivide, trefine, treparam, traise and tderive work on one direction (IRIT's
names and arguments; COL is u, ROW is v and DEPTH is w, as IRIT takes them)."""
from __future__ import annotations

from typing import Any

from ..geom import freeform as ff
from ..geom import trivar as tvk
from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import Surface, Trivar
from ..model.values import CtlPt, IritList, Point
from .constants import DIR_CONSTANTS
from .freeform import KV_KINDS, freeform_errors, knot_spec

_DIR_OF = {DIR_CONSTANTS["COL"]: 0, DIR_CONSTANTS["ROW"]: 1, DIR_CONSTANTS["DEPTH"]: 2}


def _dir(x: float, name: str, arg: int) -> int:
    d = _DIR_OF.get(float(x))
    if d is None:
        raise IritError(f"{name}: argument {arg + 1} must be ROW, COL or DEPTH", arg=arg)
    return d


def _order(x: float, name: str, arg: int) -> int:
    if x != int(x) or x < 1:
        raise IritError(f"{name}: argument {arg + 1} must be a positive integer order, got {x:g}", arg=arg)
    return int(x)


def _planes(mesh: IritList, name: str, arg: int) -> list[list[list[Any]]]:
    """A list of planes, each a list of rows, each a list of control points."""
    def items(v: Any, what: str) -> list[Any]:
        if not isinstance(v, IritList):
            raise IritError(f"{name}: argument {arg + 1} must be a list of planes, each a list of "
                            f"rows of control points; found a {getattr(v, 'TYPE_NAME', 'number')} "
                            f"for a {what}", arg=arg)
        return v.items
    return [[items(r, "row") for r in items(pl, "plane")] for pl in items(mesh, "mesh")]


def _keep(src: Any, out: Any) -> Any:
    out.attrs = dict(src.attrs)
    return out


@builtin("tbezier", P("mesh", IritList), group="trivariates",
         help="tbezier(mesh): the Bezier trivariate of a control mesh given as a list of planes "
              "(along w), each a list of rows (along v), each a list of control points (along u); "
              "its orders are the mesh's sizes.  Mixed point types are lifted to a common type.")
@freeform_errors("tbezier")
def _tbezier(st: Any, mesh: IritList) -> Trivar:
    return tvk.tbezier(_planes(mesh, "tbezier", 0))


@builtin("tbspline", P("uorder", NUM), P("vorder", NUM), P("worder", NUM), P("mesh", IritList),
         P("kvs", IritList), group="trivariates",
         help="tbspline(ku, kv, kw, mesh, kvs): the B-spline trivariate of these orders, the control "
              "mesh as tbezier's, and kvs a list of three knot vectors (u, v, w), each a list of "
              "numbers (n + k of them, or n + 2k - 1 for a periodic direction) or list(KV_OPEN), "
              "list(KV_FLOAT), list(KV_PERIODIC) for uniform knots over [0, 1].")
@freeform_errors("tbspline")
def _tbspline(st: Any, ku: float, kv: float, kw: float, mesh: IritList, kvs: IritList) -> Trivar:
    orders = [_order(k, "tbspline", i) for i, k in enumerate((ku, kv, kw))]
    specs = [knot_spec(k, "tbspline", 4) for k in kvs.items]
    return tvk.tbspline(orders, _planes(mesh, "tbspline", 3), specs)


@builtin("tfromsrfs", P("srfs", IritList), P("order", NUM), P("endcond", NUM), group="trivariates",
         help="tfromsrfs(srfs, k, KV_OPEN|KV_FLOAT|KV_PERIODIC): the trivariate whose control "
              "planes are the surfaces' meshes (made compatible: one point type, raised to common "
              "orders, refined to common knots), of order k across them; it interpolates the first "
              "and last surfaces only (with open ends).")
@freeform_errors("tfromsrfs")
def _tfromsrfs(st: Any, srfs: IritList, order: float, cond: float) -> Trivar:
    for i, s in enumerate(srfs.items):
        if not isinstance(s, Surface):
            raise IritError(f"tfromsrfs: argument 1 must be a list of surfaces; item {i + 1} is a "
                            f"{getattr(s, 'TYPE_NAME', 'number')}", arg=0)
    kind = KV_KINDS.get(float(cond))
    if kind is None:
        raise IritError("tfromsrfs: argument 3 must be KV_OPEN, KV_FLOAT or KV_PERIODIC", arg=2)
    return tvk.tfromsrfs(srfs.items, _order(order, "tfromsrfs", 1), kind)


@builtin("teval", P("trivar", Trivar), P("u", NUM), P("v", NUM), P("w", NUM), group="trivariates",
         help="teval(tv, u, v, w): the point of tv at (u, v, w), a control point of tv's point "
              "type; the parameters must lie in tv's domain (0..1 for a Bezier trivariate).")
@freeform_errors("teval")
def _teval(st: Any, tv: Trivar, u: float, v: float, w: float) -> CtlPt:
    return CtlPt(tv.ptype, tvk.teval(tv, u, v, w))


@builtin("strivar", P("trivar", Trivar), P("dir", NUM), P("t", NUM), group="trivariates",
         help="strivar(tv, dir, t): the iso surface of tv at parameter t of direction dir (COL: u, "
              "ROW: v, DEPTH: w); the surface is parametrized by tv's two other directions, in "
              "the order u, v, w.")
@freeform_errors("strivar")
def _strivar(st: Any, tv: Trivar, d: float, t: float) -> Surface:
    return _keep(tv, tvk.strivar(tv, _dir(d, "strivar", 1), t))


@builtin("tregion", P("trivar", Trivar), P("dir", NUM), P("t0", NUM), P("t1", NUM), group="trivariates",
         help="tregion(tv, dir, t0, t1): the part of tv between parameters t0 and t1 of direction "
              "dir (COL, ROW or DEPTH); a Bezier trivariate's region is a Bezier one over 0..1.")
@freeform_errors("tregion")
def _tregion(st: Any, tv: Trivar, d: float, t0: float, t1: float) -> Trivar:
    return tvk.tregion(tv, _dir(d, "tregion", 1), t0, t1)


@builtin("tdivide", P("trivar", Trivar), P("dir", NUM), P("t", NUM), group="trivariates",
         help="tdivide(tv, dir, t): tv split in two at parameter t (inside the domain) of direction "
              "dir (COL, ROW or DEPTH): a list of the two pieces.")
@freeform_errors("tdivide")
def _tdivide(st: Any, tv: Trivar, d: float, t: float) -> IritList:
    a, b = tvk.tdivide(tv, _dir(d, "tdivide", 1), t)
    return IritList([a, b])


@builtin("trefine", P("trivar", Trivar), P("dir", NUM), P("replace", NUM), P("knots", IritList),
         group="trivariates",
         help="trefine(tv, dir, replace, knots): with replace FALSE the knots inserted in direction "
              "dir (the shape is kept); with TRUE that direction's knot vector replaced by knots "
              "(of the same length).  A Bezier trivariate becomes a B-spline.")
@freeform_errors("trefine")
def _trefine(st: Any, tv: Trivar, d: float, replace: float, knots: IritList) -> Trivar:
    if not all(isinstance(x, float) for x in knots.items):
        raise IritError("trefine: argument 4 must be a list of numbers", arg=3)
    return tvk.trefine(tv, _dir(d, "trefine", 1), bool(replace), knots.items)


@builtin("treparam", P("trivar", Trivar), P("dir", NUM), P("t0", NUM), P("t1", NUM), group="trivariates",
         help="treparam(tv, dir, t0, t1): the same trivariate with direction dir's domain mapped "
              "affinely onto [t0, t1]; a Bezier trivariate becomes a B-spline.")
@freeform_errors("treparam")
def _treparam(st: Any, tv: Trivar, d: float, t0: float, t1: float) -> Trivar:
    return tvk.treparam(tv, _dir(d, "treparam", 1), t0, t1)


@builtin("traise", P("trivar", Trivar), P("dir", NUM), P("order", NUM), group="trivariates",
         help="traise(tv, dir, k): tv raised to order k in direction dir (the shape is kept).")
@freeform_errors("traise")
def _traise(st: Any, tv: Trivar, d: float, order: float) -> Trivar:
    return tvk.traise(tv, _dir(d, "traise", 1), _order(order, "traise", 2))


@builtin("tderive", P("trivar", Trivar), P("dir", NUM), group="trivariates",
         help="tderive(tv, dir): the partial derivative of tv along direction dir (COL: u, ROW: v, "
              "DEPTH: w) as a trivariate (a vector field for a trivariate in space).  Rational "
              "trivariates are not supported yet.")
@freeform_errors("tderive")
def _tderive(st: Any, tv: Trivar, d: float) -> Trivar:
    return tvk.tderive(tv, _dir(d, "tderive", 1))


@builtin("teditpt", P("trivar", Trivar), P("ctlpt", (CtlPt, Point)), P("uindex", NUM), P("vindex", NUM),
         P("windex", NUM), group="trivariates",
         help="teditpt(tv, pt, i, j, k): a copy of tv with control point (u index i, v index j, w index "
              "k, from 0) replaced by pt (the point types are lifted to a common one).")
@freeform_errors("teditpt")
def _teditpt(st: Any, tv: Trivar, pt: Any, i: float, j: float, k: float) -> Trivar:
    idx = []
    for a, (x, n) in enumerate(zip((i, j, k), tv.size)):
        if x != int(x) or not 0 <= x < n:
            raise IritError(f"teditpt: {'uvw'[a]} index {x:g} out of range 0..{n - 1}", arg=a + 2)
        idx.append(int(x))
    p_type, arr = ff.ctlpts_array([pt], 1)
    common = ff.common_ptype([tv.ptype, p_type])
    out = tv.copy()
    out.ptype = common
    out.ctlpts = ff.convert_points(tv.ctlpts, tv.ptype, common)   # a new array: tv is kept
    out.ctlpts[idx[2], idx[1], idx[0]] = ff.convert_points(arr, p_type, common)[0]
    return out


@builtin("tmorph", P("tv1", Trivar), P("tv2", Trivar), P("blend", NUM), group="trivariates",
         help="tmorph(tv1, tv2, t): the convex blend (1 - t) tv1 + t tv2 of two compatible "
              "trivariates (same orders, knots and point type: see ffcompat), control point by "
              "control point.")
@freeform_errors("tmorph")
def _tmorph(st: Any, a: Trivar, b: Trivar, t: float) -> Trivar:
    return tvk.tmorph(a, b, t)
