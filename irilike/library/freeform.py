"""Language built-ins for freeform curves and surfaces (LANGUAGE.md section 7).

The script constants E1..P9, KV_*, ROW/COL/DEPTH, PARAM_* and the geometry
type constants are exported as dicts; the interpreter defines them.
"""
from __future__ import annotations

import functools
import math
from typing import Any, Callable

import numpy as np

from ..geom import freeform as ff
from ..geom import nurbs as nb
from ..geom import tessellate as ts
from ..lang import operators as ops
from ..lang import progress
from ..lang.builtins import ANY, NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import Curve, PolyObj, Surface, Trivar
from ..model.values import PTYPES, CtlPt, IritList, Point, Vector, ptype_dim, ptype_rational
from .constants import DIR_CONSTANTS, GEOM_CONSTANTS, KV_CONSTANTS, PARAM_CONSTANTS, PTYPE_CONSTANTS, TYPE_CONSTANTS  # noqa: F401

# BEZIER_TYPE / BSPLINE_TYPE / POWER_TYPE are the interpreter's constants.
GTYPE_CONSTANTS: dict[str, float] = GEOM_CONSTANTS

_PTYPE_OF = {v: k for k, v in PTYPE_CONSTANTS.items()}
KV_KINDS = {1201.0: nb.KV_OPEN, 1202.0: nb.KV_FLOAT, 1203.0: nb.KV_PERIODIC}
FF = (Curve, Surface)
# the queries below answer for trivariates too
FFT = (Curve, Surface, Trivar)


def freeform_errors(name: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Turn FreeformError / NurbsError into IritError naming the function (and argument)."""
    def deco(f: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(f)
        def run(*a: Any) -> Any:
            try:
                return f(*a)
            except ff.FreeformError as e:
                raise IritError(f"{name}: {e}", arg=e.arg) from None
            except nb.NurbsError as e:
                raise IritError(f"{name}: {e}") from None
        return run
    return deco


def _int(x: float, name: str, arg: int, lo: int = 1) -> int:
    if not math.isfinite(x) or x != int(x) or x < lo:
        raise IritError(f"{name}: argument {arg + 1} must be an integer >= {lo}, got {x:g}", arg=arg)
    return int(x)


def _direction(x: float, name: str, arg: int) -> str:
    if x == DIR_CONSTANTS["COL"]:
        return ff.DIR_U
    if x == DIR_CONSTANTS["ROW"]:
        return ff.DIR_V
    raise IritError(f"{name}: argument {arg + 1} must be ROW or COL", arg=arg)


def _ptype(x: float, name: str, arg: int) -> str:
    pt = _PTYPE_OF.get(float(x))
    if pt is None:
        raise IritError(f"{name}: argument {arg + 1} must be a point type E1..E9 or P1..P9", arg=arg)
    return pt


def knot_spec(v: Any, name: str, arg: int) -> Any:
    """A knot-vector argument: list(KV_OPEN) etc. -> kind name, list of numbers -> array."""
    items = v.items if isinstance(v, IritList) else [v]
    if len(items) == 1 and isinstance(items[0], float) and items[0] in KV_KINDS:
        return KV_KINDS[items[0]]
    if not items or not all(isinstance(x, float) for x in items):
        raise IritError(f"{name}: argument {arg + 1} must be a knot vector (a list of numbers "
                        "or list(KV_OPEN/KV_FLOAT/KV_PERIODIC))", arg=arg)
    return np.array(items, dtype=np.float64)


def _points(lst: IritList, name: str, arg: int) -> list[Any]:
    for x in lst.items:
        if not isinstance(x, (CtlPt, Point)):
            raise IritError(f"{name}: argument {arg + 1} must be a list of control points, "
                            f"found {getattr(x, 'TYPE_NAME', 'number')}", arg=arg)
    return lst.items


def _numbers(lst: IritList, name: str, arg: int) -> np.ndarray:
    if not all(isinstance(x, float) for x in lst.items):
        raise IritError(f"{name}: argument {arg + 1} must be a list of numbers", arg=arg)
    return np.array(lst.items, dtype=np.float64)


def _ctlpt_of(ptype: str, raw: np.ndarray) -> CtlPt:
    return CtlPt(ptype, np.asarray(raw, dtype=np.float64))


def _nlist(vals: Any) -> IritList:
    return IritList(float(x) for x in vals)


def sweep_frame(frame: Any, name: str, arg: int) -> Any:
    """A sweep's frame argument: OFF (None: rotation-minimizing), a direction, or a curve."""
    if isinstance(frame, float):
        if frame != 0.0:
            raise IritError(f"{name}: argument {arg + 1} must be OFF, a vector or a curve", arg=arg)
        return None
    if isinstance(frame, (Vector, Point)):
        return frame.xyz
    if isinstance(frame, Curve):
        return frame
    raise IritError(f"{name}: argument {arg + 1} must be OFF, a vector or a curve", arg=arg)


def _keep(src: Any, out: Any) -> Any:
    """Results of operations keep the attributes of their source."""
    if hasattr(out, "attrs") and hasattr(src, "attrs"):
        out.attrs = dict(src.attrs)
    return out


# ------------------------------------------------------------ constructors
@builtin("ctlpt", P("type", NUM), varargs=P("coords", NUM), group="freeform",
         help="ctlpt(type, c1, c2, ...): a control point of point type E1..E9 (the coordinates) "
              "or P1..P9 (the weight first, then the coordinates already multiplied by it).")
def _ctlpt(st: Any, t: float, *coords: float) -> CtlPt:
    pt = _ptype(t, "ctlpt", 0)
    want = ptype_dim(pt) + ptype_rational(pt)
    if len(coords) != want:
        raise IritError(f"ctlpt: type {pt} needs {want} numbers, got {len(coords)}")
    return CtlPt(pt, coords)


@builtin("cbezier", P("ctlpts", IritList), group="freeform",
         help="cbezier(ctlpts): the Bezier curve with these control points; its order is their "
              "number. Mixed point types are lifted to a common type.")
@freeform_errors("cbezier")
def _cbezier(st: Any, pts: IritList) -> Curve:
    return ff.cbezier(_points(pts, "cbezier", 0))


@builtin("cbspline", P("order", NUM), P("ctlpts", IritList), P("kv", IritList), group="freeform",
         help="cbspline(order, ctlpts, kv): a B-spline curve. kv is list(KV_OPEN), list(KV_FLOAT), "
              "list(KV_PERIODIC) or an explicit knot list of n + order numbers (n + 2*order - 1 "
              "makes a periodic curve). As in IRIT, the uniform kinds span the domain [0, 1].")
@freeform_errors("cbspline")
def _cbspline(st: Any, order: float, pts: IritList, kv: IritList) -> Curve:
    k = _int(order, "cbspline", 0)
    return ff.cbspline(k, _points(pts, "cbspline", 1), knot_spec(kv, "cbspline", 2))


def _rows(mesh: IritList, name: str, arg: int) -> list[list[Any]]:
    rows = []
    for r in mesh.items:
        if not isinstance(r, IritList):
            raise IritError(f"{name}: argument {arg + 1} must be a list of rows (lists of "
                            "control points)", arg=arg)
        rows.append(_points(r, name, arg))
    return rows


@builtin("sbezier", P("mesh", IritList), group="freeform",
         help="sbezier(mesh): a Bezier surface from a list of rows, each row a list of control "
              "points along u; the rows step along v. Orders equal the mesh sizes.")
@freeform_errors("sbezier")
def _sbezier(st: Any, mesh: IritList) -> Surface:
    return ff.sbezier(_rows(mesh, "sbezier", 0))


@builtin("sbspline", P("uorder", NUM), P("vorder", NUM), P("mesh", IritList), P("kvs", IritList),
         group="freeform",
         help="sbspline(uorder, vorder, mesh, list(kv_u, kv_v)): a B-spline surface from a list of "
              "rows of control points (u along a row) and a knot vector per direction.")
@freeform_errors("sbspline")
def _sbspline(st: Any, ku: float, kv: float, mesh: IritList, kvs: IritList) -> Surface:
    if len(kvs.items) != 2:
        raise IritError("sbspline: argument 4 must be a list of two knot vectors", arg=3)
    specs = [knot_spec(k, "sbspline", 3) for k in kvs.items]
    return ff.sbspline(_int(ku, "sbspline", 0), _int(kv, "sbspline", 1), _rows(mesh, "sbspline", 2), specs)


@builtin("circle", P("center", Point), P("radius", NUM), group="freeform",
         help="circle(center, r): the exact circle of radius r about center in a plane parallel "
              "to XY, a rational quadratic B-spline of four 90 degree arcs (9 control points).")
@freeform_errors("circle")
def _circle(st: Any, c: Point, r: float) -> Curve:
    return ff.circle(c.xyz, r)


@builtin("pcircle", P("center", Point), P("radius", NUM), group="freeform",
         help="pcircle(center, r): a polynomial (non-rational cubic) approximation of the circle "
              "of radius r about center, parallel to XY; radial error about 0.03% of r.")
@freeform_errors("pcircle")
def _pcircle(st: Any, c: Point, r: float) -> Curve:
    return ff.pcircle(c.xyz, r)


@builtin("arc", P("start", Point), P("center", Point), P("end", Point), group="freeform",
         help="arc(start, center, end): the exact rational circular arc about center from start "
              "towards end, the shorter way round (at most 180 degrees).")
@freeform_errors("arc")
def _arc(st: Any, s: Point, c: Point, e: Point) -> Curve:
    return ff.arc(s.xyz, c.xyz, e.xyz)


@builtin("arc360", P("center", Point), P("radius", NUM), P("start_angle", NUM), P("end_angle", NUM),
         group="freeform",
         help="arc360(center, r, a0, a1): the exact circular arc of radius r about center, "
              "parallel to XY, from angle a0 to a1 in degrees (any sweep up to a full circle).")
@freeform_errors("arc360")
def _arc360(st: Any, c: Point, r: float, a0: float, a1: float) -> Curve:
    return ff.arc360(c.xyz, r, a0, a1)


@builtin("ruledsrf", P("crv1", (Curve, PolyObj)), P("crv2", (Curve, PolyObj)), group="freeform",
         help="ruledsrf(c1, c2): the ruled surface joining two curves with straight lines; the "
              "curves are made compatible (point type, order, knots) first. Of two polygons or "
              "polylines of as many vertices, as in IRIT: the quadrilaterals joining vertex i "
              "to vertex i, one per edge (a polygon's closing edge too).")
@freeform_errors("ruledsrf")
def _ruledsrf(st: Any, a: Curve | PolyObj, b: Curve | PolyObj) -> Surface | PolyObj:
    if isinstance(a, PolyObj) and isinstance(b, PolyObj):
        from ..geom.polyops import GeometryError
        from ..geom.primitives import ruled_polys
        try:
            return ruled_polys(a, b)
        except GeometryError as e:
            raise IritError(str(e)) from None
    if isinstance(a, PolyObj) or isinstance(b, PolyObj):
        raise IritError("ruledsrf: give two curves or two polygonal objects, not one of each",
                        arg=0 if isinstance(a, PolyObj) else 1)
    return ff.ruledsrf(a, b)


@builtin("extrude", P("object", (Curve, PolyObj)), P("dir", Vector), P("caps", NUM, 0.0),
         group="freeform",
         help="extrude(obj, dir, caps): a curve swept along the vector dir gives a surface (caps "
              "are ignored for curves); a polygon gives a polygonal prism with caps 0 none, 1 "
              "bottom, 2 top, 3 both.")
@freeform_errors("extrude")
def _extrude(st: Any, obj: Any, v: Vector, caps: float) -> Any:
    if isinstance(obj, PolyObj):
        fn = _poly_fn("extrude_poly", "extrude")
        return fn(st, obj, v, caps)
    return _keep(obj, ff.extrude(obj, v.xyz))


def _poly_fn(fname: str, user: str) -> Callable[..., Any]:
    try:
        from . import primitives  # lazy: written by the polygonal engineer
        return getattr(primitives, fname)
    except (ImportError, AttributeError):
        def missing(*a: Any) -> Any:
            raise IritError(f"{user} of a polygonal object is not supported yet", arg=0)
        return missing


@builtin("surfrev", P("object", (Curve, PolyObj)), group="freeform",
         help="surfrev(obj): the surface of revolution of obj about the Z axis; a curve gives "
              "an exact rational surface (u around the axis, v along the profile), a polygon or "
              "polyline a polygonal one.")
@freeform_errors("surfrev")
def _surfrev(st: Any, obj: Any) -> Any:
    if isinstance(obj, PolyObj):
        return _poly_fn("surfrev_poly", "surfrev")(st, obj)
    return _keep(obj, ff.surfrev(obj))


@builtin("surfprev", P("curve", Curve), group="freeform",
         help="surfprev(crv): the surface of revolution of crv about Z as a polynomial surface "
              "(the circle approximated by cubic pieces), for tools that need non-rational input.")
@freeform_errors("surfprev")
def _surfprev(st: Any, c: Curve) -> Surface:
    return _keep(c, ff.surfprev(c))


@builtin("sweepsrf", P("cross", Curve), P("axis", Curve), P("frame", (float, Vector, Curve), 0.0),
         group="freeform",
         help="sweepsrf(cross, axis, frame): sweeps the cross-section curve (its XY plane "
              "perpendicular to the axis) along the axis curve, one copy per axis control point "
              "(refine the axis for a closer sweep). frame OFF carries the cross-section's x "
              "along with the least turning, a vector is the binormal (the cross-section's y "
              "stays nearest it), a curve gives that binormal per axis parameter.")
@freeform_errors("sweepsrf")
def _sweepsrf(st: Any, cross: Curve, axis: Curve, frame: Any) -> Surface:
    return _keep(cross, ff.sweepsrf(cross, axis, sweep_frame(frame, "sweepsrf", 2)))


@builtin("sfromcrvs", P("curves", IritList), P("order", NUM), P("kv", (float, IritList), 1201.0),
         group="freeform",
         help="sfromcrvs(crvs, order, kv): a surface whose control rows are the given curves "
              "(made compatible), of the given order across them with end condition KV_OPEN, "
              "KV_FLOAT or KV_PERIODIC, or (an irilike extension) the knot vector across them "
              "as a list of numbers.")
@freeform_errors("sfromcrvs")
def _sfromcrvs(st: Any, lst: IritList, order: float, kv: float | IritList) -> Surface:
    crvs = lst.items
    if not all(isinstance(c, Curve) for c in crvs):
        raise IritError("sfromcrvs: argument 1 must be a list of curves", arg=0)
    if isinstance(kv, IritList):
        return ff.sfromcrvs(crvs, _int(order, "sfromcrvs", 1, 2), knot_spec(kv, "sfromcrvs", 2))
    if kv not in KV_KINDS:
        raise IritError("sfromcrvs: argument 3 must be KV_OPEN, KV_FLOAT or KV_PERIODIC", arg=2)
    return ff.sfromcrvs(crvs, _int(order, "sfromcrvs", 1, 2), KV_KINDS[kv])


# ---------------------------------------------------------------- queries
@builtin("ceval", P("curve", Curve), P("t", NUM), group="freeform",
         help="ceval(crv, t): the point of crv at parameter t as a control point of the curve's "
              "type (homogeneous for rational curves: weight, then weighted coordinates).")
@freeform_errors("ceval")
def _ceval(st: Any, c: Curve, t: float) -> CtlPt:
    ff.check_param(c, t, 1)
    k, kn, p = nb.curve_arrays(c)
    return _ctlpt_of(c.ptype, nb.eval_raw(kn, k, p, np.array([t]))[0])


@builtin("seval", P("surface", Surface), P("u", NUM), P("v", NUM), group="freeform",
         help="seval(srf, u, v): the point of srf at (u, v) as a control point of the surface's type.")
@freeform_errors("seval")
def _seval(st: Any, s: Surface, u: float, v: float) -> CtlPt:
    ff.check_srf_param(s, u, v, 1, 2)
    return _ctlpt_of(s.ptype, nb.surface_grid_raw(s, np.array([u]), np.array([v]))[0, 0])


@builtin("cderive", P("curve", Curve), group="freeform",
         help="cderive(crv): the derivative curve of crv (exact; rational curves give a rational "
              "curve of about twice the order).")
@freeform_errors("cderive")
def _cderive(st: Any, c: Curve) -> Curve:
    return ff.cderive(c)


@builtin("sderive", P("surface", Surface), P("dir", NUM), group="freeform",
         help="sderive(srf, dir): the partial derivative surface of srf along COL (u) or ROW (v).")
@freeform_errors("sderive")
def _sderive(st: Any, s: Surface, d: float) -> Surface:
    return ff.sderive(s, _direction(d, "sderive", 1))


def _unit(v: np.ndarray, name: str) -> np.ndarray:
    n = float(np.linalg.norm(v))
    if n == 0:
        raise IritError(f"{name}: the vector is zero at this parameter")
    return v / n


@builtin("ctangent", P("curve", Curve), P("t", NUM), P("normalize", NUM, 1.0), group="freeform",
         help="ctangent(crv, t, normalize): the tangent vector of crv at t, of unit length unless "
              "normalize is 0.")
@freeform_errors("ctangent")
def _ctangent(st: Any, c: Curve, t: float, norm: float) -> Vector:
    ff.check_param(c, t, 1)
    d = nb.pad3(nb.curve_derivs(c, [t], 1)[1])[0]
    return Vector(_unit(d, "ctangent") if norm else d)


@builtin("cnormal", P("curve", Curve), P("t", NUM), group="freeform",
         help="cnormal(crv, t): the unit principal normal of crv at t (towards the centre of "
              "curvature); for a straight piece a unit vector perpendicular to it.")
@freeform_errors("cnormal")
def _cnormal(st: Any, c: Curve, t: float) -> Vector:
    ff.check_param(c, t, 1)
    d = [nb.pad3(x)[0] for x in nb.curve_derivs(c, [t], 2)]
    tan = _unit(d[1], "cnormal")
    n = d[2] - np.dot(d[2], tan) * tan
    if np.linalg.norm(n) < 1e-12 * max(1.0, float(np.linalg.norm(d[2]))):
        ref = np.array([0, 0, 1.0]) if abs(tan[2]) < 0.9 else np.array([1.0, 0, 0])
        n = np.cross(ref, tan)
    return Vector(_unit(n, "cnormal"))


@builtin("stangent", P("surface", Surface), P("dir", NUM), P("u", NUM), P("v", NUM),
         P("normalize", NUM, 1.0), group="freeform",
         help="stangent(srf, dir, u, v, normalize): the partial derivative of srf at (u, v) along "
              "COL (u) or ROW (v), of unit length unless normalize is 0.")
@freeform_errors("stangent")
def _stangent(st: Any, s: Surface, d: float, u: float, v: float, norm: float) -> Vector:
    direction = _direction(d, "stangent", 1)
    ff.check_srf_param(s, u, v, 2, 3)
    _, su, sv = nb.surface_partials(s, [u], [v])
    t = nb.pad3(su if direction == ff.DIR_U else sv)[0]
    return Vector(_unit(t, "stangent") if norm else t)


@builtin("snormal", P("surface", Surface), P("u", NUM), P("v", NUM), group="freeform",
         help="snormal(srf, u, v): the unit normal of srf at (u, v), dS/dv x dS/du normalized "
              "(IRIT's direction: inward on a surfrev, outward on spheresrf).")
@freeform_errors("snormal")
def _snormal(st: Any, s: Surface, u: float, v: float) -> Vector:
    ff.check_srf_param(s, u, v, 1, 2)
    # surface_normals is du x dv (the tessellator's winding); IRIT's snormal is the reverse
    return Vector(0.0 - ts.surface_normals(s, np.array([u]), np.array([v]))[0])


@builtin("csurface", P("surface", Surface), P("dir", NUM), P("t", NUM), group="freeform",
         help="csurface(srf, dir, t): the isoparametric curve of srf at u = t (COL) or v = t (ROW).")
@freeform_errors("csurface")
def _csurface(st: Any, s: Surface, d: float, t: float) -> Curve:
    direction = _direction(d, "csurface", 1)
    if direction == ff.DIR_U:
        ff.check_srf_param(s, t, None, 2, 2)
    else:
        ff.check_srf_param(s, None, t, 2, 2)
    return ff.isocurve(s, direction, t)


@builtin("cmesh", P("surface", Surface), P("dir", NUM), P("index", NUM), group="freeform",
         help="cmesh(srf, dir, i): row i (ROW) or column i (COL) of the control mesh of srf as a "
              "curve; i counts from 0.")
@freeform_errors("cmesh")
def _cmesh(st: Any, s: Surface, d: float, i: float) -> Curve:
    return ff.mesh_curve(s, _direction(d, "cmesh", 1), _int(i, "cmesh", 2, 0))


@builtin("cregion", P("curve", Curve), P("t0", NUM), P("t1", NUM), group="freeform",
         help="cregion(crv, t0, t1): the part of crv between parameters t0 and t1, same shape.")
@freeform_errors("cregion")
def _cregion(st: Any, c: Curve, t0: float, t1: float) -> Curve:
    return _keep(c, ff.cregion(c, t0, t1))


@builtin("sregion", P("surface", Surface), P("dir", NUM), P("t0", NUM), P("t1", NUM),
         group="freeform",
         help="sregion(srf, dir, t0, t1): the part of srf with u (COL) or v (ROW) between t0 and t1.")
@freeform_errors("sregion")
def _sregion(st: Any, s: Surface, d: float, t0: float, t1: float) -> Surface:
    return _keep(s, ff.sregion(s, _direction(d, "sregion", 1), t0, t1))


@builtin("crefine", P("curve", Curve), P("replace", NUM), P("knots", IritList), group="freeform",
         help="crefine(crv, replace, knots): inserts the knots into crv keeping its shape, or with "
              "replace TRUE uses them as the new knot vector.")
@freeform_errors("crefine")
def _crefine(st: Any, c: Curve, rep: float, kn: IritList) -> Curve:
    return _keep(c, ff.crefine(c, bool(rep), _numbers(kn, "crefine", 2)))


@builtin("srefine", P("surface", Surface), P("dir", NUM), P("replace", NUM), P("knots", IritList),
         group="freeform",
         help="srefine(srf, dir, replace, knots): inserts knots along u (COL) or v (ROW) keeping "
              "the shape, or with replace TRUE sets that knot vector.")
@freeform_errors("srefine")
def _srefine(st: Any, s: Surface, d: float, rep: float, kn: IritList) -> Surface:
    return _keep(s, ff.srefine(s, _direction(d, "srefine", 1), bool(rep), _numbers(kn, "srefine", 3)))


@builtin("creparam", P("curve", Curve), P("t0", NUM), P("t1", NUM), group="freeform",
         help="creparam(crv, t0, t1): the same curve with its parameter domain mapped to [t0, t1].")
@freeform_errors("creparam")
def _creparam(st: Any, c: Curve, t0: float, t1: float) -> Curve:
    return ff.creparam(c, t0, t1)


@builtin("sreparam", P("surface", Surface), P("dir", NUM), P("t0", NUM), P("t1", NUM),
         group="freeform",
         help="sreparam(srf, dir, t0, t1): the same surface with its u (COL) or v (ROW) domain "
              "mapped to [t0, t1].")
@freeform_errors("sreparam")
def _sreparam(st: Any, s: Surface, d: float, t0: float, t1: float) -> Surface:
    return ff.sreparam(s, _direction(d, "sreparam", 1), t0, t1)


@builtin("craise", P("curve", Curve), P("order", NUM), group="freeform",
         help="craise(crv, order): crv with its order raised to the given order, shape unchanged.")
@freeform_errors("craise")
def _craise(st: Any, c: Curve, k: float) -> Curve:
    return _keep(c, ff.craise(c, _int(k, "craise", 1)))


@builtin("sraise", P("surface", Surface), P("dir", NUM), P("order", NUM), group="freeform",
         help="sraise(srf, dir, order): srf with its order along u (COL) or v (ROW) raised, "
              "shape unchanged.")
@freeform_errors("sraise")
def _sraise(st: Any, s: Surface, d: float, k: float) -> Surface:
    return _keep(s, ff.sraise(s, _direction(d, "sraise", 1), _int(k, "sraise", 2)))


@builtin("cdivide", P("curve", Curve), P("t", NUM), group="freeform",
         help="cdivide(crv, t): the two halves of crv split at parameter t, as a list.")
@freeform_errors("cdivide")
def _cdivide(st: Any, c: Curve, t: float) -> IritList:
    return IritList(_keep(c, x) for x in ff.cdivide(c, t))


@builtin("sdivide", P("surface", Surface), P("dir", NUM), P("t", NUM), group="freeform",
         help="sdivide(srf, dir, t): the two parts of srf split at u = t (COL) or v = t (ROW).")
@freeform_errors("sdivide")
def _sdivide(st: Any, s: Surface, d: float, t: float) -> IritList:
    return IritList(_keep(s, x) for x in ff.sdivide(s, _direction(d, "sdivide", 1), t))


@builtin("smerge", P("srf1", Surface), P("srf2", Surface), P("dir", NUM), P("same_edge", NUM),
         group="freeform",
         help="smerge(srf1, srf2, dir, same_edge): one B-spline surface of srf1 followed by "
              "srf2 along u (COL: srf1's last mesh column meets srf2's first) or v (ROW: last "
              "row meets first row). A non-zero same_edge says the two edges are the same and "
              "keeps it once; zero keeps both and joins them by a ruled strip. Point types and "
              "orders are made equal (degree raising); srf2's parameters follow srf1's. Along "
              "the shared edge both need the same number of control points and knots.")
@freeform_errors("smerge")
def _smerge(st: Any, s1: Surface, s2: Surface, d: float, same: float) -> Surface:
    return _keep(s1, ff.smerge(s1, s2, _direction(d, "smerge", 2), bool(same)))


@builtin("pdomain", P("freeform", FFT), group="freeform",
         help="pdomain(ff): the parameter domain: list(t0, t1) of a curve, list(u0, u1, v0, v1) "
              "of a surface, list(u0, u1, v0, v1, w0, w1) of a trivariate.")
def _pdomain(st: Any, o: Any) -> IritList:
    if isinstance(o, Trivar):
        from ..geom.trivar import trivar_domain
        return _nlist(trivar_domain(o))
    return _nlist(nb.curve_domain(o) if isinstance(o, Curve) else nb.surface_domain(o))


@builtin("ffmsize", P("freeform", FFT), group="freeform",
         help="ffmsize(ff): the number of control points: list(n) for a curve, list(nu, nv) for a "
              "surface, list(nu, nv, nw) for a trivariate.")
def _ffmsize(st: Any, o: Any) -> IritList:
    return _nlist([o.n] if isinstance(o, Curve) else list(o.size))


@builtin("fforder", P("freeform", FFT), group="freeform",
         help="fforder(ff): the order(s): list(k) for a curve, list(ku, kv) for a surface, "
              "list(ku, kv, kw) for a trivariate.")
def _fforder(st: Any, o: Any) -> IritList:
    return _nlist([o.order] if isinstance(o, Curve) else list(o.orders))


@builtin("ffctlpts", P("freeform", FFT), group="freeform",
         help="ffctlpts(ff): the control points as a list (a surface's row by row, u fastest; a "
              "trivariate's likewise, w slowest).")
def _ffctlpts(st: Any, o: Any) -> IritList:
    flat = o.ctlpts.reshape(-1, o.ctlpts.shape[-1])
    return IritList(_ctlpt_of(o.ptype, r) for r in flat)


@builtin("ffkntvec", P("freeform", FFT), group="freeform",
         help="ffkntvec(ff): the knot vectors as a list of number lists (one for a curve, u and v "
              "for a surface, u, v and w for a trivariate); Bezier directions give their implicit 0..0 1..1 knots.")
def _ffkntvec(st: Any, o: Any) -> IritList:
    if isinstance(o, Curve):
        return IritList([_nlist(o.knots if o.knots is not None else nb.bezier_knots(o.order))])
    if isinstance(o, Trivar):
        return IritList([_nlist(k if k is not None else nb.bezier_knots(o.orders[d]))
                         for d, k in enumerate(o.knots)])
    ku, kv = o.orders
    return IritList([_nlist(o.knots_u if o.knots_u is not None else nb.bezier_knots(ku)),
                     _nlist(o.knots_v if o.knots_v is not None else nb.bezier_knots(kv))])


@builtin("ffpttype", P("freeform", FFT), group="freeform",
         help="ffpttype(ff): the point type of ff's control points as a constant (E2, P3, ...).")
def _ffpttype(st: Any, o: Any) -> float:
    return PTYPE_CONSTANTS[o.ptype]


@builtin("ffgtype", P("freeform", FFT), group="freeform",
         help="ffgtype(ff): BEZIER_TYPE or BSPLINE_TYPE.")
def _ffgtype(st: Any, o: Any) -> float:
    return GTYPE_CONSTANTS["BEZIER_TYPE" if o.is_bezier else "BSPLINE_TYPE"]


@builtin("ceditpt", P("curve", Curve), P("ctlpt", (CtlPt, Point)), P("index", NUM), group="freeform",
         help="ceditpt(crv, pt, i): a copy of crv with control point i (from 0) replaced by pt.")
def _ceditpt(st: Any, c: Curve, p: Any, i: float) -> Curve:
    idx = _int(i, "ceditpt", 2, 0)
    if idx >= c.n:
        raise IritError(f"ceditpt: index {idx} out of range 0..{c.n - 1}", arg=2)
    return _edit(c, p, (idx,))


def _edit(o: Any, p: Any, idx: tuple[int, ...]) -> Any:
    pt, arr = ff.ctlpts_array([p])
    common = ff.common_ptype([o.ptype, pt])
    out = ff.with_ptype(o, common) if common != o.ptype else o.copy()
    new = out.ctlpts.copy()
    new[idx] = ff.convert_points(arr, pt, common)[0]
    out.ctlpts = new
    return out


@builtin("seditpt", P("surface", Surface), P("ctlpt", (CtlPt, Point)), P("uindex", NUM),
         P("vindex", NUM), group="freeform",
         help="seditpt(srf, pt, i, j): a copy of srf with control point (u index i, v index j, "
              "from 0) replaced by pt.")
def _seditpt(st: Any, s: Surface, p: Any, i: float, j: float) -> Surface:
    nu, nv = s.size
    iu, iv = _int(i, "seditpt", 2, 0), _int(j, "seditpt", 3, 0)
    if iu >= nu:
        raise IritError(f"seditpt: u index {iu} out of range 0..{nu - 1}", arg=2)
    if iv >= nv:
        raise IritError(f"seditpt: v index {iv} out of range 0..{nv - 1}", arg=3)
    return _edit(s, p, (iv, iu))


# ------------------------------------------------------------- coercion
def coerce_freeform(obj: Curve | Surface, code: float) -> Curve | Surface:
    """coerce(ff, E3 / P2 / BEZIER_TYPE / BSPLINE_TYPE / KV_OPEN): for the coerce built-in."""
    try:
        if code in _PTYPE_OF:
            return ff.with_ptype(obj, _PTYPE_OF[code])
        if code == GTYPE_CONSTANTS["BEZIER_TYPE"]:
            return ff.to_bezier(obj)
        if code in (GTYPE_CONSTANTS["BSPLINE_TYPE"], KV_CONSTANTS["KV_OPEN"]):
            return ff.to_bspline_any(obj)
    except ff.FreeformError as e:
        raise IritError(f"coerce: {e}", arg=0) from None
    if code in (KV_CONSTANTS["KV_FLOAT"], KV_CONSTANTS["KV_PERIODIC"]):
        raise IritError("coerce: conversion to KV_FLOAT or KV_PERIODIC is not supported yet", arg=1)
    raise IritError("coerce: a freeform converts only to a point type (E1..P9), BEZIER_TYPE, "
                    "BSPLINE_TYPE or KV_OPEN", arg=1)


def _coerce_simple(obj: Any, code: float) -> Any:
    """Points, vectors and control points among themselves (POINT_TYPE, VECTOR_TYPE, CTLPT_TYPE, E*/P*)."""
    if isinstance(obj, CtlPt):
        xyz = np.zeros(3)
        e = obj.euclidean()
        xyz[:min(3, len(e))] = e[:3]
    else:
        xyz = obj.xyz[:3]
    if code == TYPE_CONSTANTS["POINT_TYPE"]:
        return _keep(obj, Point(xyz))
    if code == TYPE_CONSTANTS["VECTOR_TYPE"]:
        return _keep(obj, Vector(xyz))
    if code == TYPE_CONSTANTS["CTLPT_TYPE"]:
        code = PTYPE_CONSTANTS["E3"] if not isinstance(obj, CtlPt) else PTYPE_CONSTANTS[obj.ptype]
    if code in _PTYPE_OF:
        src_t = obj.ptype if isinstance(obj, CtlPt) else "E3"
        src = obj.coords if isinstance(obj, CtlPt) else xyz
        return _keep(obj, CtlPt(_PTYPE_OF[code], ff.convert_points(src[None], src_t, _PTYPE_OF[code])[0]))
    raise IritError("coerce: a point, vector or control point converts only to POINT_TYPE, "
                    "VECTOR_TYPE, CTLPT_TYPE or a point type E1..P9", arg=1)


@builtin("coerce", P("object", ANY), P("type", NUM), group="freeform",
         help="coerce(obj, type): obj converted to another type: points, vectors and control "
              "points to POINT_TYPE, VECTOR_TYPE or a point type (E1..E9, P1..P9); curves and "
              "surfaces to a point type, BEZIER_TYPE (single-span only), BSPLINE_TYPE or KV_OPEN "
              "(a periodic or floating B-spline becomes an open one).")
def _coerce(st: Any, obj: Any, code: float) -> Any:
    if isinstance(obj, FF):
        return _keep(obj, coerce_freeform(obj, code))
    if isinstance(obj, (CtlPt, Point, Vector)):
        return _coerce_simple(obj, code)
    raise IritError(f"coerce: cannot convert a {getattr(obj, 'TYPE_NAME', 'number')}", arg=0)


@builtin("offset", P("freeform", (Curve, Surface, PolyObj)), P("distance", NUM), P("tolerance", NUM, 0.01),
         P("bisect", NUM, 0.0), group="freeform",
         help="offset(ff, d, tol, bisect): an approximation, within about tol, of the freeform "
              "moved by distance d along its normal: for curves the normal in the XY plane (to the "
              "right of the direction of travel), for surfaces dS/du x dS/dv. Corners of curves are "
              "bridged by straight segments; bisect is accepted and ignored. A polygon or polyline "
              "is offset in its own plane, each edge moved by d (outward for a counter-clockwise "
              "polygon) with mitred corners.")
@freeform_errors("offset")
def _offset(st: Any, o: Any, d: float, tol: float, bisect: float) -> Any:
    if isinstance(o, PolyObj):
        from ..geom import polyoffset, polyops

        try:
            return polyoffset.offset_polys(o, d)
        except polyops.GeometryError as e:
            raise IritError(f"offset: {e}", arg=0) from None
    out = ff.offset_curve(o, d, tol) if isinstance(o, Curve) else ff.offset_surface(o, d, tol)
    return _keep(o, out)


@builtin("cmorph", P("crv1", Curve), P("crv2", Curve), P("method", NUM, 0.0), P("blend", NUM, 0.5),
         group="freeform",
         help="cmorph(c1, c2, method, blend): metamorphosis of c1 into c2 (made compatible "
              "first). Method 0: the single curve (1 - blend) c1 + blend c2. Methods 1 to 4: "
              "IRIT's corner cutting, a list of curves from c1 to c2: both control polygons are "
              "cut to lines that meet in the middle; blend (in (0, 0.5]) is the cutting weight and "
              "the motion between neighbours (about blend to 2 blend per control point). Methods "
              "1 and 3 match the sizes by bounding box, 2 and 4 by length (as IRIT's program "
              "does; its manual names them the other way round); 3 and 4 also drop the near-line "
              "middle curves where both sides' tangents already agree. E2/E3 (non-rational) "
              "curves only, as in IRIT. Method 5 (multiresolution) is not supported yet.")
@freeform_errors("cmorph")
def _cmorph(st: Any, a: Curve, b: Curve, method: float, blend: float) -> Any:
    if method == 0:
        return ff.cmorph(a, b, blend)
    if method in (1.0, 2.0, 3.0, 4.0):
        m = int(method)
        return IritList(ff.cmorph_corner_cut(a, b, blend, keep_length=m in (2, 4),
                                             filter_tangents=m in (3, 4)))
    if method == 5:
        raise IritError("cmorph: method 5 (multiresolution decomposition morphing) is not "
                        "supported yet", arg=2)
    raise IritError(f"cmorph: method must be 0, 1, 2, 3, 4 or 5, got {method:g}", arg=2)


@builtin("ffcompat", P("ff1", FFT), P("ff2", FFT), group="freeform",
         help="ffcompat(ff1, ff2): makes two curves (or two surfaces, or two trivariates) "
              "compatible in place: same point type, orders and knot vectors (domains mapped to "
              "[0, 1]), shapes unchanged.")
@freeform_errors("ffcompat")
def _ffcompat(st: Any, a: Any, b: Any) -> Any:
    if type(a) is not type(b):
        raise IritError("ffcompat: expects two curves, two surfaces or two trivariates", arg=1)
    x: Any
    y: Any
    if isinstance(a, Trivar):
        from ..geom.trivar import compatible_trivars
        x, y = compatible_trivars(a, b)
    else:
        x, y = ff.ffcompat(a, b)
    # in place, as IRIT does: the variables' objects take the new representation
    st.changing(a)
    st.changing(b)
    for dst, src in ((a, x), (b, y)):
        for slot in type(dst).__slots__:
            setattr(dst, slot, getattr(src, slot))
    from ..model.values import UNDEF
    return UNDEF


_PARAM_OF = {1501.0: "uniform", 1502.0: "chord", 1503.0: "centripetal"}


@builtin("cinterp", P("points", IritList), P("order", NUM), P("size", NUM),
         P("param", NUM, 1502.0), P("periodic", NUM, 0.0), group="freeform",
         help="cinterp(pts, order, size, param, periodic): a B-spline curve of the given order "
              "with size control points through the points (size = their number) or fitted to "
              "them by least squares (fewer); param is PARAM_UNIFORM, PARAM_CHORD or "
              "PARAM_CENTRIP. Periodic fitting is not supported yet.")
@freeform_errors("cinterp")
def _cinterp(st: Any, lst: IritList, order: float, size: float, param: float, periodic: float) -> Curve:
    if periodic:
        raise IritError("cinterp: periodic interpolation is not supported yet", arg=4)
    kind = _PARAM_OF.get(param)
    if kind is None:
        raise IritError("cinterp: argument 4 must be PARAM_UNIFORM, PARAM_CHORD or PARAM_CENTRIP", arg=3)
    pt, arr = ff.ctlpts_array(_points(lst, "cinterp", 0), 0)
    if ptype_rational(pt):
        arr = arr[:, 1:] / arr[:, :1]
    k = _int(order, "cinterp", 1, 2)
    n = _int(size, "cinterp", 2, 2) if size else len(arr)
    return ff.cinterp(arr, k, n, kind)


# ---------------------------------------------------------- tessellation
def _leaves(v: Any) -> list[Any]:
    if isinstance(v, IritList):
        return [x for item in v.items for x in _leaves(item)]
    return [v]


def _merge(polys: list[PolyObj], kind: str) -> PolyObj:
    if not polys:
        return PolyObj(kind, np.zeros((0, 3)), [0], [])
    base = np.cumsum([0] + [len(p.verts) for p in polys[:-1]])
    ibase = np.cumsum([0] + [len(p.index) for p in polys[:-1]])
    verts = np.concatenate([p.verts for p in polys])
    index = np.concatenate([p.index + b for p, b in zip(polys, base)])
    offsets = np.concatenate([[0]] + [p.offsets[1:] + b for p, b in zip(polys, ibase)])
    normals = None
    if all(p.normals is not None for p in polys):
        normals = np.concatenate([p.normals for p in polys])
    return PolyObj(kind, verts, offsets, index, normals=normals)


@builtin("gpolygon", P("freeforms", ANY), P("normals", NUM, 0.0), group="freeform",
         help="gpolygon(obj, normals): approximates the surfaces in obj (a surface or a list) by "
              "triangles at the current resolution, welded so closed surfaces give closed solids; "
              "with normals TRUE each vertex gets the exact surface normal.")
def _gpolygon(st: Any, obj: Any, normals: float) -> PolyObj:
    parts = []
    leaves = list(_leaves(obj))
    with progress.task("tessellate", total=len(leaves)) as task:
        for leaf in leaves:
            if isinstance(leaf, Surface):
                parts.append(ts.surface_triangles(leaf, st.resolution, bool(normals)))
            elif isinstance(leaf, PolyObj) and leaf.kind == "polygons":
                parts.append(leaf)
            else:
                raise IritError(f"gpolygon: expects surfaces, found {getattr(leaf, 'TYPE_NAME', 'number')}",
                                arg=0)
            task.advance()
        task.rename("tessellate: welding")
        out = _merge(parts, "polygons")      # normals kept only when every part has them
    src = obj if not isinstance(obj, IritList) else None
    return _keep(src, out) if src is not None else out


@builtin("gpolyline", P("freeforms", ANY), P("optimal", NUM, 0.0), group="freeform",
         help="gpolyline(obj, optimal): curves as polylines and surfaces as isocurve polylines at "
              "the current resolution; optimal TRUE samples curves adaptively (chordal tolerance).")
def _gpolyline(st: Any, obj: Any, optimal: float) -> PolyObj:
    parts = []
    leaves = list(_leaves(obj))
    with progress.task("tessellate", total=len(leaves)) as task:
        for leaf in leaves:
            if isinstance(leaf, Curve) and optimal:
                k, kn, p = nb.curve_arrays(leaf)
                box = nb.pad3(nb.euclidean_ctlpts(leaf.ptype, p))
                tol = 1e-3 * max(1e-12, float(np.linalg.norm(box.max(0) - box.min(0))))
                pts = ts.curve_polyline_adaptive(leaf, tol)
                parts.append(PolyObj("polylines", pts, [0, len(pts)], np.arange(len(pts))))
            elif isinstance(leaf, FF):
                parts.append(ts.freeform_polylines(leaf, st.resolution))
            else:
                raise IritError(f"gpolyline: expects curves or surfaces, found "
                                f"{getattr(leaf, 'TYPE_NAME', 'number')}", arg=0)
            task.advance()
        out = _merge(parts, "polylines")
    return _keep(obj, out) if not isinstance(obj, IritList) else out


# ------------------------------------------------------------- operators
def _join(a: Any, b: Any) -> Curve:
    try:
        return ff.join_ctlpt(a, b)
    except ff.FreeformError as e:
        raise IritError(f"'+': {e}") from None


ops.binary("+", CtlPt, CtlPt, _join)
ops.binary("+", Curve, (CtlPt, Curve), _join)
ops.binary("+", CtlPt, Curve, _join)
ops.unary("-", Curve, ff.reverse_curve)
ops.unary("-", Surface, ff.reverse_surface)

assert set(PTYPE_CONSTANTS) == set(PTYPES)
