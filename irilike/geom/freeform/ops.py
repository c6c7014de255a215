"""Operations on curves and surfaces: refinement, regions and subdivision,
reparametrisation, degree raising, reversal, isocurves, derivatives, merging
and making freeforms compatible."""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from ...model.geom import Curve, Surface
from ...model.values import ptype_rational
from .. import nurbs as nb
from .base import (
    DIR_U,
    DIR_V,
    MAX_ORDER,
    FreeformError,
    check_param,
    check_srf_param,
    common_ptype,
    to_bspline,
    to_bspline_any,
    to_bspline_srf,
    with_ptype,
)


# ----------------------------------------------------------- curve ops
def crefine(crv: Curve, replace: bool, knots: Any) -> Curve:
    kn_new = np.asarray(knots, dtype=np.float64).reshape(-1)
    out = crv.copy()
    if replace:
        want = crv.n + (2 * crv.order - 1 if crv.periodic else crv.order)
        if kn_new.shape[0] != want:
            raise FreeformError(f"a replacing knot vector needs {want} knots, got {kn_new.shape[0]}", 2)
        try:
            nb.validate_knots(kn_new, crv.n, crv.order, crv.periodic)
        except nb.NurbsError as e:
            raise FreeformError(str(e), 2) from None
        out.knots = kn_new
        return out
    b = to_bspline(crv)
    t0, t1 = nb.curve_domain(b)
    if np.any((kn_new < t0) | (kn_new > t1)):
        raise FreeformError(f"knots to insert must lie in the domain [{t0:g}, {t1:g}]", 2)
    assert b.knots is not None  # to_bspline always gives knots
    b.knots, b.ctlpts = nb.refine(b.knots, b.order, b.ctlpts, kn_new)
    return b


def cregion(crv: Curve, t0: float, t1: float) -> Curve:
    check_param(crv, t0, 1)
    check_param(crv, t1, 2)
    if t0 > t1:
        t0, t1 = t1, t0
    if t1 - t0 <= 0:
        raise FreeformError("the region is empty (t0 = t1)", 2)
    b = to_bspline(crv)
    assert b.knots is not None
    kn, p = nb.region(b.knots, b.order, b.ctlpts, t0, t1)
    out = b.copy()
    out.knots, out.ctlpts = kn, p
    if crv.is_bezier:
        # a region of a Bezier curve is a Bezier curve over [0, 1]
        out.knots = None
    return out


def cdivide(crv: Curve, t: float) -> tuple[Curve, Curve]:
    check_param(crv, t, 1)
    t0, t1 = nb.curve_domain(crv)
    if t <= t0 or t >= t1:
        # IRIT divides at an end too: the whole curve (clamped there) and a piece that is
        # just the end point (here a curve of that order with every control point on it)
        whole = cregion(crv, t0, t1)
        edge = whole.ctlpts[:1] if t <= t0 else whole.ctlpts[-1:]
        flat = Curve(whole.order, whole.ptype, np.repeat(edge, whole.order, axis=0))
        return (flat, whole) if t <= t0 else (whole, flat)
    return cregion(crv, t0, t), cregion(crv, t, t1)


def creparam(crv: Curve, t0: float, t1: float) -> Curve:
    if not t1 > t0:
        raise FreeformError("the new domain must have t0 < t1", 2)
    out = crv.copy()
    if crv.is_bezier:
        out.knots = nb.bezier_knots(crv.order)
    k, kn, p = nb.curve_arrays(out)
    out.knots = nb.reparam_knots(kn, k, p.shape[0], t0, t1)
    return out


def check_order(order: int, arg: int) -> None:
    if order > MAX_ORDER:
        raise FreeformError(f"order {order} is above the supported maximum {MAX_ORDER}", arg)


def craise(crv: Curve, order: int) -> Curve:
    check_order(order, 1)
    if order < crv.order:
        raise FreeformError(f"new order {order} is lower than the curve's order {crv.order}", 1)
    if order == crv.order:
        return crv.copy()
    out = crv.copy()
    if crv.is_bezier:
        out.order, out.ctlpts = int(order), nb.bezier_raise(crv.ctlpts, int(order))
        return out
    b = to_bspline(crv)
    assert b.knots is not None
    out.knots, out.ctlpts = nb.raise_degree(b.knots, b.order, b.ctlpts, int(order))
    out.order, out.periodic = int(order), False
    return out


def reverse_curve(crv: Curve) -> Curve:
    """The same curve traversed backwards over the same domain."""
    out = crv.copy()
    if crv.knots is None:
        out.ctlpts = crv.ctlpts[::-1].copy()
        return out
    b = to_bspline(crv) if crv.periodic else crv
    kn = b.knots
    assert kn is not None
    out.knots = (kn[0] + kn[-1]) - kn[::-1]
    out.ctlpts = b.ctlpts[::-1].copy()
    out.periodic = False
    return out


def reverse_surface(srf: Surface) -> Surface:
    """Reverse the u direction (the normal flips)."""
    out = srf.copy()
    if srf.knots_u is None:
        out.ctlpts = srf.ctlpts[:, ::-1].copy()
        return out
    b = to_bspline_srf(srf) if srf.periodic_u else srf
    assert b.knots_u is not None
    out.knots_u = (b.knots_u[0] + b.knots_u[-1]) - b.knots_u[::-1]
    out.ctlpts = b.ctlpts[:, ::-1].copy()
    out.knots_v, out.periodic_v = b.knots_v, b.periodic_v
    out.periodic_u = False
    return out



# --------------------------------------------------------- surface ops
def _srf_axis(direction: str) -> int:
    return 1 if direction == DIR_U else 0


def isocurve(srf: Surface, direction: str, t: float) -> Curve:
    """The curve at constant u = t (direction 'u') or constant v = t ('v')."""
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    if direction == DIR_U:
        B = nb.basis_matrix(tu, ku, p.shape[1], np.array([t]))[0]
        pts = np.tensordot(p, B, axes=(1, 0))             # (nv, w): along v
        order, kn, per, bez = kv, srf.knots_v, srf.periodic_v, srf.knots_v is None
        if per:
            pts = pts[:srf.ctlpts.shape[0]]
    else:
        B = nb.basis_matrix(tv, kv, p.shape[0], np.array([t]))[0]
        pts = np.tensordot(B, p, axes=(0, 0))             # (nu, w): along u
        order, kn, per, bez = ku, srf.knots_u, srf.periodic_u, srf.knots_u is None
        if per:
            pts = pts[:srf.ctlpts.shape[1]]
    return Curve(order, srf.ptype, pts, None if bez else kn, per)


def mesh_curve(srf: Surface, direction: str, i: int) -> Curve:
    """Row i (direction 'v': the i-th row along u) or column i ('u') of the control mesh."""
    nv, nu = srf.ctlpts.shape[:2]
    if direction == DIR_V:
        if not 0 <= i < nv:
            raise FreeformError(f"row index {i} out of range 0..{nv - 1}", 2)
        kn, per, bez = srf.knots_u, srf.periodic_u, srf.knots_u is None
        return Curve(srf.orders[0], srf.ptype, srf.ctlpts[i], None if bez else kn, per)
    if not 0 <= i < nu:
        raise FreeformError(f"column index {i} out of range 0..{nu - 1}", 2)
    kn, per, bez = srf.knots_v, srf.periodic_v, srf.knots_v is None
    return Curve(srf.orders[1], srf.ptype, srf.ctlpts[:, i], None if bez else kn, per)


def _srf_dir_data(srf: Surface, direction: str):
    b = to_bspline_srf(srf)
    if direction == DIR_U:
        tu = b.knots_u if b.knots_u is not None else nb.bezier_knots(b.orders[0])
        return b, tu, b.orders[0], 1
    tv = b.knots_v if b.knots_v is not None else nb.bezier_knots(b.orders[1])
    return b, tv, b.orders[1], 0


def _srf_set(b: Surface, direction: str, kn: np.ndarray | None, order: int, pts: np.ndarray,
             src: Surface) -> Surface:
    out = b.copy()
    out.ctlpts = pts
    if direction == DIR_U:
        out.knots_u, out.orders, out.periodic_u = kn, (order, b.orders[1]), False
        if out.knots_v is None and kn is not None:
            out.knots_v = nb.bezier_knots(b.orders[1])
    else:
        out.knots_v, out.orders, out.periodic_v = kn, (b.orders[0], order), False
        if out.knots_u is None and kn is not None:
            out.knots_u = nb.bezier_knots(b.orders[0])
    if src.is_bezier and kn is not None and _is_bezier_knots(out.knots_u, out.orders[0]) \
            and _is_bezier_knots(out.knots_v, out.orders[1]):
        out.knots_u = out.knots_v = None
    return out


def _is_bezier_knots(kn: np.ndarray | None, k: int) -> bool:
    return kn is None or (kn.shape[0] == 2 * k and bool(np.all(kn[:k] == 0)) and bool(np.all(kn[k:] == 1)))


def sregion(srf: Surface, direction: str, t0: float, t1: float) -> Surface:
    if direction == DIR_U:
        check_srf_param(srf, t0, None, 2, 2)
        check_srf_param(srf, t1, None, 3, 3)
    else:
        check_srf_param(srf, None, t0, 2, 2)
        check_srf_param(srf, None, t1, 3, 3)
    if t0 > t1:
        t0, t1 = t1, t0
    if t1 == t0:
        raise FreeformError("the region is empty (t0 = t1)", 3)
    b, kn, k, ax = _srf_dir_data(srf, direction)
    kn2, p = nb.region(kn, k, b.ctlpts, t0, t1, axis=ax)
    if srf.is_bezier:
        kn2 = nb.reparam_knots(kn2, k, p.shape[ax], 0.0, 1.0)
    return _srf_set(b, direction, kn2, k, p, srf)


def sdivide(srf: Surface, direction: str, t: float) -> tuple[Surface, Surface]:
    u0, u1, v0, v1 = nb.surface_domain(srf)
    lo, hi = (u0, u1) if direction == DIR_U else (v0, v1)
    if t == lo or t == hi:
        # IRIT divides at an end too (bspline.irt opens a floating knot vector so): the
        # whole surface, clamped there, and a piece that is just its boundary curve
        whole = sregion(srf, direction, lo, hi)
        b, _, k, ax = _srf_dir_data(whole, direction)
        edge = np.take(b.ctlpts, [0] if t == lo else [-1], axis=ax)
        flat = _srf_set(b, direction, np.concatenate([np.zeros(k), np.ones(k)]), k,
                        np.repeat(edge, k, axis=ax), whole)
        return (flat, whole) if t == lo else (whole, flat)
    if not lo < t < hi:
        raise FreeformError(f"parameter {t:g} must lie inside [{lo:g}, {hi:g}]", 2)
    return sregion(srf, direction, lo, t), sregion(srf, direction, t, hi)


def srefine(srf: Surface, direction: str, replace: bool, knots: Any) -> Surface:
    kn_new = np.asarray(knots, dtype=np.float64).reshape(-1)
    if replace:
        k = srf.orders[0] if direction == DIR_U else srf.orders[1]
        n = srf.ctlpts.shape[1] if direction == DIR_U else srf.ctlpts.shape[0]
        per = srf.periodic_u if direction == DIR_U else srf.periodic_v
        try:
            nb.validate_knots(kn_new, n, k, per)
        except nb.NurbsError as e:
            raise FreeformError(str(e), 3) from None
        out = srf.copy()
        if direction == DIR_U:
            out.knots_u = kn_new
            if out.knots_v is None:
                out.knots_v = nb.bezier_knots(srf.orders[1])
        else:
            out.knots_v = kn_new
            if out.knots_u is None:
                out.knots_u = nb.bezier_knots(srf.orders[0])
        return out
    b, kn, k, ax = _srf_dir_data(srf, direction)
    n = b.ctlpts.shape[ax]
    t0, t1 = nb.domain(kn, k, n)
    if np.any((kn_new < t0) | (kn_new > t1)):
        raise FreeformError(f"knots to insert must lie in the domain [{t0:g}, {t1:g}]", 3)
    kn2, p = nb.refine(kn, k, b.ctlpts, kn_new, axis=ax)
    out = _srf_set(b, direction, kn2, k, p, b)
    return out


def sreparam(srf: Surface, direction: str, t0: float, t1: float) -> Surface:
    if not t1 > t0:
        raise FreeformError("the new domain must have t0 < t1", 3)
    out = srf.copy()
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    if direction == DIR_U:
        out.knots_u = nb.reparam_knots(tu, ku, p.shape[1], t0, t1)
        out.knots_v = tv
    else:
        out.knots_v = nb.reparam_knots(tv, kv, p.shape[0], t0, t1)
        out.knots_u = tu
    return out


def sraise(srf: Surface, direction: str, order: int) -> Surface:
    check_order(order, 2)
    k = srf.orders[0] if direction == DIR_U else srf.orders[1]
    if order < k:
        raise FreeformError(f"new order {order} is lower than the surface's order {k}", 2)
    if order == k:
        return srf.copy()
    ax = _srf_axis(direction)
    if srf.is_bezier:
        out = srf.copy()
        out.ctlpts = nb.bezier_raise(srf.ctlpts, int(order), axis=ax)
        out.orders = (int(order), srf.orders[1]) if direction == DIR_U else (srf.orders[0], int(order))
        return out
    b, kn, k, ax = _srf_dir_data(srf, direction)
    kn2, p = nb.raise_degree(kn, k, b.ctlpts, int(order), axis=ax)
    return _srf_set(b, direction, kn2, int(order), p, b)



# ------------------------------------------------------------ derivatives
def cderive(crv: Curve) -> Curve:
    """The derivative curve: a hodograph, or an exact rational curve (A'w - Aw') / w^2."""
    if crv.order < 2:
        raise FreeformError("a curve of order 1 has no derivative", 0)
    if not ptype_rational(crv.ptype):
        b = to_bspline(crv) if not crv.is_bezier else crv
        k, kn, p = nb.curve_arrays(b)
        kn2, k2, q = nb.hodograph(kn, k, p)
        return Curve(k2, crv.ptype, q, None if crv.is_bezier else kn2)
    b = to_bspline_any(crv)
    assert b.knots is not None  # to_bspline_any always gives knots
    k = b.order

    def piece(kn: np.ndarray, k: int, p: np.ndarray) -> tuple[np.ndarray, int, np.ndarray]:
        k2 = 2 * k - 1
        kn2 = nb.raise_knots(kn, k, k2, 1)

        def vals(t: np.ndarray) -> np.ndarray:
            a, da = nb.raw_derivatives(kn, k, p, t, 1)
            w, dw = a[:, :1], da[:, :1]
            return np.concatenate([w * w, da[:, 1:] * w - a[:, 1:] * dw], axis=1)

        return kn2, k2, nb.collocate(kn2, k2, kn2.shape[0] - k2, vals)

    kn2, k2, q = nb.piecewise(b.knots, k, b.ctlpts, k - 1, 0, piece)
    out = Curve(k2, crv.ptype, q, kn2)
    if crv.is_bezier:
        out.knots = None
    return out


def sderive(srf: Surface, direction: str) -> Surface:
    """The partial derivative surface along u or v (exact, rational included)."""
    k = srf.orders[0] if direction == DIR_U else srf.orders[1]
    if k < 2:
        raise FreeformError("order 1 in that direction: no derivative", 1)
    b = to_bspline_any(srf)
    (ku, kv), tu, tv, p = nb.surface_arrays(b)
    ax = _srf_axis(direction)
    if not ptype_rational(srf.ptype):
        kn = tu if direction == DIR_U else tv
        kn2, k2, q = nb.hodograph(kn, k, p, axis=ax)
        out = _srf_set(b, direction, kn2, k2, q, b)
        if srf.is_bezier:
            out.knots_u = out.knots_v = None
        return out
    # rational: (dA w - A dw, w^2) live in the spaces of doubled orders; pieces
    # between C0 knots of the derivative direction are done separately
    other = tv if direction == DIR_U else tu
    ko = kv if direction == DIR_U else ku
    if np.unique(other[ko:-ko], return_counts=True)[1].max(initial=0) >= ko:
        raise FreeformError("derivative of a rational surface that is discontinuous across the "
                            "other direction is not supported yet", 0)
    kd = ku if direction == DIR_U else kv
    kn_d = tu if direction == DIR_U else tv

    def piece(kn: np.ndarray, k: int, p: np.ndarray) -> tuple[np.ndarray, int, np.ndarray]:
        if direction == DIR_U:
            s_ = Surface((k, kv), srf.ptype, p, kn, tv)
            tu2, tv2 = nb.raise_knots(kn, k, 2 * k - 1, 1), nb.raise_knots(tv, kv, 2 * kv - 1)
        else:
            s_ = Surface((ku, k), srf.ptype, p, tu, kn)
            tu2, tv2 = nb.raise_knots(tu, ku, 2 * ku - 1), nb.raise_knots(kn, k, 2 * k - 1, 1)
        ku2, kv2 = 2 * s_.orders[0] - 1, 2 * s_.orders[1] - 1
        nu2, nv2 = tu2.shape[0] - ku2, tv2.shape[0] - kv2
        gu = np.clip(nb.greville(tu2, ku2, nu2), tu2[ku2 - 1], tu2[nu2])
        gv = np.clip(nb.greville(tv2, kv2, nv2), tv2[kv2 - 1], tv2[nv2])
        a = nb.surface_grid_raw(s_, gu, gv)
        da = nb.surface_grid_raw(s_, gu, gv, *((1, 0) if direction == DIR_U else (0, 1)))
        w, dw = a[..., :1], da[..., :1]
        vals = np.concatenate([w * w, da[..., 1:] * w - a[..., 1:] * dw], axis=2)   # (nv2, nu2, W)
        Bu = nb.basis_matrix(tu2, ku2, nu2, gu)
        Bv = nb.basis_matrix(tv2, kv2, nv2, gv)
        q: np.ndarray = np.linalg.solve(Bv, vals.reshape(nv2, -1)).reshape(vals.shape)
        q = np.linalg.solve(Bu, np.moveaxis(q, 1, 0).reshape(nu2, -1)).reshape(nu2, nv2, -1)
        q = np.moveaxis(q, 0, 1)
        return (tu2 if direction == DIR_U else tv2), (ku2 if direction == DIR_U else kv2), q

    kn2, k2, q = nb.piecewise(kn_d, kd, p, kd - 1, ax, piece)
    if direction == DIR_U:
        out = Surface((k2, 2 * kv - 1), srf.ptype, q, kn2, nb.raise_knots(tv, kv, 2 * kv - 1))
    else:
        out = Surface((2 * ku - 1, k2), srf.ptype, q, nb.raise_knots(tu, ku, 2 * ku - 1), kn2)
    if srf.is_bezier:
        out.knots_u = out.knots_v = None
    return out



def _span_count(kn: np.ndarray, k: int, n: int) -> int:
    t0, t1 = nb.domain(kn, k, n)
    inner = np.unique(kn[(kn > t0) & (kn < t1)])
    return len(inner) + 1


def smerge(s1: Surface, s2: Surface, direction: str, same_edge: bool) -> Surface:
    """One surface made of ``s1`` followed by ``s2`` along ``direction`` ('u' or 'v').

    The last column (u) or row (v) of s1's mesh meets the first of s2's.  With
    ``same_edge`` the two are taken to be one edge and kept once (s1's copy);
    otherwise both are kept and a ruled strip joins them.  Point types are made
    common and orders along both directions equal (degree raising), then the
    knot vectors along the merge direction are joined: s1 keeps its parameters,
    s2's domain is moved to start where s1's ends (after the strip, whose length
    is a mean knot span of the two, when the edges differ).  Along the shared
    edge the two must have the same number of control points and the same knots
    up to an affine change of parameter; the result takes s1's.
    """
    pt = common_ptype([s1.ptype, s2.ptype])
    a, b = to_bspline_srf(with_ptype(s1, pt)), to_bspline_srf(with_ptype(s2, pt))
    for d in (DIR_U, DIR_V):
        i = 0 if d == DIR_U else 1
        k = max(a.orders[i], b.orders[i])
        if a.orders[i] < k:
            a = sraise(a, d, k)
        if b.orders[i] < k:
            b = sraise(b, d, k)
    a, b = to_bspline_any(a), to_bspline_any(b)
    mi = 0 if direction == DIR_U else 1          # index into orders of the merge direction
    ax = _srf_axis(direction)                    # mesh axis along the merge direction
    eax = 1 - ax                                 # mesh axis along the shared edge
    k, ke = a.orders[mi], a.orders[1 - mi]
    edge_name, merge_name = ("v", "u") if direction == DIR_U else ("u", "v")
    if k < 2:
        raise FreeformError(f"the order along {merge_name} must be at least 2 to merge", 2)
    ne1, ne2 = a.ctlpts.shape[eax], b.ctlpts.shape[eax]
    if ne1 != ne2:
        raise FreeformError(
            f"the surfaces do not fit along the shared edge: srf1 has {ne1} control points "
            f"along {edge_name}, srf2 has {ne2} (after making their orders equal)", 1)
    ek1 = a.knots_v if direction == DIR_U else a.knots_u
    ek2 = b.knots_v if direction == DIR_U else b.knots_u
    assert ek1 is not None and ek2 is not None  # to_bspline_any gives both knot vectors
    n1e = nb.reparam_knots(ek1, ke, ne1, 0.0, 1.0)
    n2e = nb.reparam_knots(ek2, ke, ne2, 0.0, 1.0)
    if not np.allclose(n1e, n2e, atol=1e-9, rtol=0):
        raise FreeformError(
            f"the knot vectors along the shared edge ({edge_name}) differ; make them equal "
            "first (e.g. with ffcompat or srefine)", 1)
    m1 = a.knots_u if direction == DIR_U else a.knots_v
    m2 = b.knots_u if direction == DIR_U else b.knots_v
    assert m1 is not None and m2 is not None
    p1 = np.moveaxis(a.ctlpts, ax, 0)
    p2 = np.moveaxis(b.ctlpts, ax, 0)
    n1, n2 = p1.shape[0], p2.shape[0]
    a0, a1 = nb.domain(m1, k, n1)
    b0, b1 = nb.domain(m2, k, n2)
    if same_edge:
        m2s = m2 + (a1 - b0)
        knots = np.concatenate([m1[:-1], m2s[k:]])
        pts = np.concatenate([p1, p2[1:]], axis=0)
    else:
        gap = 0.5 * ((a1 - a0) / _span_count(m1, k, n1) + (b1 - b0) / _span_count(m2, k, n2))
        m2s = m2 + (a1 + gap - b0)
        knots = np.concatenate([m1[:-1], m2s[1:]])
        # the strip: a line in homogeneous space, degree-raised to order k
        s = (np.arange(1, k - 1) / (k - 1)).reshape((-1,) + (1,) * (p1.ndim - 1))
        strip = (1.0 - s) * p1[-1:] + s * p2[:1]
        pts = np.concatenate([p1, strip, p2], axis=0)
    pts = np.moveaxis(pts, 0, ax)
    try:
        nb.validate_knots(knots, pts.shape[ax], k)
    except nb.NurbsError as e:  # pragma: no cover - the construction keeps them valid
        raise FreeformError(str(e), 0) from None
    if direction == DIR_U:
        return Surface(a.orders, pt, pts, knots, ek1)
    return Surface(a.orders, pt, pts, ek1, knots)


def ffcompat(a: Curve | Surface, b: Curve | Surface) -> tuple[Curve | Surface, Curve | Surface]:
    """Two curves (or two surfaces) made compatible: same point type, orders and knots."""
    if isinstance(a, Curve) and isinstance(b, Curve):
        x, y = make_compatible([a, b])
        return x, y
    if isinstance(a, Surface) and isinstance(b, Surface):
        pt = common_ptype([a.ptype, b.ptype])
        s1, s2 = to_bspline_any(with_ptype(a, pt)), to_bspline_any(with_ptype(b, pt))
        for direction in (DIR_U, DIR_V):
            i = 0 if direction == DIR_U else 1
            k = max(s1.orders[i], s2.orders[i])
            s1, s2 = sraise(s1, direction, k), sraise(s2, direction, k)
            s1, s2 = sreparam(s1, direction, 0.0, 1.0), sreparam(s2, direction, 0.0, 1.0)
            kn1 = s1.knots_u if i == 0 else s1.knots_v
            kn2 = s2.knots_u if i == 0 else s2.knots_v
            assert kn1 is not None and kn2 is not None  # sreparam gives both knot vectors
            k1, k2 = np.round(kn1, 12), np.round(kn2, 12)
            s1 = srefine(s1, direction, False, _missing_knots(k1, k2, k)) if len(_missing_knots(k1, k2, k)) else s1
            s2 = srefine(s2, direction, False, _missing_knots(k2, k1, k)) if len(_missing_knots(k2, k1, k)) else s2
        return s1, s2
    raise FreeformError("expects two curves or two surfaces", 1)


def _missing_knots(have: np.ndarray, want: np.ndarray, k: int) -> np.ndarray:
    """Interior knots of ``want`` (with multiplicity) that ``have`` lacks."""
    hv, hc = np.unique(have[k:-k], return_counts=True)
    wv, wc = np.unique(want[k:-k], return_counts=True)
    h = dict(zip(hv.tolist(), hc.tolist()))
    return np.array([v for v, c in zip(wv.tolist(), wc.tolist()) for _ in range(c - h.get(v, 0))])


def make_compatible(curves: Sequence[Curve]) -> list[Curve]:
    """Same point type, order, domain and knot vector for every curve (shape kept)."""
    pt = common_ptype([c.ptype for c in curves])
    k = max(c.order for c in curves)
    if all(c.is_bezier for c in curves):
        return [craise(with_ptype(c, pt), k) for c in curves]
    bs = []
    for c in curves:
        b = to_bspline(craise(with_ptype(c, pt), k))
        if b.knots is None:
            b.knots = nb.bezier_knots(b.order)
        bs.append(b)
    # a domain all the curves share is kept (IRIT's sfromcrvs of curves on [0, 4] is
    # [0, 4] across them); curves of different domains meet on [0, 1]
    doms = {(float(b.knots[k - 1]), float(b.knots[-k])) for b in bs}  # type: ignore[index]
    if len(doms) != 1:
        bs = [creparam(b, 0.0, 1.0) for b in bs]
    # merge the distinct interior knots with their largest multiplicity
    allk: dict[float, int] = {}
    for b in bs:
        assert b.knots is not None  # creparam of a B-spline keeps its knots
        vals, cnt = np.unique(np.round(b.knots[k:-k], 12), return_counts=True)
        for v, c in zip(vals, cnt):
            allk[float(v)] = max(allk.get(float(v), 0), int(c))
    out = []
    for b in bs:
        assert b.knots is not None
        vals, cnt = np.unique(np.round(b.knots[k:-k], 12), return_counts=True)
        have = dict(zip(vals.tolist(), cnt.tolist()))
        ins = [v for v, c in allk.items() for _ in range(c - have.get(v, 0))]
        if ins:
            b.knots, b.ctlpts = nb.refine(np.round(b.knots, 12), k, b.ctlpts, ins)
        out.append(b)
    return out
