"""Bisector surfaces in space: of a surface and a point, of two curves, and of a
curve and a point.

Each bisector is a rational function of the inputs' parameters whose numerator
and denominator are polynomials on every knot span (products of the inputs'
coordinates, weights and derivatives).  Rather than multiplying splines
symbolically, the homogeneous bisector (w, w x, w y, w z) is evaluated in closed
form on Chebyshev-Lobatto points of each span and interpolated there by a
Bezier patch of a degree at least the polynomial's: that is exact (to rounding).
The patches join into one B-spline with full-multiplicity knots at the inputs'
breaks (a single patch of Bezier inputs is a Bezier surface), the result
parametrized as the inputs are.  Where the denominator vanishes the bisector runs
to infinity, as it does in IRIT.

Formulas (C, S the inputs, P the point, primes derivatives):
  surface-point  B = S - N |S - P|^2 / (2 N . (S - P)),  N = S_u x S_v;
  curve-curve    B solves (B - C1) . C1' = 0, (B - C2) . C2' = 0, |B - C1| = |B - C2|;
  curve-point    B = M(s) + (v - 1/2) D(s) with D = C' x (P - C) and M the point of
                 the line {(B - C) . C' = 0, |B - C| = |B - P|} nearest C; v runs
                 over [0, 1] (IRIT's parametrization, checked against IRIT; for
                 rational curves see cbisector3d_point).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from ..model.geom import Curve, Surface
from ..model.values import ptype_dim, ptype_rational
from . import nurbs as nb
from .freeform import FreeformError


# ------------------------------------------------------------ exact fitting
def _nodes(deg: int) -> np.ndarray:
    """deg + 1 Chebyshev-Lobatto points of [0, 1] (well-conditioned Bernstein interpolation)."""
    if deg == 0:
        return np.array([0.5])
    return 0.5 - 0.5 * np.cos(np.pi * np.arange(deg + 1) / deg)


def _bernstein_inverse(deg: int) -> np.ndarray:
    B = nb.bezier_knots(deg + 1)
    return np.linalg.inv(nb.basis_matrix(B, deg + 1, deg + 1, _nodes(deg)))


def _breaks(knots: np.ndarray, order: int, n: int) -> np.ndarray:
    t0, t1 = nb.domain(knots, order, n)
    ks = np.unique(knots)
    return np.concatenate([[t0], ks[(ks > t0) & (ks < t1)], [t1]])


def _samples(breaks: np.ndarray, deg: int) -> np.ndarray:
    a, b = breaks[:-1, None], breaks[1:, None]
    return (a + (b - a) * _nodes(deg)[None, :]).reshape(-1)


def fit_patches(ubreaks: np.ndarray, vbreaks: np.ndarray, du: int, dv: int,
                fn: Callable[[np.ndarray, np.ndarray], np.ndarray], bezier: bool) -> Surface:
    """The P3 surface equal, on each span [u_i, u_i+1] x [v_j, v_j+1], to the polynomial
    homogeneous map ``fn(u, v) -> (len(v), len(u), 4)`` of degree (du, dv) or less."""
    u, v = _samples(ubreaks, du), _samples(vbreaks, dv)
    vals = fn(u, v)                                             # (Nv, Nu, 4)
    npu, npv = len(ubreaks) - 1, len(vbreaks) - 1
    vals = vals.reshape(npv, dv + 1, npu, du + 1, 4)
    pts = np.einsum("ij,pjqkw,lk->piqlw", _bernstein_inverse(dv), vals, _bernstein_inverse(du))
    pts = pts.reshape(npv * (dv + 1), npu * (du + 1), 4)
    # the homogeneous scale is free: make the weights of order one, mostly positive
    w = pts[..., 0]
    scale = np.max(np.abs(w)) if np.any(w) else np.max(np.abs(pts))
    if scale > 0:
        pts = pts / scale * (1.0 if np.sum(w) >= 0 else -1.0)
    ku, kv = du + 1, dv + 1
    if npu == 1 and npv == 1:
        return Surface((ku, kv), "P3", pts)
    tu = np.repeat(ubreaks, ku)
    tv = np.repeat(vbreaks, kv)
    return Surface((ku, kv), "P3", pts, tu, tv)


# ------------------------------------------------------------ homogeneous inputs
def _split(raw: np.ndarray, ptype: str) -> tuple[np.ndarray, np.ndarray]:
    """(w (...,), X (..., 3)) of raw control points or raw values (weight 1 if not rational)."""
    if ptype_rational(ptype):
        w, x = raw[..., 0], raw[..., 1:]
    else:
        w, x = np.ones(raw.shape[:-1]), raw
    return w, nb.pad3(x)


def _curve_hom(crv: Curve, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(w, X, w', X') of a curve at t, homogeneous (X = w C)."""
    k, kn, p = nb.curve_arrays(crv)
    a, da = nb.raw_derivatives(kn, k, p, t, 1)
    w, x = _split(a, crv.ptype)
    dw, dx = _split(da, crv.ptype)
    if not ptype_rational(crv.ptype):
        dw = np.zeros_like(dw)
    return w, x, dw, dx


def _curve_breaks(crv: Curve) -> np.ndarray:
    k, kn, p = nb.curve_arrays(crv)
    return _breaks(kn, k, p.shape[0])


def _check_curve(crv: Curve, arg: int) -> None:
    if crv.order < 2:
        raise FreeformError("a curve of order 1 (piecewise constant) has no bisector", arg)
    if ptype_dim(crv.ptype) > 3:
        raise FreeformError(f"expects a curve in the plane or in space, not of type {crv.ptype}", arg)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


# ------------------------------------------------------------ surface - point
def sbisector(srf: Surface, pt: np.ndarray) -> Surface:
    """The bisector surface of a surface and a point, over the surface's domain."""
    ku, kv = srf.orders
    if ku < 2 or kv < 2:
        raise FreeformError("the surface must be of order 2 or more in both directions", 0)
    if ptype_dim(srf.ptype) > 3:
        raise FreeformError(f"expects a surface in space, not of type {srf.ptype}", 0)
    rat = ptype_rational(srf.ptype)
    p, q = ku - 1, kv - 1
    du, dv = (6 * p - 2, 6 * q - 2) if rat else (4 * p - 1, 4 * q - 1)
    P = nb.pad3(np.asarray(pt, dtype=np.float64).reshape(1, -1))[0]

    def fn(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        w, x = _split(nb.surface_grid_raw(srf, u, v), srf.ptype)
        wu, xu = _split(nb.surface_grid_raw(srf, u, v, 1, 0), srf.ptype)
        wv, xv = _split(nb.surface_grid_raw(srf, u, v, 0, 1), srf.ptype)
        if not rat:
            wu, wv = np.zeros_like(wu), np.zeros_like(wv)
        tu = xu * w[..., None] - x * wu[..., None]      # w^2 S_u
        tv = xv * w[..., None] - x * wv[..., None]
        n = np.cross(tu, tv)
        e = x - w[..., None] * P                         # w (S - P)
        ne = _dot(n, e)
        num = 2 * ne[..., None] * x - n * _dot(e, e)[..., None]
        return np.concatenate([(2 * w * ne)[..., None], num], axis=-1)

    (_, _), tu_, tv_, pts = nb.surface_arrays(srf)
    ub = _breaks(tu_, ku, pts.shape[1])
    vb = _breaks(tv_, kv, pts.shape[0])
    return fit_patches(ub, vb, du, dv, fn, srf.is_bezier)


# ------------------------------------------------------------ curve - curve
def _curve_degree(crv: Curve, poly: int, rational: tuple[int, int]) -> int:
    p = crv.order - 1
    return rational[0] * p + rational[1] if ptype_rational(crv.ptype) else poly


def cbisector3d_curves(c1: Curve, c2: Curve) -> Surface:
    """The bisector surface of two curves in space: B(s, t) is equidistant from C1(s) and
    C2(t) and lies in both normal planes; s runs over C1's domain, t over C2's."""
    _check_curve(c1, 0)
    _check_curve(c2, 0)
    d1 = _curve_degree(c1, 3 * (c1.order - 1) - 1, (5, -2))
    d2 = _curve_degree(c2, 3 * (c2.order - 1) - 1, (5, -2))

    def fn(s: np.ndarray, t: np.ndarray) -> np.ndarray:
        w1, x1, dw1, dx1 = _curve_hom(c1, s)             # (Ns,), (Ns, 3)
        w2, x2, dw2, dx2 = _curve_hom(c2, t)             # (Nt,), (Nt, 3)
        t1 = dx1 * w1[:, None] - x1 * dw1[:, None]       # w1^2 C1'
        t2 = dx2 * w2[:, None] - x2 * dw2[:, None]
        a1 = (w1[:, None] * t1)[None, :, :]              # rows, broadcast to (Nt, Ns, 3)
        r1 = _dot(x1, t1)[None, :]
        a2 = (w2[:, None] * t2)[:, None, :]
        r2 = _dot(x2, t2)[:, None]
        W1, W2 = w1[None, :, None], w2[:, None, None]
        a3 = 2 * W1 * W2 * (x2[:, None, :] * W1 - x1[None, :, :] * W2)
        r3 = (_dot(x2, x2)[:, None] * (w1 ** 2)[None, :] - _dot(x1, x1)[None, :] * (w2 ** 2)[:, None])
        a1, a2 = np.broadcast_to(a1, a3.shape), np.broadcast_to(a2, a3.shape)
        c23, c31, c12 = np.cross(a2, a3), np.cross(a3, a1), np.cross(a1, a2)
        den = _dot(a1, c23)
        num = r1[..., None] * c23 + r2[..., None] * c31 + r3[..., None] * c12
        return np.concatenate([den[..., None], num], axis=-1)

    return fit_patches(_curve_breaks(c1), _curve_breaks(c2), d1, d2, fn,
                       c1.is_bezier and c2.is_bezier)


# ------------------------------------------------------------ curve - point
def cbisector3d_point(crv: Curve, pt: np.ndarray) -> Surface:
    """The bisector surface of a curve and a point in space: through each C(s) a line
    of the normal plane, its points equidistant from C(s) and the point.

    For a rational curve C = X / w the ruling is parametrized as IRIT's (seen in its
    results): D = w^3 C' x (P - C) and the line's middle M is where (B - X) . D = 0,
    the homogeneous X standing for C (the same lines, other stretches of them)."""
    _check_curve(crv, 0)
    p = crv.order - 1
    du = max(8 * p - 4, 10 * p - 6) if ptype_rational(crv.ptype) else max(5 * p - 2, 6 * p - 3)
    P = nb.pad3(np.asarray(pt, dtype=np.float64).reshape(1, -1))[0]

    def fn(s: np.ndarray, v: np.ndarray) -> np.ndarray:
        w, x, dw, dx = _curve_hom(crv, s)
        t = dx * w[:, None] - x * dw[:, None]           # w^2 C'
        e = w[:, None] * P - x                           # w (P - C)
        dh = np.cross(t, e)                              # w^3 C' x (P - C)
        # the three planes t . B = C . t, e . B = (|P|^2 - |C|^2) w / 2, dh . B = X . dh,
        # times w: Cramer's rule gives w |dh|^2 M
        r1 = _dot(x, t)
        r2 = 0.5 * ((w ** 2) * _dot(P, P) - _dot(x, x))
        r3 = w * _dot(x, dh)
        cram = (r1[:, None] * np.cross(e, dh) + r2[:, None] * np.cross(dh, t)
                + r3[:, None] * np.cross(t, e))
        d2 = _dot(dh, dh)
        # B = M + (v - 1/2) dh over the common denominator w |dh|^2
        num = cram[None] + (v[:, None, None] - 0.5) * ((w * d2)[:, None] * dh)[None]
        den = np.broadcast_to((w * d2)[None, :], num.shape[:2])
        return np.concatenate([den[..., None], num], axis=-1)

    return fit_patches(_curve_breaks(crv), np.array([0.0, 1.0]), du, 1, fn, crv.is_bezier)
