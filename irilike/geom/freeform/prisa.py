"""Flat layouts of surfaces (IRIT's PRISA): strips of ruled surfaces unfolded
into the XY plane, for cutting out of paper.

The surface is cut along its v direction (u after a ROW transposition) into
pieces, each replaced by the ruled surface between its two boundary isocurves,
halving a piece while it strays from its ruled surface by more than the
tolerance.  Each ruled piece is then unfolded: its two boundaries are sampled
at equal parameters and the triangles between them laid flat edge by edge
(lengths kept), which is exact for developable pieces.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...model.geom import Curve, Surface
from ...model.values import ptype_rational
from .. import nurbs as nb
from .base import DIR_U, FreeformError, to_bspline_srf

# The measured distance times this is compared with the tolerance: an empirical
# factor with which the pieces match IRIT 11's on its unit sphere (2, 4, 8, 16 gores
# at tolerances 0.6, 0.3, 0.1, 0.01) and on its wine glass (tolerance 0.1); IRIT's
# own measure is not this one (it cuts parabolic cylinders a little differently).
_ERROR_SCALE = 1.4
_MAX_DEPTH = 14           # halvings of one piece (2^14 strips at most from one span)
_MAX_PIECES = 4096
_GRID = 17                # error samples per direction of a piece


def _transpose(srf: Surface) -> Surface:
    out = srf.copy()
    out.ctlpts = np.swapaxes(srf.ctlpts, 0, 1).copy()
    out.orders = (srf.orders[1], srf.orders[0])
    out.knots_u, out.knots_v = srf.knots_v, srf.knots_u
    out.periodic_u, out.periodic_v = srf.periodic_v, srf.periodic_u
    return out


def _rows(srf: Surface, v: np.ndarray) -> np.ndarray:
    """Raw (homogeneous) control rows of the isocurves at these v: (len(v), nu, w)."""
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    B = nb.basis_matrix(tv, kv, p.shape[0], v)          # (len(v), nv)
    return np.einsum("ij,jkw->ikw", B, p)


def _piece_error(srf: Surface, a: float, b: float, u: np.ndarray) -> float:
    """How far the surface strays, between v = a and v = b, from the rulings that join
    its two boundary points at the same u (perpendicular distance)."""
    v = np.linspace(a, b, _GRID)
    P = nb.pad3(nb.surface_grid(srf, u, v))              # (len(v), len(u), 3)
    A, B = P[0], P[-1]
    d = B - A
    ln2 = np.einsum("ij,ij->i", d, d)
    rel = P - A[None]
    along = np.einsum("vij,ij->vi", rel, d) / np.where(ln2 > 1e-300, ln2, 1.0)
    off = rel - along[..., None] * d[None]
    return float(np.linalg.norm(off, axis=2).max())


def ruled_pieces(srf: Surface, eps: float) -> list[tuple[float, float]]:
    """The v intervals of the ruled pieces, in order, halving while too far off."""
    u0, u1, v0, v1 = nb.surface_domain(srf)
    u = np.linspace(u0, u1, _GRID)
    out: list[tuple[float, float]] = []
    stack = [(v0, v1, 0)]
    while stack:   # one vectorized error evaluation per piece (pieces, not points)
        a, b, depth = stack.pop()
        if depth < _MAX_DEPTH and _ERROR_SCALE * _piece_error(srf, a, b, u) > eps:
            m = 0.5 * (a + b)
            stack.append((m, b, depth + 1))
            stack.append((a, m, depth + 1))
            continue
        out.append((a, b))
        if len(out) > _MAX_PIECES:
            raise FreeformError(f"the layout would need more than {_MAX_PIECES} pieces; use a "
                                "larger tolerance", 2)
    return out


def _ruled(srf: Surface, a: float, b: float) -> Surface:
    """The ruled surface between the isocurves v = a and v = b (v linear, domain [a, b])."""
    rows = _rows(srf, np.array([a, b]))
    out = srf.copy()
    out.attrs = {}
    out.ctlpts = rows
    out.orders = (srf.orders[0], 2)
    bez = srf.knots_u is None and srf.knots_v is None
    out.knots_v = None if bez else np.array([a, a, b, b])
    out.periodic_v = False
    return out


def _apex(px: np.ndarray, py: np.ndarray, qx: np.ndarray, qy: np.ndarray, dp: np.ndarray,
          dq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The point dp from P and dq from Q on the right of the direction P -> Q."""
    ex, ey = qx - px, qy - py
    ln = np.sqrt(ex * ex + ey * ey)
    ln = np.where(ln > 1e-300, ln, 1e-300)
    ex, ey = ex / ln, ey / ln
    s = (dp * dp - dq * dq + ln * ln) / (2 * ln)
    h = np.sqrt(np.maximum(dp * dp - s * s, 0.0))
    return px + s * ex + h * ey, py + s * ey - h * ex


def _unfold(A: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Flat positions of the strip between polylines A and B (rulings A_i B_i): the
    triangles A_i B_i B_i+1 and A_i B_i+1 A_i+1 (IRIT's diagonals) keep their 3D
    edge lengths.

    Each step is a rigid motion from ruling i to ruling i+1 known from lengths alone,
    so the placements are cumulative sums (no loop over the samples)."""
    n = len(A)
    r = np.linalg.norm(B - A, axis=1)
    e = np.linalg.norm(B[1:] - A[:-1], axis=1)
    bb = np.linalg.norm(B[1:] - B[:-1], axis=1)
    aa = np.linalg.norm(A[1:] - A[:-1], axis=1)
    zero = np.zeros(n - 1)
    # in the frame of ruling i: A_i at 0, B_i at (0, r_i), the strip running to +x
    bx, by = _apex(zero, zero, zero, r[:-1], e, bb)
    ax, ay = _apex(zero, zero, bx, by, aa, r[1:])
    theta = np.arctan2(-(bx - ax), by - ay)   # ruling i+1's turn from +y
    phi = np.concatenate([[0.0], np.cumsum(theta)])
    c, sn = np.cos(phi[:-1]), np.sin(phi[:-1])
    step = np.stack([c * ax - sn * ay, sn * ax + c * ay], axis=1)
    a2 = np.concatenate([np.zeros((1, 2)), np.cumsum(step, axis=0)])
    dirs = np.stack([-np.sin(phi), np.cos(phi)], axis=1)
    b2 = a2 + dirs * r[:, None]
    return a2, b2


def _place(a2: np.ndarray, b2: np.ndarray, x0: float, y0: float) -> tuple[np.ndarray, np.ndarray]:
    """Turn the strip so that the first boundary's middle segment runs along +X ending at
    x = x0 (IRIT's anchor: a symmetric piece comes out symmetric about x = x0), then move
    it up so that its lowest point is at y = y0."""
    m = max(1, len(a2) // 2)
    d = a2[m] - a2[m - 1]
    ang = -math.atan2(d[1], d[0])                # rotate d onto +x
    c, s = math.cos(ang), math.sin(ang)
    R = np.array([[c, -s], [s, c]])
    a3, b3 = (a2 - a2[m]) @ R.T, (b2 - a2[m]) @ R.T
    lo = min(a3[:, 1].min(), b3[:, 1].min())
    shift = np.array([x0, y0 - lo])
    return a3 + shift, b3 + shift


def _sample_params(tu: np.ndarray, ku: int, n: int, samples: int) -> np.ndarray:
    """Where the boundaries are sampled, as IRIT 11 does (checked on lines, one- and
    two-span quadratics and cubics, its pcircle and circle): linear boundaries at their
    corners; otherwise each piece between C0 knots gets samples / pieces points, at
    least its control point count, uniform in the parameter."""
    u0, u1 = nb.domain(tu, ku, n)
    if ku == 2:
        return np.unique(tu[(tu >= u0) & (tu <= u1)])
    vals, cnt = np.unique(tu, return_counts=True)
    inner = (vals > u0) & (vals < u1)
    cuts = np.concatenate([[u0], vals[inner & (cnt >= ku - 1)], [u1]])
    # control points per piece: a C0 knot of multiplicity m ends one piece and starts
    # the next, so a piece spans (its knots inside) + order control points less the shared
    per_ctl = np.array([int(np.sum((tu > a) & (tu < b))) + ku for a, b in zip(cuts[:-1], cuts[1:])])
    pieces = len(cuts) - 1
    counts = np.maximum(samples // pieces, per_ctl)
    f = [np.linspace(a, b, c)[:-1] for a, b, c in zip(cuts[:-1], cuts[1:], counts)]
    return np.append(np.concatenate(f), u1)


def _flat_surface(a: np.ndarray, b: np.ndarray, u: np.ndarray, va: float, vb: float) -> Surface:
    n = len(u)
    pts = np.zeros((2, n, 3))
    pts[0, :, :2], pts[1, :, :2] = a, b
    ku = np.concatenate([[u[0]], u, [u[-1]]])
    return Surface((2, 2), "E3", pts, ku, np.array([va, va, vb, vb]))


def _cross_section(srf: Surface, v: float, samples: int) -> Curve:
    """The isocurve at v moved rigidly into the XY plane by its best-fit plane (centred
    at its samples' centroid, longest extent along X), its normal offset dropped."""
    rows = _rows(srf, np.array([v]))[0]
    (ku, _), tu, _, p = nb.surface_arrays(srf)
    u0, u1 = nb.domain(tu, ku, p.shape[1])
    pts = nb.pad3(nb.project(nb.eval_raw(tu, ku, rows, np.linspace(u0, u1, max(samples, 4))),
                             ptype_rational(srf.ptype)))
    c = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - c, full_matrices=False)
    frame = np.zeros((3, 3))
    frame[:vt.shape[0]] = vt
    if vt.shape[0] < 3 or np.linalg.matrix_rank(frame) < 3:
        frame = np.eye(3)
    if np.linalg.det(frame) < 0:
        frame[2] = -frame[2]
    rational = ptype_rational(srf.ptype)
    w = rows[:, :1] if rational else np.ones((len(rows), 1))
    xyz = nb.pad3(rows[:, 1:] if rational else rows)[:, :3]
    # the affine map x -> F (x - c), without its normal part, applied to weighted points
    loc = (xyz - w * c) @ frame.T
    loc[:, 2] = 0.0
    ctl = np.concatenate([w, loc], axis=1) if rational else loc
    tu_out = None if srf.knots_u is None else srf.knots_u
    return Curve(ku, "P3" if rational else "E3", ctl, tu_out, bool(srf.periodic_u))


def prisa(srf: Surface, samples: int, eps: float, direction: str, space: tuple[float, float],
          cross_sections: bool, x0: float = 0.0) -> list[Surface | Curve]:
    """The layout of one surface: see the module text.

    eps < 0 gives the ruled pieces in 3D; cross_sections gives the boundary isocurves
    of the pieces laid flat (stacked up Y) instead of the strips.  The strips are
    stacked up the Y axis, space[1] apart, each's first boundary centred on x = x0 + space[0]."""
    if not (2 <= samples <= 100000):
        raise FreeformError(f"samples per curve must be between 2 and 100000, got {samples}", 1)
    if eps == 0 or not math.isfinite(eps):
        raise FreeformError("the tolerance must be a non-zero number (negative: the 3D ruled "
                            "pieces)", 2)
    if srf.periodic_u or srf.periodic_v:
        srf = to_bspline_srf(srf)
    work = srf if direction == DIR_U else _transpose(srf)
    spans = ruled_pieces(work, abs(eps))
    if cross_sections:
        levels = [spans[0][0]] + [b for _, b in spans]
        out_c: list[Surface | Curve] = []
        y = 0.0
        for v in levels:
            c = _cross_section(work, v, samples)
            e = nb.pad3(nb.euclidean_ctlpts(c.ptype, c.ctlpts))
            lo, hi = e[:, 1].min(), e[:, 1].max()
            shift = np.array([0.0, y - lo, 0.0])
            c.ctlpts = c.ctlpts + (np.concatenate([[0.0], shift]) * c.ctlpts[:, :1]
                                   if ptype_rational(c.ptype) else shift)
            out_c.append(c)
            y += hi - lo + space[1]
        return out_c
    if eps < 0:
        pieces = [_ruled(work, a, b) for a, b in spans]
        return [p if direction == DIR_U else _transpose(p) for p in pieces]
    (ku, _), tu, _, p = nb.surface_arrays(work)
    u0, u1 = nb.domain(tu, ku, p.shape[1])
    u = _sample_params(tu, ku, p.shape[1], samples)
    out: list[Surface | Curve] = []
    y = 0.0
    for a, b in spans:   # one unfolding per piece
        P = nb.pad3(nb.surface_grid(work, u, np.array([a, b])))
        a2, b2 = _unfold(P[0], P[1])
        a3, b3 = _place(a2, b2, x0 + space[0], y)
        # (IRIT leaves a ROW layout's strips with u across them, unlike its 3D pieces)
        out.append(_flat_surface(a3, b3, u, a, b))
        y = max(a3[:, 1].max(), b3[:, 1].max()) + space[1]
    # IRIT lists the flat strips last piece first (its 3D pieces first piece first)
    return out[::-1]


# ------------------------------------------------------------ trimmed surfaces
def _clip_half(poly: np.ndarray, axis: int, value: float, keep_above: bool) -> np.ndarray:
    """Sutherland-Hodgman against one axis-parallel half plane, for a closed polygon
    (last point equal to the first); works edge-parallel, no loop over points."""
    p = poly[:-1]
    if len(p) == 0:
        return poly
    q = np.roll(p, -1, axis=0)
    sp = p[:, axis] - value
    sq = q[:, axis] - value
    ins_p = sp >= 0 if keep_above else sp <= 0
    ins_q = sq >= 0 if keep_above else sq <= 0
    cross = ins_p != ins_q
    t = np.where(cross, sp / np.where(cross, sp - sq, 1.0), 0.0)
    x = p + t[:, None] * (q - p)
    x[cross, axis] = value
    # per edge: its start (when inside), then the crossing (when the edge crosses)
    slots = np.stack([p, x], axis=1).reshape(-1, 2)
    keep = np.stack([ins_p, cross], axis=1).reshape(-1)
    out = slots[keep]
    if len(out) == 0:
        return out
    return np.concatenate([out, out[:1]])


def _band_loops(rings: list[np.ndarray], axis: int, lo: float, hi: float) -> list[list[Curve]]:
    """The trimming loops cut to the band lo <= coordinate[axis] <= hi: clipping each
    loop to a convex region keeps the even-odd count of every point inside it."""
    out = []
    for r in rings:
        c = _clip_half(_clip_half(r, axis, lo, True), axis, hi, False)
        if len(c) < 4:
            continue
        area = 0.5 * abs(float(np.sum(c[:-1, 0] * c[1:, 1] - c[1:, 0] * c[:-1, 1])))
        if area <= 1e-14:
            continue
        kn = np.concatenate([[0.0], np.arange(len(c), dtype=float), [len(c) - 1.0]])
        out.append([Curve(2, "E2", c, kn)])
    return out


def prisa_trimmed(ts: Any, samples: int, eps: float, direction: str,
                  space: tuple[float, float], x0: float = 0.0) -> list[Any]:
    """prisa of a trimmed surface: the pieces of its surface, each trimmed by the loops
    cut to its band of the parameter domain (a flat strip keeps the (u, v) of its
    piece, so the same loops trim it); pieces the trimming leaves empty are dropped."""
    from ...model.geom import TrimSurface
    from ..trim import loop_polygons
    rings = [np.asarray(r, dtype=float)[:, :2] for r in loop_polygons(ts)]
    srf = ts.surface
    pieces = prisa(srf, samples, eps, direction, space, False, x0)
    out = []
    for p in pieces:
        assert isinstance(p, Surface)  # no cross sections asked for: surfaces only
        # a 3D piece keeps the surface's (u, v); a flat ROW strip has u across it
        flat_row = eps > 0 and direction != DIR_U
        axis = 0 if (direction != DIR_U and not flat_row) else 1
        band = p.knots_v if axis == 1 else p.knots_u
        if band is None:
            band = np.array([0.0, 1.0])
        use = [r[:, ::-1].copy() for r in rings] if flat_row else rings
        loops = _band_loops(use, axis, float(band[0]), float(band[-1]))
        if loops:
            t = TrimSurface(p, loops)
            out.append(t)
    return out
