"""Adaptive isocurves (IRIT's adapiso): isocurves in one direction, dense enough
that neighbours are never farther apart than a tolerance, so they cover the
surface to within it."""
from __future__ import annotations

import math

import numpy as np

from ...model.geom import Curve, Surface
from .. import nurbs as nb
from .base import DIR_U, FreeformError, to_bspline_any
from .ops import cregion, isocurve

_ACROSS = 65          # samples along each isocurve to measure neighbour distances
_MAX_DEPTH = 16       # halvings of the parameter range (2^16 + 1 isocurves at most)


def _iso_points(srf: Surface, direction: str, t: float, across: np.ndarray) -> np.ndarray:
    if direction == DIR_U:
        return nb.pad3(nb.surface_grid(srf, [t], across))[:, 0]
    return nb.pad3(nb.surface_grid(srf, across, [t]))[0]


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) sample indices of each run of True, widened by one sample each way."""
    d = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
    n = len(mask)
    return [(max(0, int(a) - 1), min(n - 1, int(b) + 1)) for a, b in zip(starts, ends)]


def adaptive_isocurves(srf: Surface, direction: str, eps: float, full: bool = True) -> list[Curve]:
    """Isocurves of constant u (direction 'u') or v, from one end of the domain to the
    other: a gap between neighbours is halved while the two are more than eps apart
    somewhere (points of equal parameter compared).  IRIT 11 takes the same
    isocurves on its own adap_iso example.  Without ``full`` an inserted isocurve only
    spans the stretches (between samples) where its neighbours were too far apart, and
    the halving goes on within those stretches only."""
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
    n = len(across)
    pts = {t0: _iso_points(srf, direction, t0, across), t1: _iso_points(srf, direction, t1, across)}
    found: list[tuple[float, int, int]] = [(t0, 0, n - 1)]
    stack = [(t0, t1, 0, 0, n - 1)]
    while stack:   # one vectorized evaluation per isocurve
        a, b, depth, i0, i1 = stack.pop()
        gap = np.linalg.norm(pts[a][i0:i1 + 1] - pts[b][i0:i1 + 1], axis=1) > eps
        if depth < _MAX_DEPTH and gap.any():
            m = 0.5 * (a + b)
            if m not in pts:
                pts[m] = _iso_points(srf, direction, m, across)
            runs = [(i0, i1)] if full else [(i0 + r0, i0 + r1) for r0, r1 in _runs(gap)]
            for r0, r1 in reversed(runs):
                found.append((m, r0, r1))
                stack.append((m, b, depth + 1, r0, r1))
                stack.append((a, m, depth + 1, r0, r1))
    found.append((t1, 0, n - 1))
    found.sort()
    out = []
    for t, r0, r1 in found:
        c = to_bspline_any(isocurve(srf, direction, t))   # B-splines, as IRIT's
        if r0 > 0 or r1 < n - 1:
            c = cregion(c, float(across[r0]), float(across[r1]))
        out.append(c)
    return out
