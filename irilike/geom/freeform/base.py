"""Freeform plumbing shared by the rest: the error type, point types, knot
vectors, B-spline conversion and parameter checks."""
from __future__ import annotations

import math
from typing import Any, Sequence, TypeVar, overload

import numpy as np

from ...model.geom import Curve, Surface
from ...model.values import CtlPt, make_ptype, ptype_dim, ptype_rational
from .. import nurbs as nb

SQ2 = math.sqrt(0.5)
# Orders above this are refused: nobody models with them and they only cost memory.
MAX_ORDER = 32
# Directions of surface operations: the parameter they act on.
DIR_U, DIR_V = "u", "v"
# A curve or a surface, the same kind in and out (the overloads let a Curve | Surface through).
FreeformT = TypeVar("FreeformT", Curve, Surface)





class FreeformError(ValueError):
    """Bad input to a freeform operation; ``arg`` names the argument at fault."""

    def __init__(self, message: str, arg: int | None = None) -> None:
        super().__init__(message)
        self.arg = arg



# ------------------------------------------------------------- point types
def convert_points(pts: np.ndarray, src: str, dst: str) -> np.ndarray:
    """Control points (..., width) from point type src to dst (pad/drop dims, add/drop weight)."""
    ds, dd = ptype_dim(src), ptype_dim(dst)
    rs, rd = ptype_rational(src), ptype_rational(dst)
    if rs:
        w, xyz = pts[..., :1], pts[..., 1:]
    else:
        w, xyz = np.ones(pts.shape[:-1] + (1,)), pts
    out = np.zeros(pts.shape[:-1] + (dd,))
    m = min(ds, dd)
    out[..., :m] = xyz[..., :m]
    if rd:
        if not rs:
            out = out * w  # weight 1: coordinates unchanged
        return np.concatenate([w, out], axis=-1)
    if rs:
        # dropping the weight: keep the control polygon's Euclidean position
        out = out / w
    return out


def common_ptype(ptypes: Sequence[str]) -> str:
    """The point type able to hold all of these: largest dimension, rational if any is."""
    return make_ptype(max(ptype_dim(p) for p in ptypes), any(ptype_rational(p) for p in ptypes))


def ctlpts_array(points: Sequence[Any], arg: int | None = None) -> tuple[str, np.ndarray]:
    """Unify a list of CtlPt (or Point-like with .xyz) into (ptype, (n, w) array)."""
    if len(points) == 0:
        raise FreeformError("needs at least one control point", arg)
    types, raws = [], []
    for p in points:
        if isinstance(p, CtlPt):
            types.append(p.ptype)
            raws.append(p.coords)
        elif hasattr(p, "xyz") and len(p.xyz) == 3:
            types.append("E3")
            raws.append(p.xyz)
        else:
            raise FreeformError(f"expected control points, found {getattr(p, 'TYPE_NAME', type(p).__name__)}", arg)
    pt = common_ptype(types)
    arr = np.stack([convert_points(r[None], t, pt)[0] for r, t in zip(raws, types)])
    return pt, arr


@overload
def with_ptype(obj: Curve, ptype: str) -> Curve: ...
@overload
def with_ptype(obj: Surface, ptype: str) -> Surface: ...
def with_ptype(obj: FreeformT, ptype: str) -> FreeformT:
    """The same freeform with control points converted to another point type."""
    out = obj.copy()
    out.ptype = ptype
    out.ctlpts = convert_points(obj.ctlpts, obj.ptype, ptype)
    return out


# ------------------------------------------------------------ knot vectors
def make_knots(spec: Any, n: int, order: int, arg: int | None = None) -> tuple[np.ndarray, bool]:
    """A knot vector from 'open'/'float'/'periodic' or an explicit array: (knots, periodic)."""
    if order > n:
        raise FreeformError(f"order {order} is larger than the number of control points {n}", arg)
    if isinstance(spec, str):
        # As IRIT's, every uniform knot vector spans the domain [0, 1]: an open 5-point
        # order-3 one is 0 0 0 1/3 2/3 1 1 1, a floating one runs on evenly past both ends.
        if spec == nb.KV_OPEN:
            return nb.knots_open(n, order) / (n - order + 1), False
        if spec == nb.KV_FLOAT:
            return (nb.knots_float(n, order) - (order - 1)) / (n - order + 1), False
        if spec == nb.KV_PERIODIC:
            return (nb.knots_periodic(n, order) - (order - 1)) / n, True
        raise FreeformError(f"unknown knot vector kind {spec!r}", arg)
    kn = np.asarray(spec, dtype=np.float64).reshape(-1)
    periodic = kn.shape[0] == n + 2 * order - 1 and kn.shape[0] != n + order
    try:
        nb.validate_knots(kn, n, order, periodic)
    except nb.NurbsError as e:
        raise FreeformError(str(e), arg) from None
    return kn, periodic



# ------------------------------------------------------ B-spline plumbing
def to_bspline(crv: Curve) -> Curve:
    """An open (clamped) non-periodic B-spline of the same shape."""
    k, kn, p = nb.curve_arrays(crv)
    if crv.knots is not None:
        kn, p = nb.clamp(kn, k, p)
    out = crv.copy()
    out.knots, out.ctlpts, out.periodic = kn, p, False
    return out


def to_bspline_srf(srf: Surface) -> Surface:
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    if srf.knots_u is not None:
        tu, p = nb.clamp(tu, ku, p, axis=1)
    if srf.knots_v is not None:
        tv, p = nb.clamp(tv, kv, p, axis=0)
    out = srf.copy()
    out.knots_u, out.knots_v, out.ctlpts = tu, tv, p
    out.periodic_u = out.periodic_v = False
    return out


def curve_domain(crv: Curve) -> tuple[float, float]:
    return nb.curve_domain(crv)


def check_param(crv: Curve, t: float, arg: int) -> None:
    t0, t1 = nb.curve_domain(crv)
    tol = 1e-10 * max(1.0, abs(t1 - t0))
    if not (t0 - tol <= t <= t1 + tol):
        raise FreeformError(f"parameter {t:g} is outside the curve's domain [{t0:g}, {t1:g}]", arg)


def check_srf_param(srf: Surface, u: float | None, v: float | None, arg_u: int, arg_v: int) -> None:
    u0, u1, v0, v1 = nb.surface_domain(srf)
    if u is not None and not (u0 - 1e-10 * max(1.0, u1 - u0) <= u <= u1 + 1e-10 * max(1.0, u1 - u0)):
        raise FreeformError(f"u = {u:g} is outside the surface's u domain [{u0:g}, {u1:g}]", arg_u)
    if v is not None and not (v0 - 1e-10 * max(1.0, v1 - v0) <= v <= v1 + 1e-10 * max(1.0, v1 - v0)):
        raise FreeformError(f"v = {v:g} is outside the surface's v domain [{v0:g}, {v1:g}]", arg_v)



# ------------------------------------------------------------- coercion
@overload
def to_bezier(obj: Curve) -> Curve: ...
@overload
def to_bezier(obj: Surface) -> Surface: ...
def to_bezier(obj: FreeformT) -> FreeformT:
    """A single-span freeform as a Bezier one (multi-span ones must be divided first)."""
    if isinstance(obj, Curve):
        if obj.is_bezier:
            return obj.copy()
        b = to_bspline(obj)
        if b.n != b.order:
            raise FreeformError(f"the curve has {b.n - b.order + 1} spans; a Bezier curve has one "
                                "(divide it first with cdivide)", 0)
        out = b.copy()
        out.knots = None
        return out
    if obj.is_bezier:
        return obj.copy()
    b = to_bspline_srf(obj)
    nv, nu = b.ctlpts.shape[:2]
    if nu != b.orders[0] or nv != b.orders[1]:
        raise FreeformError("the surface has more than one span; divide it first with sdivide", 0)
    out = b.copy()
    out.knots_u = out.knots_v = None
    return out


@overload
def to_bspline_any(obj: Curve) -> Curve: ...
@overload
def to_bspline_any(obj: Surface) -> Surface: ...
def to_bspline_any(obj: FreeformT) -> FreeformT:
    """Bezier -> B-spline (knots 0^k 1^k); B-splines returned as open B-splines."""
    if isinstance(obj, Curve):
        out = to_bspline(obj)
        if out.knots is None:
            out.knots = nb.bezier_knots(obj.order)
        return out
    out = to_bspline_srf(obj)
    if out.knots_u is None:
        out.knots_u = nb.bezier_knots(obj.orders[0])
    if out.knots_v is None:
        out.knots_v = nb.bezier_knots(obj.orders[1])
    return out
