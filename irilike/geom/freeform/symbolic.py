"""Symbolic arithmetic of freeforms: the sum, difference, product, dot and cross
product of two curves or two surfaces as an exact curve or surface (IRIT's
SYMBSUM, SYMBDIFF, SYMBPROD, SYMBDPROD, SYMBCPROD), and the normal surface.

The result lives in the smallest spline space holding it: its order is what the
operation makes of the two orders (a product adds the degrees), and at each
parameter where one operand has a knot its continuity is the lesser of the
operands' there, which fixes the knot's multiplicity.  Its control points come
from collocation at the Greville abscissae of that space (one linear solve per
direction, vectorised over the coordinates): the result lies in the space, so
interpolation gives it exactly, up to rounding.

Rational operands are combined in homogeneous form: with raw points (w, wX),
a product is (w1 w2, (w1 X1)(w2 X2)) and a sum (w1 w2, w2 (w1 X1) + w1 (w2 X2)).
Coordinates are combined coordinate by coordinate over the larger dimension,
the missing ones zero (an E1 curve times an E2 curve scales x and clears y, as
in IRIT).  Both are functions of one parameter: the result is defined where
both are, on the common part of their domains (IRIT's result too).  Where an
operand is discontinuous (an interior knot of full multiplicity) the operands are
split there and the pieces done one by one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...model.geom import Curve, Surface
from ...model.values import make_ptype, ptype_dim, ptype_rational
from .. import nurbs as nb
from .base import FreeformError, to_bspline_any

SUM, DIFF, PROD, DOT, CROSS = "sum", "diff", "prod", "dot", "cross"
_OPS = (SUM, DIFF, PROD, DOT, CROSS)
# continuity where an operand has no knot: smooth (any order we can make is lower)
_SMOOTH = 1 << 30


def _out_dim(op: str, d1: int, d2: int) -> int:
    if op == DOT:
        return 1
    if op == CROSS:
        return 3
    return max(d1, d2)


def _order(op: str, k1: int, k2: int, r1: bool, r2: bool) -> int:
    """Order of the result: degrees add in a product; a sum of rationals is over the
    product of the weights."""
    if op in (PROD, DOT, CROSS):
        return k1 + k2 - 1
    if not (r1 or r2):
        return max(k1, k2)
    kw1, kw2 = (k1 if r1 else 1), (k2 if r2 else 1)
    return max(k1 + kw2 - 1, k2 + kw1 - 1)


def _continuity(knots: np.ndarray, order: int) -> tuple[np.ndarray, np.ndarray]:
    """(values, continuity) of the interior knots of a clamped knot vector."""
    vals, cnt = np.unique(knots[order:-order], return_counts=True)
    return vals, (order - 1) - cnt


def _target_knots(k1: int, t1: np.ndarray, k2: int, t2: np.ndarray, order: int) -> np.ndarray:
    """Clamped knots of the smallest order-``order`` space over t1's domain holding a
    combination of splines on (k1, t1) and (k2, t2) (same domain)."""
    v1, c1 = _continuity(t1, k1)
    v2, c2 = _continuity(t2, k2)
    vals = np.union1d(v1, v2)
    cont = np.full(len(vals), _SMOOTH)
    for v, c in ((v1, c1), (v2, c2)):
        cont[np.searchsorted(vals, v)] = np.minimum(cont[np.searchsorted(vals, v)], c)
    mult = np.clip(order - 1 - cont, 0, order)
    d0, d1 = t1[k1 - 1], t1[-k1]
    return np.concatenate([np.full(order, d0), np.repeat(vals, mult), np.full(order, d1)])


def _homogeneous(raw: np.ndarray, rational: bool, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """(w (m, 1), wX (m, dim)) of raw points, coordinates padded with zeros."""
    if rational:
        w, x = raw[:, :1], raw[:, 1:]
    else:
        w, x = np.ones((raw.shape[0], 1)), raw
    if x.shape[1] < dim:
        x = np.concatenate([x, np.zeros((x.shape[0], dim - x.shape[1]))], axis=1)
    return w, x


def _combine(op: str, a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray],
             rational: bool) -> np.ndarray:
    """Raw points of ``a op b`` from their homogeneous parts (rows are samples)."""
    (w1, x1), (w2, x2) = a, b
    if op == PROD:
        num = x1 * x2
    elif op == DOT:
        num = np.einsum("ij,ij->i", x1, x2)[:, None]
    elif op == CROSS:
        num = np.cross(x1[:, :3], x2[:, :3])
    elif op == SUM:
        num = x1 * w2 + x2 * w1
    else:
        num = x1 * w2 - x2 * w1
    return np.concatenate([w1 * w2, num], axis=1) if rational else num


def _check_op(op: str) -> None:
    if op not in _OPS:
        raise ValueError(f"unknown symbolic operation {op!r}")


def _common(a: tuple[np.ndarray, int, int], b: tuple[np.ndarray, int, int]) -> tuple[float, float]:
    """The common part [d0, d1] of two (knots, order, n) domains."""
    (ka, oa, na), (kb, ob, nb_) = a, b
    a0, a1 = nb.domain(ka, oa, na)
    b0, b1 = nb.domain(kb, ob, nb_)
    d0, d1 = max(a0, b0), min(a1, b1)
    if not d1 > d0:
        raise FreeformError(f"the parameter domains [{a0:g}, {a1:g}] and [{b0:g}, {b1:g}] do not "
                            "overlap", 1)
    return d0, d1


def _restrict(kn: np.ndarray, k: int, p: np.ndarray, d0: float, d1: float, axis: int = 0
              ) -> tuple[np.ndarray, np.ndarray]:
    """The piece over [d0, d1] (the operand's domain or inside it), clamped."""
    n = np.moveaxis(p, axis, 0).shape[0]
    if nb.domain(kn, k, n) == (d0, d1):
        return kn, p
    return nb.region(kn, k, p, d0, d1, axis)


def _discontinuities(*parts: tuple[np.ndarray, int]) -> np.ndarray:
    vals = [v[c < 0] for v, c in (_continuity(kn, k) for kn, k in parts)]
    return np.unique(np.concatenate(vals)) if vals else np.zeros(0)


def curve_op(c1: Curve, c2: Curve, op: str) -> Curve:
    """``c1 op c2`` as an exact curve (op: sum, diff, prod, dot, cross)."""
    _check_op(op)
    b1, b2 = to_bspline_any(c1), to_bspline_any(c2)
    assert b1.knots is not None and b2.knots is not None
    k1, k2 = b1.order, b2.order
    r1, r2 = ptype_rational(c1.ptype), ptype_rational(c2.ptype)
    rational = r1 or r2
    d1, d2 = ptype_dim(c1.ptype), ptype_dim(c2.ptype)
    dim = _out_dim(op, d1, d2)
    wide = max(d1, d2, 3 if op == CROSS else 1)
    lo, hi = _common((b1.knots, k1, b1.n), (b2.knots, k2, b2.n))
    t1, p1 = _restrict(b1.knots, k1, b1.ctlpts, lo, hi)
    t2, p2 = _restrict(b2.knots, k2, b2.ctlpts, lo, hi)
    order = _order(op, k1, k2, r1, r2)
    cuts = _discontinuities((t1, k1), (t2, k2))
    pieces: list[tuple[np.ndarray, np.ndarray]] = []
    for c in cuts:
        (l1, q1), (t1, p1) = nb.split(t1, k1, p1, float(c))
        (l2, q2), (t2, p2) = nb.split(t2, k2, p2, float(c))
        pieces.append(_curve_piece(op, (k1, l1, q1, r1), (k2, l2, q2, r2), order, wide, rational))
    pieces.append(_curve_piece(op, (k1, t1, p1, r1), (k2, t2, p2, r2), order, wide, rational))
    knots = np.concatenate([pieces[0][0]] + [kn[order:] for kn, _ in pieces[1:]])
    pts = np.concatenate([p for _, p in pieces], axis=0)
    out = Curve(order, make_ptype(dim, rational), pts, knots)
    if c1.is_bezier and c2.is_bezier:
        out.knots = None
    return out


def _curve_piece(op: str, a: tuple[int, np.ndarray, np.ndarray, bool],
                 b: tuple[int, np.ndarray, np.ndarray, bool], order: int, wide: int,
                 rational: bool) -> tuple[np.ndarray, np.ndarray]:
    (k1, t1, p1, r1), (k2, t2, p2, r2) = a, b
    knots = _target_knots(k1, t1, k2, t2, order)
    n = len(knots) - order

    def values(t: np.ndarray) -> np.ndarray:
        h1 = _homogeneous(nb.eval_raw(t1, k1, p1, t), r1, wide)
        h2 = _homogeneous(nb.eval_raw(t2, k2, p2, t), r2, wide)
        return _combine(op, h1, h2, rational)

    return knots, nb.collocate(knots, order, n, values)


def surface_op(s1: Surface, s2: Surface, op: str) -> Surface:
    """``s1 op s2`` as an exact surface (op: sum, diff, prod, dot, cross)."""
    _check_op(op)
    b1, b2 = to_bspline_any(s1), to_bspline_any(s2)
    (ku1, kv1), tu1, tv1, p1 = nb.surface_arrays(b1)
    (ku2, kv2), tu2, tv2, p2 = nb.surface_arrays(b2)
    u0, u1 = _common((tu1, ku1, p1.shape[1]), (tu2, ku2, p2.shape[1]))
    v0, v1 = _common((tv1, kv1, p1.shape[0]), (tv2, kv2, p2.shape[0]))
    tu1, p1 = _restrict(tu1, ku1, p1, u0, u1, axis=1)
    tv1, p1 = _restrict(tv1, kv1, p1, v0, v1, axis=0)
    tu2, p2 = _restrict(tu2, ku2, p2, u0, u1, axis=1)
    tv2, p2 = _restrict(tv2, kv2, p2, v0, v1, axis=0)
    r1, r2 = ptype_rational(s1.ptype), ptype_rational(s2.ptype)
    d1, d2 = ptype_dim(s1.ptype), ptype_dim(s2.ptype)
    wide = max(d1, d2, 3 if op == CROSS else 1)
    a = _SrfPart((ku1, kv1), tu1, tv1, p1, r1)
    b = _SrfPart((ku2, kv2), tu2, tv2, p2, r2)
    ku, kv = _order(op, ku1, ku2, r1, r2), _order(op, kv1, kv2, r1, r2)
    tu, tv, pts = _surface_pieces(op, a, b, (ku, kv), wide, r1 or r2)
    out = Surface((ku, kv), make_ptype(_out_dim(op, d1, d2), r1 or r2), pts, tu, tv)
    if s1.is_bezier and s2.is_bezier:
        out.knots_u = out.knots_v = None
    return out


@dataclass(frozen=True, slots=True)
class _SrfPart:
    orders: tuple[int, int]
    tu: np.ndarray
    tv: np.ndarray
    pts: np.ndarray          # raw, (nv, nu, w)
    rational: bool

    def split(self, axis: int, t: float) -> tuple["_SrfPart", "_SrfPart"]:
        """The two pieces at u = t (axis 1) or v = t (axis 0)."""
        k = self.orders[0] if axis == 1 else self.orders[1]
        kn = self.tu if axis == 1 else self.tv
        (la, lp), (ra, rp) = nb.split(kn, k, self.pts, t, axis)
        if axis == 1:
            return (_SrfPart(self.orders, la, self.tv, lp, self.rational),
                    _SrfPart(self.orders, ra, self.tv, rp, self.rational))
        return (_SrfPart(self.orders, self.tu, la, lp, self.rational),
                _SrfPart(self.orders, self.tu, ra, rp, self.rational))


def _surface_pieces(op: str, a: _SrfPart, b: _SrfPart, orders: tuple[int, int], wide: int,
                    rational: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(knots u, knots v, raw points) of ``a op b``, split first at any discontinuity."""
    for axis, kk, ka, kb in ((1, orders[0], (a.tu, a.orders[0]), (b.tu, b.orders[0])),
                             (0, orders[1], (a.tv, a.orders[1]), (b.tv, b.orders[1]))):
        cuts = _discontinuities(ka, kb)
        if len(cuts):
            t = float(cuts[0])
            (a0, a1), (b0, b1) = a.split(axis, t), b.split(axis, t)
            lo = _surface_pieces(op, a0, b0, orders, wide, rational)
            hi = _surface_pieces(op, a1, b1, orders, wide, rational)
            # the pieces meet at t: the second's clamped start knots are the first's end
            if axis == 1:
                return np.concatenate([lo[0], hi[0][kk:]]), lo[1], np.concatenate([lo[2], hi[2]], axis=1)
            return lo[0], np.concatenate([lo[1], hi[1][kk:]]), np.concatenate([lo[2], hi[2]], axis=0)
    ku, kv = orders
    tu = _target_knots(a.orders[0], a.tu, b.orders[0], b.tu, ku)
    tv = _target_knots(a.orders[1], a.tv, b.orders[1], b.tv, kv)
    su, sv = _sites(tu, ku), _sites(tv, kv)
    g1 = _grid(a.orders[0], a.orders[1], a.tu, a.tv, a.pts, su, sv)
    g2 = _grid(b.orders[0], b.orders[1], b.tu, b.tv, b.pts, su, sv)
    vals = _combine(op, _homogeneous(g1, a.rational, wide), _homogeneous(g2, b.rational, wide),
                    rational)
    return tu, tv, _collocate_grid(tu, ku, su, tv, kv, sv, vals)


def _sites(knots: np.ndarray, order: int) -> np.ndarray:
    """The Greville abscissae of a clamped space: where its splines are interpolated."""
    n = len(knots) - order
    return np.clip(nb.greville(knots, order, n), knots[order - 1], knots[n])


def _collocate_grid(tu: np.ndarray, ku: int, su: np.ndarray, tv: np.ndarray, kv: int,
                    sv: np.ndarray, vals: np.ndarray) -> np.ndarray:
    """Control points (nv, nu, w) of the tensor-product spline taking ``vals`` (rows v-major,
    one per grid point of sv x su) at the grid: Bv P Bu^T = vals per coordinate, solved on
    the v side, then the u side."""
    nu, nv = len(su), len(sv)
    vals = vals.reshape(nv, nu, -1)
    bu = nb.basis_matrix(tu, ku, nu, su)
    bv = nb.basis_matrix(tv, kv, nv, sv)
    tmp = np.linalg.solve(bv, vals.reshape(nv, -1)).reshape(nv, nu, -1)
    pts = np.linalg.solve(bu, tmp.transpose(1, 0, 2).reshape(nu, -1)).reshape(nu, nv, -1)
    return pts.transpose(1, 0, 2).copy()


def _grid(ku: int, kv: int, tu: np.ndarray, tv: np.ndarray, p: np.ndarray, su: np.ndarray,
          sv: np.ndarray) -> np.ndarray:
    """Raw points at the grid su x sv, rows v-major: (len(sv) * len(su), w)."""
    bu = nb.basis_matrix(tu, ku, p.shape[1], su)
    bv = nb.basis_matrix(tv, kv, p.shape[0], sv)
    return np.matmul(bu, np.tensordot(bv, p, axes=(1, 0))).reshape(len(sv) * len(su), -1)


def constant_curve(vec: np.ndarray, like: Curve) -> Curve:
    """A vector as a constant (order 1) curve over ``like``'s domain."""
    d0, d1 = nb.curve_domain(like)
    return Curve(1, make_ptype(len(vec), False), np.asarray(vec, dtype=np.float64)[None, :],
                 np.array([d0, d1]))


def constant_surface(vec: np.ndarray, like: Surface) -> Surface:
    """A vector as a constant (order 1 x 1) surface over ``like``'s domain."""
    u0, u1, v0, v1 = nb.surface_domain(like)
    return Surface((1, 1), make_ptype(len(vec), False),
                   np.asarray(vec, dtype=np.float64)[None, None, :], np.array([u0, u1]),
                   np.array([v0, v1]))


def blossom_curve(knots: np.ndarray, order: int, pts: np.ndarray, values: np.ndarray) -> np.ndarray:
    """The blossom (polar form) of a B-spline's raw control points at ``values`` (k - 1 of
    them): de Boor's recursion with a different parameter at each level.

    A spline's blossom is one per polynomial piece; the piece is the one over the
    values' mean, within the domain, so that a control point's own knot
    neighbourhood gives back that control point and equal values give the curve
    point (IRIT's blossom does the same).  ``pts`` may have trailing axes."""
    k = order
    u = np.asarray(values, dtype=np.float64).reshape(-1)
    if len(u) != k - 1:
        raise FreeformError(f"a curve of order {k} has a blossom of {k - 1} values, got {len(u)}", 1)
    n = pts.shape[0]
    j = int(nb.find_spans(knots, k, n, np.array([u.mean() if len(u) else knots[k - 1]]))[0])
    q = pts[j - k + 1:j + 1].astype(np.float64)
    for r in range(1, k):
        i = np.arange(j - k + 1 + r, j + 1)
        lo, hi = knots[i], knots[i + k - r]
        den = hi - lo
        a = np.divide(u[r - 1] - lo, den, out=np.zeros_like(den), where=den != 0)
        a = a.reshape((-1,) + (1,) * (q.ndim - 1))
        q = (1.0 - a) * q[:-1] + a * q[1:]
    return q[0]


def _dual_knots(knots: np.ndarray, order: int, new_order: int) -> np.ndarray:
    """Knots of a dual's space: where the operand is C^c the dual (a product with a
    derivative) is C^(c - 1), which an order-``new_order`` spline has with
    multiplicity new_order - c."""
    vals, cont = _continuity(knots, order)
    if np.any(cont < 1):
        raise FreeformError("a C0 knot must be split off first", 0)
    mult = np.clip(new_order - cont, 0, new_order)
    d0, d1 = knots[order - 1], knots[-order]
    return np.concatenate([np.full(new_order, d0), np.repeat(vals, mult), np.full(new_order, d1)])


def dual_curve(crv: Curve) -> Curve:
    """The dual of a planar curve: each tangent line n . X + c = 0 (n = (-y', x'),
    c = -n . C) as the point n / c, a rational P2 curve.  In homogeneous form, with
    D = N'w - Nw', the weight is N_x D_y - N_y D_x and the coordinates w (-D_y, D_x):
    of order 2k - 2 (3k - 3 for a rational curve), as IRIT makes it.  At a C0 knot the
    pieces are done apart and joined continuously where they meet (a circle's
    quarters), with a jump where they do not (a polyline's corners)."""
    b = to_bspline_any(crv)
    assert b.knots is not None
    k, kn, p = b.order, b.knots, b.ctlpts
    if k < 2:
        raise FreeformError("a curve of order 1 has no tangents, so no dual", 0)
    rational = ptype_rational(crv.ptype)
    order = 3 * k - 3 if rational else 2 * k - 2
    vals, cont = _continuity(kn, k)
    pieces = []
    for c in vals[cont < 1]:
        left, (kn, p) = nb.split(kn, k, p, float(c))
        pieces.append(_dual_piece(*left, k, order, rational))
    pieces.append(_dual_piece(kn, p, k, order, rational))
    knots, pts = pieces[0]
    for kk, pp in pieces[1:]:
        scale = max(1.0, float(np.abs(pts).max()), float(np.abs(pp).max()))
        if np.allclose(pts[-1], pp[0], rtol=0, atol=1e-9 * scale):
            knots, pts = np.concatenate([knots[:-1], kk[order:]]), np.concatenate([pts, pp[1:]])
        else:
            knots, pts = np.concatenate([knots, kk[order:]]), np.concatenate([pts, pp])
    out = Curve(order, "P2", pts, knots)
    if crv.is_bezier:
        out.knots = None
    return out


def _dual_piece(kn: np.ndarray, p: np.ndarray, k: int, order: int, rational: bool
                ) -> tuple[np.ndarray, np.ndarray]:
    knots = _dual_knots(kn, k, order)

    def values(t: np.ndarray) -> np.ndarray:
        a, da = nb.raw_derivatives(kn, k, p, t, 1)
        (w, x), (dw, dx) = _homogeneous(a, rational, 2), _homogeneous(da, rational, 2)
        if not rational:
            dw = np.zeros_like(dw)      # the constant weight 1 does not change
        d = dx * w - x * dw
        weight = x[:, 0] * d[:, 1] - x[:, 1] * d[:, 0]
        return np.column_stack([weight, -w[:, 0] * d[:, 1], w[:, 0] * d[:, 0]])

    return knots, nb.collocate(knots, order, len(knots) - order, values)


def dual_surface(srf: Surface) -> Surface:
    """The dual of a surface: each tangent plane n . X + c = 0 (n = S_v x S_u, IRIT's
    normal, c = -n . S) as the point n / c, a rational P3 surface.  In homogeneous
    form, with D_u = N_u w - N w_u and likewise D_v, n = D_v x D_u, the weight is
    -n . N and the coordinates w n: of orders 3k - 3, or 5k - 4 for a rational
    surface (IRIT's orders).  Between C0 knots the patches are done apart and joined
    with full multiplicity, as IRIT joins them."""
    b = to_bspline_any(srf)
    (ku, kv), tu, tv, p = nb.surface_arrays(b)
    if min(ku, kv) < 2:
        raise FreeformError("a surface of order 1 in a direction has no tangent plane, so no dual", 0)
    rational = ptype_rational(srf.ptype)
    ou, ov = (5 * ku - 4, 5 * kv - 4) if rational else (3 * ku - 3, 3 * kv - 3)
    strips_u = _split_c0(tu, ku, p, axis=1)
    cols = []
    for kn_u, pu in strips_u:
        patches = [_dual_patch((ku, kv), kn_u, kn_v, pv, (ou, ov), rational)
                   for kn_v, pv in _split_c0(tv, kv, pu, axis=0)]
        knots_v = np.concatenate([patches[0][1]] + [q[1][ov:] for q in patches[1:]])
        cols.append((patches[0][0], knots_v, np.concatenate([q[2] for q in patches], axis=0)))
    knots_u = np.concatenate([cols[0][0]] + [c[0][ou:] for c in cols[1:]])
    pts = np.concatenate([c[2] for c in cols], axis=1)
    out = Surface((ou, ov), "P3", pts, knots_u, cols[0][1])
    if srf.is_bezier:
        out.knots_u = out.knots_v = None
    return out


def _split_c0(kn: np.ndarray, k: int, p: np.ndarray, axis: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """The pieces between C0 (or weaker) knots along one axis of the control points."""
    vals, cont = _continuity(kn, k)
    out = []
    for c in vals[cont < 1]:
        left, (kn, p) = nb.split(kn, k, p, float(c), axis)
        out.append(left)
    out.append((kn, p))
    return out


def _dual_patch(orders: tuple[int, int], tu: np.ndarray, tv: np.ndarray, p: np.ndarray,
                new: tuple[int, int], rational: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    (ku, kv), (ou, ov) = orders, new
    knots_u, knots_v = _dual_knots(tu, ku, ou), _dual_knots(tv, kv, ov)
    su, sv = _sites(knots_u, ou), _sites(knots_v, ov)
    nu, nv = len(su), len(sv)
    piece = Surface(orders, "P3" if rational else "E3", p, tu, tv)

    def grid(du: int, dv: int) -> tuple[np.ndarray, np.ndarray]:
        raw = nb.surface_grid_raw(piece, su, sv, du, dv).reshape(nv * nu, -1)
        return _homogeneous(raw, rational, 3)

    (w, x), (wu, xu), (wv, xv) = grid(0, 0), grid(1, 0), grid(0, 1)
    if not rational:
        wu, wv = np.zeros_like(wu), np.zeros_like(wv)   # the weight 1 is constant
    normal = np.cross(xv * w - x * wv, xu * w - x * wu)
    # the plane n . X + c = 0 becomes the point n / c, c = -n . S (the curves' rule too)
    vals = np.column_stack([-np.einsum("ij,ij->i", normal, x), w * normal])
    return knots_u, knots_v, _collocate_grid(knots_u, ou, su, knots_v, ov, sv, vals)


# ---------------------------------------------------------------- weights
def moebius(pts: np.ndarray, rational: bool, ratio: float, axis: int) -> np.ndarray:
    """Raw control points (weight first) after the Moebius reparametrisation along
    ``axis``: weight i times c^i, the Euclidean points kept, so the shape stays and the
    speed changes.  c = ratio, or with ratio 0 the c that makes the first and last
    weights (of the first row or column) equal; the weights are then scaled so that
    the largest is 1 (IRIT's normalisation)."""
    p = np.moveaxis(pts, axis, 0).astype(np.float64)
    if not rational:
        p = np.concatenate([np.ones(p.shape[:-1] + (1,)), p], axis=-1)
    n = p.shape[0] - 1
    if n == 0:
        return np.moveaxis(p, 0, axis)
    if ratio == 0:
        first = p[0].reshape(-1, p.shape[-1])[0, 0]
        last = p[-1].reshape(-1, p.shape[-1])[0, 0]
        if first == 0 or last == 0 or (first > 0) != (last > 0):
            raise FreeformError("the first and last weights must be non-zero and of one sign to "
                                "be made equal", 1)
        c = (first / last) ** (1.0 / n)
    elif ratio < 0:
        raise FreeformError(f"the ratio must be positive (or 0), got {ratio:g}", 1)
    else:
        c = ratio
    scale = (c ** np.arange(n + 1)).reshape((-1,) + (1,) * (p.ndim - 1))
    q = p * scale     # the homogeneous point times the weight's factor: Euclidean kept
    q /= np.abs(q[..., 0]).max()
    return np.moveaxis(q, 0, axis)


def has_poles(ff: Curve | Surface) -> bool:
    """Whether a rational freeform may have poles (zeros of its weight): IRIT's test,
    its control weights not all of one strict sign.  (A weight function with a zero
    or mixed control weights may still never vanish; IRIT answers yes then too, and
    so do we, so that scripts branch alike.)"""
    if not ptype_rational(ff.ptype):
        return False
    w = ff.ctlpts[..., 0]
    return not (bool(np.all(w > 0)) or bool(np.all(w < 0)))


# ---------------------------------------------------------------- integrals
def integral(knots: np.ndarray, order: int, pts: np.ndarray, axis: int = 0
             ) -> tuple[np.ndarray, np.ndarray]:
    """The integral of a clamped polynomial B-spline along ``axis``, zero at the domain's
    start: one order more, the end knots once more each, and control points
    Q_0 = 0, Q_i = Q_(i-1) + P_(i-1) (t_(i+k-1) - t_(i-1)) / k."""
    p = np.moveaxis(pts, axis, 0)
    n, k = p.shape[0], order
    step = (knots[k:k + n] - knots[:n]) / k
    q = np.concatenate([np.zeros((1,) + p.shape[1:]),
                        np.cumsum(p * step.reshape((-1,) + (1,) * (p.ndim - 1)), axis=0)])
    kn = np.concatenate([knots[:1], knots, knots[-1:]])
    return kn, np.moveaxis(q, 0, axis)
