"""Constructors and operations on Curve/Surface objects.

Everything here takes and returns model objects (never modifying them) and
raises ``FreeformError(message, arg)`` for bad input, where ``arg`` is the
0-based index of the offending argument of the calling built-in when the
caller passes it through (see ``irilike.library.freeform``).
"""
from __future__ import annotations

import math
from typing import Any, Sequence, TypeVar, overload

import numpy as np

from ..model.geom import Curve, Surface
from ..model.values import CtlPt, make_ptype, ptype_dim, ptype_rational
from . import nurbs as nb

SQ2 = math.sqrt(0.5)
# Orders above this are refused: nobody models with them and they only cost memory.
MAX_ORDER = 32
# Directions of surface operations: the parameter they act on.
DIR_U, DIR_V = "u", "v"
# A curve or a surface, the same kind in and out (the overloads let a Curve | Surface through).
FreeformT = TypeVar("FreeformT", Curve, Surface)


class FreeformError(ValueError):
    """Bad input to a freeform operation; ``arg`` names the argument at fault."""

    def __init__(self, message: str, arg: int | None = None) -> None:
        super().__init__(message)
        self.arg = arg


# ------------------------------------------------------------- point types
def convert_points(pts: np.ndarray, src: str, dst: str) -> np.ndarray:
    """Control points (..., width) from point type src to dst (pad/drop dims, add/drop weight)."""
    ds, dd = ptype_dim(src), ptype_dim(dst)
    rs, rd = ptype_rational(src), ptype_rational(dst)
    if rs:
        w, xyz = pts[..., :1], pts[..., 1:]
    else:
        w, xyz = np.ones(pts.shape[:-1] + (1,)), pts
    out = np.zeros(pts.shape[:-1] + (dd,))
    m = min(ds, dd)
    out[..., :m] = xyz[..., :m]
    if rd:
        if not rs:
            out = out * w  # weight 1: coordinates unchanged
        return np.concatenate([w, out], axis=-1)
    if rs:
        # dropping the weight: keep the control polygon's Euclidean position
        out = out / w
    return out


def common_ptype(ptypes: Sequence[str]) -> str:
    """The point type able to hold all of these: largest dimension, rational if any is."""
    return make_ptype(max(ptype_dim(p) for p in ptypes), any(ptype_rational(p) for p in ptypes))


def ctlpts_array(points: Sequence[Any], arg: int | None = None) -> tuple[str, np.ndarray]:
    """Unify a list of CtlPt (or Point-like with .xyz) into (ptype, (n, w) array)."""
    if len(points) == 0:
        raise FreeformError("needs at least one control point", arg)
    types, raws = [], []
    for p in points:
        if isinstance(p, CtlPt):
            types.append(p.ptype)
            raws.append(p.coords)
        elif hasattr(p, "xyz") and len(p.xyz) == 3:
            types.append("E3")
            raws.append(p.xyz)
        else:
            raise FreeformError(f"expected control points, found {getattr(p, 'TYPE_NAME', type(p).__name__)}", arg)
    pt = common_ptype(types)
    arr = np.stack([convert_points(r[None], t, pt)[0] for r, t in zip(raws, types)])
    return pt, arr


@overload
def with_ptype(obj: Curve, ptype: str) -> Curve: ...
@overload
def with_ptype(obj: Surface, ptype: str) -> Surface: ...
def with_ptype(obj: FreeformT, ptype: str) -> FreeformT:
    """The same freeform with control points converted to another point type."""
    out = obj.copy()
    out.ptype = ptype
    out.ctlpts = convert_points(obj.ctlpts, obj.ptype, ptype)
    return out


# ------------------------------------------------------------ knot vectors
def make_knots(spec: Any, n: int, order: int, arg: int | None = None) -> tuple[np.ndarray, bool]:
    """A knot vector from 'open'/'float'/'periodic' or an explicit array: (knots, periodic)."""
    if order > n:
        raise FreeformError(f"order {order} is larger than the number of control points {n}", arg)
    if isinstance(spec, str):
        if spec == nb.KV_OPEN:
            return nb.knots_open(n, order), False
        if spec == nb.KV_FLOAT:
            return nb.knots_float(n, order), False
        if spec == nb.KV_PERIODIC:
            return nb.knots_periodic(n, order), True
        raise FreeformError(f"unknown knot vector kind {spec!r}", arg)
    kn = np.asarray(spec, dtype=np.float64).reshape(-1)
    periodic = kn.shape[0] == n + 2 * order - 1 and kn.shape[0] != n + order
    try:
        nb.validate_knots(kn, n, order, periodic)
    except nb.NurbsError as e:
        raise FreeformError(str(e), arg) from None
    return kn, periodic


# ----------------------------------------------------------- constructors
def cbezier(points: Sequence[Any]) -> Curve:
    pt, arr = ctlpts_array(points, 0)
    if len(arr) < 2:
        raise FreeformError("a Bezier curve needs at least two control points", 0)
    return Curve(len(arr), pt, arr)


def cbspline(order: int, points: Sequence[Any], kv: Any) -> Curve:
    if order < 1 or order != int(order):
        raise FreeformError(f"order must be a positive integer, got {order}", 0)
    check_order(int(order), 0)
    pt, arr = ctlpts_array(points, 1)
    if order > len(arr):
        raise FreeformError(f"order {int(order)} is larger than the number of control points {len(arr)}", 0)
    kn, periodic = make_knots(kv, len(arr), int(order), 2)
    return Curve(int(order), pt, arr, kn, periodic)


def _mesh(rows: Sequence[Sequence[Any]], arg: int) -> tuple[str, np.ndarray]:
    if len(rows) < 1:
        raise FreeformError("the control mesh has no rows", arg)
    lens = {len(r) for r in rows}
    if len(lens) != 1:
        raise FreeformError(f"the rows of the control mesh have different lengths {sorted(lens)}", arg)
    flat = [p for r in rows for p in r]
    pt, arr = ctlpts_array(flat, arg)
    return pt, arr.reshape(len(rows), lens.pop(), -1)


def sbezier(rows: Sequence[Sequence[Any]]) -> Surface:
    """Rows of the mesh run along u; successive rows step along v."""
    pt, arr = _mesh(rows, 0)
    nv, nu = arr.shape[:2]
    if nu < 2 or nv < 2:
        raise FreeformError("a Bezier surface needs at least 2x2 control points", 0)
    return Surface((nu, nv), pt, arr)


def sbspline(ku: int, kv: int, rows: Sequence[Sequence[Any]], kvs: Sequence[Any]) -> Surface:
    pt, arr = _mesh(rows, 2)
    nv, nu = arr.shape[:2]
    check_order(int(ku), 0)
    check_order(int(kv), 1)
    if len(kvs) != 2:
        raise FreeformError("expects a list of two knot vectors (u and v)", 3)
    if int(ku) > nu:
        raise FreeformError(f"u order {int(ku)} is larger than the {nu} control points of a row", 0)
    if int(kv) > nv:
        raise FreeformError(f"v order {int(kv)} is larger than the {nv} rows", 1)
    tu, pu = make_knots(kvs[0], nu, int(ku), 3)
    tv, pv = make_knots(kvs[1], nv, int(kv), 3)
    return Surface((int(ku), int(kv)), pt, arr, tu, tv, pu, pv)


def _arc_pieces(center: np.ndarray, r: float, a0: float, sweep: float,
                ex: np.ndarray, ey: np.ndarray) -> Curve:
    """Exact rational quadratic arc from angle a0 (radians) sweeping ``sweep`` in the (ex, ey) plane."""
    m = max(1, int(math.ceil(abs(sweep) / (math.pi / 2) - 1e-9)))
    half = sweep / (2 * m)
    ang = a0 + np.arange(2 * m + 1) * half
    rad = np.full(2 * m + 1, r)
    rad[1::2] = r / math.cos(half)
    pos = center + (rad * np.cos(ang))[:, None] * ex + (rad * np.sin(ang))[:, None] * ey
    w = np.ones(2 * m + 1)
    w[1::2] = math.cos(half)
    raw = np.concatenate([w[:, None], pos * w[:, None]], axis=1)
    inner = np.repeat(np.arange(1, m, dtype=np.float64), 2)
    kn = np.concatenate([np.zeros(3), inner, np.full(3, float(m))])
    return Curve(3, "P3", raw, kn)


def circle(center: Any, r: float) -> Curve:
    """The exact circle in the XY plane: 9 rational control points, four 90 degree arcs."""
    c = np.asarray(center, dtype=np.float64)
    return _arc_pieces(c, float(r), 0.0, 2 * math.pi, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))


def pcircle(center: Any, r: float) -> Curve:
    """A polynomial (cubic, E3) approximation of the circle: four cubic Bezier quarter arcs."""
    c = np.asarray(center, dtype=np.float64)
    kappa = 4.0 / 3.0 * (math.sqrt(2) - 1)
    pts = []
    for q in range(4):
        a, b = q * math.pi / 2, (q + 1) * math.pi / 2
        p0 = np.array([math.cos(a), math.sin(a), 0.0])
        p3 = np.array([math.cos(b), math.sin(b), 0.0])
        t0 = np.array([-math.sin(a), math.cos(a), 0.0])
        t3 = np.array([-math.sin(b), math.cos(b), 0.0])
        seg = [p0, p0 + kappa * t0, p3 - kappa * t3]
        pts.extend(seg)
    pts.append(pts[0])
    arr = c + r * np.array(pts)
    kn = np.concatenate([np.zeros(4), np.repeat([1.0, 2.0, 3.0], 3), np.full(4, 4.0)])
    return Curve(4, "E3", arr, kn)


def arc(start: Any, center: Any, end: Any) -> Curve:
    """The circular arc from start to end about center (the shorter way, at most 180 degrees)."""
    s, c, e = (np.asarray(v, dtype=np.float64) for v in (start, center, end))
    a, b = s - c, e - c
    r = float(np.linalg.norm(a))
    rb = float(np.linalg.norm(b))
    if r == 0:
        raise FreeformError("the start point coincides with the center", 0)
    if rb == 0:
        raise FreeformError("the end point coincides with the center", 2)
    if not (math.isfinite(r * rb) and r * rb > 0):
        raise FreeformError("the points are too far apart (or too close) to make an arc", 2)
    ex = a / r
    nrm = np.cross(a, b)
    if np.linalg.norm(nrm) < 1e-12 * r * rb:
        if np.dot(a, b) > 0:
            raise FreeformError("start and end give a zero-length arc", 2)
        # A half circle: start, center and end on one line leave the plane undefined.
        raise FreeformError("start, center and end are collinear, so the arc's plane is "
                            "undefined; use arc360 for a half circle in the XY plane", 2)
    nrm = nrm / np.linalg.norm(nrm)
    ey = np.cross(nrm, ex)
    sweep = math.atan2(float(np.dot(b, ey)), float(np.dot(b, ex)))
    if not math.isfinite(sweep):
        raise FreeformError("the arc's angle is not a finite number", 2)
    if sweep <= 0:
        sweep += 2 * math.pi
    return _arc_pieces(c, r, 0.0, sweep, ex, ey)


def arc360(center: Any, r: float, a0: float, a1: float) -> Curve:
    """The arc of radius r in the XY plane from angle a0 to a1 (degrees), any sweep up to 360."""
    sweep = math.radians(a1 - a0)
    if sweep == 0:
        raise FreeformError("the start and end angles are equal", 3)
    if abs(sweep) > 2 * math.pi + 1e-12:
        raise FreeformError("an arc cannot sweep more than 360 degrees", 3)
    if r <= 0:
        raise FreeformError("the radius must be positive", 1)
    c = np.asarray(center, dtype=np.float64)
    return _arc_pieces(c, float(r), math.radians(a0), sweep, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))


# ------------------------------------------------------ B-spline plumbing
def to_bspline(crv: Curve) -> Curve:
    """An open (clamped) non-periodic B-spline of the same shape."""
    k, kn, p = nb.curve_arrays(crv)
    if crv.knots is not None:
        kn, p = nb.clamp(kn, k, p)
    out = crv.copy()
    out.knots, out.ctlpts, out.periodic = kn, p, False
    return out


def to_bspline_srf(srf: Surface) -> Surface:
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    if srf.knots_u is not None:
        tu, p = nb.clamp(tu, ku, p, axis=1)
    if srf.knots_v is not None:
        tv, p = nb.clamp(tv, kv, p, axis=0)
    out = srf.copy()
    out.knots_u, out.knots_v, out.ctlpts = tu, tv, p
    out.periodic_u = out.periodic_v = False
    return out


def curve_domain(crv: Curve) -> tuple[float, float]:
    return nb.curve_domain(crv)


def check_param(crv: Curve, t: float, arg: int) -> None:
    t0, t1 = nb.curve_domain(crv)
    tol = 1e-10 * max(1.0, abs(t1 - t0))
    if not (t0 - tol <= t <= t1 + tol):
        raise FreeformError(f"parameter {t:g} is outside the curve's domain [{t0:g}, {t1:g}]", arg)


def check_srf_param(srf: Surface, u: float | None, v: float | None, arg_u: int, arg_v: int) -> None:
    u0, u1, v0, v1 = nb.surface_domain(srf)
    if u is not None and not (u0 - 1e-10 * max(1.0, u1 - u0) <= u <= u1 + 1e-10 * max(1.0, u1 - u0)):
        raise FreeformError(f"u = {u:g} is outside the surface's u domain [{u0:g}, {u1:g}]", arg_u)
    if v is not None and not (v0 - 1e-10 * max(1.0, v1 - v0) <= v <= v1 + 1e-10 * max(1.0, v1 - v0)):
        raise FreeformError(f"v = {v:g} is outside the surface's v domain [{v0:g}, {v1:g}]", arg_v)


# ----------------------------------------------------------- curve ops
def crefine(crv: Curve, replace: bool, knots: Any) -> Curve:
    kn_new = np.asarray(knots, dtype=np.float64).reshape(-1)
    out = crv.copy()
    if replace:
        want = crv.n + (2 * crv.order - 1 if crv.periodic else crv.order)
        if kn_new.shape[0] != want:
            raise FreeformError(f"a replacing knot vector needs {want} knots, got {kn_new.shape[0]}", 2)
        try:
            nb.validate_knots(kn_new, crv.n, crv.order, crv.periodic)
        except nb.NurbsError as e:
            raise FreeformError(str(e), 2) from None
        out.knots = kn_new
        return out
    b = to_bspline(crv)
    t0, t1 = nb.curve_domain(b)
    if np.any((kn_new < t0) | (kn_new > t1)):
        raise FreeformError(f"knots to insert must lie in the domain [{t0:g}, {t1:g}]", 2)
    assert b.knots is not None  # to_bspline always gives knots
    b.knots, b.ctlpts = nb.refine(b.knots, b.order, b.ctlpts, kn_new)
    return b


def cregion(crv: Curve, t0: float, t1: float) -> Curve:
    check_param(crv, t0, 1)
    check_param(crv, t1, 2)
    if t0 > t1:
        t0, t1 = t1, t0
    if t1 - t0 <= 0:
        raise FreeformError("the region is empty (t0 = t1)", 2)
    b = to_bspline(crv)
    assert b.knots is not None
    kn, p = nb.region(b.knots, b.order, b.ctlpts, t0, t1)
    out = b.copy()
    out.knots, out.ctlpts = kn, p
    if crv.is_bezier:
        # a region of a Bezier curve is a Bezier curve over [0, 1]
        out.knots = None
    return out


def cdivide(crv: Curve, t: float) -> tuple[Curve, Curve]:
    check_param(crv, t, 1)
    t0, t1 = nb.curve_domain(crv)
    if t <= t0 or t >= t1:
        raise FreeformError(f"cannot divide at the domain end {t:g}", 1)
    return cregion(crv, t0, t), cregion(crv, t, t1)


def creparam(crv: Curve, t0: float, t1: float) -> Curve:
    if not t1 > t0:
        raise FreeformError("the new domain must have t0 < t1", 2)
    out = crv.copy()
    if crv.is_bezier:
        out.knots = nb.bezier_knots(crv.order)
    k, kn, p = nb.curve_arrays(out)
    out.knots = nb.reparam_knots(kn, k, p.shape[0], t0, t1)
    return out


def check_order(order: int, arg: int) -> None:
    if order > MAX_ORDER:
        raise FreeformError(f"order {order} is above the supported maximum {MAX_ORDER}", arg)


def craise(crv: Curve, order: int) -> Curve:
    check_order(order, 1)
    if order < crv.order:
        raise FreeformError(f"new order {order} is lower than the curve's order {crv.order}", 1)
    if order == crv.order:
        return crv.copy()
    out = crv.copy()
    if crv.is_bezier:
        out.order, out.ctlpts = int(order), nb.bezier_raise(crv.ctlpts, int(order))
        return out
    b = to_bspline(crv)
    assert b.knots is not None
    out.knots, out.ctlpts = nb.raise_degree(b.knots, b.order, b.ctlpts, int(order))
    out.order, out.periodic = int(order), False
    return out


def reverse_curve(crv: Curve) -> Curve:
    """The same curve traversed backwards over the same domain."""
    out = crv.copy()
    if crv.knots is None:
        out.ctlpts = crv.ctlpts[::-1].copy()
        return out
    b = to_bspline(crv) if crv.periodic else crv
    kn = b.knots
    assert kn is not None
    out.knots = (kn[0] + kn[-1]) - kn[::-1]
    out.ctlpts = b.ctlpts[::-1].copy()
    out.periodic = False
    return out


def reverse_surface(srf: Surface) -> Surface:
    """Reverse the u direction (the normal flips)."""
    out = srf.copy()
    if srf.knots_u is None:
        out.ctlpts = srf.ctlpts[:, ::-1].copy()
        return out
    b = to_bspline_srf(srf) if srf.periodic_u else srf
    assert b.knots_u is not None
    out.knots_u = (b.knots_u[0] + b.knots_u[-1]) - b.knots_u[::-1]
    out.ctlpts = b.ctlpts[:, ::-1].copy()
    out.knots_v, out.periodic_v = b.knots_v, b.periodic_v
    out.periodic_u = False
    return out


# --------------------------------------------------------- compatibility
def make_compatible(curves: Sequence[Curve]) -> list[Curve]:
    """Same point type, order, domain and knot vector for every curve (shape kept)."""
    pt = common_ptype([c.ptype for c in curves])
    k = max(c.order for c in curves)
    if all(c.is_bezier for c in curves):
        return [craise(with_ptype(c, pt), k) for c in curves]
    bs = []
    for c in curves:
        b = to_bspline(craise(with_ptype(c, pt), k))
        if b.knots is None:
            b.knots = nb.bezier_knots(b.order)
        b = creparam(b, 0.0, 1.0)
        bs.append(b)
    # merge the distinct interior knots with their largest multiplicity
    allk: dict[float, int] = {}
    for b in bs:
        assert b.knots is not None  # creparam of a B-spline keeps its knots
        vals, cnt = np.unique(np.round(b.knots[k:-k], 12), return_counts=True)
        for v, c in zip(vals, cnt):
            allk[float(v)] = max(allk.get(float(v), 0), int(c))
    out = []
    for b in bs:
        assert b.knots is not None
        vals, cnt = np.unique(np.round(b.knots[k:-k], 12), return_counts=True)
        have = dict(zip(vals.tolist(), cnt.tolist()))
        ins = [v for v, c in allk.items() for _ in range(c - have.get(v, 0))]
        if ins:
            b.knots, b.ctlpts = nb.refine(np.round(b.knots, 12), k, b.ctlpts, ins)
        out.append(b)
    return out


def ruledsrf(c1: Curve, c2: Curve) -> Surface:
    """The ruled surface between two curves: u along the curves, v (order 2) across."""
    a, b = make_compatible([c1, c2])
    pts = np.stack([a.ctlpts, b.ctlpts])
    if a.is_bezier:
        return Surface((a.order, 2), a.ptype, pts)
    return Surface((a.order, 2), a.ptype, pts, a.knots, nb.knots_open(2, 2))


def _translate_raw(ptype: str, pts: np.ndarray, vec: np.ndarray) -> tuple[str, np.ndarray]:
    pt = common_ptype([ptype, "E3"])
    p = convert_points(pts, ptype, pt)
    out = p.copy()
    if ptype_rational(pt):
        out[..., 1:4] += p[..., :1] * vec
    else:
        out[..., :3] += vec
    return pt, out


def extrude(crv: Curve, vec: Any) -> Surface:
    """The curve swept along a vector: u along the curve, v linear (order 2)."""
    v = np.asarray(vec, dtype=np.float64)
    pt, base = _translate_raw(crv.ptype, crv.ctlpts, np.zeros(3))
    _, top = _translate_raw(crv.ptype, crv.ctlpts, v)
    pts = np.stack([base, top])
    if crv.is_bezier:
        return Surface((crv.order, 2), pt, pts)
    return Surface((crv.order, 2), pt, pts, crv.knots, nb.knots_open(2, 2), crv.periodic, False)


def surfrev(crv: Curve) -> Surface:
    """The exact rational surface of revolution of a curve about the Z axis.

    u runs around the axis (the 9-point rational circle), v along the profile.
    """
    c = with_ptype(crv, common_ptype([crv.ptype, "P3"]))
    raw = c.ctlpts                     # (n, 4+) w, wx, wy, wz
    ang = np.arange(9) * (math.pi / 4)
    cos, sin = np.cos(ang), np.sin(ang)
    odd = (np.arange(9) % 2 == 1)
    wfac = np.where(odd, SQ2, 1.0)
    n = raw.shape[0]
    out = np.zeros((n, 9, raw.shape[1]))
    wx, wy = raw[:, 1:2], raw[:, 2:3]
    # the odd (corner) points sit at 1/cos(45) of the radius with weight cos(45):
    # their weighted xy is the rotated weighted xy, their weighted z is scaled
    out[:, :, 0] = raw[:, :1] * wfac
    out[:, :, 1] = wx * cos - wy * sin
    out[:, :, 2] = wx * sin + wy * cos
    out[:, :, 3] = raw[:, 3:4] * wfac
    if raw.shape[1] > 4:
        out[:, :, 4:] = raw[:, None, 4:] * wfac[None, :, None]
    knots_u = np.array([0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4], dtype=np.float64)
    knots_v = nb.bezier_knots(c.order) if c.knots is None else c.knots
    return Surface((3, c.order), c.ptype, out, knots_u, knots_v, False, c.periodic)


def surfprev(crv: Curve) -> Surface:
    """A polynomial (cubic in u) approximation of the surface of revolution about Z."""
    circ = pcircle((0, 0, 0), 1.0)
    q = circ.ctlpts[:, :2]                   # unit circle control polygon (13, 2)
    c = with_ptype(crv, common_ptype([crv.ptype, "E3"]))
    raw = c.ctlpts
    rat = ptype_rational(c.ptype)
    off = 1 if rat else 0
    x, y = raw[:, off:off + 1], raw[:, off + 1:off + 2]
    n, m = raw.shape[0], q.shape[0]
    out = np.zeros((n, m, raw.shape[1]))
    # rotate each profile point: scale the unit control polygon by (x, y) as a complex number
    out[:, :, off] = x * q[None, :, 0] - y * q[None, :, 1]
    out[:, :, off + 1] = x * q[None, :, 1] + y * q[None, :, 0]
    out[:, :, off + 2:] = raw[:, None, off + 2:]
    if rat:
        out[:, :, 0] = raw[:, :1]
    knots_v = nb.bezier_knots(c.order) if c.knots is None else c.knots
    return Surface((4, c.order), c.ptype, out, circ.knots, knots_v, False, c.periodic)


def sfromcrvs(curves: Sequence[Curve], order: int, kv: Any) -> Surface:
    """A surface whose control rows are the (made compatible) curves, order ``order`` across them."""
    if len(curves) < 2:
        raise FreeformError("needs at least two curves", 0)
    cs = make_compatible(list(curves))
    n = len(cs)
    order = int(order)
    if order < 2:
        raise FreeformError("the order across the curves must be at least 2", 1)
    if order > n:
        raise FreeformError(f"order {order} is larger than the number of curves {n}", 1)
    check_order(order, 1)
    tv, pv = make_knots(kv, n, order, 2)
    pts = np.stack([c.ctlpts for c in cs])
    a = cs[0]
    tu = nb.bezier_knots(a.order) if a.knots is None else a.knots
    return Surface((a.order, order), a.ptype, pts, tu, tv, a.periodic, pv)


def _frames(axis: Curve, t: np.ndarray, frame: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(T, N, B) unit frames of an axis curve at parameters t for sweepsrf."""
    d = nb.curve_derivs(axis, t, 2)
    tan = nb.pad3(d[1])
    ln = np.linalg.norm(tan, axis=1, keepdims=True)
    if np.any(ln < 1e-14):
        raise FreeformError("the axis curve has a zero tangent", 1)
    T = tan / ln
    if isinstance(frame, Curve):
        t0, t1 = nb.curve_domain(axis)
        f0, f1 = nb.curve_domain(frame)
        ref = nb.pad3(nb.curve_eval(frame, f0 + (t - t0) * (f1 - f0) / (t1 - t0)))
    elif frame is not None:
        try:
            ref = np.broadcast_to(np.asarray(frame, dtype=np.float64).reshape(-1)[:3], T.shape)
        except (TypeError, ValueError):
            raise FreeformError("the frame must be a vector or a curve", 2) from None
    else:
        ref = None
    if ref is not None:
        N = ref - np.sum(ref * T, axis=1, keepdims=True) * T
        nl = np.linalg.norm(N, axis=1, keepdims=True)
        if np.any(nl < 1e-12):
            raise FreeformError("the frame direction is parallel to the axis tangent", 2)
        N = N / nl
    else:
        # rotation-minimizing frame by double reflection, started from any normal
        N = np.zeros_like(T)
        x0 = np.array([0, 0, 1.0]) if abs(T[0, 2]) < 0.9 else np.array([1.0, 0, 0])
        n0 = x0 - np.dot(x0, T[0]) * T[0]
        N[0] = n0 / np.linalg.norm(n0)
        P = nb.pad3(d[0])
        for i in range(len(t) - 1):  # sequential by nature: each frame depends on the previous
            v1 = P[i + 1] - P[i]
            c1 = v1 @ v1
            if c1 < 1e-30:
                N[i + 1] = N[i]
                continue
            rL = N[i] - (2 / c1) * (v1 @ N[i]) * v1
            tL = T[i] - (2 / c1) * (v1 @ T[i]) * v1
            v2 = T[i + 1] - tL
            c2 = v2 @ v2
            N[i + 1] = rL - (2 / c2) * (v2 @ rL) * v2 if c2 > 1e-30 else rL
    B = np.cross(T, N)
    return T, N, B


def sweepsrf(cross: Curve, axis: Curve, frame: Any = None) -> Surface:
    """Sweep a cross-section along an axis curve.

    ``frame`` is None (a rotation-minimizing frame), a vector (fixed orientation:
    the cross-section's x axis follows that direction projected normal to the
    axis) or a curve (the orientation at each axis parameter).  The cross-section
    is placed at each axis control point (at its Greville parameter), which is
    exact for straight axes and a close approximation otherwise; the axis is
    refined first so that the approximation follows curved axes well.
    """
    ax = to_bspline(with_ptype(axis, common_ptype([axis.ptype, "E3"])))
    assert ax.knots is not None
    if ax.order > 2 and ax.n < 4 * ax.order:
        t0, t1 = nb.curve_domain(ax)
        mids = np.unique(np.concatenate([ax.knots[ax.order:-ax.order], np.linspace(t0, t1, 9)[1:-1]]))
        have = set(np.round(ax.knots, 12).tolist())
        ins = [m for m in mids if round(float(m), 12) not in have]
        if ins:
            ax = crefine(ax, False, ins)
    kx = ax.order
    assert ax.knots is not None  # crefine keeps a B-spline's knots
    g = nb.greville(ax.knots, kx, ax.n)
    T, N, B = _frames(ax, g, frame)
    centers = nb.pad3(nb.euclidean_ctlpts(ax.ptype, ax.ctlpts))
    cs = with_ptype(cross, common_ptype([cross.ptype, "E3"]))
    rat = ptype_rational(cs.ptype)
    off = 1 if rat else 0
    cp = cs.ctlpts
    w = cp[:, :1] if rat else np.ones((cp.shape[0], 1))
    xyz = cp[:, off:off + 3]
    # placed raw point = w * center + wx * N + wy * B + wz * T (affine, so exact in the cross direction)
    placed = (w[None] * centers[:, None, :] + xyz[None, :, 0:1] * N[:, None, :]
              + xyz[None, :, 1:2] * B[:, None, :] + xyz[None, :, 2:3] * T[:, None, :])
    if rat:
        pts = np.concatenate([np.broadcast_to(w[None], placed.shape[:2] + (1,)), placed], axis=2)
    else:
        pts = placed
    tu = nb.bezier_knots(cs.order) if cs.knots is None else cs.knots
    return Surface((cs.order, kx), cs.ptype, pts, tu, ax.knots, cs.periodic, False)


def swpsclsrf(cross: Curve, axis: Curve, scale: float | Curve, frame: Any = None,
              refine: int = 0) -> Surface:
    """Sweep like :func:`sweepsrf`, the cross-section scaled along the axis.

    ``scale`` is a number or a curve whose domain is mapped onto the axis's:
    its first coordinate for a scalar curve, its second (Y) for a curve of
    two or more coordinates.  The sweep places one copy of the
    cross-section per axis control point; each copy is scaled about its axis
    point by the scale at that point's Greville parameter.  ``refine`` adds that
    many evenly spaced knots to the axis first, so a varying scale is followed
    more closely.
    """
    if not isinstance(scale, Curve) and not np.isfinite(scale):
        raise FreeformError("the scale is not a finite number", 2)
    ax = axis
    if refine > 0:
        ax = to_bspline(axis)
        t0, t1 = nb.curve_domain(ax)
        ins = np.linspace(t0, t1, int(refine) + 2)[1:-1]
        ax = crefine(ax, False, [float(t) for t in ins])
    full = sweepsrf(cross, ax, frame)
    # The same sweep of a cross-section shrunk to a point gives each row's axis point.
    zero = Curve(cross.order, cross.ptype, _shrink(cross), cross.knots, cross.periodic)
    centers = sweepsrf(zero, ax, frame).ctlpts
    kv = full.knots_v
    assert kv is not None  # sweepsrf's v knots are the B-spline axis's
    g = nb.greville(kv, full.orders[1], full.ctlpts.shape[0])
    if isinstance(scale, Curve):
        a0, a1 = float(kv[full.orders[1] - 1]), float(kv[-full.orders[1]])
        f0, f1 = nb.curve_domain(scale)
        t = f0 + (g - a0) * (f1 - f0) / ((a1 - a0) or 1.0)
        sv = nb.curve_eval(scale, np.clip(t, f0, f1))
        # a scalar curve gives the scale; an E2 curve is (parameter, scale), IRIT's
        # common form for profiles of the scale along the axis
        sv = np.asarray(sv, dtype=np.float64).reshape(len(g), -1)
        sv = sv[:, 1] if sv.shape[1] >= 2 else sv[:, 0]
    else:
        sv = np.full(len(g), float(scale))
    pts = centers + sv[:, None, None] * (full.ctlpts - centers)
    # (weights come out unchanged: both sweeps carry the same ones)
    return Surface(full.orders, full.ptype, pts, full.knots_u, full.knots_v, full.periodic_u, full.periodic_v)


def _shrink(crv: Curve) -> np.ndarray:
    """Control points of the curve with every (weighted) coordinate zeroed, weights kept."""
    pts = np.zeros_like(crv.ctlpts)
    if ptype_rational(crv.ptype):
        pts[:, 0] = crv.ctlpts[:, 0]
    return pts


# ------------------------------------------------------------ joining
def _line(p0: np.ndarray, p1: np.ndarray, ptype: str) -> Curve:
    return Curve(2, ptype, np.stack([p0, p1]), nb.knots_open(2, 2))


def join(a: Curve, b: Curve) -> Curve:
    """a followed by b as one B-spline; a straight bridge joins distinct end points."""
    pt = common_ptype([a.ptype, b.ptype])
    k = max(a.order, b.order)
    ca = to_bspline(craise(with_ptype(a, pt), k))
    cb = to_bspline(craise(with_ptype(b, pt), k))
    if ca.knots is None:
        ca.knots = nb.bezier_knots(k)
    if cb.knots is None:
        cb.knots = nb.bezier_knots(k)
    ea = nb.euclidean_ctlpts(pt, ca.ctlpts[-1:])[0]
    sb = nb.euclidean_ctlpts(pt, cb.ctlpts[:1])[0]
    scale = max(1.0, float(np.abs(ea).max()), float(np.abs(sb).max()))
    if np.linalg.norm(ea - sb) > 1e-12 * scale:
        bridge = craise(_line(ca.ctlpts[-1], cb.ctlpts[0], pt), k)
        bridge = to_bspline(bridge)
        return join(join(ca, bridge), cb)
    # shift b's knots to start where a ends
    end = ca.knots[-1]
    kb = cb.knots - cb.knots[0] + end
    # match the weights at the joint so the shared point is one control point
    wa = ca.ctlpts[-1, 0] if ptype_rational(pt) else 1.0
    wb = cb.ctlpts[0, 0] if ptype_rational(pt) else 1.0
    pb = cb.ctlpts * (wa / wb) if ptype_rational(pt) else cb.ctlpts
    pts = np.concatenate([ca.ctlpts, pb[1:]])
    knots = np.concatenate([ca.knots[:-1], kb[k:]])
    return Curve(k, pt, pts, knots)


def join_ctlpt(a: Curve | CtlPt, b: Curve | CtlPt) -> Curve:
    """ctlpt+ctlpt (a line), curve+ctlpt, ctlpt+curve, curve+curve."""
    if isinstance(a, CtlPt) and isinstance(b, CtlPt):
        pt, arr = ctlpts_array([a, b])
        return _line(arr[0], arr[1], pt)
    if isinstance(a, CtlPt):
        assert isinstance(b, Curve)  # two CtlPts are handled above
        pt = common_ptype([a.ptype, b.ptype])
        start = convert_points(b.ctlpts[:1], b.ptype, pt)[0]
        line = _line(convert_points(a.coords[None], a.ptype, pt)[0], start, pt)
        return join(line, b)
    if isinstance(b, CtlPt):
        pt = common_ptype([a.ptype, b.ptype])
        k, kn, p = nb.curve_arrays(a)
        end = convert_points(nb.clamp(kn, k, p)[1][-1:] if a.knots is not None else a.ctlpts[-1:],
                             a.ptype, pt)[0]
        line = _line(end, convert_points(b.coords[None], b.ptype, pt)[0], pt)
        return join(a, line)
    return join(a, b)


# --------------------------------------------------------- surface ops
def _srf_axis(direction: str) -> int:
    return 1 if direction == DIR_U else 0


def isocurve(srf: Surface, direction: str, t: float) -> Curve:
    """The curve at constant u = t (direction 'u') or constant v = t ('v')."""
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    if direction == DIR_U:
        B = nb.basis_matrix(tu, ku, p.shape[1], np.array([t]))[0]
        pts = np.tensordot(p, B, axes=(1, 0))             # (nv, w): along v
        order, kn, per, bez = kv, srf.knots_v, srf.periodic_v, srf.knots_v is None
        if per:
            pts = pts[:srf.ctlpts.shape[0]]
    else:
        B = nb.basis_matrix(tv, kv, p.shape[0], np.array([t]))[0]
        pts = np.tensordot(B, p, axes=(0, 0))             # (nu, w): along u
        order, kn, per, bez = ku, srf.knots_u, srf.periodic_u, srf.knots_u is None
        if per:
            pts = pts[:srf.ctlpts.shape[1]]
    return Curve(order, srf.ptype, pts, None if bez else kn, per)


def mesh_curve(srf: Surface, direction: str, i: int) -> Curve:
    """Row i (direction 'v': the i-th row along u) or column i ('u') of the control mesh."""
    nv, nu = srf.ctlpts.shape[:2]
    if direction == DIR_V:
        if not 0 <= i < nv:
            raise FreeformError(f"row index {i} out of range 0..{nv - 1}", 2)
        kn, per, bez = srf.knots_u, srf.periodic_u, srf.knots_u is None
        return Curve(srf.orders[0], srf.ptype, srf.ctlpts[i], None if bez else kn, per)
    if not 0 <= i < nu:
        raise FreeformError(f"column index {i} out of range 0..{nu - 1}", 2)
    kn, per, bez = srf.knots_v, srf.periodic_v, srf.knots_v is None
    return Curve(srf.orders[1], srf.ptype, srf.ctlpts[:, i], None if bez else kn, per)


def _srf_dir_data(srf: Surface, direction: str):
    b = to_bspline_srf(srf)
    if direction == DIR_U:
        tu = b.knots_u if b.knots_u is not None else nb.bezier_knots(b.orders[0])
        return b, tu, b.orders[0], 1
    tv = b.knots_v if b.knots_v is not None else nb.bezier_knots(b.orders[1])
    return b, tv, b.orders[1], 0


def _srf_set(b: Surface, direction: str, kn: np.ndarray | None, order: int, pts: np.ndarray,
             src: Surface) -> Surface:
    out = b.copy()
    out.ctlpts = pts
    if direction == DIR_U:
        out.knots_u, out.orders, out.periodic_u = kn, (order, b.orders[1]), False
        if out.knots_v is None and kn is not None:
            out.knots_v = nb.bezier_knots(b.orders[1])
    else:
        out.knots_v, out.orders, out.periodic_v = kn, (b.orders[0], order), False
        if out.knots_u is None and kn is not None:
            out.knots_u = nb.bezier_knots(b.orders[0])
    if src.is_bezier and kn is not None and _is_bezier_knots(out.knots_u, out.orders[0]) \
            and _is_bezier_knots(out.knots_v, out.orders[1]):
        out.knots_u = out.knots_v = None
    return out


def _is_bezier_knots(kn: np.ndarray | None, k: int) -> bool:
    return kn is None or (kn.shape[0] == 2 * k and bool(np.all(kn[:k] == 0)) and bool(np.all(kn[k:] == 1)))


def sregion(srf: Surface, direction: str, t0: float, t1: float) -> Surface:
    if direction == DIR_U:
        check_srf_param(srf, t0, None, 2, 2)
        check_srf_param(srf, t1, None, 3, 3)
    else:
        check_srf_param(srf, None, t0, 2, 2)
        check_srf_param(srf, None, t1, 3, 3)
    if t0 > t1:
        t0, t1 = t1, t0
    if t1 == t0:
        raise FreeformError("the region is empty (t0 = t1)", 3)
    b, kn, k, ax = _srf_dir_data(srf, direction)
    kn2, p = nb.region(kn, k, b.ctlpts, t0, t1, axis=ax)
    if srf.is_bezier:
        kn2 = nb.reparam_knots(kn2, k, p.shape[ax], 0.0, 1.0)
    return _srf_set(b, direction, kn2, k, p, srf)


def sdivide(srf: Surface, direction: str, t: float) -> tuple[Surface, Surface]:
    u0, u1, v0, v1 = nb.surface_domain(srf)
    lo, hi = (u0, u1) if direction == DIR_U else (v0, v1)
    if not lo < t < hi:
        raise FreeformError(f"parameter {t:g} must lie strictly inside [{lo:g}, {hi:g}]", 2)
    return sregion(srf, direction, lo, t), sregion(srf, direction, t, hi)


def srefine(srf: Surface, direction: str, replace: bool, knots: Any) -> Surface:
    kn_new = np.asarray(knots, dtype=np.float64).reshape(-1)
    if replace:
        k = srf.orders[0] if direction == DIR_U else srf.orders[1]
        n = srf.ctlpts.shape[1] if direction == DIR_U else srf.ctlpts.shape[0]
        per = srf.periodic_u if direction == DIR_U else srf.periodic_v
        try:
            nb.validate_knots(kn_new, n, k, per)
        except nb.NurbsError as e:
            raise FreeformError(str(e), 3) from None
        out = srf.copy()
        if direction == DIR_U:
            out.knots_u = kn_new
            if out.knots_v is None:
                out.knots_v = nb.bezier_knots(srf.orders[1])
        else:
            out.knots_v = kn_new
            if out.knots_u is None:
                out.knots_u = nb.bezier_knots(srf.orders[0])
        return out
    b, kn, k, ax = _srf_dir_data(srf, direction)
    n = b.ctlpts.shape[ax]
    t0, t1 = nb.domain(kn, k, n)
    if np.any((kn_new < t0) | (kn_new > t1)):
        raise FreeformError(f"knots to insert must lie in the domain [{t0:g}, {t1:g}]", 3)
    kn2, p = nb.refine(kn, k, b.ctlpts, kn_new, axis=ax)
    out = _srf_set(b, direction, kn2, k, p, b)
    return out


def sreparam(srf: Surface, direction: str, t0: float, t1: float) -> Surface:
    if not t1 > t0:
        raise FreeformError("the new domain must have t0 < t1", 3)
    out = srf.copy()
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    if direction == DIR_U:
        out.knots_u = nb.reparam_knots(tu, ku, p.shape[1], t0, t1)
        out.knots_v = tv
    else:
        out.knots_v = nb.reparam_knots(tv, kv, p.shape[0], t0, t1)
        out.knots_u = tu
    return out


def sraise(srf: Surface, direction: str, order: int) -> Surface:
    check_order(order, 2)
    k = srf.orders[0] if direction == DIR_U else srf.orders[1]
    if order < k:
        raise FreeformError(f"new order {order} is lower than the surface's order {k}", 2)
    if order == k:
        return srf.copy()
    ax = _srf_axis(direction)
    if srf.is_bezier:
        out = srf.copy()
        out.ctlpts = nb.bezier_raise(srf.ctlpts, int(order), axis=ax)
        out.orders = (int(order), srf.orders[1]) if direction == DIR_U else (srf.orders[0], int(order))
        return out
    b, kn, k, ax = _srf_dir_data(srf, direction)
    kn2, p = nb.raise_degree(kn, k, b.ctlpts, int(order), axis=ax)
    return _srf_set(b, direction, kn2, int(order), p, b)


# ------------------------------------------------------------- coercion
@overload
def to_bezier(obj: Curve) -> Curve: ...
@overload
def to_bezier(obj: Surface) -> Surface: ...
def to_bezier(obj: FreeformT) -> FreeformT:
    """A single-span freeform as a Bezier one (multi-span ones must be divided first)."""
    if isinstance(obj, Curve):
        if obj.is_bezier:
            return obj.copy()
        b = to_bspline(obj)
        if b.n != b.order:
            raise FreeformError(f"the curve has {b.n - b.order + 1} spans; a Bezier curve has one "
                                "(divide it first with cdivide)", 0)
        out = b.copy()
        out.knots = None
        return out
    if obj.is_bezier:
        return obj.copy()
    b = to_bspline_srf(obj)
    nv, nu = b.ctlpts.shape[:2]
    if nu != b.orders[0] or nv != b.orders[1]:
        raise FreeformError("the surface has more than one span; divide it first with sdivide", 0)
    out = b.copy()
    out.knots_u = out.knots_v = None
    return out


@overload
def to_bspline_any(obj: Curve) -> Curve: ...
@overload
def to_bspline_any(obj: Surface) -> Surface: ...
def to_bspline_any(obj: FreeformT) -> FreeformT:
    """Bezier -> B-spline (knots 0^k 1^k); B-splines returned as open B-splines."""
    if isinstance(obj, Curve):
        out = to_bspline(obj)
        if out.knots is None:
            out.knots = nb.bezier_knots(obj.order)
        return out
    out = to_bspline_srf(obj)
    if out.knots_u is None:
        out.knots_u = nb.bezier_knots(obj.orders[0])
    if out.knots_v is None:
        out.knots_v = nb.bezier_knots(obj.orders[1])
    return out


# ------------------------------------------------------------ derivatives
def cderive(crv: Curve) -> Curve:
    """The derivative curve: a hodograph, or an exact rational curve (A'w - Aw') / w^2."""
    if crv.order < 2:
        raise FreeformError("a curve of order 1 has no derivative", 0)
    if not ptype_rational(crv.ptype):
        b = to_bspline(crv) if not crv.is_bezier else crv
        k, kn, p = nb.curve_arrays(b)
        kn2, k2, q = nb.hodograph(kn, k, p)
        return Curve(k2, crv.ptype, q, None if crv.is_bezier else kn2)
    b = to_bspline_any(crv)
    assert b.knots is not None  # to_bspline_any always gives knots
    k = b.order

    def piece(kn: np.ndarray, k: int, p: np.ndarray) -> tuple[np.ndarray, int, np.ndarray]:
        k2 = 2 * k - 1
        kn2 = nb.raise_knots(kn, k, k2, 1)

        def vals(t: np.ndarray) -> np.ndarray:
            a, da = nb.raw_derivatives(kn, k, p, t, 1)
            w, dw = a[:, :1], da[:, :1]
            return np.concatenate([w * w, da[:, 1:] * w - a[:, 1:] * dw], axis=1)

        return kn2, k2, nb.collocate(kn2, k2, kn2.shape[0] - k2, vals)

    kn2, k2, q = nb.piecewise(b.knots, k, b.ctlpts, k - 1, 0, piece)
    out = Curve(k2, crv.ptype, q, kn2)
    if crv.is_bezier:
        out.knots = None
    return out


def sderive(srf: Surface, direction: str) -> Surface:
    """The partial derivative surface along u or v (exact, rational included)."""
    k = srf.orders[0] if direction == DIR_U else srf.orders[1]
    if k < 2:
        raise FreeformError("order 1 in that direction: no derivative", 1)
    b = to_bspline_any(srf)
    (ku, kv), tu, tv, p = nb.surface_arrays(b)
    ax = _srf_axis(direction)
    if not ptype_rational(srf.ptype):
        kn = tu if direction == DIR_U else tv
        kn2, k2, q = nb.hodograph(kn, k, p, axis=ax)
        out = _srf_set(b, direction, kn2, k2, q, b)
        if srf.is_bezier:
            out.knots_u = out.knots_v = None
        return out
    # rational: (dA w - A dw, w^2) live in the spaces of doubled orders; pieces
    # between C0 knots of the derivative direction are done separately
    other = tv if direction == DIR_U else tu
    ko = kv if direction == DIR_U else ku
    if np.unique(other[ko:-ko], return_counts=True)[1].max(initial=0) >= ko:
        raise FreeformError("derivative of a rational surface that is discontinuous across the "
                            "other direction is not supported yet", 0)
    kd = ku if direction == DIR_U else kv
    kn_d = tu if direction == DIR_U else tv

    def piece(kn: np.ndarray, k: int, p: np.ndarray) -> tuple[np.ndarray, int, np.ndarray]:
        if direction == DIR_U:
            s_ = Surface((k, kv), srf.ptype, p, kn, tv)
            tu2, tv2 = nb.raise_knots(kn, k, 2 * k - 1, 1), nb.raise_knots(tv, kv, 2 * kv - 1)
        else:
            s_ = Surface((ku, k), srf.ptype, p, tu, kn)
            tu2, tv2 = nb.raise_knots(tu, ku, 2 * ku - 1), nb.raise_knots(kn, k, 2 * k - 1, 1)
        ku2, kv2 = 2 * s_.orders[0] - 1, 2 * s_.orders[1] - 1
        nu2, nv2 = tu2.shape[0] - ku2, tv2.shape[0] - kv2
        gu = np.clip(nb.greville(tu2, ku2, nu2), tu2[ku2 - 1], tu2[nu2])
        gv = np.clip(nb.greville(tv2, kv2, nv2), tv2[kv2 - 1], tv2[nv2])
        a = nb.surface_grid_raw(s_, gu, gv)
        da = nb.surface_grid_raw(s_, gu, gv, *((1, 0) if direction == DIR_U else (0, 1)))
        w, dw = a[..., :1], da[..., :1]
        vals = np.concatenate([w * w, da[..., 1:] * w - a[..., 1:] * dw], axis=2)   # (nv2, nu2, W)
        Bu = nb.basis_matrix(tu2, ku2, nu2, gu)
        Bv = nb.basis_matrix(tv2, kv2, nv2, gv)
        q: np.ndarray = np.linalg.solve(Bv, vals.reshape(nv2, -1)).reshape(vals.shape)
        q = np.linalg.solve(Bu, np.moveaxis(q, 1, 0).reshape(nu2, -1)).reshape(nu2, nv2, -1)
        q = np.moveaxis(q, 0, 1)
        return (tu2 if direction == DIR_U else tv2), (ku2 if direction == DIR_U else kv2), q

    kn2, k2, q = nb.piecewise(kn_d, kd, p, kd - 1, ax, piece)
    if direction == DIR_U:
        out = Surface((k2, 2 * kv - 1), srf.ptype, q, kn2, nb.raise_knots(tv, kv, 2 * kv - 1))
    else:
        out = Surface((2 * ku - 1, k2), srf.ptype, q, nb.raise_knots(tu, ku, 2 * ku - 1), kn2)
    if srf.is_bezier:
        out.knots_u = out.knots_v = None
    return out


# ------------------------------------------------------- morph, offset
def cmorph(c1: Curve, c2: Curve, t: float) -> Curve:
    """The convex blend (1 - t) c1 + t c2 of two curves made compatible (t in [0, 1])."""
    a, b = make_compatible([c1, c2])
    out = a.copy()
    out.ctlpts = (1.0 - t) * a.ctlpts + t * b.ctlpts
    return out


# Corner-cutting metamorphosis (IRIT's cmorph methods 1 to 4): each curve's control
# polygon is smoothed step by step until it is a straight line; the two sequences are
# rotated, scaled and moved to meet at a common middle line and joined.
_LINE_EPS = 1e-3          # a polygon this close to its end-to-end line counts as a line
_MAX_CUT_STEPS = 200_000  # corner cuts per curve before giving up
_MAX_MORPH_CURVES = 20_000


def _corner_cut(p: np.ndarray, blend: float) -> np.ndarray:
    """One smoothing step: interior points move toward their neighbours, length kept."""
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    dmin = seg.min()
    q = p.copy()
    w_prev = blend * (dmin / seg[1:]) ** 2   # pull toward P[i-1] grows as the next edge shrinks
    w_next = blend * (dmin / seg[:-1]) ** 2
    q[1:-1] = ((1.0 - w_prev - w_next)[:, None] * p[1:-1] + w_prev[:, None] * p[:-2]
               + w_next[:, None] * p[2:])
    new_len = np.linalg.norm(np.diff(q, axis=0), axis=1).sum()
    c = q.mean(axis=0)
    return c + (q - c) * (seg.sum() / new_len)


def _is_line(p: np.ndarray) -> bool:
    d = p[-1] - p[0]
    ln = np.linalg.norm(d)
    if ln < 1e-14:
        return False
    rel = p[1:-1] - p[0]
    off = rel - np.outer(rel @ d / (ln * ln), d)
    return bool(np.all(np.linalg.norm(off, axis=1) <= _LINE_EPS))


def _l1(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).sum())


def _cut_to_line(p: np.ndarray, step: float) -> list[np.ndarray]:
    """Polygons from p to a straight line, kept when they moved visibly (>= 10 step per point)."""
    keep_dist = step * len(p) * 10.0
    seq = [p]
    cur = p
    for _ in range(_MAX_CUT_STEPS):
        cur = _corner_cut(cur, step)
        if _is_line(cur):
            seq.append(cur)
            return seq
        if _l1(cur, seq[-1]) >= keep_dist:
            seq.append(cur)
    raise FreeformError(f"the corner cutting did not flatten a curve in {_MAX_CUT_STEPS} steps; "
                        "use a larger step", 3)


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # row vectors: p @ R


def _bbox_ratio(line: np.ndarray, orig: np.ndarray) -> float:
    """Size of the original over the line's, along the line's longer bounding-box side."""
    ext_l = line.max(axis=0) - line.min(axis=0)
    ext_o = orig.max(axis=0) - orig.min(axis=0)
    ax = 0 if ext_l[0] > ext_l[1] else 1
    return float(ext_o[ax] / ext_l[ax]) if ext_l[ax] > 1e-14 else 1.0


def _tangents_agree(kn: np.ndarray, k: int, a: np.ndarray, b: np.ndarray, ts: np.ndarray) -> bool:
    da = nb.raw_derivatives(kn, k, a, ts, 1)[1]
    db = nb.raw_derivatives(kn, k, b, ts, 1)[1]
    return bool(np.all(np.einsum("ij,ij->i", da, db) > 0.0))


def cmorph_corner_cut(c1: Curve, c2: Curve, step: float, keep_length: bool,
                      filter_tangents: bool) -> list[Curve]:
    """IRIT's corner-cutting morph of two curves: a list of curves from c1 to c2.

    Both control polygons are cut to lines (``step`` is the cutting weight and the
    visible motion between kept curves); the two sequences are turned, scaled (to a
    common length, or by bounding box when not ``keep_length``) and moved to meet.
    ``filter_tangents`` drops the near-line middle curves while the tangents of both
    sides already agree.  The neighbours are then evened out to between step and
    twice step (L1 distance per control point).
    """
    if not (0.0 < step <= 0.5) or not math.isfinite(step):
        raise FreeformError("the step (argument 4) must be in (0, 0.5] for methods 1 to 4", 3)
    a, b = make_compatible([c1, c2])
    if ptype_rational(a.ptype):
        raise FreeformError("methods 1 to 4 take non-rational (E2 or E3) curves", 0)
    dim = ptype_dim(a.ptype)
    if dim not in (2, 3):
        raise FreeformError(f"methods 1 to 4 take E2 or E3 curves, not {a.ptype}", 0)
    if a.n < 3:
        raise FreeformError("the curves need at least three control points to morph by corner "
                            "cutting", 0)
    polys = []
    for i, c in enumerate((a, b)):
        p = nb.pad3(c.ctlpts.astype(float))
        if np.any(np.linalg.norm(np.diff(p, axis=0), axis=1) < 1e-14):
            raise FreeformError("a curve has two equal consecutive control points; corner "
                                "cutting needs distinct ones", i)
        if np.linalg.norm(p[-1] - p[0]) < _LINE_EPS:
            p = p.copy()
            p[0, 1] -= 10 * _LINE_EPS  # a closed polygon would shrink to a point: open it
        polys.append(p)
    seqs = [_cut_to_line(p, step) for p in polys]
    lines = [s[-1] for s in seqs]
    dirs = [ln[-1] - ln[0] for ln in lines]
    lens = [float(np.linalg.norm(d)) for d in dirs]
    mid = math.sqrt(lens[0] * lens[1])
    if not keep_length:
        mid *= math.sqrt(_bbox_ratio(lines[0], polys[0]) * _bbox_ratio(lines[1], polys[1]))
    scales = [mid / lens[0], mid / lens[1]]
    u1, u2 = dirs[0] / lens[0], dirs[1] / lens[1]
    angle = math.atan2(float(np.cross(u1, u2)[2]), float(u1 @ u2))
    cents = [polys[0].mean(axis=0), polys[1].mean(axis=0)]
    shift = cents[1] - cents[0]
    moved = []
    for side, seq in enumerate(seqs):
        sign = 1.0 if side == 0 else -1.0
        n = len(seq)
        out = []
        for j, p in enumerate(seq):
            t = j / (n - 1)  # 0 at the original curve, 1 at its line: the two lines then meet
            c = p.mean(axis=0)
            q = ((p - c) @ _rot_z(sign * angle * t / 2)) * (1.0 + (scales[side] - 1.0) * t)
            out.append(q + cents[side] + sign * shift * t / 2)
        moved.append(out)
    s1, s2 = moved[0], moved[1][::-1]  # s1: c1 -> line, s2: line -> c2
    if filter_tangents:
        ts = np.linspace(*nb.domain(a.knots, a.order, a.n), 64) if a.knots is not None \
            else np.linspace(0.0, 1.0, 64)
        kn = a.knots if a.knots is not None else nb.bezier_knots(a.order)
        while len(s1) > 1 and len(s2) > 1 and \
                _tangents_agree(kn, a.order, s1[-2], s2[1], ts):
            s1, s2 = s1[:-1], s2[1:]
    seq = s1 + s2
    # even out the motion: drop curves closer than step per point, split the far ones
    lim = step * a.n
    i = 0
    while i < len(seq) - 1:
        d = _l1(seq[i], seq[i + 1])
        if d < lim and i + 2 < len(seq):
            del seq[i + 1]
        elif d > 2.0 * lim:
            seq.insert(i + 1, 0.5 * (seq[i] + seq[i + 1]))
            if len(seq) > _MAX_MORPH_CURVES:
                raise FreeformError(f"the morph would have more than {_MAX_MORPH_CURVES} curves; "
                                    "use a larger step", 3)
        else:
            i += 1
    curves = []
    for p in seq:
        c = a.copy()
        c.ctlpts = p[:, :dim].copy()
        curves.append(c)
    return curves


def _xy_normals(tan: np.ndarray) -> np.ndarray:
    """Unit normals in the XY plane, the tangent turned clockwise by 90 degrees."""
    t = nb.pad3(tan)
    n = np.stack([t[:, 1], -t[:, 0], np.zeros(len(t))], axis=1)
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    if np.any(ln < 1e-14):
        raise FreeformError("the curve's tangent has no XY component somewhere (offset is "
                            "measured in the XY plane)", 0)
    return n / ln


def _fit_offset_piece(crv: Curve, d: float, tol: float) -> Curve:
    """Fit C + d N by collocation, refining spans whose error exceeds tol."""
    k = crv.order
    kn = crv.knots
    assert kn is not None  # the pieces of offset_curve are B-splines
    ko = 2 if k == 2 else max(k, 4)       # lines offset to lines; curves get cubics or more
    space = nb.raise_knots(kn, k, ko)

    def target(t: np.ndarray) -> np.ndarray:
        c, dc = nb.curve_derivs(crv, t, 1)
        return nb.pad3(c) + d * _xy_normals(dc)

    for _ in range(14):
        n = space.shape[0] - ko
        q = nb.collocate(space, ko, n, target)
        brk = np.unique(space)
        # check between the collocation sites: at quarter points of every span
        f = np.array([0.25, 0.5, 0.75])
        probe = (brk[:-1, None] + np.diff(brk)[:, None] * f[None, :]).reshape(-1)
        err = np.linalg.norm(nb.eval_raw(space, ko, q, probe) - target(probe), axis=1)
        bad = err.reshape(-1, 3).max(axis=1) > tol
        if not np.any(bad) or ko == 2 or brk.shape[0] > 4096:
            break
        mids = 0.5 * (brk[:-1] + brk[1:])[bad]
        space = np.sort(np.concatenate([space, mids]))
    return Curve(ko, "E3", q, space)


def _check_offset_args(d: float, tol: float) -> None:
    if not math.isfinite(d):
        raise FreeformError("the offset distance must be a finite number", 1)
    if not (tol > 0 and math.isfinite(tol)):
        raise FreeformError("the tolerance must be a positive number", 2)


def offset_curve(crv: Curve, d: float, tol: float) -> Curve:
    """An approximate offset by distance d in the XY plane, within about tol.

    Positive distances go to the right of the direction of travel (outward for
    a counter-clockwise closed curve).  At corners (C0 knots) the pieces'
    offsets are joined by straight bridges.
    """
    _check_offset_args(d, tol)
    b = to_bspline_any(crv)
    assert b.knots is not None
    pieces: list[Curve] = []

    def one(kn: np.ndarray, k: int, p: np.ndarray) -> tuple[np.ndarray, int, np.ndarray]:
        pieces.append(_fit_offset_piece(Curve(k, b.ptype, p, kn), d, tol))
        return kn, k, p

    nb.piecewise(b.knots, b.order, b.ctlpts, max(1, b.order - 1), 0, one)
    out = pieces[0]
    for p in pieces[1:]:
        out = join(out, p)
    return out


def offset_surface(srf: Surface, d: float, tol: float) -> Surface:
    """An approximate offset S + d n (n the unit normal) fitted within about tol."""
    from .tessellate import surface_normals
    _check_offset_args(d, tol)
    b = to_bspline_any(srf)
    (ku, kv), tu, tv, _ = nb.surface_arrays(b)
    ko_u, ko_v = max(ku, 4), max(kv, 4)
    su, sv = nb.raise_knots(tu, ku, ko_u), nb.raise_knots(tv, kv, ko_v)

    def target(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        uu, vv = np.meshgrid(u, v)
        uu, vv = uu.reshape(-1), vv.reshape(-1)
        p = nb.pad3(nb.surface_eval(b, uu, vv)) + d * surface_normals(b, uu, vv)
        return p.reshape(len(v), len(u), 3)

    for _ in range(8):
        nu, nv = su.shape[0] - ko_u, sv.shape[0] - ko_v
        gu = np.clip(nb.greville(su, ko_u, nu), su[ko_u - 1], su[nu])
        gv = np.clip(nb.greville(sv, ko_v, nv), sv[ko_v - 1], sv[nv])
        vals = target(gu, gv)
        Bu, Bv = nb.basis_matrix(su, ko_u, nu, gu), nb.basis_matrix(sv, ko_v, nv, gv)
        q = np.linalg.solve(Bv, vals.reshape(nv, -1)).reshape(nv, nu, 3)
        q = np.moveaxis(np.linalg.solve(Bu, np.moveaxis(q, 1, 0).reshape(nu, -1)).reshape(nu, nv, 3), 0, 1)
        fit = Surface((ko_u, ko_v), "E3", q, su, sv)
        bu, bv = np.unique(su), np.unique(sv)
        pu = 0.5 * (bu[:-1] + bu[1:])
        pv = 0.5 * (bv[:-1] + bv[1:])
        err = np.linalg.norm(nb.surface_grid(fit, pu, pv) - target(pu, pv), axis=2)   # (len(pv), len(pu))
        bad_u, bad_v = err.max(axis=0) > tol, err.max(axis=1) > tol
        if not (np.any(bad_u) or np.any(bad_v)) or bu.shape[0] * bv.shape[0] > 65536:
            break
        su = np.sort(np.concatenate([su, pu[bad_u]]))
        sv = np.sort(np.concatenate([sv, pv[bad_v]]))
    return fit


def _span_count(kn: np.ndarray, k: int, n: int) -> int:
    t0, t1 = nb.domain(kn, k, n)
    inner = np.unique(kn[(kn > t0) & (kn < t1)])
    return len(inner) + 1


def smerge(s1: Surface, s2: Surface, direction: str, same_edge: bool) -> Surface:
    """One surface made of ``s1`` followed by ``s2`` along ``direction`` ('u' or 'v').

    The last column (u) or row (v) of s1's mesh meets the first of s2's.  With
    ``same_edge`` the two are taken to be one edge and kept once (s1's copy);
    otherwise both are kept and a ruled strip joins them.  Point types are made
    common and orders along both directions equal (degree raising), then the
    knot vectors along the merge direction are joined: s1 keeps its parameters,
    s2's domain is moved to start where s1's ends (after the strip, whose length
    is a mean knot span of the two, when the edges differ).  Along the shared
    edge the two must have the same number of control points and the same knots
    up to an affine change of parameter; the result takes s1's.
    """
    pt = common_ptype([s1.ptype, s2.ptype])
    a, b = to_bspline_srf(with_ptype(s1, pt)), to_bspline_srf(with_ptype(s2, pt))
    for d in (DIR_U, DIR_V):
        i = 0 if d == DIR_U else 1
        k = max(a.orders[i], b.orders[i])
        if a.orders[i] < k:
            a = sraise(a, d, k)
        if b.orders[i] < k:
            b = sraise(b, d, k)
    a, b = to_bspline_any(a), to_bspline_any(b)
    mi = 0 if direction == DIR_U else 1          # index into orders of the merge direction
    ax = _srf_axis(direction)                    # mesh axis along the merge direction
    eax = 1 - ax                                 # mesh axis along the shared edge
    k, ke = a.orders[mi], a.orders[1 - mi]
    edge_name, merge_name = ("v", "u") if direction == DIR_U else ("u", "v")
    if k < 2:
        raise FreeformError(f"the order along {merge_name} must be at least 2 to merge", 2)
    ne1, ne2 = a.ctlpts.shape[eax], b.ctlpts.shape[eax]
    if ne1 != ne2:
        raise FreeformError(
            f"the surfaces do not fit along the shared edge: srf1 has {ne1} control points "
            f"along {edge_name}, srf2 has {ne2} (after making their orders equal)", 1)
    ek1 = a.knots_v if direction == DIR_U else a.knots_u
    ek2 = b.knots_v if direction == DIR_U else b.knots_u
    assert ek1 is not None and ek2 is not None  # to_bspline_any gives both knot vectors
    n1e = nb.reparam_knots(ek1, ke, ne1, 0.0, 1.0)
    n2e = nb.reparam_knots(ek2, ke, ne2, 0.0, 1.0)
    if not np.allclose(n1e, n2e, atol=1e-9, rtol=0):
        raise FreeformError(
            f"the knot vectors along the shared edge ({edge_name}) differ; make them equal "
            "first (e.g. with ffcompat or srefine)", 1)
    m1 = a.knots_u if direction == DIR_U else a.knots_v
    m2 = b.knots_u if direction == DIR_U else b.knots_v
    assert m1 is not None and m2 is not None
    p1 = np.moveaxis(a.ctlpts, ax, 0)
    p2 = np.moveaxis(b.ctlpts, ax, 0)
    n1, n2 = p1.shape[0], p2.shape[0]
    a0, a1 = nb.domain(m1, k, n1)
    b0, b1 = nb.domain(m2, k, n2)
    if same_edge:
        m2s = m2 + (a1 - b0)
        knots = np.concatenate([m1[:-1], m2s[k:]])
        pts = np.concatenate([p1, p2[1:]], axis=0)
    else:
        gap = 0.5 * ((a1 - a0) / _span_count(m1, k, n1) + (b1 - b0) / _span_count(m2, k, n2))
        m2s = m2 + (a1 + gap - b0)
        knots = np.concatenate([m1[:-1], m2s[1:]])
        # the strip: a line in homogeneous space, degree-raised to order k
        s = (np.arange(1, k - 1) / (k - 1)).reshape((-1,) + (1,) * (p1.ndim - 1))
        strip = (1.0 - s) * p1[-1:] + s * p2[:1]
        pts = np.concatenate([p1, strip, p2], axis=0)
    pts = np.moveaxis(pts, 0, ax)
    try:
        nb.validate_knots(knots, pts.shape[ax], k)
    except nb.NurbsError as e:  # pragma: no cover - the construction keeps them valid
        raise FreeformError(str(e), 0) from None
    if direction == DIR_U:
        return Surface(a.orders, pt, pts, knots, ek1)
    return Surface(a.orders, pt, pts, ek1, knots)


def ffcompat(a: Curve | Surface, b: Curve | Surface) -> tuple[Curve | Surface, Curve | Surface]:
    """Two curves (or two surfaces) made compatible: same point type, orders and knots."""
    if isinstance(a, Curve) and isinstance(b, Curve):
        x, y = make_compatible([a, b])
        return x, y
    if isinstance(a, Surface) and isinstance(b, Surface):
        pt = common_ptype([a.ptype, b.ptype])
        s1, s2 = to_bspline_any(with_ptype(a, pt)), to_bspline_any(with_ptype(b, pt))
        for direction in (DIR_U, DIR_V):
            i = 0 if direction == DIR_U else 1
            k = max(s1.orders[i], s2.orders[i])
            s1, s2 = sraise(s1, direction, k), sraise(s2, direction, k)
            s1, s2 = sreparam(s1, direction, 0.0, 1.0), sreparam(s2, direction, 0.0, 1.0)
            kn1 = s1.knots_u if i == 0 else s1.knots_v
            kn2 = s2.knots_u if i == 0 else s2.knots_v
            assert kn1 is not None and kn2 is not None  # sreparam gives both knot vectors
            k1, k2 = np.round(kn1, 12), np.round(kn2, 12)
            s1 = srefine(s1, direction, False, _missing_knots(k1, k2, k)) if len(_missing_knots(k1, k2, k)) else s1
            s2 = srefine(s2, direction, False, _missing_knots(k2, k1, k)) if len(_missing_knots(k2, k1, k)) else s2
        return s1, s2
    raise FreeformError("expects two curves or two surfaces", 1)


def _missing_knots(have: np.ndarray, want: np.ndarray, k: int) -> np.ndarray:
    """Interior knots of ``want`` (with multiplicity) that ``have`` lacks."""
    hv, hc = np.unique(have[k:-k], return_counts=True)
    wv, wc = np.unique(want[k:-k], return_counts=True)
    h = dict(zip(hv.tolist(), hc.tolist()))
    return np.array([v for v, c in zip(wv.tolist(), wc.tolist()) for _ in range(c - h.get(v, 0))])


def cinterp(points: np.ndarray, order: int, size: int, param: str) -> Curve:
    """A B-spline of ``size`` control points through (size = number of points) or
    fitted by least squares to (size < number of points) the points.

    Parameters come from the point spacing (uniform, chord length or
    centripetal); interior knots average the parameters (de Boor) when
    interpolating, and are spread evenly over them when fitting.
    """
    pts = np.asarray(points, dtype=np.float64)
    m = pts.shape[0]
    if order < 2:
        raise FreeformError("the order must be at least 2", 1)
    check_order(order, 1)
    if size < order:
        raise FreeformError(f"the number of control points {size} is below the order {order}", 2)
    if size > m:
        raise FreeformError(f"cannot have more control points ({size}) than points ({m})", 2)
    t = nb.chord_params(pts, param)
    if np.any(np.diff(t) <= 0):
        raise FreeformError("consecutive points coincide", 0)
    if size == m:
        inner = np.array([t[j:j + order - 1].mean() for j in range(1, m - order + 1)])
    else:
        # knots at evenly spaced quantiles of the parameters (each span holds points)
        inner = np.interp(np.linspace(0, m - 1, size - order + 2)[1:-1], np.arange(m), t)
    kn = np.concatenate([np.zeros(order), inner, np.ones(order)])
    B = nb.basis_matrix(kn, order, size, t)
    q = np.linalg.lstsq(B, pts, rcond=None)[0]
    return Curve(order, make_ptype(pts.shape[1], False), q, kn)
