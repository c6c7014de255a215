"""Built-ins for polygonal modeling: primitives, polygon utilities, and the
Boolean operator rows (+ union, * intersection, - difference, unary - inside
out, ^ merge) on polygonal objects and freeform surfaces."""
from __future__ import annotations

from typing import Any, Callable

import numpy as np

from ..geom import booleans as boo
from ..geom import polyops
from ..geom import primitives as prim
from ..lang import operators as ops
from ..lang.builtins import ANY, NUM, P, builtin, type_name
from ..lang.errors import IritError
from ..model.geom import POLYGONS, POLYLINES, Curve, PolyObj, Surface
from ..model.values import CtlPt, IritList, Point, Vector, ptype_dim, ptype_rational, walk

PT = (Point, Vector)


def _srf_mode(st: Any) -> bool | None:
    """None for polygonal primitives, else whether their surfaces are rational:
    iritstate("PrimType", 1) asks for surfaces, "PrimRatSrfs" (on by default) for
    exact rational ones rather than polynomial approximations."""
    if st.states.get("primtype") != 1.0:
        return None
    return bool(st.states.get("primratsrfs", 1.0))


def _srf(fn: Callable[..., Any], *args: Any) -> Any:
    from ..geom import freeform as ff
    try:
        return fn(*args)
    except ff.FreeformError as e:
        raise IritError(str(e), arg=e.arg) from None


def _geom(fn: Callable[..., Any], *args: Any, arg: int | None = None) -> Any:
    """Run a geometry function, turning its GeometryError into a user error."""
    try:
        return fn(*args)
    except boo.BooleanError as e:
        raise IritError(str(e), arg=e.operand) from None
    except polyops.GeometryError as e:
        raise IritError(str(e), arg=arg) from None


# -- primitives ---------------------------------------------------------------

@builtin("box", P("corner", PT), P("dx", NUM), P("dy", NUM), P("dz", NUM), group="primitives",
         help="box(corner, dx, dy, dz): an axis-parallel box with one corner at the given point "
              "and edges dx, dy, dz along X, Y and Z (negative sizes go the other way). "
              "Under iritstate(\"PrimType\", 1) it is a list of its six faces as bilinear "
              "surfaces, as cone, con2, cylin, sphere and torus are then surfaces (exact "
              "rational ones unless iritstate(\"PrimRatSrfs\", off)).")
def _box(st, corner, dx, dy, dz) -> Any:
    if dx == 0 or dy == 0 or dz == 0:
        raise IritError("box sizes must not be zero", arg=1 if dx == 0 else 2 if dy == 0 else 3)
    if _srf_mode(st) is not None:
        from ..geom.freeform import primsrf
        return IritList(primsrf.box(corner.xyz, dx, dy, dz))
    return _geom(prim.box, corner.xyz, dx, dy, dz)


@builtin("gbox", P("corner", PT), P("v1", Vector), P("v2", Vector), P("v3", Vector), group="primitives",
         help="gbox(corner, v1, v2, v3): a parallelepiped spanned by three edge vectors from a corner.")
def _gbox(st, corner, v1, v2, v3) -> PolyObj:
    return _geom(prim.gbox, corner.xyz, v1.xyz, v2.xyz, v3.xyz, arg=1)


def _caps_arg(caps: float, i: int) -> int:
    if caps not in (0.0, 1.0, 2.0, 3.0):
        raise IritError(f"caps must be 0 (none), 1 (bottom), 2 (top) or 3 (both), got {caps:g}", arg=i)
    return int(caps)


def _radius_arg(r: float, i: int, allow_zero: bool = False) -> None:
    if r < 0 or (r == 0 and not allow_zero):
        raise IritError(f"the radius must be {'non-negative' if allow_zero else 'positive'}, got {r:g}", arg=i)


def _dir_arg(d: Vector, i: int) -> None:
    if not np.linalg.norm(d.xyz) > 0:
        raise IritError("the direction is a zero vector", arg=i)


@builtin("cone", P("center", PT), P("dir", Vector), P("radius", NUM), P("caps", NUM, 1.0),
         group="primitives",
         help="cone(center, dir, r, caps): a cone whose base circle of radius r is centred at "
              "center and whose apex is at center + dir; caps 1 closes the base (the default), "
              "0 leaves it open.")
def _cone(st, center, d, r, caps) -> Any:
    _dir_arg(d, 1)
    _radius_arg(r, 2)
    if (rat := _srf_mode(st)) is not None:
        from ..geom.freeform import primsrf
        return _srf(primsrf.cone, center.xyz, d.xyz, r, _caps_arg(caps, 3), rat)
    return _geom(prim.cone, center.xyz, d.xyz, r, _caps_arg(caps, 3), st.resolution)


@builtin("con2", P("center", PT), P("dir", Vector), P("r1", NUM), P("r2", NUM), P("caps", NUM, 3.0),
         group="primitives",
         help="con2(center, dir, r1, r2, caps): a truncated cone from radius r1 at center to r2 at "
              "center + dir; caps 0 none, 1 bottom, 2 top, 3 both (default).")
def _con2(st, center, d, r1, r2, caps) -> Any:
    _dir_arg(d, 1)
    _radius_arg(r1, 2, allow_zero=True)
    _radius_arg(r2, 3, allow_zero=True)
    if r1 == 0 and r2 == 0:
        raise IritError("con2 needs at least one positive radius", arg=2)
    if (rat := _srf_mode(st)) is not None:
        from ..geom.freeform import primsrf
        return _srf(primsrf.con2, center.xyz, d.xyz, r1, r2, _caps_arg(caps, 4), rat)
    return _geom(prim.con2, center.xyz, d.xyz, r1, r2, _caps_arg(caps, 4), st.resolution)


@builtin("cylin", P("center", PT), P("dir", Vector), P("radius", NUM), P("caps", NUM, 3.0),
         group="primitives",
         help="cylin(center, dir, r, caps): a cylinder of radius r from center to center + dir; "
              "caps 0 none, 1 bottom, 2 top, 3 both (default).")
def _cylin(st, center, d, r, caps) -> Any:
    _dir_arg(d, 1)
    _radius_arg(r, 2)
    if (rat := _srf_mode(st)) is not None:
        from ..geom.freeform import primsrf
        return _srf(primsrf.cylinder, center.xyz, d.xyz, r, _caps_arg(caps, 3), rat)
    return _geom(prim.cylin, center.xyz, d.xyz, r, _caps_arg(caps, 3), st.resolution)


@builtin("sphere", P("center", PT), P("radius", NUM), group="primitives",
         help="sphere(center, r): a faceted sphere with `resolution` facets around its Z axis "
              "and half as many from pole to pole.")
def _sphere(st, center, r) -> Any:
    _radius_arg(r, 1)
    if (rat := _srf_mode(st)) is not None:
        from ..geom.freeform import primsrf
        return _srf(primsrf.sphere, center.xyz, r, rat)
    return _geom(prim.sphere, center.xyz, r, st.resolution)


@builtin("torus", P("center", PT), P("normal", Vector), P("rmajor", NUM), P("rminor", NUM),
         group="primitives",
         help="torus(center, normal, R, r): a faceted torus around the axis normal through "
              "center, with major radius R and tube radius r (r < R).")
def _torus(st, center, normal, rmaj, rmin) -> Any:
    _dir_arg(normal, 1)
    _radius_arg(rmin, 3)
    if not rmaj > rmin:
        raise IritError("the major radius must be larger than the minor radius", arg=2)
    if (rat := _srf_mode(st)) is not None:
        from ..geom.freeform import primsrf
        return _srf(primsrf.torus, center.xyz, normal.xyz, rmaj, rmin, rat)
    return _geom(prim.torus, center.xyz, normal.xyz, rmaj, rmin, st.resolution)


def _point_list(lst: IritList, what: str) -> np.ndarray:
    pts = []
    for i, item in enumerate(lst.items):
        if isinstance(item, PT):
            pts.append(item.xyz)
        elif isinstance(item, CtlPt):
            e = item.euclidean()
            p = np.zeros(3)
            p[:min(3, len(e))] = e[:3]
            pts.append(p)
        else:
            raise IritError(f"{what}: item {i + 1} of the list is {type_name(item)}, "
                            "expected a point, vector or control point", arg=0)
    return np.array(pts, dtype=np.float64).reshape(-1, 3)


@builtin("poly", P("points", IritList), P("is_polyline", NUM, 0.0), group="primitives",
         help="poly(list of points, is_polyline): one polygon through the points, or a "
              "polyline when is_polyline is true. As in IRIT, a polygon's inside (the solid it "
              "bounds, for Booleans and volume) is the side its points turn counter-clockwise "
              "around: poly(list(point(0,0,0), point(1,0,0), point(0,1,0)), off) has the "
              "IRIT plane normal +z and its solid lies above it. coord(p, i) gives the points "
              "back in the order given.")
def _poly(st, lst, is_polyline) -> PolyObj:
    return _geom(prim.poly, _point_list(lst, "poly"), bool(is_polyline), arg=0)


@builtin("circpoly", P("normal", Vector), P("center", PT), P("radius", NUM), group="primitives",
         help="circpoly(normal, center, r): a flat regular polygon with `resolution` vertices at "
              "distance r from center, in the plane through center perpendicular to normal. As in "
              "IRIT, its points turn counter-clockwise about normal, so the solid it bounds in a "
              "Boolean lies on the side normal points to.")
def _circpoly(st, normal, center, r) -> PolyObj:
    _dir_arg(normal, 0)
    _radius_arg(r, 2)
    return _geom(prim.circpoly, normal.xyz, center.xyz, r, st.resolution)


# -- polygon utilities ----------------------------------------------------------

def _polys_arg(obj: Any, fname: str, i: int = 0) -> PolyObj:
    if not isinstance(obj, PolyObj) or obj.kind != POLYGONS:
        what = type_name(obj) if not isinstance(obj, PolyObj) else f"{obj.kind[:-1]} object"
        raise IritError(f"{fname} needs a polygonal object, got a {what}", arg=i)
    return obj


@builtin("convex", P("object", (PolyObj, IritList)), group="polygons",
         help="convex(obj): the object with every non-convex polygon split into convex pieces "
              "(triangles); convex polygons are kept. Works through lists.")
def _convex(st, obj) -> Any:
    if isinstance(obj, IritList):
        out = IritList(_convex(st, o) if isinstance(o, (PolyObj, IritList)) else o for o in obj.items)
        out.copy_attrs_from(obj)
        return out
    if obj.kind != POLYGONS:
        return obj.copy()
    return _geom(polyops.convex, obj, arg=0)


@builtin("triangl", P("object", PolyObj), P("method", NUM, 0.0), group="polygons",
         help="triangl(obj, method): every polygon split into triangles; the new diagonals are "
              "marked internal edges. IRIT's method argument is accepted for compatibility: "
              "irilike always fans convex polygons and ear-clips the others.")
def _triangl(st, obj, method) -> PolyObj:
    _polys_arg(obj, "triangl")
    return _geom(polyops.triangulate, obj, arg=0)


@builtin("mergepoly", P("objects", IritList), group="polygons",
         help="mergepoly(list of objects): one object holding all the polygons of the list, "
              "without intersecting them (like a ^ b); the faces remember which object they "
              "came from, and the first object's attributes are kept.")
def _mergepoly(st, lst) -> PolyObj:
    objs = []
    for i, item in enumerate(lst.items):
        if not isinstance(item, PolyObj):
            raise IritError(f"mergepoly: item {i + 1} of the list is {type_name(item)}, "
                            "not a polygonal object", arg=0)
        objs.append(item)
    if not objs:  # IRIT returns an empty polygonal object
        return PolyObj(POLYGONS, np.zeros((0, 3)), [0], np.zeros(0, dtype=np.int64))
    return _geom(polyops.merge, objs, arg=0)


def _bbox_points(value: Any) -> np.ndarray:
    chunks = []
    for leaf, _ in walk(value):
        if isinstance(leaf, PolyObj):
            if len(leaf.index):
                chunks.append(leaf.verts[np.unique(leaf.index)])
        elif isinstance(leaf, PT):
            chunks.append(leaf.xyz[None])
        elif isinstance(leaf, CtlPt):
            e = leaf.euclidean()
            p = np.zeros(3)
            p[:min(3, len(e))] = e[:3]
            chunks.append(p[None])
        elif isinstance(leaf, (Curve, Surface)):
            # The control polygon bounds the freeform (convex hull property).
            c = leaf.ctlpts.reshape(-1, leaf.ctlpts.shape[-1])
            dim = ptype_dim(leaf.ptype)
            xyz = c[:, 1:1 + dim] / c[:, :1] if ptype_rational(leaf.ptype) else c[:, :dim]
            p = np.zeros((len(c), 3))
            p[:, :min(3, dim)] = xyz[:, :3]
            chunks.append(p)
    return np.concatenate(chunks) if chunks else np.zeros((0, 3))


@builtin("bbox", P("object", ANY), group="polygons",
         help="bbox(obj): the bounding box of an object or a list of objects, as the list "
              "(xmin, xmax, ymin, ymax, zmin, zmax). Freeforms are bounded by their control points.")
def _bbox(st, obj) -> IritList:
    from .instances import expand_instances
    pts = _bbox_points(expand_instances(st, obj))
    if len(pts) == 0:
        raise IritError(f"bbox: a {type_name(obj)} with no geometry has no bounding box", arg=0)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return IritList([float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]), float(lo[2]), float(hi[2])])


@builtin("area", P("object", PolyObj), group="polygons",
         help="area(obj): the total area of the polygons of a polygonal object.")
def _area(st, obj) -> float:
    _polys_arg(obj, "area")
    return polyops.area(obj)


@builtin("volume", P("object", PolyObj), group="polygons",
         help="volume(obj): the volume enclosed by a closed polygonal object (negative when "
              "it is inside out).")
def _volume(st, obj) -> float:
    _polys_arg(obj, "volume")
    return polyops.volume(obj)


# -- polygonal extrude / surfrev (called by the freeform built-ins for PolyObj) --

def extrude_poly(st: Any, obj: PolyObj, vec: Vector, caps: float) -> PolyObj:
    """extrude of a polygonal object: its first polygon (or polyline) swept along vec."""
    if obj.n_records == 0:
        raise IritError("extrude: the polygonal object is empty", arg=0)
    if obj.kind not in (POLYGONS, POLYLINES):
        raise IritError("extrude: a point list cannot be extruded", arg=0)
    _dir_arg(vec, 1)
    c = _caps_arg(caps, 2)
    out = _geom(prim.extrude_polygon, obj.record(0), vec.xyz, c, obj.kind == POLYGONS, arg=1)
    out.copy_attrs_from(obj)
    return out


def surfrev_poly(st: Any, obj: PolyObj) -> PolyObj:
    """surfrev of a polygonal object: its first polygon or polyline rotated about Z."""
    if obj.n_records == 0:
        raise IritError("surfrev: the polygonal object is empty", arg=0)
    if obj.kind not in (POLYGONS, POLYLINES):
        raise IritError("surfrev: a point list cannot be revolved", arg=0)
    out = _geom(prim.revolve_profile, obj.record(0), obj.kind == POLYGONS, st.resolution, arg=0)
    out.copy_attrs_from(obj)
    return out


# -- operators ------------------------------------------------------------------

def _resolution(st: Any) -> int:
    """Freeform operands are tessellated at the script's resolution."""
    return st.resolution if st is not None else boo.DEFAULT_RESOLUTION


def _inter_crv(st: Any) -> bool:
    """iritstate("InterCrv", on): Booleans give the intersection curves instead of a solid."""
    v = st.states.get("intercrv") if st is not None else None
    return type(v) is float and v != 0.0


def _all_polylines(objs: list) -> bool:
    return all(isinstance(o, PolyObj) and o.kind == POLYLINES for o in objs)


def _bool_op(op: str) -> Callable[[Any, Any, Any], PolyObj]:
    def fn(a: Any, b: Any, st: Any = None) -> PolyObj:
        if op == boo.UNION and _all_polylines([a, b]):
            return _geom(boo.merge, a, b)  # IRIT: the union of polylines holds them all
        if _inter_crv(st):
            return _geom(boo.intersection_curves, a, b, op, _resolution(st))
        return _geom(boo.boolean, a, b, op, _resolution(st))
    return fn


def _union_chain(objs: list, st: Any) -> PolyObj:
    if _all_polylines(objs):
        return _geom(polyops.merge, objs)
    if _inter_crv(st):
        # IRIT folds a chain pairwise; the curves are those of the first operand
        # against the union of the others.
        rest = objs[1] if len(objs) == 2 else _geom(boo.union_all, objs[1:], _resolution(st))
        return _geom(boo.intersection_curves, objs[0], rest, boo.UNION, _resolution(st))
    # a + b + c + ...: one manifold3d batch union instead of a fold of pairs.
    return _geom(boo.union_all, objs, _resolution(st))


def _inside_out(a: PolyObj) -> PolyObj:
    return _geom(boo.inside_out, a, arg=0)


def _merge_op(a: PolyObj, b: PolyObj) -> PolyObj:
    return _geom(boo.merge, a, b)


def _cut_op(a: Any, b: Any, st: Any = None) -> PolyObj:
    return _geom(boo.cut, a, b, _resolution(st))


ops.binary("/", PolyObj, PolyObj, _cut_op, state=True)
ops.binary("+", PolyObj, PolyObj, _bool_op(boo.UNION), state=True)
ops.binary("*", PolyObj, PolyObj, _bool_op(boo.INTERSECTION), state=True)
ops.binary("-", PolyObj, PolyObj, _bool_op(boo.DIFFERENCE), state=True)
ops.nary("+", (PolyObj, Surface), _union_chain)
ops.binary("^", PolyObj, PolyObj, _merge_op)
ops.unary("-", PolyObj, _inside_out)
for _l, _r in ((PolyObj, Surface), (Surface, PolyObj), (Surface, Surface)):
    ops.binary("+", _l, _r, _bool_op(boo.UNION), state=True)
    ops.binary("*", _l, _r, _bool_op(boo.INTERSECTION), state=True)
    ops.binary("-", _l, _r, _bool_op(boo.DIFFERENCE), state=True)
    ops.binary("/", _l, _r, _cut_op, state=True)
