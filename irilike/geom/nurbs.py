"""NURBS kernels over numpy arrays: knot vectors, basis matrices, evaluation,
derivatives, knot insertion, degree raising, splitting and reparametrization.

The kernels work on *raw* control points: an (n, ...) array whose first axis
runs over the control points and whose trailing axes are anything (for a
rational form the columns are (w, wx, wy, ...), which is itself a polynomial
B-spline, so every linear operation is done on it unchanged and only the final
projection divides by w).  Curve/Surface objects are unpacked by
``curve_arrays`` / ``surface_arrays`` into (order, full knots, raw points) with
Bezier knots filled in and periodic control points wrapped.

Errors here are ``NurbsError`` (a ValueError); the freeform layer turns them
into IritErrors naming the argument.
"""
from __future__ import annotations

from math import comb
from typing import Any

import numpy as np

from ..model.geom import Curve, Surface
from ..model.values import ptype_rational

KV_OPEN, KV_FLOAT, KV_PERIODIC = "open", "float", "periodic"
_EPS = 1e-12


class NurbsError(ValueError):
    """An invalid freeform description (bad knots, order, parameter)."""


# ---------------------------------------------------------------- knot vectors
def knots_open(n: int, order: int) -> np.ndarray:
    """Open (clamped) uniform knots as IRIT makes them: 0^k 1 2 .. (n-k+1)^k."""
    inner = np.arange(1, n - order + 1, dtype=np.float64)
    last = float(n - order + 1)
    return np.concatenate([np.zeros(order), inner, np.full(order, last)])


def knots_float(n: int, order: int) -> np.ndarray:
    """Floating (unclamped) uniform knots 0, 1, .., n + k - 1."""
    return np.arange(n + order, dtype=np.float64)


def knots_periodic(n: int, order: int) -> np.ndarray:
    """Uniform knots of a periodic curve with n distinct control points (n + 2k - 1)."""
    return np.arange(n + 2 * order - 1, dtype=np.float64)


def bezier_knots(order: int) -> np.ndarray:
    return np.concatenate([np.zeros(order), np.ones(order)])


def validate_knots(knots: np.ndarray, n: int, order: int, periodic: bool = False) -> None:
    """Raise NurbsError when the knot vector does not fit n control points of this order."""
    if order < 1:
        raise NurbsError(f"order must be at least 1, got {order}")
    if order > n:
        raise NurbsError(f"order {order} is larger than the number of control points {n}")
    want = n + 2 * order - 1 if periodic else n + order
    if knots.shape[0] != want:
        raise NurbsError(f"knot vector has {knots.shape[0]} knots, expected {want} "
                         f"(number of control points {n} + order {order}"
                         f"{' * 2 - 1 for a periodic curve' if periodic else ''})")
    if not np.all(np.isfinite(knots)):
        raise NurbsError("knot vector holds a non-finite number")
    if np.any(np.diff(knots) < 0):
        raise NurbsError("knot vector must be non-decreasing")
    m = n + order - 1 if periodic else n
    if knots[m] - knots[order - 1] <= 0:
        raise NurbsError("knot vector has an empty parameter domain")
    # multiplicity above the order makes the basis discontinuous beyond repair
    _, counts = np.unique(knots[1:-1], return_counts=True)
    if counts.size and counts.max() > order:
        raise NurbsError(f"an interior knot repeats more than the order ({order}) times")


def domain(knots: np.ndarray, order: int, n_full: int) -> tuple[float, float]:
    """Parameter domain [t_{k-1}, t_n] of n_full (wrapped) control points."""
    return float(knots[order - 1]), float(knots[n_full])


# --------------------------------------------------------- object unpacking
def wrap_periodic(pts: np.ndarray, order: int, axis: int = 0) -> np.ndarray:
    """Append the first k-1 control points (along axis) so a periodic form evaluates as a float one."""
    if order <= 1:
        return pts
    head = np.take(pts, np.arange(order - 1) % pts.shape[axis], axis=axis)
    return np.concatenate([pts, head], axis=axis)


def curve_arrays(crv: Curve) -> tuple[int, np.ndarray, np.ndarray]:
    """(order, full knot vector, raw control points (n, w)) of a curve, periodic wrapped."""
    k = crv.order
    if crv.knots is None:
        return k, bezier_knots(k), crv.ctlpts
    if crv.periodic:
        return k, crv.knots, wrap_periodic(crv.ctlpts, k, 0)
    return k, crv.knots, crv.ctlpts


def surface_arrays(srf: Surface) -> tuple[tuple[int, int], np.ndarray, np.ndarray, np.ndarray]:
    """(orders, knots_u, knots_v, raw control points (nv, nu, w)), Bezier filled, periodic wrapped."""
    ku, kv = srf.orders
    pts = srf.ctlpts
    tu = bezier_knots(ku) if srf.knots_u is None else srf.knots_u
    tv = bezier_knots(kv) if srf.knots_v is None else srf.knots_v
    if srf.periodic_u:
        pts = wrap_periodic(pts, ku, axis=1)
    if srf.periodic_v:
        pts = wrap_periodic(pts, kv, axis=0)
    return (ku, kv), tu, tv, pts


def curve_domain(crv: Curve) -> tuple[float, float]:
    k, t, p = curve_arrays(crv)
    return domain(t, k, p.shape[0])


def surface_domain(srf: Surface) -> tuple[float, float, float, float]:
    (ku, kv), tu, tv, p = surface_arrays(srf)
    u0, u1 = domain(tu, ku, p.shape[1])
    v0, v1 = domain(tv, kv, p.shape[0])
    return u0, u1, v0, v1


# ------------------------------------------------------------------ basis
def find_spans(knots: np.ndarray, order: int, n: int, t: np.ndarray) -> np.ndarray:
    """Knot span index i (k-1 <= i <= n-1, t_i <= t < t_{i+1}, non-empty) for every t."""
    lo, hi = knots[order - 1], knots[n]
    span = np.searchsorted(knots, t, side="right") - 1
    # at (or beyond) the domain end use the last non-empty span
    last = int(np.searchsorted(knots, hi, side="left")) - 1
    span = np.where(t >= hi, last, span)
    span = np.where(t < lo, order - 1, span)
    return np.clip(span, order - 1, last)


def _triangle(knots: np.ndarray, order: int, t: np.ndarray, span: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
    """Cox-de Boor's triangle at t in the given spans: (the k values of degree k - 1,
    the k - 1 values of degree k - 2 it passed through (none for k = 1))."""
    N = np.zeros((t.shape[0], order))
    N[:, 0] = 1.0
    lower = N[:, :0].copy()
    left = np.empty((t.shape[0], order))
    right = np.empty((t.shape[0], order))
    for j in range(1, order):
        if j == order - 1:
            lower = N[:, :j].copy()
        left[:, j] = t - knots[span + 1 - j]
        right[:, j] = knots[span + j] - t
        saved = np.zeros(t.shape[0])
        for r in range(j):
            den = right[:, r + 1] + left[:, j - r]
            temp = np.divide(N[:, r], den, out=np.zeros_like(den), where=den != 0)
            N[:, r] = saved + right[:, r + 1] * temp
            saved = left[:, j - r] * temp
        N[:, j] = saved
    return N, lower


def basis_funs(knots: np.ndarray, order: int, n: int, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The k non-zero B-spline basis values at each t: (spans (N,), values (N, k)).

    Cox-de Boor's triangle, vectorized over the parameters (the loops run over
    the degree only).  values[:, r] belongs to control point spans - k + 1 + r.
    """
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    span = find_spans(knots, order, n, t)
    return span, _triangle(knots, order, t, span)[0]


def basis_funs_d1(knots: np.ndarray, order: int, n: int, t: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``basis_funs`` with the first derivatives: (spans, values (N, k), d/dt (N, k)),
    from one Cox-de Boor triangle (the derivative of a degree-p basis function is
    p times a difference of two degree-(p-1) ones)."""
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    span = find_spans(knots, order, n, t)
    N, lower = _triangle(knots, order, t, span)
    p = order - 1
    if p == 0:
        return span, N, np.zeros_like(N)
    i = span[:, None] - p + np.arange(order)[None, :]
    a = knots[i + p] - knots[i]
    b = knots[i + p + 1] - knots[i + 1]
    zero = np.zeros((len(t), 1))
    nl = np.concatenate([zero, lower], axis=1)      # N_{i, p-1}
    nr = np.concatenate([lower, zero], axis=1)      # N_{i+1, p-1}
    d = p * (np.divide(nl, a, out=np.zeros_like(nl), where=a != 0)
             - np.divide(nr, b, out=np.zeros_like(nr), where=b != 0))
    return span, N, d


def _bernstein(t0: float, t1: float, order: int, t: np.ndarray) -> np.ndarray:
    """(N, order) Bernstein polynomials of degree order - 1 over [t0, t1] at t: a Bezier
    knot vector's basis in closed form (no Cox-de Boor triangle: a small patch's grid is
    mostly that triangle's per-call cost)."""
    p = order - 1
    u = np.clip((np.asarray(t, dtype=np.float64).reshape(-1) - t0) / (t1 - t0), 0.0, 1.0)[:, None]
    i = np.arange(order, dtype=np.float64)[None, :]
    binom = np.array([comb(p, j) for j in range(order)], dtype=np.float64)[None, :]
    return binom * u ** i * (1.0 - u) ** (p - i)


def basis_matrix(knots: np.ndarray, order: int, n: int, t: np.ndarray) -> np.ndarray:
    """Dense (N, n) matrix of all basis functions at the parameters t."""
    if n == order and len(knots) == 2 * order and order <= 8 and knots[0] == knots[order - 1] \
            and knots[order] == knots[-1] and knots[order - 1] < knots[order]:
        return _bernstein(float(knots[order - 1]), float(knots[order]), order, t)
    span, vals = basis_funs(knots, order, n, t)
    B = np.zeros((vals.shape[0], n))
    cols = span[:, None] - order + 1 + np.arange(order)[None, :]
    np.put_along_axis(B, cols, vals, axis=1)
    return B


# ------------------------------------------------------------- evaluation
def eval_raw(knots: np.ndarray, order: int, pts: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Raw (homogeneous if rational) points of a B-spline at parameters t: (N, ...)."""
    n = pts.shape[0]
    span, vals = basis_funs(knots, order, n, t)
    idx = span[:, None] - order + 1 + np.arange(order)[None, :]
    g = pts[idx]                                   # (N, k, ...)
    return np.einsum("nk,nk...->n...", vals, g)


def project(raw: np.ndarray, rational: bool) -> np.ndarray:
    """Divide weighted coordinates by the weight (column 0) for rational forms."""
    if not rational:
        return raw
    return raw[..., 1:] / raw[..., :1]


def hodograph(knots: np.ndarray, order: int, pts: np.ndarray, axis: int = 0
              ) -> tuple[np.ndarray, int, np.ndarray]:
    """The derivative B-spline along ``axis``: (knots[1:-1], order - 1, difference points)."""
    p = order - 1
    pts = np.moveaxis(pts, axis, 0)
    n = pts.shape[0]
    if p == 0:
        raise NurbsError("an order 1 (piecewise constant) spline has no derivative spline")
    den = knots[1 + p:n + p] - knots[1:n]
    fac = np.divide(p, den, out=np.zeros_like(den), where=den > 0)
    q = (pts[1:] - pts[:-1]) * fac.reshape((-1,) + (1,) * (pts.ndim - 1))
    return knots[1:-1], p, np.moveaxis(q, 0, axis)


def raw_derivatives(knots: np.ndarray, order: int, pts: np.ndarray, t: np.ndarray,
                    d: int) -> list[np.ndarray]:
    """[A(t), A'(t), ..., A^(d)(t)] of a raw (polynomial) B-spline."""
    out = [eval_raw(knots, order, pts, t)]
    kn, k, p = knots, order, pts
    for _ in range(d):
        if k == 1:
            out.append(np.zeros_like(out[0]))
            continue
        kn, k, p = hodograph(kn, k, p)
        out.append(eval_raw(kn, k, p, t))
    return out


def rational_derivatives(raw: list[np.ndarray]) -> list[np.ndarray]:
    """Euclidean derivatives C, C', ... from homogeneous ones (w column 0): Leibniz on A = w C."""
    w = [r[..., :1] for r in raw]
    a = [r[..., 1:] for r in raw]
    c: list[np.ndarray] = []
    for m in range(len(raw)):
        v = a[m].copy()
        for i in range(1, m + 1):
            v -= comb(m, i) * w[i] * c[m - i]
        c.append(v / w[0])
    return c


def curve_eval(crv: Curve, t: Any) -> np.ndarray:
    """Euclidean points (N, dim) of a curve at parameters t (inside its domain)."""
    k, kn, p = curve_arrays(crv)
    return project(eval_raw(kn, k, p, np.asarray(t, dtype=np.float64).reshape(-1)),
                   ptype_rational(crv.ptype))


def curve_derivs(crv: Curve, t: Any, d: int) -> list[np.ndarray]:
    """Euclidean [C, C', .., C^(d)] at parameters t, rational forms included."""
    k, kn, p = curve_arrays(crv)
    raw = raw_derivatives(kn, k, p, np.asarray(t, dtype=np.float64).reshape(-1), d)
    return rational_derivatives(raw) if ptype_rational(crv.ptype) else raw


def surface_grid_raw(srf: Surface, u: np.ndarray, v: np.ndarray, du: int = 0, dv: int = 0
                     ) -> np.ndarray:
    """Raw points of the (du, dv) partial derivative on the grid u x v: (len(v), len(u), w)."""
    (ku, kv), tu, tv, p = _derived_surface(srf, du, dv)
    Bu = basis_matrix(tu, ku, p.shape[1], np.asarray(u, dtype=np.float64).reshape(-1))
    Bv = basis_matrix(tv, kv, p.shape[0], np.asarray(v, dtype=np.float64).reshape(-1))
    # two small matrix products: rows first, then columns
    tmp = np.tensordot(Bv, p, axes=(1, 0))          # (Nv, nu, w)
    return np.matmul(Bu, tmp)                        # (Nu, nu) @ (Nv, nu, w) -> (Nv, Nu, w)


def surface_grid(srf: Surface, u: Any, v: Any) -> np.ndarray:
    """Euclidean points (len(v), len(u), dim) of a surface on a parameter grid."""
    return project(surface_grid_raw(srf, u, v), ptype_rational(srf.ptype))


def surface_eval(srf: Surface, u: Any, v: Any) -> np.ndarray:
    """Euclidean points (N, dim) at paired parameters (u_i, v_i)."""
    u = np.asarray(u, dtype=np.float64).reshape(-1)
    v = np.asarray(v, dtype=np.float64).reshape(-1)
    (ku, kv), tu, tv, p = surface_arrays(srf)
    su, bu = basis_funs(tu, ku, p.shape[1], u)
    sv, bv = basis_funs(tv, kv, p.shape[0], v)
    iu = su[:, None] - ku + 1 + np.arange(ku)
    iv = sv[:, None] - kv + 1 + np.arange(kv)
    g = p[iv[:, :, None], iu[:, None, :]]          # (N, kv, ku, w)
    raw = np.einsum("nj,ni,njiw->nw", bv, bu, g)
    return project(raw, ptype_rational(srf.ptype))


def surface_partials(srf: Surface, u: Any, v: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(S, dS/du, dS/dv) at paired parameters, each (N, dim), rational forms included."""
    u = np.asarray(u, dtype=np.float64).reshape(-1)
    v = np.asarray(v, dtype=np.float64).reshape(-1)
    rat = ptype_rational(srf.ptype)
    (ku, kv), tu, tv, p = surface_arrays(srf)
    su, bu, du = basis_funs_d1(tu, ku, p.shape[1], u)
    sv, bv, dv = basis_funs_d1(tv, kv, p.shape[0], v)
    iu = su[:, None] - ku + 1 + np.arange(ku)
    iv = sv[:, None] - kv + 1 + np.arange(kv)
    g = p[iv[:, :, None], iu[:, None, :]]          # (N, kv, ku, w)
    a = np.einsum("nj,ni,njiw->nw", bv, bu, g)
    au = np.einsum("nj,ni,njiw->nw", bv, du, g)
    av = np.einsum("nj,ni,njiw->nw", dv, bu, g)
    if not rat:
        return a, au, av
    w, wu, wv = a[:, :1], au[:, :1], av[:, :1]
    s = a[:, 1:] / w
    return s, (au[:, 1:] - wu * s) / w, (av[:, 1:] - wv * s) / w


def _derived_surface(srf: Surface, du: int, dv: int):
    (ku, kv), tu, tv, p = surface_arrays(srf)
    for _ in range(du):
        tu, ku, p = (tu, ku, np.zeros_like(p)) if ku == 1 else hodograph(tu, ku, p, axis=1)
    for _ in range(dv):
        tv, kv, p = (tv, kv, np.zeros_like(p)) if kv == 1 else hodograph(tv, kv, p, axis=0)
    return (ku, kv), tu, tv, p


# ------------------------------------------------------------ knot insertion
def insert_knot(knots: np.ndarray, order: int, pts: np.ndarray, t: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """Boehm insertion of one knot t into a B-spline (points along axis 0)."""
    n = pts.shape[0]
    p = order - 1
    s = int(find_spans(knots, order, n, np.array([t]))[0])
    if t >= knots[n]:
        s = int(np.searchsorted(knots, t, side="left")) - 1
    i = np.arange(s - p + 1, s + 1)
    den = knots[i + p] - knots[i]
    a = np.divide(t - knots[i], den, out=np.ones_like(den), where=den > 0)
    a = a.reshape((-1,) + (1,) * (pts.ndim - 1))
    mid = (1 - a) * pts[i - 1] + a * pts[i]
    new_pts = np.concatenate([pts[:s - p + 1], mid, pts[s:]], axis=0)
    new_knots = np.concatenate([knots[:s + 1], [t], knots[s + 1:]])
    return new_knots, new_pts


def refine(knots: np.ndarray, order: int, pts: np.ndarray, new: Any, axis: int = 0
           ) -> tuple[np.ndarray, np.ndarray]:
    """Insert every knot of ``new`` (each insertion is vectorized over the control points)."""
    p = np.moveaxis(pts, axis, 0)
    kn = knots
    for t in np.sort(np.asarray(new, dtype=np.float64).reshape(-1)):
        kn, p = insert_knot(kn, order, p, float(t))
    return kn, np.moveaxis(p, 0, axis)


def multiplicity(knots: np.ndarray, t: float) -> int:
    return int(np.sum(np.abs(knots - t) <= _EPS * max(1.0, abs(t))))


def split(knots: np.ndarray, order: int, pts: np.ndarray, t: float, axis: int = 0
          ) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """Split a B-spline at t (inside its domain) into two clamped pieces."""
    p = np.moveaxis(pts, axis, 0)
    kn = np.where(np.abs(knots - t) <= _EPS * max(1.0, abs(t)), t, knots)  # snap near-equal knots
    m = multiplicity(kn, t)
    if m < order - 1:
        kn, p = refine(kn, order, p, [t] * (order - 1 - m))
        m = order - 1
    a = int(np.searchsorted(kn, t, side="left"))
    left = (np.concatenate([kn[:a], np.full(order, t)]), p[:a])
    right = (np.concatenate([np.full(order, t), kn[a + m:]]), p[a + m - order:])
    return ((left[0], np.moveaxis(left[1], 0, axis)), (right[0], np.moveaxis(right[1], 0, axis)))


def clamp(knots: np.ndarray, order: int, pts: np.ndarray, axis: int = 0
          ) -> tuple[np.ndarray, np.ndarray]:
    """The same B-spline with open (clamped) end knots over its domain."""
    n = np.moveaxis(pts, axis, 0).shape[0]
    t0, t1 = domain(knots, order, n)
    kn, p = knots, pts
    if multiplicity(kn[:order], t0) < order or kn[0] != t0:
        kn, p = split(kn, order, p, t0, axis)[1]
    n = np.moveaxis(p, axis, 0).shape[0]
    if multiplicity(kn[n:], t1) < order or kn[-1] != t1:
        kn, p = split(kn, order, p, t1, axis)[0]
    return kn, p


def region(knots: np.ndarray, order: int, pts: np.ndarray, t0: float, t1: float, axis: int = 0
           ) -> tuple[np.ndarray, np.ndarray]:
    """The piece of a B-spline over [t0, t1] (t0 < t1, inside the domain), clamped."""
    kn, p = clamp(knots, order, pts, axis)
    n = np.moveaxis(p, axis, 0).shape[0]
    d0, d1 = domain(kn, order, n)
    if t0 > d0:
        kn, p = split(kn, order, p, t0, axis)[1]
    if t1 < d1:
        kn, p = split(kn, order, p, t1, axis)[0]
    return kn, p


# ----------------------------------------------------------- degree raising
def greville(knots: np.ndarray, order: int, n: int) -> np.ndarray:
    """Greville abscissae: averages of k-1 consecutive knots (interpolation sites)."""
    if order == 1:
        return 0.5 * (knots[:n] + knots[1:n + 1])
    c = np.cumsum(np.concatenate([[0.0], knots]))
    return (c[order:order + n] - c[1:1 + n]) / (order - 1)


def piecewise(knots: np.ndarray, order: int, pts: np.ndarray, min_mult: int, axis: int,
              fn: Any) -> tuple[np.ndarray, int, np.ndarray]:
    """Apply ``fn(knots, order, pts) -> (knots', order', pts')`` to each piece between
    interior knots of multiplicity >= min_mult (where the result is discontinuous),
    then join the pieces back with full-multiplicity knots.  ``pts`` is clamped."""
    n = np.moveaxis(pts, axis, 0).shape[0]
    d0, d1 = domain(knots, order, n)
    vals, cnt = np.unique(knots, return_counts=True)
    brk = [float(v) for v, c in zip(vals, cnt) if d0 < v < d1 and c >= min_mult]
    pieces = []
    kn, p = knots, pts
    for b in brk:
        (lk, lp), (kn, p) = split(kn, order, p, b, axis)
        pieces.append((lk, lp))
    pieces.append((kn, p))
    outs = [fn(a, order, b) for a, b in pieces]
    k2 = outs[0][1]
    knots_out = [outs[0][0]]
    pts_out = [np.moveaxis(outs[0][2], axis, 0)]
    for kk, _, pp in outs[1:]:
        # the previous piece ends with its end knot k2 times: skip this piece's start knots
        knots_out.append(kk[k2:])
        pts_out.append(np.moveaxis(pp, axis, 0))
    return (np.concatenate(knots_out), k2, np.moveaxis(np.concatenate(pts_out, axis=0), 0, axis))


def collocate(knots: np.ndarray, order: int, n: int, values_at: Any) -> np.ndarray:
    """Control points of the spline in (knots, order) whose values are ``values_at(t)``.

    Interpolation at the Greville abscissae; exact when the target lies in the
    space and the space has no interior knot of full multiplicity.
    """
    sites = np.clip(greville(knots, order, n), knots[order - 1], knots[n])
    B = basis_matrix(knots, order, n, sites)
    vals = values_at(sites)
    shape = vals.shape
    return np.linalg.solve(B, vals.reshape(n, -1)).reshape(shape)


def raise_knots(knots: np.ndarray, order: int, new_order: int, extra: int = 0) -> np.ndarray:
    """Knots of the order-``new_order`` space containing the order-``order`` splines on ``knots``.

    A knot of multiplicity m leaves C^(order-1-m) continuity, which in the new
    order needs multiplicity m + new_order - order (``extra`` more when the
    target lost a degree of continuity, e.g. a derivative).  Ends are clamped.
    """
    vals, cnt = np.unique(knots, return_counts=True)
    cnt = np.minimum(cnt + (new_order - order) + extra, new_order)
    cnt[0] = cnt[-1] = new_order
    return np.repeat(vals, cnt)


def raise_degree(knots: np.ndarray, order: int, pts: np.ndarray, new_order: int, axis: int = 0
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Raise a B-spline to ``new_order`` keeping its shape exactly.

    The raised spline space (each distinct knot's multiplicity grows by the
    order increase) contains the original, so interpolating the original at
    the new Greville abscissae recovers the raised control points; the
    collocation matrix is totally positive and well conditioned.  Pieces
    between discontinuities (knots of full multiplicity) are done separately.
    """
    if new_order <= order:
        return knots, pts
    kn, p = clamp(knots, order, pts, axis)

    def one(kn: np.ndarray, k: int, p: np.ndarray) -> tuple[np.ndarray, int, np.ndarray]:
        p0 = np.moveaxis(p, axis, 0)
        new_kn = raise_knots(kn, k, new_order)
        n_new = new_kn.shape[0] - new_order
        q = collocate(new_kn, new_order, n_new, lambda t: eval_raw(kn, k, p0, t))
        return new_kn, new_order, np.moveaxis(q, 0, axis)

    kn2, _, q = piecewise(kn, order, p, order, axis, one)
    return kn2, q


def bezier_raise(pts: np.ndarray, new_order: int, axis: int = 0) -> np.ndarray:
    """Degree elevation of a Bezier control polygon (closed form, repeated)."""
    p = np.moveaxis(pts, axis, 0)
    while p.shape[0] < new_order:
        n = p.shape[0]          # current order
        a = (np.arange(1, n) / n).reshape((-1,) + (1,) * (p.ndim - 1))
        mid = a * p[:-1] + (1 - a) * p[1:]
        p = np.concatenate([p[:1], mid, p[-1:]], axis=0)
    return np.moveaxis(p, 0, axis)


# ---------------------------------------------------------- reparametrizing
def reparam_knots(knots: np.ndarray, order: int, n: int, t0: float, t1: float) -> np.ndarray:
    """Affine map of the knots so that the domain becomes [t0, t1]."""
    d0, d1 = domain(knots, order, n)
    return t0 + (knots - d0) * ((t1 - t0) / (d1 - d0))


def chord_params(pts: np.ndarray, kind: str = "chord") -> np.ndarray:
    """Parameters in [0, 1] from point spacing: uniform, chord length or centripetal."""
    n = pts.shape[0]
    if kind == "uniform" or n < 2:
        return np.linspace(0.0, 1.0, max(n, 1))
    d = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    if kind == "centripetal":
        d = np.sqrt(d)
    tot = d.sum()
    if tot <= 0:
        return np.linspace(0.0, 1.0, n)
    return np.concatenate([[0.0], np.cumsum(d) / tot])


def euclidean_ctlpts(ptype: str, pts: np.ndarray) -> np.ndarray:
    """Control points divided by their weights (the control polygon in space)."""
    if ptype_rational(ptype):
        return pts[..., 1:] / pts[..., :1]
    return pts


def pad3(pts: np.ndarray) -> np.ndarray:
    """(N, d) -> (N, 3): pad with zeros or keep the first three coordinates."""
    d = pts.shape[-1]
    if d == 3:
        return pts
    if d > 3:
        return pts[..., :3]
    out = np.zeros(pts.shape[:-1] + (3,))
    out[..., :d] = pts
    return out
