"""Sweep surfaces: a cross-section curve moved along an axis curve (sweepsrf,
swpsclsrf).

The construction follows IRIT's, as measured on its output (control points
compared one by one):

* one copy of the cross-section per axis control point, centred on that
  control point and oriented by the frame at its Greville parameter, so the
  surface has the axis's knots and number of control points in v;
* the frame's x axis N (the cross-section's x), its y axis B = T x N and its
  z axis the unit tangent T;
* with no frame given (OFF), N starts opposite to the principal normal at the
  axis start (or, on a straight start, perpendicular to T and the coordinate
  axis T has least of) and is carried along by projecting it onto each new
  normal plane, ten steps per gap between placements;
* a frame vector F (or a frame curve evaluated at the placement) is the
  binormal: N = F x T normalized;
* at an interior control point where the control polygon turns by an angle
  a, the cross-section's x is stretched by 1 / cos(a / 2), the mitre that
  keeps an offset of the control polygon at the right distance (it makes the
  sweep of a circle along a rational circle the exact torus).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...model.geom import Curve, Surface
from ...model.values import ptype_rational
from .. import nurbs as nb
from .base import FreeformError, common_ptype, to_bspline, with_ptype
from .ops import crefine

# steps of the normal's transport between two placements (IRIT's count)
_TRANSPORT_STEPS = 10
# where the start is degenerate (a zero tangent or a zero curvature there) the
# start frame is taken this fraction of the domain inside it, as IRIT does
_START_NUDGE = 1e-5


def _tangents(axis: Curve, t: np.ndarray) -> np.ndarray:
    """Unit tangents of the axis at t; a vanishing first derivative (a repeated end
    control point) falls back on the second one, then on a point a hair inside."""
    d = nb.curve_derivs(axis, t, 2)
    tan = nb.pad3(d[1]).copy()
    ln = np.linalg.norm(tan, axis=1)
    bad = ln < 1e-14
    if bad.any():
        tan[bad] = nb.pad3(d[2])[bad]
        ln = np.linalg.norm(tan, axis=1)
        bad = ln < 1e-14
        if bad.any():
            t0, t1 = nb.curve_domain(axis)
            h = 1e-6 * (t1 - t0)
            tb = t[bad]
            near = np.where(tb + h <= t1, tb + h, tb - h)
            tan[bad] = nb.pad3(nb.curve_derivs(axis, near, 1)[1])
            ln = np.linalg.norm(tan, axis=1)
            if np.any(ln < 1e-14):
                raise FreeformError("the axis curve has a zero tangent", 1)
    return tan / ln[:, None]


def _start_normal(axis: Curve, size: float) -> tuple[np.ndarray, np.ndarray]:
    """(T, N) at the axis start for a frame left OFF."""
    t0, t1 = nb.curve_domain(axis)
    for t in (t0, t0 + _START_NUDGE * (t1 - t0)):
        d = nb.curve_derivs(axis, np.array([t]), 2)
        d1, d2 = nb.pad3(d[1])[0], nb.pad3(d[2])[0]
        s = float(np.linalg.norm(d1))
        if s < 1e-14:
            continue
        tan = d1 / s
        perp = d2 - (d2 @ tan) * tan
        # curvature |perp| / s^2, compared with the axis's size
        if float(np.linalg.norm(perp)) * size > 1e-9 * s * s:
            return tan, -perp / np.linalg.norm(perp)
    tan = _tangents(axis, np.array([t0]))[0]
    # a straight start: perpendicular to T and to the coordinate axis T has least
    # of (the last such axis on a tie)
    a = np.abs(tan)
    k = 2 - int(np.argmin(a[::-1]))
    n = np.cross(tan, np.eye(3)[k])
    return tan, n / np.linalg.norm(n)


def _transported(axis: Curve, g: np.ndarray, T: np.ndarray, size: float) -> np.ndarray:
    """Frame-OFF normals at the placements g, each carried from the previous one.
    T[0] becomes the start frame's tangent (a degenerate start takes both a hair inside)."""
    t_start, n0 = _start_normal(axis, size)
    N = np.empty_like(T)
    N[0] = n0
    T[0] = t_start
    if len(g) == 1:
        return N
    steps = np.linspace(0.0, 1.0, _TRANSPORT_STEPS + 1)[1:]
    ts = (g[:-1, None] + (g[1:] - g[:-1])[:, None] * steps[None, :]).reshape(-1)
    tans = _tangents(axis, ts).tolist()
    n = [float(x) for x in n0]
    j = 0
    for i in range(1, len(g)):  # sequential by nature: each normal comes from the previous one
        for _ in range(_TRANSPORT_STEPS):
            tx, ty, tz = tans[j]
            j += 1
            dot = n[0] * tx + n[1] * ty + n[2] * tz
            m = [n[0] - dot * tx, n[1] - dot * ty, n[2] - dot * tz]
            ln = math.sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2])
            if ln > 1e-14:  # a normal swung onto the tangent in one step keeps its old value
                n = [m[0] / ln, m[1] / ln, m[2] / ln]
        N[i] = n
    return N


def _binormal_frame(ref: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Normals for a given binormal direction per placement: N = ref x T, normalized."""
    N = np.cross(ref, T)
    nl = np.linalg.norm(N, axis=1, keepdims=True)
    if np.any(nl < 1e-12):
        raise FreeformError("the frame direction is parallel to the axis tangent", 2)
    return N / nl


def _mitres(P: np.ndarray) -> np.ndarray:
    """1 / cos(a / 2) per control point, a the turn of the control polygon there."""
    out = np.ones(P.shape[0])
    if P.shape[0] < 3:
        return out
    a = P[1:-1] - P[:-2]
    b = P[2:] - P[1:-1]
    la, lb = np.linalg.norm(a, axis=1), np.linalg.norm(b, axis=1)
    ok = (la > 1e-14) & (lb > 1e-14)
    c = np.ones_like(la)
    c[ok] = np.einsum("ij,ij->i", a[ok], b[ok]) / (la[ok] * lb[ok])
    # a polygon folding back on itself has no finite mitre: leave it unstretched
    half = (1.0 + np.clip(c, -1.0, 1.0)) / 2.0
    out[1:-1] = np.where(half > 1e-12, 1.0 / np.sqrt(np.maximum(half, 1e-12)), 1.0)
    return out


def _place(cross: Curve, axis: Curve, frame: Any, scales: np.ndarray | None) -> Surface:
    """The sweep of ``cross`` along the B-spline ``axis`` (u along the cross-section)."""
    assert axis.knots is not None
    kx, n = axis.order, axis.n
    g = nb.greville(axis.knots, kx, n)
    rat_ax = ptype_rational(axis.ptype)
    P = nb.pad3(nb.euclidean_ctlpts(axis.ptype, axis.ctlpts))
    size = float(np.ptp(P, axis=0).max()) or 1.0
    T = _tangents(axis, g)
    if isinstance(frame, Curve):
        t0, t1 = nb.curve_domain(axis)
        f0, f1 = nb.curve_domain(frame)
        ref = nb.pad3(nb.curve_eval(frame, f0 + (g - t0) * (f1 - f0) / ((t1 - t0) or 1.0)))
        N = _binormal_frame(ref, T)
    elif frame is not None:
        try:
            ref = np.broadcast_to(np.asarray(frame, dtype=np.float64).reshape(-1)[:3], T.shape)
        except (TypeError, ValueError):
            raise FreeformError("the frame must be a vector or a curve", 2) from None
        N = _binormal_frame(ref, T)
    else:
        N = _transported(axis, g, T, size)
    B = np.cross(T, N)
    sx = _mitres(P)
    sy = np.ones(n)
    if scales is not None:
        sx, sy = sx * scales, sy * scales
    cs = with_ptype(cross, common_ptype([cross.ptype, "E3"]))
    rat_cs = ptype_rational(cs.ptype)
    off = 1 if rat_cs else 0
    cp = cs.ctlpts
    w = cp[:, 0] if rat_cs else np.ones(cp.shape[0])
    x, y, z = cp[:, off], cp[:, off + 1], cp[:, off + 2]
    # the weighted cross point (w x, w y, w z; w) placed: w centre + (w x) s N + (w y) B + (w z) T,
    # affine in the cross-section's coordinates, so exact across the cross-section
    placed = (w[None, :, None] * P[:, None, :]
              + (sx[:, None] * x[None, :])[..., None] * N[:, None, :]
              + (sy[:, None] * y[None, :])[..., None] * B[:, None, :]
              + (sy[:, None] * z[None, :])[..., None] * T[:, None, :])
    wt = np.broadcast_to(w[None, :], (n, cp.shape[0]))
    if rat_ax:
        wa = axis.ctlpts[:, 0]
        placed = placed * wa[:, None, None]
        wt = wt * wa[:, None]
    if rat_cs or rat_ax:
        pts = np.concatenate([wt[..., None], placed], axis=2)
        ptype = "P3"
    else:
        pts = placed
        ptype = "E3"
    tu = nb.bezier_knots(cs.order) if cs.knots is None else cs.knots
    return Surface((cs.order, kx), ptype, pts, tu, axis.knots, cs.periodic, False)


def _axis(axis: Curve) -> Curve:
    ax = to_bspline(with_ptype(axis, common_ptype([axis.ptype, "E3"])))
    assert ax.knots is not None
    return ax


def sweepsrf(cross: Curve, axis: Curve, frame: Any = None) -> Surface:
    """Sweep a cross-section along an axis curve (IRIT's placement, see the module).

    ``frame`` is None (a normal carried along the axis with the least turning), a
    vector (a fixed binormal: the cross-section's y stays nearest it) or a curve (the
    binormal at each axis parameter, its domain mapped onto the axis's).  The result
    is an approximation that improves as the axis is refined.
    """
    return _place(cross, _axis(axis), frame, None)


def refine_knots(axis: Curve, refine: int) -> np.ndarray:
    """The knots swpsclsrf inserts: each knot span of the domain (empty ones too)
    cut into ``refine`` equal parts, every cut but the domain's end."""
    ax = _axis(axis)
    assert ax.knots is not None
    k = ax.order
    dom = ax.knots[k - 1:ax.n + 1]
    if refine <= 0 or len(dom) < 2:
        return np.zeros(0)
    f = np.arange(1, refine + 1) / refine
    cuts = (dom[:-1, None] + (dom[1:] - dom[:-1])[:, None] * f[None, :]).reshape(-1)
    return cuts[:-1]


def swpsclsrf(cross: Curve, axis: Curve, scale: float | Curve, frame: Any = None,
              refine: int = 0) -> Surface:
    """Sweep like :func:`sweepsrf`, the cross-section scaled along the axis.

    ``scale`` is a number or a curve whose domain is mapped onto the axis's: its
    first coordinate for a scalar curve, its second (Y) for a curve of two or more
    coordinates, read at each placement's Greville parameter.  ``refine`` cuts every
    knot span of the axis into that many equal parts first (:func:`refine_knots`),
    so a varying scale is followed more closely.
    """
    if not isinstance(scale, Curve) and not np.isfinite(scale):
        raise FreeformError("the scale is not a finite number", 2)
    ax = _axis(axis)
    ins = refine_knots(ax, int(refine))
    if len(ins):
        ax = crefine(ax, False, ins)
    assert ax.knots is not None
    g = nb.greville(ax.knots, ax.order, ax.n)
    if isinstance(scale, Curve):
        a0, a1 = nb.curve_domain(ax)
        f0, f1 = nb.curve_domain(scale)
        t = f0 + (g - a0) * (f1 - f0) / ((a1 - a0) or 1.0)
        sv = nb.curve_eval(scale, np.clip(t, f0, f1))
        # a scalar curve gives the scale; an E2 curve is (parameter, scale), IRIT's
        # common form for profiles of the scale along the axis
        sv = np.asarray(sv, dtype=np.float64).reshape(len(g), -1)
        sv = sv[:, 1] if sv.shape[1] >= 2 else sv[:, 0]
    else:
        sv = np.full(len(g), float(scale))
    return _place(cross, ax, frame, sv)
