"""Trivariates (tensor-product volumes): construction, evaluation, iso surfaces,
boundary surfaces, and the per-direction operations (region, subdivision, knot
insertion, reparametrization, degree raising, derivatives) and trivariates made
of a list of surfaces.

A direction is 0 (u), 1 (v) or 2 (w).  ``Trivar.ctlpts`` is (nw, nv, nu, width),
u fastest, so direction d lives on array axis ``2 - d``; the NURBS kernels of
``nurbs`` take any axis, so every operation here is one kernel call on that
axis.  IRIT's conventions (checked against IRIT itself): a Bezier trivariate
stays Bezier under region, subdivision and degree raising, and becomes a
B-spline under knot insertion and reparametrization; a derivative of a
floating direction is not clamped first.  Errors are ``FreeformError``s naming
the argument of the calling built-in.
"""
from __future__ import annotations

from bisect import bisect_left, bisect_right
from typing import Any, Sequence

import numpy as np

from ..model.geom import Surface, Trivar
from ..model.values import ptype_rational
from . import freeform as ff
from . import nurbs as nb
from .freeform import FreeformError, check_order, common_ptype, ctlpts_array, make_knots, with_ptype

DIR_NAMES = ("u", "v", "w")


def _axis(d: int) -> int:
    return 2 - d


def boundary_surfaces(tv: Trivar) -> list[Surface]:
    """The six faces of a trivariate's parameter box, as surfaces: w at its two ends
    (u, v surfaces), then v (u, w), then u (v, w).  A periodic direction has no ends,
    so it gives no faces."""
    ku, kv, kw = tv.orders
    tu, tv_, tw = tv.knots
    pu, pv, pw = tv.periodic
    c = tv.ctlpts                                   # (nw, nv, nu, width)
    out = []
    if not pw:
        for k in (0, -1):
            out.append(Surface((ku, kv), tv.ptype, c[k], tu, tv_, pu, pv))
    if not pv:
        for j in (0, -1):
            out.append(Surface((ku, kw), tv.ptype, c[:, j], tu, tw, pu, pw))
    if not pu:
        for i in (0, -1):
            out.append(Surface((kv, kw), tv.ptype, c[:, :, i], tv_, tw, pv, pw))
    return out


# ------------------------------------------------------------------ unpacking
def knots_of(tv: Trivar, d: int) -> np.ndarray:
    """The knot vector of direction d (Bezier directions: 0^k 1^k)."""
    kn = tv.knots[d]
    return nb.bezier_knots(tv.orders[d]) if kn is None else kn


def wrapped(tv: Trivar, dirs: Sequence[int] = (0, 1, 2)) -> np.ndarray:
    """The control points with the periodic directions among ``dirs`` wrapped."""
    p = tv.ctlpts
    for d in dirs:
        if tv.periodic[d]:
            p = nb.wrap_periodic(p, tv.orders[d], axis=_axis(d))
    return p


def trivar_domain(tv: Trivar) -> list[float]:
    """[u0, u1, v0, v1, w0, w1]."""
    p = wrapped(tv)
    out: list[float] = []
    for d in range(3):
        out.extend(nb.domain(knots_of(tv, d), tv.orders[d], p.shape[_axis(d)]))
    return out


def check_tv_param(tv: Trivar, d: int, t: float, arg: int) -> None:
    dom = trivar_domain(tv)
    t0, t1 = dom[2 * d], dom[2 * d + 1]
    tol = 1e-10 * max(1.0, t1 - t0)
    if not t0 - tol <= t <= t1 + tol:
        raise FreeformError(f"{DIR_NAMES[d]} = {t:g} is outside the trivariate's {DIR_NAMES[d]} "
                            f"domain [{t0:g}, {t1:g}]", arg)


# -------------------------------------------------------------- constructors
def _mesh3(planes: Sequence[Sequence[Sequence[Any]]], arg: int) -> tuple[str, np.ndarray]:
    """(ptype, (nw, nv, nu, width)) of a list of planes of rows of control points."""
    if len(planes) < 1:
        raise FreeformError("the control mesh has no planes", arg)
    nv = {len(pl) for pl in planes}
    if len(nv) != 1:
        raise FreeformError(f"the planes of the control mesh have different numbers of rows {sorted(nv)}",
                            arg)
    nu = {len(r) for pl in planes for r in pl}
    if len(nu) != 1:
        raise FreeformError(f"the rows of the control mesh have different lengths {sorted(nu)}", arg)
    flat = [p for pl in planes for r in pl for p in r]
    pt, arr = ctlpts_array(flat, arg)
    return pt, arr.reshape(len(planes), nv.pop(), nu.pop(), -1)


def tbezier(planes: Sequence[Sequence[Sequence[Any]]]) -> Trivar:
    """A Bezier trivariate: its orders are the mesh's sizes (u along a row, v across
    the rows of a plane, w across the planes)."""
    pt, arr = _mesh3(planes, 0)
    nw, nv, nu = arr.shape[:3]
    if min(nu, nv, nw) < 2:
        raise FreeformError("a Bezier trivariate needs at least 2 control points in each direction", 0)
    for n in (nu, nv, nw):
        check_order(n, 0)
    return Trivar((nu, nv, nw), pt, arr)


def tbspline(orders: Sequence[int], planes: Sequence[Sequence[Sequence[Any]]],
             kvs: Sequence[Any]) -> Trivar:
    """A B-spline trivariate of these orders and knot vectors (each a kind name or an array)."""
    pt, arr = _mesh3(planes, 3)
    nw, nv, nu = arr.shape[:3]
    sizes = (nu, nv, nw)
    if min(sizes) < 2:
        raise FreeformError("a B-spline trivariate needs at least 2 control points in each direction", 3)
    if len(kvs) != 3:
        raise FreeformError("expects a list of three knot vectors (u, v and w)", 4)
    knots, per = [], []
    for d in range(3):
        k = int(orders[d])
        check_order(k, d)
        if k > sizes[d]:
            raise FreeformError(f"{DIR_NAMES[d]} order {k} is larger than the {sizes[d]} control "
                                f"points in that direction", d)
        kn, p = make_knots(kvs[d], sizes[d], k, 4)
        knots.append(kn)
        per.append(p)
    return Trivar(tuple(int(k) for k in orders), pt, arr, tuple(knots), tuple(per))  # type: ignore[arg-type]


# ----------------------------------------------------------------- evaluation
def eval_raw(tv: Trivar, u: Any, v: Any, w: Any) -> np.ndarray:
    """Raw (homogeneous for rational types) points (N, width) at paired (u_i, v_i, w_i)."""
    p = wrapped(tv)
    idx, vals = [], []
    for d, t in enumerate((u, v, w)):
        k = tv.orders[d]
        s, b = nb.basis_funs(knots_of(tv, d), k, p.shape[_axis(d)],
                             np.asarray(t, dtype=np.float64).reshape(-1))
        idx.append(s[:, None] - k + 1 + np.arange(k))
        vals.append(b)
    g = p[idx[2][:, :, None, None], idx[1][:, None, :, None], idx[0][:, None, None, :]]
    return np.einsum("nc,nb,na,ncbaw->nw", vals[2], vals[1], vals[0], g)


class _Prepared:
    """A trivariate unpacked for evaluation at one point at a time: knots as Python
    lists, periodic directions wrapped, the domain.  Scripts warp models vertex by
    vertex with teval, so a call must cost microseconds, not a numpy pipeline."""

    __slots__ = ("tv", "key", "orders", "knots", "sizes", "dom", "pts")

    def __init__(self, tv: Trivar) -> None:
        self.tv = tv                     # held, so that its id is not reused while cached
        self.key = _prep_key(tv)
        self.orders = tv.orders
        self.pts = wrapped(tv)
        self.knots = [knots_of(tv, d).tolist() for d in range(3)]
        self.sizes = [self.pts.shape[_axis(d)] for d in range(3)]
        self.dom = trivar_domain(tv)

    def basis(self, d: int, t: float) -> tuple[int, list[float]]:
        """(first control point index, the k non-zero basis values) at t: Cox-de Boor
        on floats, spans chosen as ``nurbs.find_spans`` does."""
        kn, k, n = self.knots[d], self.orders[d], self.sizes[d]
        lo, hi = kn[k - 1], kn[n]
        if t >= hi:
            span = bisect_left(kn, hi) - 1
        elif t < lo:
            span = k - 1
        else:
            span = bisect_right(kn, t) - 1
        span = min(max(span, k - 1), bisect_left(kn, hi) - 1)
        N = [1.0] + [0.0] * (k - 1)
        left = [0.0] * k
        right = [0.0] * k
        for j in range(1, k):
            left[j] = t - kn[span + 1 - j]
            right[j] = kn[span + j] - t
            saved = 0.0
            for r in range(j):
                den = right[r + 1] + left[j - r]
                tmp = N[r] / den if den != 0 else 0.0
                N[r] = saved + right[r + 1] * tmp
                saved = left[j - r] * tmp
            N[j] = saved
        return span - k + 1, N

    def point(self, u: float, v: float, w: float) -> np.ndarray:
        (iu, bu), (iv, bv), (iw, bw) = self.basis(0, u), self.basis(1, v), self.basis(2, w)
        ku, kv, kw = self.orders
        block = self.pts[iw:iw + kw, iv:iv + kv, iu:iu + ku]
        # the tensor of basis products as one vector (an einsum or outer products cost far more than
        # the sums on so few numbers)
        wts = np.array([c * b * a for c in bw for b in bv for a in bu])
        return wts @ block.reshape(-1, block.shape[-1])


def _prep_key(tv: Trivar) -> tuple[Any, ...]:
    return (id(tv.ctlpts), tv.orders, tuple(id(k) for k in tv.knots), tv.periodic)


_PREPARED: dict[int, _Prepared] = {}


def _prepared(tv: Trivar) -> _Prepared:
    pr = _PREPARED.get(id(tv))
    if pr is None or pr.tv is not tv or pr.key != _prep_key(tv):
        if len(_PREPARED) >= 8:          # a few trivariates in use at a time
            _PREPARED.pop(next(iter(_PREPARED)))
        pr = _PREPARED[id(tv)] = _Prepared(tv)
    return pr


def teval(tv: Trivar, u: float, v: float, w: float) -> np.ndarray:
    """The raw control point of the trivariate at (u, v, w), inside its domain."""
    pr = _prepared(tv)
    for d, t in enumerate((u, v, w)):
        t0, t1 = pr.dom[2 * d], pr.dom[2 * d + 1]
        tol = 1e-10 * max(1.0, t1 - t0)
        if not t0 - tol <= t <= t1 + tol:
            raise FreeformError(f"{DIR_NAMES[d]} = {t:g} is outside the trivariate's {DIR_NAMES[d]} "
                                f"domain [{t0:g}, {t1:g}]", d + 1)
    return pr.point(u, v, w)


def strivar(tv: Trivar, d: int, t: float) -> Surface:
    """The iso surface at parameter t of direction d; the surface's u, v are the
    trivariate's two other directions in order (u < v < w)."""
    check_tv_param(tv, d, t, 2)
    k = tv.orders[d]
    p = wrapped(tv, (d,))
    B = nb.basis_matrix(knots_of(tv, d), k, p.shape[_axis(d)], np.array([float(t)]))[0]
    pts = np.tensordot(p, B, axes=(_axis(d), 0))      # the two other directions, w outermost
    a, b = [e for e in range(3) if e != d]
    if tv.is_bezier:
        return Surface((tv.orders[a], tv.orders[b]), tv.ptype, pts)
    return Surface((tv.orders[a], tv.orders[b]), tv.ptype, pts, tv.knots[a], tv.knots[b],
                   tv.periodic[a], tv.periodic[b])


# ------------------------------------------------------ per-direction plumbing
def _is_bezier_knots(kn: np.ndarray, k: int) -> bool:
    return kn.shape[0] == 2 * k and bool(np.all(kn[:k] == 0)) and bool(np.all(kn[k:] == 1))


def _dir_data(tv: Trivar, d: int, clamp: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(knots, control points) of direction d made non-periodic (wrapped, and clamped
    when asked: an open end makes region and splitting plain)."""
    kn, p = knots_of(tv, d), wrapped(tv, (d,))
    if clamp and tv.knots[d] is not None:
        kn, p = nb.clamp(kn, tv.orders[d], p, axis=_axis(d))
    return kn, p


def _dir_set(tv: Trivar, d: int, kn: np.ndarray, order: int, pts: np.ndarray,
             keep_bezier: bool) -> Trivar:
    """tv with direction d's knots, order and points replaced (no longer periodic there).
    ``keep_bezier``: a Bezier source stays Bezier when every knot vector is 0^k 1^k."""
    orders = list(tv.orders)
    orders[d] = order
    knots = [knots_of(tv, e) for e in range(3)]
    knots[d] = kn
    per = list(tv.periodic)
    per[d] = False
    if keep_bezier and tv.is_bezier and all(_is_bezier_knots(knots[e], orders[e]) for e in range(3)):
        out = Trivar(tuple(orders), tv.ptype, pts)  # type: ignore[arg-type]
    else:
        out = Trivar(tuple(orders), tv.ptype, pts, tuple(knots), tuple(per))  # type: ignore[arg-type]
    out.attrs = dict(tv.attrs)
    return out


# ------------------------------------------------------------------ operations
def tregion(tv: Trivar, d: int, t0: float, t1: float) -> Trivar:
    """The piece of tv over [t0, t1] in direction d (a Bezier one is reparametrized to [0, 1])."""
    check_tv_param(tv, d, t0, 2)
    check_tv_param(tv, d, t1, 3)
    if t0 > t1:
        t0, t1 = t1, t0
    if t0 == t1:
        raise FreeformError("the region is empty (MinParam = MaxParam)", 3)
    k = tv.orders[d]
    kn, p = _dir_data(tv, d)
    kn2, p2 = nb.region(kn, k, p, t0, t1, axis=_axis(d))
    if tv.is_bezier:  # one clamped span again: a Bezier piece over [0, 1]
        kn2 = nb.bezier_knots(k)
    return _dir_set(tv, d, kn2, k, p2, True)


def tdivide(tv: Trivar, d: int, t: float) -> tuple[Trivar, Trivar]:
    """tv split at parameter t (strictly inside the domain) of direction d."""
    dom = trivar_domain(tv)
    lo, hi = dom[2 * d], dom[2 * d + 1]
    if not lo < t < hi:
        raise FreeformError(f"parameter {t:g} must lie inside ({lo:g}, {hi:g})", 2)
    return tregion(tv, d, lo, t), tregion(tv, d, t, hi)


def trefine(tv: Trivar, d: int, replace: bool, knots: Any) -> Trivar:
    """Knots inserted in direction d, or (replace) that direction's knot vector replaced."""
    new = np.asarray(knots, dtype=np.float64).reshape(-1)
    k = tv.orders[d]
    if replace:
        n = tv.ctlpts.shape[_axis(d)]
        try:
            nb.validate_knots(new, n, k, tv.periodic[d])
        except nb.NurbsError as e:
            raise FreeformError(str(e), 3) from None
        orders, kns = tv.orders, [knots_of(tv, e) for e in range(3)]
        kns[d] = new
        out = Trivar(orders, tv.ptype, tv.ctlpts, tuple(kns), tv.periodic)  # type: ignore[arg-type]
        out.attrs = dict(tv.attrs)
        return out
    kn, p = _dir_data(tv, d)
    t0, t1 = nb.domain(kn, k, p.shape[_axis(d)])
    if np.any((new < t0) | (new > t1)):
        raise FreeformError(f"knots to insert must lie in the domain [{t0:g}, {t1:g}]", 3)
    kn2, p2 = nb.refine(kn, k, p, new, axis=_axis(d))
    return _dir_set(tv, d, kn2, k, p2, False)


def treparam(tv: Trivar, d: int, t0: float, t1: float) -> Trivar:
    """The same trivariate over [t0, t1] in direction d (its knots mapped affinely)."""
    if not t1 > t0:
        raise FreeformError("the new domain must have MinParam < MaxParam", 3)
    p = wrapped(tv, (d,))
    kns = [knots_of(tv, e) for e in range(3)]
    kns[d] = nb.reparam_knots(kns[d], tv.orders[d], p.shape[_axis(d)], t0, t1)
    out = Trivar(tv.orders, tv.ptype, tv.ctlpts, tuple(kns), tv.periodic)  # type: ignore[arg-type]
    out.attrs = dict(tv.attrs)
    return out


def traise(tv: Trivar, d: int, order: int) -> Trivar:
    """tv raised to ``order`` in direction d (the shape is kept exactly)."""
    check_order(order, 2)
    k = tv.orders[d]
    if order < k:
        raise FreeformError(f"new order {order} is lower than the trivariate's {DIR_NAMES[d]} order {k}", 2)
    if order == k:
        return tv.copy()
    if tv.is_bezier:
        out = tv.copy()
        out.ctlpts = nb.bezier_raise(tv.ctlpts, order, axis=_axis(d))
        out.orders = tuple(order if e == d else tv.orders[e] for e in range(3))
        return out
    kn, p = _dir_data(tv, d)
    kn2, p2 = nb.raise_degree(kn, k, p, order, axis=_axis(d))
    return _dir_set(tv, d, kn2, order, p2, False)


def tderive(tv: Trivar, d: int) -> Trivar:
    """The partial derivative along direction d, a trivariate of one order less there."""
    k = tv.orders[d]
    if k < 2:
        raise FreeformError(f"order 1 in {DIR_NAMES[d]}: no derivative", 1)
    if ptype_rational(tv.ptype):
        raise FreeformError("the derivative of a rational trivariate is not supported yet", 0)
    kn, p = _dir_data(tv, d, clamp=False)
    kn2, k2, q = nb.hodograph(kn, k, p, axis=_axis(d))
    return _dir_set(tv, d, kn2, k2, q, True)


# ------------------------------------------------------------ from surfaces
def _srf_dir(s: Surface, i: int) -> tuple[np.ndarray, int]:
    kn = s.knots_u if i == 0 else s.knots_v
    k = s.orders[i]
    return (nb.bezier_knots(k) if kn is None else kn), k


def compatible_surfaces(srfs: Sequence[Surface]) -> list[Surface]:
    """Surfaces of one point type, orders and knot vectors (shapes kept): Bezier ones
    of different orders are raised; when any is a B-spline all become open B-splines,
    raised to the largest orders, on a common domain ([0, 1] unless they share one),
    and refined to the union of their knots."""
    pt = common_ptype([s.ptype for s in srfs])
    out = [with_ptype(s, pt) for s in srfs]
    for i, direction in enumerate(("u", "v")):
        k = max(s.orders[i] for s in out)
        out = [ff.sraise(s, direction, k) for s in out]
    if all(s.is_bezier for s in out):
        return out
    out = [ff.to_bspline_any(s) for s in out]
    for i, direction in enumerate(("u", "v")):
        k = out[0].orders[i]
        doms = {tuple(np.round(nb.domain(_srf_dir(s, i)[0], k, s.ctlpts.shape[1 - i]), 12)) for s in out}
        if len(doms) != 1:
            out = [ff.sreparam(s, direction, 0.0, 1.0) for s in out]
        allk: dict[float, int] = {}
        for s in out:
            vals, cnt = np.unique(np.round(_srf_dir(s, i)[0][k:-k], 12), return_counts=True)
            for a, c in zip(vals.tolist(), cnt.tolist()):
                allk[a] = max(allk.get(a, 0), c)
        res = []
        for s in out:
            vals, cnt = np.unique(np.round(_srf_dir(s, i)[0][k:-k], 12), return_counts=True)
            have = dict(zip(vals.tolist(), cnt.tolist()))
            ins = [a for a, c in allk.items() for _ in range(c - have.get(a, 0))]
            res.append(ff.srefine(s, direction, False, ins) if ins else s)
        out = res
    return out


def tfromsrfs(srfs: Sequence[Surface], order: int, kv: str) -> Trivar:
    """The trivariate whose control planes (along w) are the surfaces' meshes, made
    compatible, of ``order`` across them with open, floating or periodic ends."""
    if len(srfs) < 2:
        raise FreeformError("needs at least two surfaces", 0)
    n = len(srfs)
    check_order(int(order), 1)
    if order < 2:
        raise FreeformError("the order across the surfaces must be at least 2", 1)
    if order > n:
        raise FreeformError(f"order {order} is larger than the number of surfaces {n}", 1)
    ss = compatible_surfaces(srfs)
    pts = np.stack([s.ctlpts for s in ss])
    a = ss[0]
    if kv == nb.KV_PERIODIC:
        # IRIT spaces these knots 1 / (n - k + 1) apart (not 1 / n as a curve's)
        tw = (nb.knots_periodic(n, order) - (order - 1)) / (n - order + 1)
        per = True
    else:
        tw, per = make_knots(kv, n, order, 2)
    if a.is_bezier and kv == nb.KV_OPEN and order == n:
        return Trivar((a.orders[0], a.orders[1], order), a.ptype, pts)
    tu, _ = _srf_dir(a, 0)
    tv_, _ = _srf_dir(a, 1)
    return Trivar((a.orders[0], a.orders[1], order), a.ptype, pts, (tu, tv_, tw),
                  (a.periodic_u, a.periodic_v, per))


# ------------------------------------------------------------ compatibility
def _merge_knots(kns: Sequence[np.ndarray], k: int) -> dict[float, int]:
    """The union of interior knots (rounded), each with its largest multiplicity."""
    allk: dict[float, int] = {}
    for kn in kns:
        vals, cnt = np.unique(np.round(kn[k:-k], 12), return_counts=True)
        for a, c in zip(vals.tolist(), cnt.tolist()):
            allk[a] = max(allk.get(a, 0), c)
    return allk


def compatible_trivars(a: Trivar, b: Trivar) -> tuple[Trivar, Trivar]:
    """Two trivariates of one point type, orders and knot vectors (shapes kept): raised
    to the larger orders; unless both are Bezier, open B-splines over [0, 1] in every
    direction refined to the union of their knots (as ffcompat does for surfaces)."""
    pt = common_ptype([a.ptype, b.ptype])
    out = []
    for t in (a, b):
        c = t.copy()
        c.ptype, c.ctlpts = pt, ff.convert_points(t.ctlpts, t.ptype, pt)
        out.append(c)
    x, y = out
    for d in range(3):
        k = max(x.orders[d], y.orders[d])
        x, y = traise(x, d, k), traise(y, d, k)
    if x.is_bezier and y.is_bezier:
        return x, y
    res = []
    for t in (x, y):
        for d in range(3):
            kn, p = _dir_data(t, d)
            kn = nb.reparam_knots(kn, t.orders[d], p.shape[_axis(d)], 0.0, 1.0)
            t = _dir_set(t, d, kn, t.orders[d], p, False)
        res.append(t)
    x, y = res
    for d in range(3):
        k = x.orders[d]
        allk = _merge_knots([knots_of(x, d), knots_of(y, d)], k)
        pair = []
        for t in (x, y):
            vals, cnt = np.unique(np.round(knots_of(t, d)[k:-k], 12), return_counts=True)
            have = dict(zip(vals.tolist(), cnt.tolist()))
            ins = [v for v, c in allk.items() for _ in range(c - have.get(v, 0))]
            if ins:
                kn2, p2 = nb.refine(np.round(knots_of(t, d), 12), k, t.ctlpts, ins, axis=_axis(d))
                t = _dir_set(t, d, kn2, k, p2, False)
            pair.append(t)
        x, y = pair
    return x, y


def tmorph(a: Trivar, b: Trivar, blend: float) -> Trivar:
    """The convex blend (1 - t) a + t b of two compatible trivariates."""
    if (a.orders != b.orders or a.ptype != b.ptype or a.ctlpts.shape != b.ctlpts.shape
            or a.periodic != b.periodic
            or any((p is None) != (q is None) or (p is not None and q is not None and
                   (p.shape != q.shape or not np.allclose(p, q))) for p, q in zip(a.knots, b.knots))):
        raise FreeformError("the trivariates are not compatible (make them so with ffcompat)", 1)
    out = a.copy()
    out.ctlpts = (1.0 - blend) * a.ctlpts + blend * b.ctlpts
    return out
