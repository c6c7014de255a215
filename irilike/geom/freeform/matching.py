"""Curve matching (IRIT's ffmatch): a reparametrisation of one curve so that
equal parameters of two curves correspond well under a chosen norm.

Both curves are sampled uniformly in their parameters; a dynamic program over
the grid of sample pairs finds the monotone correspondence of least cost
(steps right, up or diagonal, the diagonal weighted by sqrt 2 so that ties go
straight); a B-spline s(t) is fitted to that correspondence by least squares,
kept monotone, and the second curve is composed with it.
"""
from __future__ import annotations

import math

import numpy as np

from ...model.geom import Curve
from .. import nurbs as nb
from .base import FreeformError
from .compose import compose_curves

# The norms (IRIT's numbering): 1 short rulings (ruled surfaces), 2 agreeing tangents
# (morphing), 3 the largest distance (walking the dog), 4 bisector feet.
NORM_RULED, NORM_MORPH, NORM_DISTANCE, NORM_BISECTOR = 1, 2, 3, 4
_MAX_SAMPLES = 2000


def _unit(v: np.ndarray) -> np.ndarray:
    ln = np.linalg.norm(v, axis=1, keepdims=True)
    return v / np.where(ln > 1e-300, ln, 1.0)


def _costs(p: np.ndarray, tp: np.ndarray, q: np.ndarray, tq: np.ndarray, norm: int) -> np.ndarray:
    """Cost of matching sample i of curve 1 with sample j of curve 2: (n1, n2)."""
    d = p[:, None, :] - q[None, :, :]
    dist = np.linalg.norm(d, axis=2)
    if norm in (NORM_RULED, NORM_DISTANCE):
        return dist
    if norm == NORM_MORPH:
        return 1.0 - np.einsum("ik,jk->ij", tp, tq)
    # bisector: the second tangent is the first mirrored in the chord's perpendicular
    # bisector (then the two normals meet at a point as far from both feet)
    dn = d / np.where(dist > 1e-300, dist, 1.0)[:, :, None]
    along = np.einsum("ijk,ik->ij", dn, tp)
    mirrored = tp[:, None, :] - 2.0 * along[:, :, None] * dn
    return np.linalg.norm(tq[None, :, :] - mirrored, axis=2)


def _best_path(cost: np.ndarray, bottleneck: bool) -> np.ndarray:
    """The monotone path (0, 0) -> (n1-1, n2-1) of least cost: (m, 2) index pairs.

    Swept by anti-diagonals (each depends on the two before it), so every step is one
    vector operation.  ``bottleneck`` minimises the largest cost on the path first and
    the sum second."""
    n1, n2 = cost.shape
    inf = np.inf
    tot = np.full((n1, n2), inf)
    top = np.full((n1, n2), inf)
    move = np.zeros((n1, n2), dtype=np.int8)   # 0 from (i-1, j), 1 from (i, j-1), 2 diagonal
    tot[0, 0], top[0, 0] = 0.0, cost[0, 0]
    w = (1.0, 1.0, math.sqrt(2.0))
    for k in range(1, n1 + n2 - 1):
        i = np.arange(max(0, k - n2 + 1), min(n1, k + 1))
        j = k - i
        c = cost[i, j]
        cand_t, cand_m = [], []
        for m, (di, dj) in enumerate(((1, 0), (0, 1), (1, 1))):
            pi, pj = i - di, j - dj
            ok = (pi >= 0) & (pj >= 0)
            t = np.full(len(i), inf)
            b = np.full(len(i), inf)
            t[ok] = tot[pi[ok], pj[ok]] + w[m] * c[ok]
            b[ok] = np.maximum(top[pi[ok], pj[ok]], c[ok])
            cand_t.append(t)
            cand_m.append(b)
        ts, bs = np.stack(cand_t), np.stack(cand_m)
        if bottleneck:
            # smallest maximum, then smallest sum among (nearly) equal maxima
            key = np.where(bs <= bs.min(axis=0) * (1 + 1e-12) + 1e-15, ts, inf)
            pick = np.argmin(key, axis=0)
        else:
            pick = np.argmin(ts, axis=0)
        col = np.arange(len(i))
        tot[i, j] = ts[pick, col]
        top[i, j] = bs[pick, col]
        move[i, j] = pick
    path = [(n1 - 1, n2 - 1)]
    i, j = n1 - 1, n2 - 1
    steps = ((1, 0), (0, 1), (1, 1))
    while i or j:   # one step per path point (at most n1 + n2): no per-sample hot loop
        di, dj = steps[int(move[i, j])]
        i, j = i - di, j - dj
        path.append((i, j))
    return np.array(path[::-1])


def _fit_reparam(t: np.ndarray, s: np.ndarray, n_ctl: int, order: int) -> tuple[np.ndarray, np.ndarray]:
    """A monotone B-spline s(t) on [0, 1] with s(0) = 0, s(1) = 1, least squares to (t, s)."""
    kn = nb.knots_open(n_ctl, order) / (n_ctl - order + 1)
    B = nb.basis_matrix(kn, order, n_ctl, t)
    # the ends are fixed: solve for the inner control values only
    rhs = s - B[:, -1]
    inner = B[:, 1:-1]
    if n_ctl > 2:
        sol, *_ = np.linalg.lstsq(inner, rhs, rcond=None)
        c = np.concatenate([[0.0], sol, [1.0]])
    else:
        c = np.array([0.0, 1.0])
    # a non-decreasing control polygon gives a non-decreasing function
    c = np.clip(np.maximum.accumulate(np.clip(c, 0.0, 1.0)), 0.0, 1.0)
    c[-1] = 1.0
    return kn, c


def compose(crv: Curve, kr: np.ndarray, order_r: int, r: np.ndarray) -> Curve:
    """crv(r(t)) for a scalar B-spline r (knots kr, order order_r, values r inside crv's
    domain), exactly: ``compose_curves`` of crv and r."""
    inner = Curve(order_r, "E1", np.asarray(r, dtype=np.float64).reshape(-1, 1), kr)
    return compose_curves(crv, inner)


def ffmatch(c1: Curve, c2: Curve, reduce: int, samples: int, order: int, norm: int) -> Curve:
    """c2 reparametrised (on c1's domain) to match c1 under the norm (1 to 4, sign ignored)."""
    if abs(norm) not in (1, 2, 3, 4):
        raise FreeformError(f"the norm must be 1, 2, 3 or 4 (or their negatives), got {norm}", 6)
    if not (2 <= samples <= _MAX_SAMPLES):
        raise FreeformError(f"samples must be between 2 and {_MAX_SAMPLES}, got {samples}", 3)
    if order < 2:
        raise FreeformError(f"the reparametrisation order must be at least 2, got {order}", 4)
    if not (order <= reduce <= samples):
        raise FreeformError(f"the reparametrisation's control points ({reduce}) must be at "
                            f"least its order ({order}) and at most the samples ({samples})", 2)
    nrm = abs(norm)
    a, b = nb.curve_domain(c1), nb.curve_domain(c2)
    u = np.linspace(0.0, 1.0, samples)
    ta, tb = a[0] + (a[1] - a[0]) * u, b[0] + (b[1] - b[0]) * u
    p, dp = nb.curve_derivs(c1, ta, 1)
    q, dq = nb.curve_derivs(c2, tb, 1)
    cost = _costs(nb.pad3(p), _unit(nb.pad3(dp)), nb.pad3(q), _unit(nb.pad3(dq)), nrm)
    # a small cost per step: equally good correspondences (parallel lines) go straight
    cost = cost + 1e-3 * float(cost.mean()) + 1e-9
    path = _best_path(cost, bottleneck=nrm == NORM_DISTANCE)
    kr, r = _fit_reparam(u[path[:, 0]], u[path[:, 1]], reduce, order)
    # r maps c1's normalised parameter to c2's: scale both to the real domains
    kr = a[0] + (a[1] - a[0]) * kr
    r = b[0] + (b[1] - b[0]) * r
    return compose(c2, kr, order, r)
