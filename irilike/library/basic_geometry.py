"""Basic geometry of points, lines, planes and circles (IRIT's PLN3PTS, DSTPTLN,
DSTPTPLN, DSTLNLN, PTPTLN, PTLNPLN, PTSLNLN, PT3BARY, TNSCRCR, PTSCRCR).

A line is a point and a direction ("ray"), a plane the (a, b, c, d) of
a*x + b*y + c*z + d = 0, a circle in space its centre, the normal of its plane and
its radius.  Where IRIT has no answer (collinear points, parallel lines, a point
outside the triangle) the result is the undefined value, as in IRIT.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import POLYLINES, PolyObj
from ..model.values import UNDEF, IritList, Plane, Point, Vector

_EPS = 1e-12    # relative: of the sizes involved (vectors' lengths, coordinates)
_ON_EPS = 1e-8  # relative: a point on a circle, a point in a triangle's plane


def _v(p: Any) -> np.ndarray:
    return np.asarray(p.xyz, dtype=np.float64)


def _finite(*arrays: np.ndarray, what: str) -> None:
    if not all(np.all(np.isfinite(a)) for a in arrays):
        raise IritError(f"{what}: the arguments are not finite numbers")


def _plane_normal(pl: Plane, what: str, arg: int) -> tuple[np.ndarray, float, float]:
    n = pl.xyz[:3]
    ln = float(np.linalg.norm(n))
    if ln == 0.0:
        raise IritError(f"{what}: the plane's normal (a, b, c) is zero", arg=arg)
    return n, float(pl.xyz[3]), ln


@builtin("pln3pts", P("pt1", Point), P("pt2", Point), P("pt3", Point), group="primitives",
         help="pln3pts(p1, p2, p3): the plane through three points, its unit normal "
              "(p2 - p1) x (p3 - p1); undefined when the points are on one line.")
def _pln3pts(st: Any, p1: Point, p2: Point, p3: Point) -> Any:
    a, b, c = _v(p1), _v(p2), _v(p3)
    _finite(a, b, c, what="pln3pts")
    n = np.cross(b - a, c - a)
    ln = float(np.linalg.norm(n))
    if ln <= _EPS * max(float(np.linalg.norm(b - a) * np.linalg.norm(c - a)), 1e-300):
        return UNDEF
    n = n / ln
    return Plane(*n, 0.0 - float(n @ a))


@builtin("dstptln", P("pt", Point), P("lineorig", Point), P("lineray", Vector), group="primitives",
         help="dstptln(pt, orig, ray): the distance from the point pt to the line through orig "
              "along ray (to orig itself when ray is zero).")
def _dstptln(st: Any, pt: Point, orig: Point, ray: Vector) -> float:
    p, o, r = _v(pt), _v(orig), _v(ray)
    _finite(p, o, r, what="dstptln")
    rr = float(r @ r)
    if rr == 0.0:
        return float(np.linalg.norm(p - o))
    return float(np.linalg.norm(np.cross(p - o, r)) / math.sqrt(rr))


@builtin("dstptpln", P("pt", Point), P("plane", Plane), group="primitives",
         help="dstptpln(pt, plane): the signed distance from pt to the plane, positive on "
              "the side its normal (a, b, c) points to.")
def _dstptpln(st: Any, pt: Point, pl: Plane) -> float:
    n, d, ln = _plane_normal(pl, "dstptpln", 1)
    return float((n @ _v(pt) + d) / ln)


def _line_pair(o1: Point, r1: Vector, o2: Point, r2: Vector, what: str
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    a, u, b, v = _v(o1), _v(r1), _v(o2), _v(r2)
    _finite(a, u, b, v, what=what)
    if not u.any() or not v.any():
        raise IritError(f"{what}: a line's direction (ray) is a zero vector",
                        arg=1 if not u.any() else 3)
    return a, u, b, v


def _parallel(u: np.ndarray, v: np.ndarray) -> bool:
    return float(np.linalg.norm(np.cross(u, v))) <= _EPS * float(np.linalg.norm(u) * np.linalg.norm(v))


@builtin("dstlnln", P("line1orig", Point), P("line1ray", Vector), P("line2orig", Point),
         P("line2ray", Vector), group="primitives",
         help="dstlnln(o1, r1, o2, r2): the distance between the line through o1 along r1 and "
              "the one through o2 along r2 (parallel lines too).")
def _dstlnln(st: Any, o1: Point, r1: Vector, o2: Point, r2: Vector) -> float:
    a, u, b, v = _line_pair(o1, r1, o2, r2, "dstlnln")
    if _parallel(u, v):
        return float(np.linalg.norm(np.cross(b - a, u)) / np.linalg.norm(u))
    w = np.cross(u, v)
    return float(abs((b - a) @ w) / np.linalg.norm(w))


@builtin("ptptln", P("pt", Point), P("lineorig", Point), P("lineray", Vector), group="primitives",
         help="ptptln(pt, orig, ray): the point of the line through orig along ray closest to "
              "pt (orig when ray is zero).")
def _ptptln(st: Any, pt: Point, orig: Point, ray: Vector) -> Point:
    p, o, r = _v(pt), _v(orig), _v(ray)
    _finite(p, o, r, what="ptptln")
    rr = float(r @ r)
    return Point(o if rr == 0.0 else o + (float((p - o) @ r) / rr) * r)


@builtin("ptlnpln", P("lineorig", Point), P("lineray", Vector), P("plane", Plane), group="primitives",
         help="ptlnpln(orig, ray, plane): the point where the line through orig along ray meets "
              "the plane; undefined when they are parallel.")
def _ptlnpln(st: Any, orig: Point, ray: Vector, pl: Plane) -> Any:
    n, d, _ = _plane_normal(pl, "ptlnpln", 2)
    o, r = _v(orig), _v(ray)
    _finite(o, r, what="ptlnpln")
    nr = float(n @ r)
    if abs(nr) <= _EPS * float(np.linalg.norm(n) * np.linalg.norm(r)) or nr == 0.0:
        return UNDEF
    return Point(o - (float(n @ o + d) / nr) * r)


@builtin("ptslnln", P("line1orig", Point), P("line1ray", Vector), P("line2orig", Point),
         P("line2ray", Vector), group="primitives",
         help="ptslnln(o1, r1, o2, r2): list(p1, p2), the points of the two lines (through o1 "
              "along r1, through o2 along r2) closest to each other; undefined for parallel "
              "lines.")
def _ptslnln(st: Any, o1: Point, r1: Vector, o2: Point, r2: Vector) -> Any:
    a, u, b, v = _line_pair(o1, r1, o2, r2, "ptslnln")
    if _parallel(u, v):
        return UNDEF
    w = b - a
    uu, uv, vv = float(u @ u), float(u @ v), float(v @ v)
    den = uu * vv - uv * uv
    s = (float(w @ u) * vv - float(w @ v) * uv) / den
    t = (float(w @ u) * uv - float(w @ v) * uu) / den
    return IritList([Point(a + s * u), Point(b + t * v)])


@builtin("pt3bary", P("pt1", Point), P("pt2", Point), P("pt3", Point), P("interiorpt", Point),
         group="primitives",
         help="pt3bary(p1, p2, p3, p): the barycentric coordinates of p in the triangle p1 p2 "
              "p3, as a point (w1, w2, w3) with w1 p1 + w2 p2 + w3 p3 = p; undefined when p "
              "is outside the triangle or off its plane, or the triangle is degenerate.")
def _pt3bary(st: Any, p1: Point, p2: Point, p3: Point, pt: Point) -> Any:
    a, b, c, p = _v(p1), _v(p2), _v(p3), _v(pt)
    _finite(a, b, c, p, what="pt3bary")
    n = np.cross(b - a, c - a)
    nn = float(n @ n)
    size = max(float(np.max(np.abs(np.stack([b - a, c - a])))), 1e-300)
    if nn <= (_EPS * size * size) ** 2:
        return UNDEF
    if abs(float((p - a) @ n)) / math.sqrt(nn) > _ON_EPS * size:
        return UNDEF
    # each weight: the signed area of the sub-triangle opposite its vertex
    w = np.array([np.cross(c - b, p - b) @ n, np.cross(a - c, p - c) @ n,
                  np.cross(b - a, p - a) @ n]) / nn
    if np.any(w < -_ON_EPS):
        return UNDEF
    return Point(w)


def _polyline(a: np.ndarray, b: np.ndarray) -> PolyObj:
    return PolyObj.from_records(POLYLINES, [np.array([a, b])])


@builtin("tnscrcr", P("center1", Point), P("radius1", NUM), P("center2", Point),
         P("radius2", NUM), P("outer", NUM), group="primitives",
         help="tnscrcr(c1, r1, c2, r2, outer): the two lines tangent to both circles of the XY "
              "plane (centres c1, c2, radii r1, r2; z ignored): the outer tangents when outer "
              "is TRUE, the inner ones (crossing between the circles) when FALSE; each a "
              "polyline from its point on the first circle to its point on the second. An "
              "empty list when there are none (one circle inside the other; for the inner "
              "ones, circles that touch or overlap).")
def _tnscrcr(st: Any, c1: Point, r1: float, c2: Point, r2: float, outer: float) -> IritList:
    p, q = _v(c1)[:2], _v(c2)[:2]
    _finite(p, q, np.array([r1, r2]), what="tnscrcr")
    if r1 < 0 or r2 < 0:
        raise IritError("tnscrcr: a radius is negative", arg=1 if r1 < 0 else 3)
    d = q - p
    dist = float(np.hypot(*d))
    if dist == 0.0:
        return IritList()
    u = d / dist
    v = np.array([-u[1], u[0]])
    a = ((r1 - r2) if outer else (r1 + r2)) / dist
    if abs(a) >= 1.0:
        return IritList()
    b = math.sqrt(1.0 - a * a)
    # which of the two comes first, as IRIT orders them (checked on six pairs of circles)
    first = -1.0 if (outer and r1 > r2) or (not outer and r1 <= r2) else 1.0
    out = []
    for side in (first, -first):
        n = a * u + side * b * v
        s, e = p + r1 * n, q + (r2 * n if outer else -r2 * n)
        out.append(_polyline(np.array([s[0], s[1], 0.0]), np.array([e[0], e[1], 0.0])))
    return IritList(out)


def _signed_dir(d: np.ndarray) -> np.ndarray:
    """``d`` unit length, its largest coordinate made positive: the direction along which
    IRIT lists the two points where circles of one plane meet (checked on 14 pairs)."""
    d = d / np.linalg.norm(d)
    return d if d[int(np.argmax(np.abs(d)))] > 0 else 0.0 - d


def _circle(c: Point, n: Vector, r: float, what: str, arg: int) -> tuple[np.ndarray, np.ndarray, float]:
    cc, nn = _v(c), _v(n)
    _finite(cc, nn, np.array([r]), what=what)
    ln = float(np.linalg.norm(nn))
    if ln == 0.0:
        raise IritError(f"{what}: a circle's normal is a zero vector", arg=arg + 1)
    if r < 0:
        raise IritError(f"{what}: a circle's radius is negative", arg=arg + 2)
    return cc, nn / ln, float(r)


@builtin("ptscrcr", P("center1", Point), P("normal1", Vector), P("radius1", NUM),
         P("center2", Point), P("normal2", Vector), P("radius2", NUM), group="primitives",
         help="ptscrcr(c1, n1, r1, c2, n2, r2): the points where two circles in space meet "
              "(each a centre, the normal of its plane and a radius), a list of none, one "
              "(circles of different planes that touch) or two points (two equal ones for "
              "circles of one plane that touch).")
def _ptscrcr(st: Any, c1: Point, n1: Vector, r1: float, c2: Point, n2: Vector,
             r2: float) -> IritList:
    a, na, ra = _circle(c1, n1, r1, "ptscrcr", 0)
    b, nb, rb = _circle(c2, n2, r2, "ptscrcr", 3)
    size = max(float(np.max(np.abs(np.concatenate([a, b])))), ra, rb, 1e-300)
    tol = _ON_EPS * size
    line = np.cross(na, nb)
    if float(np.linalg.norm(line)) <= _EPS:        # parallel planes
        if abs(float((b - a) @ na)) > tol:
            return IritList()
        d = b - a - float((b - a) @ na) * na
        dist = float(np.linalg.norm(d))
        if dist <= tol:
            return IritList()
        u = d / dist
        x = (dist * dist + ra * ra - rb * rb) / (2.0 * dist)
        h2 = ra * ra - x * x
        if h2 < -tol * size:
            return IritList()
        h = math.sqrt(max(h2, 0.0))
        mid = a + x * u
        w = _signed_dir(np.cross(na, u))
        return IritList([Point(mid + h * w), Point(mid - h * w)])
    # the line where the two planes meet: a point of it, then where it cuts circle 1
    w = line / np.linalg.norm(line)
    m = np.array([na, nb, w])
    p0 = np.linalg.solve(m, np.array([float(na @ a), float(nb @ b), float(w @ a)]))
    h2 = ra * ra - float((p0 - a) @ (p0 - a))
    if h2 < -tol * size:
        return IritList()
    # touching (the line tangent to circle 1): one point, as IRIT gives
    # (IRIT lists first the point against n1 x n2: checked on ten pairs of circles)
    pts = [p0] if h2 <= tol * tol else [p0 - math.sqrt(h2) * w, p0 + math.sqrt(h2) * w]
    on2 = [p for p in pts if abs(float(np.linalg.norm(p - b)) - rb) <= 1e2 * tol]
    return IritList([Point(p) for p in on2])
