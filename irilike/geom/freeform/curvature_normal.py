"""The curvature normal of a curve as a rational curve (IRIT's CNRMLCRV).

k N = ((C' x C'') x C') / (C' . C')^2: for a polynomial curve of degree p both the
numerator (degree 3p - 4) and the weight (degree 4p - 4) are polynomials, so on each
polynomial span the result is a rational Bezier piece of degree 4p - 4, fitted from
that many + 1 samples (exact).  Pieces are kept apart (full-multiplicity knots), as
the second derivative may jump at a knot.

For a rational curve C = P / w (degree p): with A = P'w - Pw' and B = A'w - 2Aw',
C' = A / w^2 and C'' = B / w^3, so k N = w ((A x B) x A) / |A|^4, numerator and weight
of degree 8p - 8: the same fit, exact again (IRIT's own result there is of a higher
degree, the same curve).
"""
from __future__ import annotations

import numpy as np

from ...model.geom import Curve
from ...model.values import ptype_rational
from .. import nurbs as nb
from .compose import _bernstein


def _samples_polynomial(c: Curve, t: np.ndarray) -> np.ndarray:
    _, d1, d2 = (nb.pad3(np.asarray(v)[:, :3]) for v in nb.curve_derivs(c, t, 2))
    num = np.cross(np.cross(d1, d2), d1)
    w = np.einsum("ij,ij->i", d1, d1) ** 2
    return np.hstack([w[:, None], num])


def _samples_rational(c: Curve, t: np.ndarray) -> np.ndarray:
    k, kn, p = nb.curve_arrays(c)
    r0, r1, r2 = nb.raw_derivatives(kn, k, p, t, 2)
    w0, w1, w2 = r0[:, :1], r1[:, :1], r2[:, :1]
    p0, p1, p2 = (nb.pad3(r[:, 1:]) for r in (r0, r1, r2))
    a = p1 * w0 - p0 * w1
    da = p2 * w0 - p0 * w2          # (the P'w' terms cancel)
    b = da * w0 - 2.0 * a * w1
    num = w0 * np.cross(np.cross(a, b), a)
    w = np.einsum("ij,ij->i", a, a) ** 2
    return np.hstack([w[:, None], num])


def curvature_normal(c: Curve) -> Curve:
    k = c.order
    if k <= 2:     # a straight piece: no curvature (IRIT: a zero scalar curve)
        return Curve(2, "E1", np.zeros((2, 1)))
    rational = ptype_rational(c.ptype)
    deg = (8 if rational else 4) * (k - 2)
    samples = _samples_rational if rational else _samples_polynomial
    t0, t1 = nb.curve_domain(c)
    kn = nb.curve_arrays(c)[1]
    br = np.unique(np.concatenate([[t0], kn[(kn > t0) & (kn < t1)], [t1]]))
    n = deg + 1
    x = 0.5 - 0.5 * np.cos((2 * np.arange(n) + 1) * np.pi / (2 * n))
    m = _bernstein(deg, x)
    pieces = []
    for a, b in zip(br[:-1], br[1:]):
        pieces.append(np.linalg.solve(m, samples(c, a + (b - a) * x)))
    ctl = np.concatenate(pieces) + 0.0   # (no negative zeros in files)
    if c.knots is None:
        return Curve(n, "P3", ctl)
    kv = np.concatenate([np.repeat(br[:-1], n), [br[-1]] * n])
    return Curve(n, "P3", ctl, kv)
