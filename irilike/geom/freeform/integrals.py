"""Volume and moments under a surface (IRIT's SVOLUME and SMOMENTS, evaluated).

Both are surface integrals by the divergence theorem, so a closed surface gives the
volume (moment) it bounds.  They are summed by Gauss-Legendre quadrature over each
knot span: exact for polynomial surfaces (the integrand is a polynomial in each span),
to rounding for rational ones with the many points used there.
"""
from __future__ import annotations

import math

import numpy as np

from ...model.geom import Surface
from ...model.values import ptype_rational
from .. import nurbs as nb

_RATIONAL_POINTS = 24


def _spans(knots: np.ndarray, t0: float, t1: float) -> np.ndarray:
    k = np.unique(knots[(knots >= t0) & (knots <= t1)])
    return np.unique(np.concatenate([[t0], k, [t1]]))


def _nodes(breaks: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    a, b = breaks[:-1, None], breaks[1:, None]
    return ((a + b) / 2 + (b - a) / 2 * x).ravel(), ((b - a) / 2 * w).ravel()


def _grid(srf: Surface, degree: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(S, S_u, S_v) as (N, 3) arrays at the quadrature nodes, and their weights."""
    u0, u1, v0, v1 = nb.surface_domain(srf)
    (ku, kv), tu, tv, _ = nb.surface_arrays(srf)
    n = math.ceil((degree * (max(ku, kv) - 1) + 2) / 2) + 1
    if ptype_rational(srf.ptype):
        n = max(n, _RATIONAL_POINTS)
    us, wu = _nodes(_spans(tu, u0, u1), n)
    vs, wv = _nodes(_spans(tv, v0, v1), n)
    uu, vv = np.meshgrid(us, vs)
    s, su, sv = nb.surface_partials(srf, uu.ravel(), vv.ravel())
    w = np.outer(wv, wu).ravel()
    s3, su3, sv3 = (nb.pad3(np.asarray(a)) for a in (s, su, sv))
    return s3, su3, sv3, w


def volume(srf: Surface, method: int) -> float:
    """IRIT's volume integral of a surface: method 1 between it and the XY plane, 2 between
    it and the origin (the same number for a closed surface). The sign is IRIT's: a
    surface whose u x v normal points outwards gives a negative volume."""
    s, su, sv, w = _grid(srf, 3)
    n = np.cross(su, sv)
    if method == 1:
        f = s[:, 2] * n[:, 2]
    else:
        f = np.einsum("ij,ij->i", s, n) / 3.0
    return float(-(f @ w))


def moment(srf: Surface, order: int, a1: int, a2: int) -> float:
    """IRIT's first (order 1, of axis a1) or second (order 2, of axes a1 and a2) moment
    of the volume between the surface and the XY plane (axes 0, 1, 2 for X, Y, Z),
    signed as ``volume``."""
    s, su, sv, w = _grid(srf, 5)
    nz = np.cross(su, sv)[:, 2]
    z = s[:, 2]
    axes = [a1] if order == 1 else [a1, a2]
    # the integral over z from 0 to the surface of the product of the coordinates
    k = sum(1 for a in axes if a == 2)
    f = np.ones_like(z)
    for a in axes:
        if a != 2:
            f = f * s[:, a]
    f = f * z ** (k + 1) / (k + 1)
    return float(-((f * nz) @ w))
