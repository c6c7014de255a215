"""Simple types: constructors, lists, transforms and their operator rows."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..lang import operators as ops
from ..lang.builtins import ANY, NUM, P, builtin, type_name
from ..lang.errors import IritError
from ..lang.limits import check_list
from ..model import transform as tf
from ..model.geom import POLYGONS, Curve, Instance, PolyObj, Surface, TrimSurface, Trivar
from ..model.values import CtlPt, IObj, IritList, Matrix, Plane, Point, Vector, copy_value, walk
from .files import nonfinite_leaf
from .setup import also_accept_points_and_vectors

# IRIT takes points and vectors for one another in built-in arguments.
also_accept_points_and_vectors()

# -- constructors --------------------------------------------------------------


@builtin("point", P("x", NUM), P("y", NUM), P("z", NUM), group="constructors",
         help="point(x, y, z): a point.")
def _point(st, x: float, y: float, z: float) -> Point:
    return Point(x, y, z)


@builtin("vector", P("x", NUM), P("y", NUM), P("z", NUM), group="constructors",
         help="vector(x, y, z): a vector.")
def _vector(st, x: float, y: float, z: float) -> Vector:
    return Vector(x, y, z)


@builtin("plane", P("a", NUM), P("b", NUM), P("c", NUM), P("d", NUM), group="constructors",
         help="plane(a, b, c, d): the plane a*x + b*y + c*z + d = 0.")
def _plane(st, a: float, b: float, c: float, d: float) -> Plane:
    return Plane(a, b, c, d)


@builtin("list", varargs=P("item", ANY), group="lists",
         help="list(a, b, ...): a list of the given values (list() is the empty list).")
def _list(st, *items: Any) -> IritList:
    return IritList(copy_value(v) for v in items)


@builtin("nil", group="lists", help="nil(): the empty list.")
def _nil(st) -> IritList:
    return IritList()


def _matrix_from_rows(rows: IritList) -> np.ndarray:
    if len(rows.items) != 4 or any(not isinstance(r, IritList) or len(r.items) != 4 for r in rows.items):
        raise IritError("homomat expects a list of 4 lists of 4 numbers", arg=0)
    vals = [[v for v in r.items] for r in rows.items]
    if any(type(v) is not float for r in vals for v in r):
        raise IritError("homomat: every entry must be a number", arg=0)
    return np.array(vals, dtype=np.float64)


@builtin("homomat", P("rows", IritList), group="transforms",
         help="homomat(list(list(a,b,c,d), ...)): a 4x4 matrix from four rows of four numbers "
              "(row vectors: a point p maps to p * M).")
def _homomat(st, rows: IritList) -> Matrix:
    return Matrix(_matrix_from_rows(rows))

# -- transforms ------------------------------------------------------------------


@builtin("trans", P("offset", (Vector, Point)), group="transforms",
         help="trans(vector(dx, dy, dz)): a translation matrix.")
def _trans(st, v: Vector) -> Matrix:
    return Matrix(tf.translate(v.xyz))


@builtin("scale", P("factors", (Vector, Point)), group="transforms",
         help="scale(vector(sx, sy, sz)): a scaling matrix about the origin.")
def _scale(st, v: Vector) -> Matrix:
    return Matrix(tf.scale(v.xyz))


def _rot(axis: int, letter: str) -> None:
    def impl(st, deg: float) -> Matrix:
        return Matrix(tf.rot_axis(axis, deg))
    builtin(f"rot{letter}", P("degrees", NUM), group="transforms",
            help=f"rot{letter}(degrees): a rotation about the {letter.upper()} axis "
                 "(counter-clockwise looking down the axis toward the origin).")(impl)


for _a, _l in enumerate("xyz"):
    _rot(_a, _l)


@builtin("rotvec", P("axis", Vector), P("degrees", NUM), group="transforms",
         help="rotvec(axis, degrees): a rotation about the vector axis through the origin.")
def _rotvec(st, v: Vector, deg: float) -> Matrix:
    if not np.any(v.xyz):
        raise IritError("rotvec: the axis is a zero vector", arg=0)
    return Matrix(tf.rot_vec(v.xyz, deg))


def _rot_to(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """A rotation taking direction src to direction dst (row-vector form)."""
    a = src / np.linalg.norm(src)
    b = dst / np.linalg.norm(dst)
    axis = np.cross(a, b)
    s = np.linalg.norm(axis)
    c = float(np.clip(np.dot(a, b), -1.0, 1.0))
    if s < 1e-12:
        if c > 0:
            return np.eye(4)
        # Opposite directions: half a turn about any axis perpendicular to a.
        perp = np.cross(a, [1.0, 0, 0])
        if np.linalg.norm(perp) < 1e-6:
            perp = np.cross(a, [0, 1.0, 0])
        return tf.rot_vec(perp, 180.0)
    return tf.rot_vec(axis, math.degrees(math.atan2(s, c)))


@builtin("rotz2v", P("direction", Vector), group="transforms",
         help="rotz2v(dir): a rotation taking the Z axis to the direction dir.")
def _rotz2v(st, v: Vector) -> Matrix:
    if not np.any(v.xyz):
        raise IritError("rotz2v: the direction is a zero vector", arg=0)
    return Matrix(_rot_to(np.array([0, 0, 1.0]), v.xyz))


@builtin("rotv2v", P("from", Vector), P("to", Vector), group="transforms",
         help="rotv2v(from, to): a rotation taking direction from to direction to.")
def _rotv2v(st, a: Vector, b: Vector) -> Matrix:
    for i, v in enumerate((a, b)):
        if not np.any(v.xyz):
            raise IritError("rotv2v: a direction is a zero vector", arg=i)
    return Matrix(_rot_to(a.xyz, b.xyz))


@builtin("matposdir", P("position", (Point, Vector)), P("direction", Vector), P("up", Vector),
         group="transforms",
         help="matposdir(pos, dir, up): a frame matrix taking the origin to pos, the Z axis to "
              "dir and the Y axis toward up.")
def _matposdir(st, pos: Point, d: Vector, up: Vector) -> Matrix:
    z = d.xyz / (np.linalg.norm(d.xyz) or 1.0)
    if not np.any(d.xyz):
        raise IritError("matposdir: the direction is a zero vector", arg=1)
    x = np.cross(up.xyz, z)
    if np.linalg.norm(x) < 1e-12:
        raise IritError("matposdir: up is parallel to the direction", arg=2)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3], m[3, :3] = x, y, z, pos.xyz
    return Matrix(m)

# -- lists -----------------------------------------------------------------------


def _index(i: float, n: int, base: int, what: str, arg: int) -> int:
    if i != int(i):
        raise IritError(f"{what}: the index must be a whole number, got {i:g}", arg=arg)
    k = int(i) - base
    if not 0 <= k < n:
        lo, hi = base, n - 1 + base
        raise IritError(f"{what}: index {i:g} is out of range ({lo}..{hi})" if n else
                        f"{what}: the object is empty", arg=arg)
    return k


@builtin("nth", P("list", IritList), P("index", NUM), group="lists",
         help="nth(list, i): the i-th item of a list, counting from 1.")
def _nth(st, lst: IritList, i: float) -> Any:
    return copy_value(lst.items[_index(i, len(lst.items), 1, "nth", 1)])


@builtin("nref", P("list", IritList), P("index", NUM), group="lists",
         help="nref(list, i): the i-th item of a list (counting from 1) itself, not a copy.")
def _nref(st, lst: IritList, i: float) -> Any:
    return lst.items[_index(i, len(lst.items), 1, "nref", 1)]


@builtin("snoc", P("item", ANY), P("list", IritList), group="lists",
         help="snoc(item, list): append item at the end of list, changing the list in place.")
def _snoc(st, item: Any, lst: IritList) -> None:
    check_list(len(lst.items) + 1)
    st.changing(lst)
    lst.items.append(copy_value(item))


def sizeof(v: Any) -> int:
    if isinstance(v, IritList):
        return len(v.items)
    if type(v) is str:
        return len(v)
    if isinstance(v, PolyObj):
        # IRIT: the number of polygons, or of vertices for a single polygon/polyline.
        return v.n_records if v.n_records != 1 else int(v.offsets[1] - v.offsets[0])
    if isinstance(v, Curve):
        return v.n
    if isinstance(v, Surface):
        nu, nv = v.size
        return nu * nv
    if isinstance(v, (Point, Vector, Plane)):
        return len(v.xyz)
    if isinstance(v, CtlPt):
        return len(v.coords)
    raise IritError(f"sizeof is not defined for {type_name(v)}", arg=0)


@builtin("sizeof", P("object", ANY), group="lists",
         help="sizeof(obj): the number of items of a list, characters of a string, polygons of a "
              "polygonal object (vertices when it holds one polygon), control points of a curve or "
              "surface, or coordinates of a point, vector or plane.")
def _sizeof(st, v: Any) -> float:
    return float(sizeof(v))


@builtin("coord", P("object", ANY), P("index", NUM), group="lists",
         help="coord(obj, i): the i-th element counting from 0: a coordinate of a point, vector "
              "or plane, a slot of a control point (0 is the weight, 1.. the coordinates, as in "
              "IRIT), a polygon of a polygonal object (a "
              "vertex, as a point, when it holds one polygon), a control point of a curve, "
              "surface or trivariate (u fastest); of a list (such as pdomain's) the i-th item "
              "counting from 1, as nth; of a matrix its i-th number (0..15) row by row.")
def _coord(st, v: Any, i: float) -> Any:
    if isinstance(v, (Point, Vector, Plane)):
        return float(v.xyz[_index(i, len(v.xyz), 0, "coord", 1)])
    if isinstance(v, CtlPt):
        # IRIT numbers a control point's slots with the weight at 0 (1 for E types).
        stored = v.coords if v.ptype[0] == "P" else np.concatenate([[1.0], v.coords])
        return float(stored[_index(i, len(stored), 0, "coord", 1)])
    if isinstance(v, Matrix):  # one of the 16 numbers, row by row, as in IRIT
        return float(v.m.reshape(-1)[_index(i, 16, 0, "coord", 1)])
    if isinstance(v, IritList):
        # IRIT's coord on a list is nth: coord(pdomain(c), 1) is the domain's start
        return copy_value(v.items[_index(i, len(v.items), 1, "coord", 1)])
    if isinstance(v, PolyObj):
        if v.n_records == 1:
            rec = v.record(0)
            k = _index(i, len(rec), 0, "coord", 1)
            # a polygon's vertices in IRIT's order, the reverse of ours (see poly)
            return Point(*rec[len(rec) - 1 - k if v.kind == POLYGONS else k])
        k = _index(i, v.n_records, 0, "coord", 1)
        out = PolyObj.from_records(v.kind, [v.record(k)])
        out.copy_attrs_from(v)
        return out
    if isinstance(v, Curve):
        return CtlPt(v.ptype, v.ctlpts[_index(i, v.n, 0, "coord", 1)])
    if isinstance(v, (Surface, Trivar)):
        flat = v.ctlpts.reshape(-1, v.ctlpts.shape[-1])
        return CtlPt(v.ptype, flat[_index(i, len(flat), 0, "coord", 1)])
    raise IritError(f"coord is not defined for {type_name(v)}", arg=0)

# -- operator rows ---------------------------------------------------------------


def _vec(cls, a: np.ndarray) -> Any:
    if not np.isfinite(a).all():  # keep infinity and NaN out of the session
        raise IritError("number overflow: a coordinate is not a finite number")
    out = cls.__new__(cls)
    IObj.__init__(out)
    out.xyz = a
    return out


# As in IRIT, a sum or difference of points and vectors is a vector, whatever the mix.
ops.binary("+", (Vector, Point), (Vector, Point), lambda a, b: _vec(Vector, a.xyz + b.xyz))
ops.binary("-", (Vector, Point), (Vector, Point), lambda a, b: _vec(Vector, a.xyz - b.xyz))
ops.binary("*", (Vector, Point), float, lambda a, b: _vec(type(a), a.xyz * b))
ops.binary("*", float, (Vector, Point), lambda a, b: _vec(type(b), b.xyz * a))
ops.binary("/", (Vector, Point), float, lambda a, b: _div_vec(a, b))
ops.binary("*", (Vector, Point), (Vector, Point), lambda a, b: float(np.dot(a.xyz, b.xyz)))
# IRIT evaluates a ^ b as b x a (checked against IRIT itself; scripts depend on it).
ops.binary("^", (Vector, Point), (Vector, Point), lambda a, b: _vec(Vector, np.cross(b.xyz, a.xyz)))
ops.binary("+", Plane, Plane, lambda a, b: _vec(Plane, a.xyz + b.xyz))
ops.binary("*", Plane, float, lambda a, b: _vec(Plane, a.xyz * b))
for _cls in (Point, Vector, Plane):
    ops.unary("-", _cls, lambda a: _vec(type(a), -a.xyz))


def _div_vec(a: Any, b: float) -> Any:
    if b == 0:
        raise IritError("division by zero")
    return _vec(type(a), a.xyz / b)


def _mat(m: np.ndarray) -> Matrix:
    if not np.isfinite(m).all():
        raise IritError("number overflow: a matrix entry is not a finite number")
    return Matrix(m)


ops.binary("+", Matrix, Matrix, lambda a, b: _mat(a.m + b.m))
ops.binary("-", Matrix, Matrix, lambda a, b: _mat(a.m - b.m))
ops.binary("*", Matrix, float, lambda a, b: _mat(a.m * b))
ops.binary("*", float, Matrix, lambda a, b: _mat(b.m * a))
ops.unary("-", Matrix, lambda a: _mat(-a.m))


def _mat_power(a: Matrix, n: float) -> Matrix:
    if n != int(n):
        raise IritError("a matrix power must be an integer")
    try:
        return _mat(np.linalg.matrix_power(a.m, int(n)))
    except np.linalg.LinAlgError:
        raise IritError("the matrix is singular and has no inverse") from None


ops.binary("^", Matrix, float, _mat_power)


_MOVABLE = (Point, Vector, Plane, CtlPt, Matrix, PolyObj, Curve, Surface, TrimSurface, Trivar,
            Instance)


def _transform(a: Any, m: Matrix) -> Any:
    if isinstance(a, Matrix):
        return _mat(a.m @ m.m)
    if isinstance(a, IritList):
        bad = next((type_name(v) for v, _ in walk(a) if not isinstance(v, _MOVABLE)), None)
        if bad is not None:
            raise IritError(f"a list times a matrix transforms geometry; this list holds a {bad}")
    try:
        out = tf.transform(a, m)
    except np.linalg.LinAlgError:
        # Planes and normals transform by the inverse: a flattening matrix has none.
        raise IritError("the matrix is singular (it flattens space); objects with planes or "
                        "normals cannot be transformed by it yet") from None
    if nonfinite_leaf(out) is not None:
        raise IritError("number overflow: the transformed coordinates are not finite numbers")
    return out


# X * matrix transforms X (matrix * matrix is the product, M1 applied first).
ops.binary("*", _MOVABLE + (IritList,), Matrix, _transform)
ops.unary("-", CtlPt, lambda a: CtlPt(a.ptype, -a.coords))


def _concat(a: IritList, b: IritList) -> IritList:
    check_list(len(a.items) + len(b.items))
    out = IritList([copy_value(v) for v in a.items] + [copy_value(v) for v in b.items])
    out.attrs = dict(a.attrs)
    return out


ops.binary("+", IritList, IritList, _concat)
