"""Curve metamorphosis (IRIT's cmorph, corner cutting) and offsets of curves
and surfaces."""
from __future__ import annotations

import math

import numpy as np

from ...model.geom import Curve, Surface
from ...model.values import ptype_dim, ptype_rational
from .. import nurbs as nb
from .base import FreeformError, to_bspline_any
from .construct import join
from .ops import make_compatible


# ------------------------------------------------------- morph, offset
def cmorph(c1: Curve, c2: Curve, t: float) -> Curve:
    """The convex blend (1 - t) c1 + t c2 of two curves made compatible (t in [0, 1])."""
    a, b = make_compatible([c1, c2])
    out = a.copy()
    out.ctlpts = (1.0 - t) * a.ctlpts + t * b.ctlpts
    return out


def smorph(s1: Surface, s2: Surface, t: float) -> Surface:
    """The blend (1 - t) s1 + t s2 of two compatible surfaces, control point by point.

    As IRIT's, the surfaces must already be compatible (same kind, point type,
    orders, mesh size, knot vectors and periodicity; see ffcompat); t outside
    [0, 1] extrapolates.  Rational points blend in homogeneous coordinates.
    """
    if not math.isfinite(t):
        raise FreeformError("the blend must be a finite number", 2)
    why = _incompatible(s1, s2)
    if why:
        raise FreeformError(f"the surfaces are not compatible ({why}); make them so with "
                            "ffcompat first", 1)
    out = s1.copy()
    out.attrs = {}  # a new surface: IRIT gives it neither operand's attributes
    out.ctlpts = (1.0 - t) * s1.ctlpts + t * s2.ctlpts
    return out


def _incompatible(a: Surface, b: Surface) -> str:
    """Why two surfaces cannot be blended point by point ('' when they can)."""
    if a.ptype != b.ptype:
        return f"point types {a.ptype} and {b.ptype}"
    if tuple(a.orders) != tuple(b.orders):
        return f"orders {tuple(a.orders)} and {tuple(b.orders)}"
    if a.ctlpts.shape != b.ctlpts.shape:
        return "different control mesh sizes"
    if (a.periodic_u, a.periodic_v) != (b.periodic_u, b.periodic_v):
        return "different periodicity"
    for ka, kb in ((a.knots_u, b.knots_u), (a.knots_v, b.knots_v)):
        if (ka is None) != (kb is None):
            return "a Bezier and a B-spline surface"
        if ka is not None and kb is not None and (
                ka.shape != kb.shape or not np.allclose(ka, kb, rtol=0.0, atol=1e-10)):
            return "different knot vectors"
    return ""


# Corner-cutting metamorphosis (IRIT's cmorph methods 1 to 4): each curve's control
# polygon is smoothed step by step until it is a straight line; the two sequences are
# rotated, scaled and moved to meet at a common middle line and joined.
_LINE_EPS = 1e-3          # a polygon this close to its end-to-end line counts as a line
_MAX_CUT_STEPS = 200_000  # corner cuts per curve before giving up
_MAX_MORPH_CURVES = 20_000


def _corner_cut(p: np.ndarray, blend: float) -> np.ndarray:
    """One smoothing step: interior points move toward their neighbours, length kept."""
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    dmin = seg.min()
    q = p.copy()
    w_prev = blend * (dmin / seg[1:]) ** 2   # pull toward P[i-1] grows as the next edge shrinks
    w_next = blend * (dmin / seg[:-1]) ** 2
    q[1:-1] = ((1.0 - w_prev - w_next)[:, None] * p[1:-1] + w_prev[:, None] * p[:-2]
               + w_next[:, None] * p[2:])
    new_len = np.linalg.norm(np.diff(q, axis=0), axis=1).sum()
    c = q.mean(axis=0)
    return c + (q - c) * (seg.sum() / new_len)


def _is_line(p: np.ndarray) -> bool:
    d = p[-1] - p[0]
    ln = np.linalg.norm(d)
    if ln < 1e-14:
        return False
    rel = p[1:-1] - p[0]
    off = rel - np.outer(rel @ d / (ln * ln), d)
    return bool(np.all(np.linalg.norm(off, axis=1) <= _LINE_EPS))


def _l1(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).sum())


def _cut_to_line(p: np.ndarray, step: float) -> list[np.ndarray]:
    """Polygons from p to a straight line, kept when they moved visibly (>= 10 step per point)."""
    keep_dist = step * len(p) * 10.0
    seq = [p]
    cur = p
    for _ in range(_MAX_CUT_STEPS):
        cur = _corner_cut(cur, step)
        if _is_line(cur):
            seq.append(cur)
            return seq
        if _l1(cur, seq[-1]) >= keep_dist:
            seq.append(cur)
    raise FreeformError(f"the corner cutting did not flatten a curve in {_MAX_CUT_STEPS} steps; "
                        "use a larger step", 3)


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # row vectors: p @ R


def _bbox_ratio(line: np.ndarray, orig: np.ndarray) -> float:
    """Size of the original over the line's, along the line's longer bounding-box side."""
    ext_l = line.max(axis=0) - line.min(axis=0)
    ext_o = orig.max(axis=0) - orig.min(axis=0)
    ax = 0 if ext_l[0] > ext_l[1] else 1
    return float(ext_o[ax] / ext_l[ax]) if ext_l[ax] > 1e-14 else 1.0


def _tangents_agree(kn: np.ndarray, k: int, a: np.ndarray, b: np.ndarray, ts: np.ndarray) -> bool:
    da = nb.raw_derivatives(kn, k, a, ts, 1)[1]
    db = nb.raw_derivatives(kn, k, b, ts, 1)[1]
    return bool(np.all(np.einsum("ij,ij->i", da, db) > 0.0))


def cmorph_corner_cut(c1: Curve, c2: Curve, step: float, keep_length: bool,
                      filter_tangents: bool) -> list[Curve]:
    """IRIT's corner-cutting morph of two curves: a list of curves from c1 to c2.

    Both control polygons are cut to lines (``step`` is the cutting weight and the
    visible motion between kept curves); the two sequences are turned, scaled (to a
    common length, or by bounding box when not ``keep_length``) and moved to meet.
    ``filter_tangents`` drops the near-line middle curves while the tangents of both
    sides already agree.  The neighbours are then evened out to between step and
    twice step (L1 distance per control point).
    """
    if not (0.0 < step <= 0.5) or not math.isfinite(step):
        raise FreeformError("the step (argument 4) must be in (0, 0.5] for methods 1 to 4", 3)
    a, b = make_compatible([c1, c2])
    if ptype_rational(a.ptype):
        raise FreeformError("methods 1 to 4 take non-rational (E2 or E3) curves", 0)
    dim = ptype_dim(a.ptype)
    if dim not in (2, 3):
        raise FreeformError(f"methods 1 to 4 take E2 or E3 curves, not {a.ptype}", 0)
    if a.n < 3:
        raise FreeformError("the curves need at least three control points to morph by corner "
                            "cutting", 0)
    polys = []
    for i, c in enumerate((a, b)):
        p = nb.pad3(c.ctlpts.astype(float))
        if np.any(np.linalg.norm(np.diff(p, axis=0), axis=1) < 1e-14):
            raise FreeformError("a curve has two equal consecutive control points; corner "
                                "cutting needs distinct ones", i)
        if np.linalg.norm(p[-1] - p[0]) < _LINE_EPS:
            p = p.copy()
            p[0, 1] -= 10 * _LINE_EPS  # a closed polygon would shrink to a point: open it
        polys.append(p)
    seqs = [_cut_to_line(p, step) for p in polys]
    lines = [s[-1] for s in seqs]
    dirs = [ln[-1] - ln[0] for ln in lines]
    lens = [float(np.linalg.norm(d)) for d in dirs]
    mid = math.sqrt(lens[0] * lens[1])
    if not keep_length:
        mid *= math.sqrt(_bbox_ratio(lines[0], polys[0]) * _bbox_ratio(lines[1], polys[1]))
    scales = [mid / lens[0], mid / lens[1]]
    u1, u2 = dirs[0] / lens[0], dirs[1] / lens[1]
    angle = math.atan2(float(np.cross(u1, u2)[2]), float(u1 @ u2))
    cents = [polys[0].mean(axis=0), polys[1].mean(axis=0)]
    shift = cents[1] - cents[0]
    moved = []
    for side, seq in enumerate(seqs):
        sign = 1.0 if side == 0 else -1.0
        n = len(seq)
        out = []
        for j, p in enumerate(seq):
            t = j / (n - 1)  # 0 at the original curve, 1 at its line: the two lines then meet
            c = p.mean(axis=0)
            q = ((p - c) @ _rot_z(sign * angle * t / 2)) * (1.0 + (scales[side] - 1.0) * t)
            out.append(q + cents[side] + sign * shift * t / 2)
        moved.append(out)
    s1, s2 = moved[0], moved[1][::-1]  # s1: c1 -> line, s2: line -> c2
    if filter_tangents:
        ts = np.linspace(*nb.domain(a.knots, a.order, a.n), 64) if a.knots is not None \
            else np.linspace(0.0, 1.0, 64)
        kn = a.knots if a.knots is not None else nb.bezier_knots(a.order)
        while len(s1) > 1 and len(s2) > 1 and \
                _tangents_agree(kn, a.order, s1[-2], s2[1], ts):
            s1, s2 = s1[:-1], s2[1:]
    seq = s1 + s2
    # even out the motion: drop curves closer than step per point, split the far ones
    lim = step * a.n
    i = 0
    while i < len(seq) - 1:
        d = _l1(seq[i], seq[i + 1])
        if d < lim and i + 2 < len(seq):
            del seq[i + 1]
        elif d > 2.0 * lim:
            seq.insert(i + 1, 0.5 * (seq[i] + seq[i + 1]))
            if len(seq) > _MAX_MORPH_CURVES:
                raise FreeformError(f"the morph would have more than {_MAX_MORPH_CURVES} curves; "
                                    "use a larger step", 3)
        else:
            i += 1
    curves = []
    for p in seq:
        c = a.copy()
        c.ctlpts = p[:, :dim].copy()
        curves.append(c)
    return curves


def _xy_normals(tan: np.ndarray) -> np.ndarray:
    """Unit normals in the XY plane, the tangent turned clockwise by 90 degrees."""
    t = nb.pad3(tan)
    n = np.stack([t[:, 1], -t[:, 0], np.zeros(len(t))], axis=1)
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    if np.any(ln < 1e-14):
        raise FreeformError("the curve's tangent has no XY component somewhere (offset is "
                            "measured in the XY plane)", 0)
    return n / ln


def _fit_offset_piece(crv: Curve, d: float, tol: float) -> Curve:
    """Fit C + d N by collocation, refining spans whose error exceeds tol."""
    k = crv.order
    kn = crv.knots
    assert kn is not None  # the pieces of offset_curve are B-splines
    ko = 2 if k == 2 else max(k, 4)       # lines offset to lines; curves get cubics or more
    space = nb.raise_knots(kn, k, ko)

    def target(t: np.ndarray) -> np.ndarray:
        c, dc = nb.curve_derivs(crv, t, 1)
        return nb.pad3(c) + d * _xy_normals(dc)

    for _ in range(14):
        n = space.shape[0] - ko
        q = nb.collocate(space, ko, n, target)
        brk = np.unique(space)
        # check between the collocation sites: at quarter points of every span
        f = np.array([0.25, 0.5, 0.75])
        probe = (brk[:-1, None] + np.diff(brk)[:, None] * f[None, :]).reshape(-1)
        err = np.linalg.norm(nb.eval_raw(space, ko, q, probe) - target(probe), axis=1)
        bad = err.reshape(-1, 3).max(axis=1) > tol
        if not np.any(bad) or ko == 2 or brk.shape[0] > 4096:
            break
        mids = 0.5 * (brk[:-1] + brk[1:])[bad]
        space = np.sort(np.concatenate([space, mids]))
    return Curve(ko, "E3", q, space)


def _check_offset_args(d: float, tol: float) -> None:
    if not math.isfinite(d):
        raise FreeformError("the offset distance must be a finite number", 1)
    if not (tol > 0 and math.isfinite(tol)):
        raise FreeformError("the tolerance must be a positive number", 2)


def offset_curve(crv: Curve, d: float, tol: float) -> Curve:
    """An approximate offset by distance d in the XY plane, within about tol.

    Positive distances go to the right of the direction of travel (outward for
    a counter-clockwise closed curve).  At corners (C0 knots) the pieces'
    offsets are joined by straight bridges.
    """
    _check_offset_args(d, tol)
    b = to_bspline_any(crv)
    assert b.knots is not None
    pieces: list[Curve] = []

    def one(kn: np.ndarray, k: int, p: np.ndarray) -> tuple[np.ndarray, int, np.ndarray]:
        pieces.append(_fit_offset_piece(Curve(k, b.ptype, p, kn), d, tol))
        return kn, k, p

    nb.piecewise(b.knots, b.order, b.ctlpts, max(1, b.order - 1), 0, one)
    out = pieces[0]
    for p in pieces[1:]:
        out = join(out, p)
    return out


def offset_surface(srf: Surface, d: float, tol: float) -> Surface:
    """An approximate offset S + d n (n the unit normal) fitted within about tol."""
    from ..tessellate import surface_normals
    _check_offset_args(d, tol)
    b = to_bspline_any(srf)
    (ku, kv), tu, tv, _ = nb.surface_arrays(b)
    ko_u, ko_v = max(ku, 4), max(kv, 4)
    su, sv = nb.raise_knots(tu, ku, ko_u), nb.raise_knots(tv, kv, ko_v)

    def target(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        uu, vv = np.meshgrid(u, v)
        uu, vv = uu.reshape(-1), vv.reshape(-1)
        p = nb.pad3(nb.surface_eval(b, uu, vv)) + d * surface_normals(b, uu, vv)
        return p.reshape(len(v), len(u), 3)

    for _ in range(8):
        nu, nv = su.shape[0] - ko_u, sv.shape[0] - ko_v
        gu = np.clip(nb.greville(su, ko_u, nu), su[ko_u - 1], su[nu])
        gv = np.clip(nb.greville(sv, ko_v, nv), sv[ko_v - 1], sv[nv])
        vals = target(gu, gv)
        Bu, Bv = nb.basis_matrix(su, ko_u, nu, gu), nb.basis_matrix(sv, ko_v, nv, gv)
        q = np.linalg.solve(Bv, vals.reshape(nv, -1)).reshape(nv, nu, 3)
        q = np.moveaxis(np.linalg.solve(Bu, np.moveaxis(q, 1, 0).reshape(nu, -1)).reshape(nu, nv, 3), 0, 1)
        fit = Surface((ko_u, ko_v), "E3", q, su, sv)
        bu, bv = np.unique(su), np.unique(sv)
        pu = 0.5 * (bu[:-1] + bu[1:])
        pv = 0.5 * (bv[:-1] + bv[1:])
        err = np.linalg.norm(nb.surface_grid(fit, pu, pv) - target(pu, pv), axis=2)   # (len(pv), len(pu))
        bad_u, bad_v = err.max(axis=0) > tol, err.max(axis=1) > tol
        if not (np.any(bad_u) or np.any(bad_v)) or bu.shape[0] * bv.shape[0] > 65536:
            break
        su = np.sort(np.concatenate([su, pu[bad_u]]))
        sv = np.sort(np.concatenate([sv, pv[bad_v]]))
    return fit
