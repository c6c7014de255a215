"""Composition of freeforms: C1(C2(t)) for a scalar curve C2, S(C(t)) for a curve C in
a surface's parameter space (IRIT's COMPOSE), exactly.

Where the inner curve stays inside one polynomial span of the outer shape (and inside
one span of itself) the composition is a polynomial of known degree: (k1 - 1)(k2 - 1)
for curves, ((ku - 1) + (kv - 1))(k - 1) for a surface (rational: the homogeneous
coordinates, multiplied by the inner weight's power to clear the division).  Each such
piece is recovered from that many + 1 samples (an interpolation, exact for a polynomial)
and the pieces are joined as a B-spline with full-multiplicity knots at the breaks:
the inner curve's knots and the parameters where it crosses a knot of the outer shape.
"""
from __future__ import annotations

from math import comb

import numpy as np

from ...model.geom import Curve, Surface
from ...model.values import make_ptype, ptype_dim, ptype_rational
from .. import nurbs as nb
from .base import FreeformError

_ROOT_SAMPLES = 64   # per span of the inner curve, to bracket its crossings of a knot
_BISECT = 60


def _inner(crv: Curve, dim: int) -> tuple[int, np.ndarray, np.ndarray, bool]:
    """The inner curve's order, knots and raw columns [numerators (dim), weight]."""
    k, kn, p = nb.curve_arrays(crv)
    if ptype_dim(crv.ptype) < dim:
        raise FreeformError(f"the inner curve needs {dim} coordinate{'s' if dim > 1 else ''}, "
                            f"it is {crv.ptype}", arg=1)
    rat = ptype_rational(crv.ptype)
    num = p[:, 1:1 + dim] if rat else p[:, :dim]
    w = p[:, :1] if rat else np.ones((len(p), 1))
    return k, kn, np.hstack([num, w]), rat


def _inner_eval(k: int, kn: np.ndarray, cols: np.ndarray, t: np.ndarray) -> np.ndarray:
    return nb.eval_raw(kn, k, cols, t)


def _breaks(k: int, kn: np.ndarray, cols: np.ndarray, outer_knots: list[np.ndarray],
            t0: float, t1: float) -> np.ndarray:
    """The inner curve's knots and every parameter where its coordinate j crosses a knot
    of the outer shape's direction j: all spans sampled at once, every bracket of every
    knot bisected together (one evaluation of the inner curve per bisection step)."""
    inner_knots = np.unique(kn[(kn > t0) & (kn < t1)])
    spans = np.concatenate([[t0], inner_knots, [t1]])
    ns = len(spans) - 1
    frac = np.linspace(0.0, 1.0, _ROOT_SAMPLES + 1)
    t = spans[:-1, None] + (spans[1:] - spans[:-1])[:, None] * frac[None, :]   # (S, N + 1)
    r = _inner_eval(k, kn, cols, t.reshape(-1)).reshape(ns, _ROOT_SAMPLES + 1, -1)
    pts = [t0, t1, *inner_knots.tolist()]
    bj, blev, ba, bb, bya = [], [], [], [], []
    for j, ok in enumerate(outer_knots):
        if len(ok) == 0:
            continue
        lev = np.asarray(ok, dtype=np.float64)
        f = r[None, :, :, j] - lev[:, None, None] * r[None, :, :, -1]         # (L, S, N + 1)
        fa, fb = f[..., :-1], f[..., 1:]
        lo, hi = np.broadcast_to(t[:, :-1], fa.shape), np.broadcast_to(t[:, 1:], fa.shape)
        hit = (fa == 0.0) & (lo > spans[:-1][None, :, None])
        pts.extend(lo[hit].tolist())
        brk = fa * fb < 0.0
        li = np.nonzero(brk)[0]
        bj.append(np.full(len(li), j))
        blev.append(lev[li])
        ba.append(lo[brk])
        bb.append(hi[brk])
        bya.append(fa[brk])
    if bj:
        jj, lv, a, b, ya = (np.concatenate(x) for x in (bj, blev, ba, bb, bya))
        rows = np.arange(len(a))
        for _ in range(_BISECT):
            m = 0.5 * (a + b)
            rm = _inner_eval(k, kn, cols, m)
            ym = rm[rows, jj] - lv * rm[:, -1]
            left = ya * ym <= 0.0
            b = np.where(left, m, b)
            a = np.where(left, a, m)
            ya = np.where(left, ya, ym)
        pts.extend((0.5 * (a + b)).tolist())
    br = np.unique(np.array(pts))
    br = br[(br >= t0) & (br <= t1)]
    # crossings found twice (at a span's end) or a hair apart: one break
    keep = np.concatenate([[True], np.diff(br) > 1e-12 * max(1.0, t1 - t0)])
    br = br[keep]
    br[-1] = t1
    return br


def _bernstein(deg: int, x: np.ndarray) -> np.ndarray:
    i = np.arange(deg + 1)
    c = np.array([comb(deg, j) for j in range(deg + 1)], dtype=np.float64)
    return c * x[:, None] ** i * (1.0 - x[:, None]) ** (deg - i)


#: the highest degree of a piece fitted (beyond it the interpolation loses digits)
MAX_DEGREE = 40


def _fit_pieces(breaks: np.ndarray, deg: int, values_at) -> np.ndarray:
    """Bezier control points of each piece (deg + 1 interpolated samples), joined."""
    if deg > MAX_DEGREE:
        raise FreeformError(f"the composition would be of degree {deg}, above the {MAX_DEGREE} "
                            "supported (lower the orders)")
    n = deg + 1
    # Chebyshev nodes (well conditioned for a high degree), strictly inside the piece
    x = 0.5 - 0.5 * np.cos((2 * np.arange(n) + 1) * np.pi / (2 * n))
    m = _bernstein(deg, x)
    rows = []
    for j, (a, b) in enumerate(zip(breaks[:-1], breaks[1:])):
        h = values_at(a + (b - a) * x)
        ctl = np.linalg.solve(m, h)
        rows.append(ctl if j == 0 else ctl[1:])
    return np.concatenate(rows)


def _assemble(breaks: np.ndarray, deg: int, ctl: np.ndarray, rational: bool, dim: int,
              bezier: bool) -> Curve:
    order = deg + 1
    ptype = make_ptype(dim, rational)
    if bezier and len(breaks) == 2:
        return Curve(order, ptype, ctl)
    kv = np.concatenate([[breaks[0]] * order, np.repeat(breaks[1:-1], deg), [breaks[-1]] * order])
    return Curve(order, ptype, ctl, kv)


def _outer_knots(knots: np.ndarray, order: int, n: int) -> tuple[np.ndarray, float, float]:
    lo, hi = nb.domain(knots, order, n)
    return np.unique(knots[(knots > lo) & (knots < hi)]), lo, hi


def compose_curves(c1: Curve, c2: Curve) -> Curve:
    """C1(C2(t)), C2's first coordinate as the parameter of C1, over C2's domain."""
    k1, kn1, p1 = nb.curve_arrays(c1)
    rat1 = ptype_rational(c1.ptype)
    k2, kn2, cols, rat2 = _inner(c2, 1)
    t0, t1 = nb.curve_domain(c2)
    knots1, lo, hi = _outer_knots(kn1, k1, len(p1))
    deg = (k1 - 1) * (k2 - 1)

    def values(t: np.ndarray) -> np.ndarray:
        r = _inner_eval(k2, kn2, cols, t)
        s = r[:, 0] / r[:, 1]
        # past the domain the end pieces' polynomials go on (IRIT's compose does not stop)
        h = nb.eval_raw(kn1, k1, p1, s)
        if rat2:
            h = h * (r[:, 1:2] ** (k1 - 1))
            if not rat1:
                h = np.hstack([r[:, 1:2] ** (k1 - 1), h])
        return h

    br = _breaks(k2, kn2, cols, [knots1], t0, t1)
    ctl = _fit_pieces(br, deg, values)
    return _assemble(br, deg, ctl, rat1 or rat2, ptype_dim(c1.ptype), False)


def _surface_raw(srf: Surface, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    su, bu = nb.basis_funs(tu, ku, p.shape[1], u)
    sv, bv = nb.basis_funs(tv, kv, p.shape[0], v)
    iu = su[:, None] - ku + 1 + np.arange(ku)
    iv = sv[:, None] - kv + 1 + np.arange(kv)
    g = p[iv[:, :, None], iu[:, None, :]]
    return np.einsum("nj,ni,njiw->nw", bv, bu, g)


def compose_surface(srf: Surface, crv: Curve) -> Curve:
    """S(C(t)): the curve's first two coordinates as (u, v) of the surface."""
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    rat_s = ptype_rational(srf.ptype)
    k, kn, cols, rat_c = _inner(crv, 2)
    t0, t1 = nb.curve_domain(crv)
    knu, ulo, uhi = _outer_knots(tu, ku, p.shape[1])
    knv, vlo, vhi = _outer_knots(tv, kv, p.shape[0])
    e = (ku - 1) + (kv - 1)
    deg = e * (k - 1)

    def values(t: np.ndarray) -> np.ndarray:
        r = _inner_eval(k, kn, cols, t)
        u, v = r[:, 0] / r[:, 2], r[:, 1] / r[:, 2]
        # past the domain the border patches' polynomials go on (as the curves' above)
        h = _surface_raw(srf, u, v)
        if rat_c:
            h = h * (r[:, 2:3] ** e)
            if not rat_s:
                h = np.hstack([r[:, 2:3] ** e, h])
        return h

    br = _breaks(k, kn, cols, [knu, knv], t0, t1)
    ctl = _fit_pieces(br, deg, values)
    bezier = srf.knots_u is None and srf.knots_v is None and crv.knots is None
    return _assemble(br, deg, ctl, rat_s or rat_c, ptype_dim(srf.ptype), bezier)
