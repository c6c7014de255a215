"""Trimmed surfaces in their parameter space: the trimming loops as polygons, which
parameters lie inside, polylines clipped to the trimmed region, and its facets.

A trimmed surface keeps the part of its surface's domain that lies inside an odd
number of its loops (even-odd: the outer loop, its holes, islands in holes).  The
loops are sampled into (u, v) polygons finely enough that the cuts land on the
curves to well under a pixel; everything after that is arrays.
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np

from ..model.geom import Curve, Surface, TrimSurface
from . import nurbs as nb

#: samples per control point of a trimming curve (and at least _MIN_SAMPLES)
_PER_CTLPT = 12
_MIN_SAMPLES = 32
#: point x edge pairs handled at once by the inside test and the crossings
_CHUNK = 1 << 21


def loop_samples(crv: Curve) -> np.ndarray:
    """(n, 2) points of one trimming curve in (u, v), finer for curves of more
    control points and sampled at every knot (a corner of a piecewise curve)."""
    t0, t1 = nb.curve_domain(crv)
    n = max(_MIN_SAMPLES, _PER_CTLPT * crv.n)
    t = np.linspace(t0, t1, n)
    if crv.knots is not None:
        k = crv.knots[(crv.knots > t0) & (crv.knots < t1)]
        t = np.union1d(t, k)
    p = nb.curve_eval(crv, t)
    p = np.asarray(p, dtype=np.float64).reshape(len(t), -1)
    return np.ascontiguousarray(p[:, :2])


class Rings(list):
    """Closed (u, v) polygons, with the parameter domain (u0, u1, v0, v1) they trim."""

    def __init__(self, rings: list[np.ndarray], domain: tuple[float, float, float, float]) -> None:
        super().__init__(rings)
        self.domain = domain


def loop_polygons(ts: TrimSurface) -> Rings:
    """Each trimming loop as a closed (u, v) polygon (its segments joined in order;
    the last point repeats the first)."""
    out = []
    for loop in ts.loops:
        pts = np.concatenate([loop_samples(c) for c in loop])
        if not np.allclose(pts[0], pts[-1]):
            pts = np.concatenate([pts, pts[:1]])
        out.append(pts)
    return Rings(out, nb.surface_domain(ts.surface))


#: how far (of the domain's size) a point moves into the domain, and then aside, before
#: the inside test: a point on the domain's edge (where an outer loop usually runs) is
#: inside, and a line along a loop's edge lies wholly on one side of it
_INTO, _ASIDE = 1e-9, (3.1e-11, 1.7e-11)
#: points farther than this outside the domain are outside
_OFF = 1e-7


def _edges(rings: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    a = np.concatenate([r[:-1] for r in rings]) if rings else np.zeros((0, 2))
    b = np.concatenate([r[1:] for r in rings]) if rings else np.zeros((0, 2))
    return a, b


def _nudge(uv: np.ndarray, rings: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray | None]:
    """The points moved into the domain of ``Rings`` (``_INTO``, ``_ASIDE``), and which
    lie beyond it (None for plain rings)."""
    dom = getattr(rings, "domain", None)
    if dom is None or not len(uv):
        return uv, None
    u0, u1, v0, v1 = dom
    su, sv = max(u1 - u0, 1e-300), max(v1 - v0, 1e-300)
    beyond = ((uv[:, 0] < u0 - _OFF * su) | (uv[:, 0] > u1 + _OFF * su)
              | (uv[:, 1] < v0 - _OFF * sv) | (uv[:, 1] > v1 + _OFF * sv))
    uv = np.stack([np.clip(uv[:, 0] + _ASIDE[0] * su, u0 + _INTO * su, u1 - _INTO * su),
                   np.clip(uv[:, 1] + _ASIDE[1] * sv, v0 + _INTO * sv, v1 - _INTO * sv)], axis=1)
    return uv, beyond


def inside(uv: np.ndarray, rings: list[np.ndarray]) -> np.ndarray:
    """(N,) bool: the points (u, v) lie inside an odd number of the closed rings
    (a ray towards +u crosses their edges an odd number of times).  NaN points are
    outside.  Rings with a domain (``Rings``) nudge the points first (``_INTO``)."""
    uv, beyond = _nudge(np.asarray(uv, dtype=np.float64).reshape(-1, 2), rings)
    a, b = _edges(rings)
    out = np.zeros(len(uv), dtype=bool)
    if len(a) == 0 or len(uv) == 0:
        return out
    # only edges whose v span is not empty can be crossed
    keep = a[:, 1] != b[:, 1]
    a, b = a[keep], b[keep]
    slope = (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    step = max(1, _CHUNK // max(1, len(a)))
    for s in range(0, len(uv), step):
        p = uv[s:s + step]
        pu, pv = p[:, :1], p[:, 1:]
        spans = (a[:, 1] > pv) != (b[:, 1] > pv)
        x = a[:, 0] + (pv - a[:, 1]) * slope
        out[s:s + step] = (np.count_nonzero(spans & (pu < x), axis=1) & 1).astype(bool)
    if beyond is not None:
        out &= ~beyond
    return out


def _crossings(p: np.ndarray, q: np.ndarray, rings: list[np.ndarray]) -> np.ndarray:
    """(S,) the parameter t in [0, 1] along each segment p -> q where it first meets
    a ring edge from p's end (1 where it meets none)."""
    p, q = _nudge(p, rings)[0], _nudge(q, rings)[0]
    a, b = _edges(rings)
    out = np.ones(len(p))
    if len(a) == 0 or len(p) == 0:
        return out
    e = b - a
    step = max(1, _CHUNK // max(1, len(a)))
    for s in range(0, len(p), step):
        ps, d = p[s:s + step, None, :], (q - p)[s:s + step, None, :]
        den = d[..., 0] * e[:, 1] - d[..., 1] * e[:, 0]
        w = a[None] - ps
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (w[..., 0] * e[:, 1] - w[..., 1] * e[:, 0]) / den
            r = (w[..., 0] * d[..., 1] - w[..., 1] * d[..., 0]) / den
        ok = (den != 0) & (t >= 0) & (t <= 1) & (r >= 0) & (r <= 1)
        out[s:s + step] = np.where(ok, t, 1.0).min(axis=1)
    return out


def clip_polylines(points: np.ndarray, offsets: np.ndarray, uv_cols: slice, rings: list[np.ndarray],
                   keep_record: np.ndarray | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """CSR polylines whose columns ``uv_cols`` hold (u, v), cut to the inside of the
    rings: a segment that leaves or enters is cut where it meets the loop (the new
    point's other columns interpolated linearly).  Records ``keep_record`` marks stay
    whole.  Returns (points, offsets, the source record of each piece, and which
    points were made at a cut, to be put back on the surface)."""
    pts = np.asarray(points, dtype=np.float64)
    off = np.asarray(offsets, dtype=np.int64)
    n, m = len(pts), len(off) - 1
    if n == 0:
        return pts, off.copy(), np.zeros(0, np.int64), np.zeros(0, bool)
    rec = np.repeat(np.arange(m), np.diff(off))
    fin = inside(pts[:, uv_cols], rings)
    if keep_record is not None:
        fin |= np.asarray(keep_record, dtype=bool)[rec]
    # segments i -> i + 1 inside one record that go in or out
    same = np.zeros(n, dtype=bool)
    same[:-1] = rec[:-1] == rec[1:]
    cross = np.flatnonzero(same & (fin != np.roll(fin, -1)))
    # from the inside end, so that the cut is where the piece leaves the region
    start = np.where(fin[cross], cross, cross + 1)
    end = np.where(fin[cross], cross + 1, cross)
    t = _crossings(pts[start][:, uv_cols], pts[end][:, uv_cols], rings)
    cut = pts[start] + t[:, None] * (pts[end] - pts[start])
    # the points in order, a cut point after the segment's first point
    key = np.concatenate([np.arange(n) * 2.0, cross * 2.0 + 1.0])
    order = np.argsort(key, kind="stable")
    allp = np.concatenate([pts, cut])[order]
    made = np.concatenate([np.zeros(n, bool), np.ones(len(cross), bool)])[order]
    kept = np.concatenate([fin, np.ones(len(cross), bool)])[order]
    arec = np.concatenate([rec, rec[cross]])[order]
    # pieces: runs of kept points in one record; a cut point that leaves ends its run
    leaves = np.zeros(len(allp), dtype=bool)
    leaves[len(pts):] = fin[cross]  # (before reordering)
    leaves = leaves[order]
    sel = np.flatnonzero(kept)
    if len(sel) == 0:
        return np.zeros((0, pts.shape[1])), np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros(0, bool)
    brk = np.ones(len(sel), dtype=bool)
    brk[1:] = (sel[1:] != sel[:-1] + 1) | (arec[sel[1:]] != arec[sel[:-1]]) | leaves[sel[:-1]]
    starts = np.flatnonzero(brk)
    new_off = np.append(starts, len(sel)).astype(np.int64)
    good = np.diff(new_off) >= 2
    piece_of = np.repeat(np.arange(len(starts)), np.diff(new_off))
    take = good[piece_of]
    counts = np.diff(new_off)[good]
    out_off = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    return (allp[sel][take], out_off, arec[sel[starts[good]]], made[sel][take])


def boundary_uv(ts: TrimSurface, samples: int = 32) -> tuple[np.ndarray, np.ndarray]:
    """The trimming loops as CSR polylines in (u, v) to draw on the surface: chords no
    longer than 1 / (2 samples) of the domain (a straight loop edge in parameters is a
    curve on the surface), without the stretches along the domain's edge (the
    surface's boundary isocurves draw those)."""
    rings = loop_polygons(ts)
    u0, u1, v0, v1 = rings.domain
    if not rings:
        return np.zeros((0, 2)), np.zeros(1, np.int64)
    size = np.array([max(u1 - u0, 1e-300), max(v1 - v0, 1e-300)])
    pts = np.concatenate(rings)
    pts = np.stack([np.clip(pts[:, 0], u0, u1), np.clip(pts[:, 1], v0, v1)], axis=1)
    off = np.concatenate([[0], np.cumsum([len(r) for r in rings])]).astype(np.int64)
    # chords: each segment split into k equal ones
    n = len(pts)
    seg = np.ones(n, dtype=bool)
    seg[off[1:] - 1] = False
    a = np.flatnonzero(seg)
    d = (pts[a + 1] - pts[a]) / size
    k = np.maximum(1, np.ceil(np.hypot(d[:, 0], d[:, 1]) * 2 * max(int(samples), 2))).astype(np.int64)
    # along the domain's edge: both ends on the same edge
    eps = 1e-9
    lo = np.array([u0, v0]) + eps * size
    hi = np.array([u1, v1]) - eps * size
    edge = np.zeros(len(a), dtype=bool)
    for c in (0, 1):
        edge |= ((pts[a, c] <= lo[c]) & (pts[a + 1, c] <= lo[c])) | ((pts[a, c] >= hi[c]) & (pts[a + 1, c] >= hi[c]))
    a, k = a[~edge], k[~edge]
    if len(a) == 0:
        return np.zeros((0, 2)), np.zeros(1, np.int64)
    # runs of consecutive kept segments make polylines
    new_run = np.ones(len(a), dtype=bool)
    new_run[1:] = a[1:] != a[:-1] + 1
    j = np.arange(int(k.sum())) - np.repeat(np.cumsum(k) - k, k)
    s0 = np.repeat(a, k)
    t = (j / np.repeat(k, k))[:, None]
    inner = pts[s0] + t * (pts[s0 + 1] - pts[s0])
    # each run: its segments' sub-points, then the last segment's end
    run = np.cumsum(new_run) - 1
    runs = int(run[-1]) + 1
    last = np.append(np.flatnonzero(new_run[1:]), len(a) - 1)      # last segment of each run
    ends = pts[a[last] + 1]
    key = np.concatenate([np.repeat(run, k) * 2.0, np.arange(runs) * 2.0 + 1.0])
    order = np.argsort(key, kind="stable")
    out = np.concatenate([inner, ends])[order]
    per = np.bincount(run, weights=k, minlength=runs).astype(np.int64) + 1
    return out, np.concatenate([[0], np.cumsum(per)]).astype(np.int64)


def on_surface(srf: Surface, uv: np.ndarray) -> np.ndarray:
    """(N, 3) surface points at (u, v) pairs, clamped into the domain."""
    u0, u1, v0, v1 = nb.surface_domain(srf)
    u = np.clip(uv[:, 0], u0, u1)
    v = np.clip(uv[:, 1], v0, v1)
    return nb.pad3(nb.surface_eval(srf, u, v)).reshape(-1, 3)


def trimmed_facets(ts: TrimSurface, resolution: int, flatness: float | None = None,
                   facing: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
                   refine: int = 4) -> tuple[np.ndarray, np.ndarray, bool, Any]:
    """The facets of the trimmed region: the surface's own facets (``surface_facets``)
    whose parameter cell lies inside, and, for cells the loops pass through, smaller
    cells of the region (``_split_cells``) evaluated on the surface.  Returns
    (tris, surface points at their centres, closed (False), FacetParams)."""
    from .tessellate import FacetParams, surface_facets
    tris, mids, _closed, fp = surface_facets(ts.surface, resolution, flatness, facing,
                                             refine, params=True)
    rings = loop_polygons(ts)
    lp = np.concatenate(rings) if rings else np.zeros((0, 2))
    boxes = fp.boxes
    state = _classify(boxes, rings, lp)
    whole = state == _IN
    cb = np.unique(boxes[state == _CUT], axis=0) if np.any(state == _CUT) else np.zeros((0, 4))
    u0, u1, v0, v1 = nb.surface_domain(ts.surface)
    fine = (max(u1 - u0, 1e-300) / (_FINER * resolution), max(v1 - v0, 1e-300) / (_FINER * resolution))
    sub_t, sub_m, sub_b = _split_cells(ts.surface, cb, rings, lp, fine)
    out = FacetParams(np.concatenate([boxes[whole], sub_b]),
                      np.concatenate([fp.free[whole], np.zeros((len(sub_b), 2), bool)]),
                      fp.period)
    return (np.concatenate([tris[whole], sub_t]), np.concatenate([mids[whole], sub_m]), False, out)


_OUT, _IN, _CUT = 0, 1, 2
#: cut cells are split down to 1 / (_FINER * resolution) of the domain
_FINER = 6
_MAX_LEVELS = 10


def _classify(boxes: np.ndarray, rings: list[np.ndarray], lp: np.ndarray) -> np.ndarray:
    """Per parameter cell (u0, u1, v0, v1): _IN, _OUT, or _CUT (a loop passes through:
    its corners and centre disagree, or a loop point lies in it)."""
    u0, u1, v0, v1 = boxes[:, 0], boxes[:, 1], boxes[:, 2], boxes[:, 3]
    probes = np.stack([np.stack([u0, v0], 1), np.stack([u1, v0], 1), np.stack([u1, v1], 1),
                       np.stack([u0, v1], 1), np.stack([(u0 + u1) / 2, (v0 + v1) / 2], 1)], axis=1)
    fin = inside(probes.reshape(-1, 2), rings).reshape(-1, 5)
    cut: np.ndarray = np.asarray(fin.any(axis=1) & ~fin.all(axis=1))
    if len(lp):
        # a loop small enough to miss every probe of a cell still puts its points in it
        order = np.argsort(lp[:, 0], kind="stable")
        lu, lv = lp[order, 0], lp[order, 1]
        lo = np.searchsorted(lu, u0, side="left")
        hi = np.searchsorted(lu, u1, side="right")
        cand = np.flatnonzero((hi > lo) & ~cut)
        if len(cand):
            # the loop points in each candidate's u range, one flat array of pairs
            n = hi[cand] - lo[cand]
            cell = np.repeat(cand, n)
            at = np.repeat(lo[cand] - (np.cumsum(n) - n), n) + np.arange(int(n.sum()))
            hit = (lv[at] >= v0[cell]) & (lv[at] <= v1[cell])
            cut[np.unique(cell[hit])] = True
    return np.where(cut, _CUT, np.where(fin.all(axis=1), _IN, _OUT))


def _split_cells(srf: Surface, boxes: np.ndarray, rings: list[np.ndarray], lp: np.ndarray,
                 fine: tuple[float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Triangles, centre points and cells of the trimmed region inside ``boxes``: each
    cell a loop passes through splits in four, its quarters kept, dropped or split
    again, down to cells of ``fine`` size, which are kept when their centre is inside."""
    kept = []
    for _ in range(_MAX_LEVELS):
        if len(boxes) == 0:
            break
        um, vm = (boxes[:, 0] + boxes[:, 1]) / 2, (boxes[:, 2] + boxes[:, 3]) / 2
        boxes = np.concatenate([np.stack([boxes[:, 0], um, boxes[:, 2], vm], 1),
                                np.stack([um, boxes[:, 1], boxes[:, 2], vm], 1),
                                np.stack([boxes[:, 0], um, vm, boxes[:, 3]], 1),
                                np.stack([um, boxes[:, 1], vm, boxes[:, 3]], 1)])
        state = _classify(boxes, rings, lp)
        kept.append(boxes[state == _IN])
        boxes = boxes[state == _CUT]
        small = (boxes[:, 1] - boxes[:, 0] <= fine[0]) & (boxes[:, 3] - boxes[:, 2] <= fine[1])
        last = boxes[small]
        centre = np.stack([(last[:, 0] + last[:, 1]) / 2, (last[:, 2] + last[:, 3]) / 2], axis=1)
        kept.append(last[inside(centre, rings)])
        boxes = boxes[~small]
    if len(boxes):  # (past the last level: by their centres)
        centre = np.stack([(boxes[:, 0] + boxes[:, 1]) / 2, (boxes[:, 2] + boxes[:, 3]) / 2], axis=1)
        kept.append(boxes[inside(centre, rings)])
    sub = np.concatenate(kept) if kept else np.zeros((0, 4))
    if len(sub) == 0:
        return np.zeros((0, 3, 3)), np.zeros((0, 3)), np.zeros((0, 4))
    corners = np.stack([sub[:, [0, 2]], sub[:, [1, 2]], sub[:, [1, 3]], sub[:, [0, 3]]], axis=1)
    p = on_surface(srf, corners.reshape(-1, 2)).reshape(-1, 4, 3)
    tris = np.concatenate([p[:, [0, 1, 2]], p[:, [0, 2, 3]]])
    from .tessellate import surface_orientation
    if surface_orientation(srf)[1] < 0:  # wound as the surface's own facets are
        tris = tris[:, ::-1]
    mid = on_surface(srf, np.stack([(sub[:, 0] + sub[:, 1]) / 2, (sub[:, 2] + sub[:, 3]) / 2], axis=1))
    return tris, np.concatenate([mid, mid]), np.concatenate([sub, sub])
