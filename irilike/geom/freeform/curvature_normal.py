"""The curvature normal of a curve as a rational curve (IRIT's CNRMLCRV).

k N = ((C' x C'') x C') / (C' . C')^2: for a polynomial curve of degree p both the
numerator (degree 3p - 4) and the weight (degree 4p - 4) are polynomials, so on each
polynomial span the result is a rational Bezier piece of degree 4p - 4, fitted from
that many + 1 samples (exact).  Pieces are kept apart (full-multiplicity knots), as
the second derivative may jump at a knot.
"""
from __future__ import annotations

import numpy as np

from ...model.geom import Curve
from ...model.values import ptype_rational
from .. import nurbs as nb
from .base import FreeformError
from .compose import _bernstein


def curvature_normal(c: Curve) -> Curve:
    if ptype_rational(c.ptype):
        raise FreeformError("rational curves are not supported yet", arg=0)
    k = c.order
    if k <= 2:     # a straight piece: no curvature (IRIT: a zero scalar curve)
        return Curve(2, "E1", np.zeros((2, 1)))
    deg = 4 * (k - 2)
    t0, t1 = nb.curve_domain(c)
    kn = nb.curve_arrays(c)[1]
    br = np.unique(np.concatenate([[t0], kn[(kn > t0) & (kn < t1)], [t1]]))
    n = deg + 1
    x = 0.5 - 0.5 * np.cos((2 * np.arange(n) + 1) * np.pi / (2 * n))
    m = _bernstein(deg, x)
    pieces = []
    for a, b in zip(br[:-1], br[1:]):
        t = a + (b - a) * x
        _, d1, d2 = (nb.pad3(np.asarray(v)[:, :3]) for v in nb.curve_derivs(c, t, 2))
        num = np.cross(np.cross(d1, d2), d1)
        w = np.einsum("ij,ij->i", d1, d1) ** 2
        pieces.append(np.linalg.solve(m, np.hstack([w[:, None], num])))
    ctl = np.concatenate(pieces) + 0.0   # (no negative zeros in files)
    if c.knots is None:
        return Curve(n, "P3", ctl)
    kv = np.concatenate([np.repeat(br[:-1], n), [br[-1]] * n])
    return Curve(n, "P3", ctl, kv)
