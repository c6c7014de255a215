"""Adaptive isocurves (IRIT's adapiso): isocurves in one direction, dense enough
that neighbours are never farther apart than a tolerance, so they cover the
surface to within it."""
from __future__ import annotations

import math

import numpy as np

from ...model.geom import Curve, Surface
from .. import nurbs as nb
from .base import DIR_U, FreeformError
from .ops import isocurve

_ACROSS = 65          # samples along each isocurve to measure neighbour distances
_MAX_DEPTH = 16       # halvings of the parameter range (2^16 + 1 isocurves at most)


def _iso_points(srf: Surface, direction: str, t: float, across: np.ndarray) -> np.ndarray:
    if direction == DIR_U:
        return nb.pad3(nb.surface_grid(srf, [t], across))[:, 0]
    return nb.pad3(nb.surface_grid(srf, across, [t]))[0]


def adaptive_isocurves(srf: Surface, direction: str, eps: float) -> list[Curve]:
    """Isocurves of constant u (direction 'u') or v, from one end of the domain to the
    other: a gap between neighbours is halved while the two are more than eps apart
    somewhere (points of equal parameter compared).  IRIT 11 takes the same
    isocurves on its own adap_iso example."""
    if not (eps > 0 and math.isfinite(eps)):
        raise FreeformError("the tolerance must be a positive number", 3)
    u0, u1, v0, v1 = nb.surface_domain(srf)
    t0, t1 = (u0, u1) if direction == DIR_U else (v0, v1)
    lo, hi = (v0, v1) if direction == DIR_U else (u0, u1)
    # measure at the knots of the other direction too, so narrow spans are seen
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    kn = tv if direction == DIR_U else tu
    across = np.unique(np.concatenate([np.linspace(lo, hi, _ACROSS),
                                       kn[(kn > lo) & (kn < hi)]]))
    pts = {t0: _iso_points(srf, direction, t0, across), t1: _iso_points(srf, direction, t1, across)}
    params = [t0]
    stack = [(t0, t1, 0)]
    while stack:   # one vectorized evaluation per isocurve
        a, b, depth = stack.pop()
        if depth < _MAX_DEPTH and np.linalg.norm(pts[a] - pts[b], axis=1).max() > eps:
            m = 0.5 * (a + b)
            pts[m] = _iso_points(srf, direction, m, across)
            stack.append((m, b, depth + 1))
            stack.append((a, m, depth + 1))
        else:
            params.append(b)
    return [isocurve(srf, direction, t) for t in params]
