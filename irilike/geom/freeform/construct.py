"""Freeform constructors: Bezier and B-spline curves and surfaces from points,
circles and arcs, ruled, extruded, revolved and swept surfaces, surfaces from
curves, joins and interpolation."""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ...model.geom import Curve, Surface
from ...model.values import CtlPt, make_ptype, ptype_rational
from .. import nurbs as nb
from .base import SQ2, FreeformError, common_ptype, convert_points, ctlpts_array, make_knots, to_bspline, with_ptype
from .ops import check_order, craise, crefine, make_compatible


# ----------------------------------------------------------- constructors
def cbezier(points: Sequence[Any]) -> Curve:
    pt, arr = ctlpts_array(points, 0)
    if len(arr) < 1:  # one point is a constant curve of order 1, as in IRIT
        raise FreeformError("a Bezier curve needs at least one control point", 0)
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
    """A polynomial (cubic, E3) approximation of the circle: four cubic Bezier quarter arcs
    joined C1 as IRIT does (double knots, 10 control points: each joint, the midpoint
    of its two neighbours, is not stored)."""
    c = np.asarray(center, dtype=np.float64)
    kappa = 4.0 / 3.0 * (math.sqrt(2) - 1)
    pts = [np.array([1.0, 0.0, 0.0])]
    for q in range(4):
        a, b = q * math.pi / 2, (q + 1) * math.pi / 2
        p0 = np.array([math.cos(a), math.sin(a), 0.0])
        p3 = np.array([math.cos(b), math.sin(b), 0.0])
        t0 = np.array([-math.sin(a), math.cos(a), 0.0])
        t3 = np.array([-math.sin(b), math.cos(b), 0.0])
        pts.extend([p0 + kappa * t0, p3 - kappa * t3])
    pts.append(pts[0])
    arr = c + r * np.array(pts)
    kn = np.concatenate([np.zeros(4), np.repeat([1.0, 2.0, 3.0], 2), np.full(4, 4.0)])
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



# --------------------------------------------------------- compatibility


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
    bad = ln[:, 0] < 1e-14
    if bad.any():
        # A zero first derivative (two equal control points at an end, as IRIT's scripts
        # write): the curve still leaves in a direction, the second derivative's; failing
        # that, the tangent a hair further inside the domain.
        tan[bad] = nb.pad3(d[2])[bad]
        ln = np.linalg.norm(tan, axis=1, keepdims=True)
        bad = ln[:, 0] < 1e-14
        if bad.any():
            t0, t1 = nb.curve_domain(axis)
            h = 1e-6 * (t1 - t0)
            tb = t[bad]
            near = np.where(tb + h <= t1, tb + h, tb - h)
            tan[bad] = nb.pad3(nb.curve_derivs(axis, near, 1)[1])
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
