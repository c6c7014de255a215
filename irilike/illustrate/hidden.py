"""Object-space hidden-line classification of polylines against opaque triangles.

Everything happens in VIEW space: x, y are the projection, larger z is nearer
the viewer.  Each polyline is cut exactly where it passes behind (or comes
out from behind) a triangle edge in the projection, and every piece is marked
visible or hidden.

Pipeline, all whole-array numpy (no loop per segment, triangle or pair):

1. candidate (segment, triangle) pairs from a uniform grid over the xy
   bounding boxes; a pair is kept in exactly one cell (the cell holding the
   low corner of the two boxes' overlap), so no de-duplication sort is needed;
   pair generation is chunked to bound memory;
2. per pair, the parameter interval of the segment inside the triangle's
   projection (the 2D segment clipped by the three edge half-planes), then
   intersected with the interval where the triangle is in front (the depth
   difference is linear in the segment parameter);
3. the union of hidden intervals per segment (sort by segment then start,
   merged coverage from a grouped running maximum);
4. the split: original vertices and interval ends sorted along each record,
   consecutive sub-intervals of equal state joined into pieces.

Lines lying on their own surface must survive: a pair only hides when the
triangle is in front by more than ``tol`` (scaled by the facet's slope, so it
is nearly a distance along the facet normal) somewhere over the covered
interval, so a line on or just under its own facet is never hidden by it;
and the triangles owning a mesh edge (``edge_owner``) are skipped for that
edge.  Isocurves that know which side of their surface they show (cut at the
contours by ``facing.py``) get sharper rules: facets of the other side hide
them by the plain gap, the tolerance is mostly the faceting error rather than
a share of the scene, the piece just past a contour is hidden where the facets stop
short of the true outline, and the far side of a closed surface is hidden
outright (see ``classify_visibility``).  Where the pair does hide, the cut is
exact (no offset), so an edge hidden up to a silhouette vertex leaves no
visible sliver.  Those rules (per pair: a tolerance and a slope cap) and the fill
past contours live in ``hidden_rules.py``; this module is the kernel.

Helpers for the pipeline: ``scene_occluders`` (opaque triangles of a scene in
view space, surfaces tessellated finer where they bend and along the view's
contours, with each facet's distance from its surface), ``classify_set`` (the
stage on a PolylineSet), ``apply_to_set``, ``fan_triangles`` and
``mesh_edge_owner``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .hidden_rules import FOLD_REACH, PairRules, build_rules, facet_size, fold_fill, longest_edges
from .occluders import mesh_edge_owner
from .polylines import FLAG_DTYPE, FLAG_FILL, FLAG_NOPROCESS, FLAG_TRIM_END, FLAG_TRIM_START, PolylineSet, concat

#: default depth tolerance as a fraction of the scene's z extent
DEFAULT_TOL_FRACTION = 0.005
#: pairs examined per chunk (the temporaries stay in the processor cache)
PAIR_CHUNK = 1 << 17
#: relative size (to the scene) of the xy growth of triangles and of slivers dropped
_REL_EPS = 1e-12
_PARAM_EPS = 1e-9


@dataclass(frozen=True, slots=True)
class Visibility:
    """Pieces of the input polylines with their visibility.

    ``points`` (P, 3) and ``offsets`` (K + 1,) hold K pieces in CSR form (piece i
    is ``points[offsets[i]:offsets[i+1]]``); ``record`` (K,) is the input
    polyline each piece came from, ``hidden`` (K,) whether it is hidden.
    Pieces of one record follow each other in order along it, and records stay
    in input order.  ``first`` / ``last`` (K,) tell whether a piece begins at
    its record's first point / ends at its last point (cuts made here are new
    ends).
    """

    points: np.ndarray
    offsets: np.ndarray
    record: np.ndarray
    hidden: np.ndarray
    first: np.ndarray
    last: np.ndarray

    @property
    def n_pieces(self) -> int:
        return len(self.offsets) - 1


# --------------------------------------------------------------------------- segments
def _segments(points: np.ndarray, offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Segments of every record: (start point index, record, local index, is-real-segment).

    A one-point record gets one degenerate segment (start == end) so that a
    point's visibility goes through the same code; it is not an input segment
    for ``edge_owner``.
    """
    counts = np.diff(offsets)
    nseg = np.where(counts >= 2, counts - 1, np.where(counts == 1, 1, 0))
    rec = np.repeat(np.arange(len(counts)), nseg)
    first = np.cumsum(nseg) - nseg
    local = np.arange(len(rec)) - np.repeat(first, nseg)
    start = offsets[:-1][rec] + local
    real = counts[rec] >= 2
    return start, rec, local, real


def _owner_per_segment(edge_owner: np.ndarray | None, real: np.ndarray) -> np.ndarray:
    """Expand ``edge_owner`` (given for the real segments) to all internal segments: (S, 2)."""
    s = len(real)
    out = np.full((s, 2), -1, dtype=np.int64)
    if edge_owner is None:
        return out
    eo = np.asarray(edge_owner, dtype=np.int64)
    if eo.ndim == 1:
        eo = np.stack([eo, np.full_like(eo, -1)], axis=1)
    n_real = int(np.count_nonzero(real))
    if eo.ndim != 2 or eo.shape[0] != n_real or eo.shape[1] > 2 or eo.shape[1] < 1:
        raise ValueError(f"edge_owner must be ({n_real},) or ({n_real}, 2), got {eo.shape}")
    if eo.shape[1] == 1:
        eo = np.concatenate([eo, np.full_like(eo, -1)], axis=1)
    out[real] = eo
    return out


# --------------------------------------------------------------------------- triangles
@dataclass(frozen=True, slots=True)
class _Tris:
    """Triangles prepared for the pair tests (only those with a proper projection)."""

    ids: np.ndarray     # (T',) index into the caller's triangle array
    lo: np.ndarray      # (T', 2) xy bounding box
    hi: np.ndarray
    zmax: np.ndarray    # (T',)
    side: np.ndarray    # (T',) int8: +1 counter-clockwise in view xy as given, -1 clockwise
    edge_cols: tuple    # 3 edges x (a, b, c) arrays (T',): unit inward lines a x + b y + c >= 0
    plane_cols: tuple   # (p0, p1, p2) arrays (T',): the plane z = p0 x + p1 y + p2


def _prepare_tris(tris: np.ndarray, eps_xy: float, closed: np.ndarray | None = None) -> _Tris:
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    area2 = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    ext = np.maximum(np.ptp(tris[:, :, 0], axis=1), np.ptp(tris[:, :, 1], axis=1))
    # edge-on triangles have no area in the projection and cannot cover anything
    ok = np.abs(area2) > 1e-12 * np.maximum(ext, 1e-300) ** 2
    ok &= np.all(np.isfinite(tris.reshape(len(tris), -1)), axis=1)
    if closed is not None:
        cl = np.asarray(closed, dtype=bool).reshape(-1)
        if cl.shape != (len(tris),):
            raise ValueError(f"closed must be ({len(tris)},) bool, got {cl.shape}")
        ok &= ~(cl & (area2 < 0))           # back faces of closed solids hide nothing new
    ids = np.flatnonzero(ok)
    t = tris[ids]
    flip = area2[ids] < 0
    # counter-clockwise in xy so that every inward normal is the left normal
    t = np.where(flip[:, None, None], t[:, [0, 2, 1]], t)
    p = t[:, :, :2]
    q = np.roll(p, -1, axis=1)                       # edge i goes from vertex i to i + 1
    d = q - p
    ln = np.hypot(d[..., 0], d[..., 1])
    ln = np.where(ln > 0, ln, 1.0)
    na, nb = -d[..., 1] / ln, d[..., 0] / ln         # left normal, unit length
    nc = -(na * p[..., 0] + nb * p[..., 1]) + eps_xy  # grown by eps_xy: robust on shared edges
    edges = np.stack([na, nb, nc], axis=-1)
    e1, e2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    n = np.cross(e1, e2)
    gx, gy = -n[:, 0] / n[:, 2], -n[:, 1] / n[:, 2]
    plane = np.stack([gx, gy, t[:, 0, 2] - gx * t[:, 0, 0] - gy * t[:, 0, 1]], axis=1)
    lo = p.min(axis=1) - eps_xy
    hi = p.max(axis=1) + eps_xy
    # contiguous columns: the pair stage gathers them one by one
    edge_cols = tuple(tuple(np.ascontiguousarray(edges[:, i, j]) for j in range(3)) for i in range(3))
    plane_cols = tuple(np.ascontiguousarray(plane[:, j]) for j in range(3))
    side = np.where(flip, -1, 1).astype(np.int8)
    return _Tris(ids, lo, hi, t[:, :, 2].max(axis=1), side, edge_cols, plane_cols)


# --------------------------------------------------------------------------- grid
def _expand_cells(i0: np.ndarray, i1: np.ndarray, gx: int
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All cells of integer boxes [i0, i1] (inclusive), one entry each: (owner index,
    cell id, corner bits: 1 = the box's lowest column, 2 = its lowest row)."""
    nx = i1[:, 0] - i0[:, 0] + 1
    ny = i1[:, 1] - i0[:, 1] + 1
    cnt = nx * ny
    own = np.repeat(np.arange(len(cnt), dtype=np.int32), cnt)
    k = np.arange(len(own)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    nxo = nx[own]
    kx, ky = k % nxo, k // nxo
    cell = (i0[own, 1] + ky) * gx + i0[own, 0] + kx
    bits = ((kx == 0).astype(np.uint8) | ((ky == 0).astype(np.uint8) << 1))
    return own, cell, bits


def _cell_counts(lo: np.ndarray, hi: np.ndarray, origin: np.ndarray, h: float,
                 g: np.ndarray) -> np.ndarray:
    """Number of grid cells each box touches, for a cell size h."""
    i0 = np.clip(np.floor((lo - origin) / h), 0, g - 1)
    i1 = np.clip(np.floor((hi - origin) / h), 0, g - 1)
    return np.prod(i1 - i0 + 1, axis=1)


def _choose_cell(tlo: np.ndarray, thi: np.ndarray, slo: np.ndarray, shi: np.ndarray,
                 origin: np.ndarray, span: np.ndarray) -> float:
    """Cell size minimising an estimate of the work: entries of both kinds plus the
    candidate pairs they make (assuming the triangles spread evenly over the cells)."""
    text = float(np.median(np.max(thi - tlo, axis=1)))
    sext = float(np.median(np.max(shi - slo, axis=1)))
    floor_h = float(span.max()) / 2048.0          # at most 2048 cells a side
    base = max(text, sext, floor_h, 1e-300)
    best, best_h = np.inf, base
    # estimates on a sample keep the choice cheap for large inputs
    rng = np.random.default_rng(0)
    ts = rng.choice(len(tlo), min(len(tlo), 20000), replace=False)
    ss = rng.choice(len(slo), min(len(slo), 20000), replace=False)
    tf, sf = len(tlo) / len(ts), len(slo) / len(ss)
    for f in (4.0, 2.0, 1.0, 0.5, 0.25, 0.125, 0.0625):
        h = max(base * f, floor_h)
        g = np.maximum(np.ceil(span / h), 1)
        te = float(_cell_counts(tlo[ts], thi[ts], origin, h, g).sum()) * tf
        se = float(_cell_counts(slo[ss], shi[ss], origin, h, g).sum()) * sf
        pairs = se * te / float(g[0] * g[1])
        cost = 2.0 * te + se + pairs
        if cost < best:
            best, best_h = cost, h
    return best_h


class _Grid:
    """A uniform grid over xy with the triangles bucketed per cell (CSR)."""

    def __init__(self, tr: _Tris, slo: np.ndarray, shi: np.ndarray) -> None:
        lo = np.minimum(tr.lo.min(axis=0), slo.min(axis=0))
        hi = np.maximum(tr.hi.max(axis=0), shi.max(axis=0))
        span = np.maximum(hi - lo, 1e-300)
        self.origin = lo
        self.h = _choose_cell(tr.lo, tr.hi, slo, shi, lo, span)
        self.g = np.maximum(np.ceil(span / self.h).astype(np.int64), 1)
        own, cell, bits = _expand_cells(self.cells(tr.lo), self.cells(tr.hi), int(self.g[0]))
        order = np.argsort(cell, kind="stable")
        self.tri_of_entry = own[order]
        self.bits_of_entry = bits[order]
        if len(order) >= 2 ** 31:
            raise MemoryError("too many grid entries for 32-bit indices")
        ncell = int(self.g[0] * self.g[1])
        self.start = np.zeros(ncell + 1, dtype=np.int64)
        np.cumsum(np.bincount(cell, minlength=ncell), out=self.start[1:])

    def cells(self, xy: np.ndarray) -> np.ndarray:
        c = np.floor((xy - self.origin) / self.h).astype(np.int64)
        return np.clip(c, 0, self.g - 1)


# --------------------------------------------------------------------------- pair intervals
def _linear_ge(f0: np.ndarray, f1: np.ndarray, thr: np.ndarray | float
               ) -> tuple[np.ndarray, np.ndarray]:
    """Interval [lo, hi] of t in R where f0 + t (f1 - f0) >= thr (may be empty: lo > hi)."""
    df = f1 - f0
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (thr - f0) / df
    lo = np.where(df > 0, r, -np.inf)
    hi = np.where(df < 0, r, np.inf)
    # constant below the threshold: empty
    lo[(df == 0) & (f0 < thr)] = np.inf
    return lo, hi


def _pair_intervals(sa: np.ndarray, sb: np.ndarray, tr: _Tris, ti: np.ndarray,
                    tol: np.ndarray | float, cap: np.ndarray | float, eps_z: float
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hidden parameter interval of segment (sa -> sb) behind triangle ti: (lo, hi, ok)."""
    x0, y0, z0 = sa[:, 0], sa[:, 1], sa[:, 2]
    x1, y1, z1 = sb[:, 0], sb[:, 1], sb[:, 2]
    ta = np.zeros(len(ti))
    tb = np.ones(len(ti))
    for i in range(3):                         # the three edge half-planes, one at a time
        ea, eb, ec = tr.edge_cols[i]
        a, b, c = ea[ti], eb[ti], ec[ti]
        lo, hi = _linear_ge(a * x0 + b * y0 + c, a * x1 + b * y1 + c, 0.0)
        np.maximum(ta, lo, out=ta)
        np.minimum(tb, hi, out=tb)
    px, py, pc = tr.plane_cols
    gx, gy, gc = px[ti], py[ti], pc[ti]
    d0 = gx * x0 + gy * y0 + gc - z0           # triangle z - line z at the two ends
    d1 = gx * x1 + gy * y1 + gc - z1
    # a line on (or barely under) the facet over the whole covered part is not hidden by it
    ca, cb = np.clip(ta, 0.0, 1.0), np.clip(tb, 0.0, 1.0)   # empty intervals have inf ends
    dd = d1 - d0
    # measured along the facet's normal, not along z: a facet seen nearly edge-on is in
    # front of a line lying on the surface next to it by a large z gap but a tiny distance
    # front by z gap; the factor is capped (lines just behind a rim stay hidden) except
    # for contour lines, whose own facets are always seen edge-on
    slope = np.minimum(np.sqrt(1.0 + gx * gx + gy * gy), cap)
    deep = np.maximum(d0 + ca * dd, d0 + cb * dd) > tol * slope
    zl, zh = _linear_ge(d0, d1, eps_z)
    np.maximum(ta, zl, out=ta)
    np.minimum(tb, zh, out=tb)
    return ta, tb, deep & (tb > ta)



def _hidden_intervals(pts: np.ndarray, seg_start: np.ndarray, real: np.ndarray,
                      seg_owner: np.ndarray, tr: _Tris, rules: PairRules, eps_xy: float,
                      eps_z: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All (segment, t_lo, t_hi) hidden intervals, unmerged."""
    # a one-point record's degenerate segment ends where it starts
    sa, sb = pts[seg_start], pts[seg_start + real]
    slo = np.minimum(sa[:, :2], sb[:, :2])
    shi = np.maximum(sa[:, :2], sb[:, :2])
    szmin = np.minimum(sa[:, 2], sb[:, 2])
    grid = _Grid(tr, slo, shi)
    i0, i1 = grid.cells(slo), grid.cells(shi)
    # segments entirely in front of every triangle cannot be hidden: skip early
    zcut = float(tr.zmax.max()) if len(tr.zmax) else -np.inf
    cand = np.flatnonzero(szmin < zcut)
    own, cell, sbits = _expand_cells(i0[cand], i1[cand], int(grid.g[0]))
    own = cand[own].astype(np.int32)
    per = grid.start[cell + 1] - grid.start[cell]
    keep = per > 0
    own, cell, per, sbits = own[keep], cell[keep], per[keep], sbits[keep]
    first_entry = grid.start[cell].astype(np.int32)
    per = per.astype(np.int32)
    csum = np.cumsum(per, dtype=np.int64)
    sx0, sy0 = np.ascontiguousarray(slo[:, 0]), np.ascontiguousarray(slo[:, 1])
    sx1, sy1 = np.ascontiguousarray(shi[:, 0]), np.ascontiguousarray(shi[:, 1])
    tx0, ty0 = np.ascontiguousarray(tr.lo[:, 0]), np.ascontiguousarray(tr.lo[:, 1])
    tx1, ty1 = np.ascontiguousarray(tr.hi[:, 0]), np.ascontiguousarray(tr.hi[:, 1])
    zlim = szmin + eps_z
    own0, own1 = np.ascontiguousarray(seg_owner[:, 0]), np.ascontiguousarray(seg_owner[:, 1])
    has_owner = bool(np.any(seg_owner >= 0))
    out_s, out_a, out_b = [], [], []
    n_entries = len(own)
    pos = 0
    while pos < n_entries:
        base = csum[pos - 1] if pos > 0 else 0
        end = int(np.searchsorted(csum, base + PAIR_CHUNK, side="right"))
        end = max(end, pos + 1)
        e_per = per[pos:end]
        # 32-bit indices: the raw pair arrays are the biggest of the whole stage
        e_before = (csum[pos:end] - e_per - base).astype(np.int32)
        tent = np.repeat(first_entry[pos:end] - e_before, e_per)
        tent += np.arange(len(tent), dtype=np.int32)
        # a pair is met in every cell both boxes touch; keep it in one: the cell of the
        # low corner of the overlap, i.e. a cell on the lowest column of one box and the
        # lowest row of one box (both boxes touch the cell, so their low cells are <= it)
        m = (np.repeat(sbits[pos:end], e_per) | grid.bits_of_entry[tent]) == 3
        s = np.repeat(own[pos:end], e_per)[m]
        t = grid.tri_of_entry[tent[m]]
        pos = end
        m = ((sx0[s] <= tx1[t]) & (tx0[t] <= sx1[s]) & (sy0[s] <= ty1[t]) & (ty0[t] <= sy1[s])
             & (tr.zmax[t] > zlim[s]))
        s, t = s[m], t[m]
        if has_owner:
            tid = tr.ids[t]
            m = (tid != own0[s]) & (tid != own1[s])
            s, t = s[m], t[m]
        if len(s) == 0:
            continue
        tol, cap = rules.pairs(s, t, tr.side)
        ta, tb, ok = _pair_intervals(sa[s], sb[s], tr, t, tol, cap, eps_z)
        out_s.append(s[ok])
        out_a.append(ta[ok])
        out_b.append(tb[ok])
    if not out_s:
        z = np.zeros(0)
        return np.zeros(0, dtype=np.int64), z, z
    return np.concatenate(out_s).astype(np.int64), np.concatenate(out_a), np.concatenate(out_b)


def _merge(seg: np.ndarray, a: np.ndarray, b: np.ndarray, eps_t: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Union of intervals per segment; gaps narrower than eps_t[seg] are closed, and
    intervals reaching within eps_t of a segment end are snapped to it."""
    if len(seg) == 0:
        return seg, a, b
    order = np.lexsort((a, seg))
    seg, a, b = seg[order], a[order], b[order]
    n = len(seg)
    # grouped running max of b, exact: run it on integer keys (segment, rank of b)
    rank_order = np.argsort(b, kind="stable")
    rank = np.empty(n, dtype=np.int64)
    rank[rank_order] = np.arange(n)
    key = seg * n + rank
    run = np.maximum.accumulate(key)
    bmax = b[rank_order[run - seg * n]]
    tol_t = eps_t[seg]
    new = np.ones(n, dtype=bool)
    new[1:] = (seg[1:] != seg[:-1]) | (a[1:] > bmax[:-1] + tol_t[1:])
    starts = np.flatnonzero(new)
    ends = np.append(starts[1:] - 1, n - 1)
    ms, ma, mb = seg[starts], a[starts], bmax[ends]
    et = eps_t[ms]
    ma = np.where(ma <= et, 0.0, ma)
    mb = np.where(mb >= 1.0 - et, 1.0, mb)
    keep = mb - ma > et
    return ms[keep], ma[keep], mb[keep]


# --------------------------------------------------------------------------- split
def _split(pts: np.ndarray, offsets: np.ndarray, seg_start: np.ndarray, seg_rec: np.ndarray,
           seg_local: np.ndarray, real: np.ndarray, ms: np.ndarray, ma: np.ndarray,
           mb: np.ndarray) -> Visibility:
    counts = np.diff(offsets)
    m = len(counts)
    # one-point records: a single piece, hidden when its degenerate segment is covered
    point_seg = np.flatnonzero(~real)
    pt_hidden = np.zeros(len(point_seg), dtype=bool)
    if len(point_seg):
        covered = np.zeros(len(seg_start), dtype=bool)
        covered[ms] = True
        pt_hidden = covered[point_seg]
    line_rec = counts >= 2
    # items along each line record: vertices (+0), interval starts (+1), ends (-1)
    vrec = np.repeat(np.arange(m), np.where(line_rec, counts, 0))
    vloc = np.arange(len(vrec)) - np.repeat(np.cumsum(np.where(line_rec, counts, 0))
                                            - np.where(line_rec, counts, 0),
                                            np.where(line_rec, counts, 0))
    vpt = pts[offsets[:-1][vrec] + vloc]
    lm = real[ms]
    ms, ma, mb = ms[lm], ma[lm], mb[lm]
    sa, sb = pts[seg_start[ms]], pts[seg_start[ms] + 1]
    irec = np.concatenate([vrec, seg_rec[ms], seg_rec[ms]])
    iu_int = np.concatenate([vloc, seg_local[ms], seg_local[ms]])
    iu_frac = np.concatenate([np.zeros(len(vrec)), ma, mb])
    # (1 - t) a + t b is exact at both ends, so cuts at t = 0 or 1 repeat the vertex bit for bit
    ipt = np.concatenate([vpt, (1.0 - ma)[:, None] * sa + ma[:, None] * sb,
                          (1.0 - mb)[:, None] * sa + mb[:, None] * sb])
    step = np.concatenate([np.zeros(len(vrec), np.int64), np.ones(len(ms), np.int64),
                           -np.ones(len(ms), np.int64)])
    # an interval ending at t = 1 is the next vertex: sort it by (local + 1, 0)
    at_end = iu_frac >= 1.0
    iu_int = np.where(at_end, iu_int + 1, iu_int)
    iu_frac = np.where(at_end, 0.0, iu_frac)
    # at one position the order does not matter: only the level after the last item
    # there is used (the sub-intervals between items at the same position are dropped)
    order = np.lexsort((-step, iu_frac, iu_int, irec))
    irec, iu_int, iu_frac, ipt, step = irec[order], iu_int[order], iu_frac[order], ipt[order], step[order]
    level = np.cumsum(step)            # items never straddle records: each record nets to 0
    # sub-interval i runs from item i to item i + 1 (same record, positive length)
    same = irec[1:] == irec[:-1]
    pos_len = (iu_int[1:] != iu_int[:-1]) | (iu_frac[1:] != iu_frac[:-1])
    sub = np.flatnonzero(same & pos_len)
    s_rec = irec[sub]
    s_hid = level[sub] > 0
    n_sub = len(sub)
    brk = np.ones(n_sub, dtype=bool)
    if n_sub:
        brk[1:] = (s_rec[1:] != s_rec[:-1]) | (s_hid[1:] != s_hid[:-1])
    npieces = int(brk.sum())
    # a piece's points: the start of its first sub-interval, then the end of each one
    per_sub = 1 + brk.astype(np.int64)
    out_pos = np.cumsum(per_sub) - per_sub
    out = np.empty((int(per_sub.sum()), 3))
    out[out_pos[brk]] = ipt[sub[brk]]
    out[out_pos + per_sub - 1] = ipt[sub + 1]
    piece_first_sub = np.flatnonzero(brk)
    p_off = np.append(out_pos[piece_first_sub], len(out)).astype(np.int64)
    p_rec = s_rec[piece_first_sub]
    p_hid = s_hid[piece_first_sub]
    p_first = np.zeros(npieces, dtype=bool)
    p_last = np.zeros(npieces, dtype=bool)
    if npieces:
        p_first[0] = True
        p_first[1:] = p_rec[1:] != p_rec[:-1]
        p_last[-1] = True
        p_last[:-1] = p_rec[1:] != p_rec[:-1]
    # merge the one-point records back in record order
    pt_rec = seg_rec[point_seg]
    if len(pt_rec) == 0:
        return Visibility(out, p_off, p_rec.astype(np.int64), p_hid, p_first, p_last)
    all_rec = np.concatenate([p_rec, pt_rec])
    all_cnt = np.concatenate([np.diff(p_off), np.ones(len(pt_rec), np.int64)])
    all_src = np.concatenate([p_off[:-1], len(out) + np.arange(len(pt_rec))])
    all_pts = np.concatenate([out, pts[offsets[:-1][pt_rec]]])
    o = np.argsort(all_rec, kind="stable")
    cnt = all_cnt[o]
    new_off = np.concatenate([[0], np.cumsum(cnt)]).astype(np.int64)
    pidx = np.repeat(all_src[o] - new_off[:-1], cnt) + np.arange(new_off[-1])
    return Visibility(all_pts[pidx], new_off, all_rec[o].astype(np.int64),
                      np.concatenate([p_hid, pt_hidden])[o],
                      np.concatenate([p_first, np.ones(len(pt_rec), bool)])[o],
                      np.concatenate([p_last, np.ones(len(pt_rec), bool)])[o])


# --------------------------------------------------------------------------- public
def default_tolerance(points: np.ndarray, tris: np.ndarray) -> float:
    """The default depth tolerance: a small fraction of the scene's z extent."""
    z = np.concatenate([np.asarray(points)[:, 2].reshape(-1), np.asarray(tris)[..., 2].reshape(-1)])
    z = z[np.isfinite(z)]
    if len(z) == 0:
        return 0.0
    return DEFAULT_TOL_FRACTION * float(np.ptp(z))


def classify_visibility(points: np.ndarray, offsets: np.ndarray, tris: np.ndarray, *,
                        edge_owner: np.ndarray | None = None,
                        tol: float | None = None,
                        closed: np.ndarray | None = None,
                        contour: np.ndarray | None = None,
                        facing: np.ndarray | None = None,
                        behind: np.ndarray | None = None,
                        line_obj: np.ndarray | None = None,
                        tri_obj: np.ndarray | None = None,
                        tri_dev: np.ndarray | None = None,
                        edge_on: np.ndarray | None = None,
                        line_uv: np.ndarray | None = None,
                        tri_uv: np.ndarray | None = None,
                        tri_free: np.ndarray | None = None,
                        tri_period: np.ndarray | None = None,
                        line_normal: np.ndarray | None = None) -> Visibility:
    """Split polylines where they pass behind triangles; mark each piece hidden or visible.

    ``points`` (N, 3) and ``offsets`` (M + 1,) are the polylines (CSR, view space);
    ``tris`` (T, 3, 3) the opaque triangles, in the same space.  ``edge_owner``
    names, per input segment (segments of the records with two or more points,
    in order: record i contributes counts[i] - 1), the triangles the segment is
    an edge of, as a (S, 2) or (S,) int array with -1 for none; those triangles
    never hide that segment.  ``tol`` is the depth tolerance (default
    ``DEFAULT_TOL_FRACTION`` of the scene's z extent): a triangle hides a
    segment only where it is in front of it, and only when it is in front by
    more than ``tol`` somewhere over the part it covers.  One-point records are
    single points tested the same way; records with no points give no piece.

    ``closed`` (T,) bool, optional, marks triangles of closed solids whose
    corners run counter-clockwise seen from outside: those facing away from the
    viewer (clockwise in view xy) are dropped, since anything behind them is
    behind a front face of the same solid too (lines inside solids excepted).
    The caller must flip the orientation itself when the view mirrors.

    The depth gap is compared with ``tol`` times the facet's slope factor
    (1 + |grad z|^2)^(1/2), i.e. measured along the facet normal, so that a facet
    seen nearly edge-on does not hide the surface's own lines next to it; the
    factor is capped at ``_SLOPE_CAP`` so that lines just behind a rim stay
    hidden, except on records marked in ``contour`` (M,) bool: silhouette curves,
    which lie where their surface is seen exactly edge-on.

    Lines on surfaces that know their side (``facing.split_at_contour``) do better:
    ``facing`` (M,) gives per record +1 (the side the viewer sees), -1 (the far
    side) or 0 (unknown), in the sense of the triangles' winding in view xy.  A
    facet of the other side hides such a line by the plain gap (the near sheet over
    a line just past a rim); a facet of the line's own side and own object
    (``line_obj`` (M,) against ``tri_obj`` (T,), when given) only by the gap along
    its normal, even when steep (the slope factor is capped at ``_OWN_CAP`` only);
    with ``tri_dev`` (T,), how far each facet strays
    from its true surface, the tolerance for these lines becomes what the line and
    the facet may stray (``_FIT_FACTOR`` times the line's bulge and the facet's
    deviation, plus ``_FIT_FLOOR`` of ``tol``) instead of a share of the scene.
    Where two records of opposite sides meet (an isocurve crossing a contour), the
    piece going away from the viewer is hidden from the contour point on up to
    where the occluders begin to hide it, if that is within ``FOLD_REACH``
    facets: facets stop short of the true outline.  ``behind`` (M,) bool marks
    records hidden outright (the far side of a closed surface).  An ``edge_on``
    record (M,) bool, a curve lying along its own contour (a silhouette, an isocurve
    seen edge-on), is not hidden by curved facets (``tri_dev`` above rounding) of its
    own object in front of it by less than ``_CONTOUR_REACH`` times their size: its
    chords cut inside the outline, under the facets rising there.

    "Own" means more with surface parameters: ``line_uv`` (N, 2) per point (NaN off
    surfaces) and, per triangle, ``tri_uv`` (T, 4) its parameter cell, ``tri_free``
    (T, 2) whether the cell meets a pole (any u / v there) and ``tri_period`` (T, 2)
    the period of a closed direction (0 open).  Then a facet of the line's own object
    counts as its own only if its cell touches the line's parameters: another sheet of
    the same surface (the outer wall of a cup over its inner wall) hides the line as
    any other object would.  A line along its contour, whose chords the facets beside
    it rise over, has those of a few rows round as its own, and with ``line_normal``
    (N, 3, the surface's view-space normals wound as the triangles are; NaN off
    surfaces) only those facing the way its surface does there.
    """
    pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    off = np.asarray(offsets, dtype=np.int64).reshape(-1)
    tri = np.ascontiguousarray(tris, dtype=np.float64).reshape(-1, 3, 3)
    if len(off) == 0 or off[0] != 0 or off[-1] != len(pts) or np.any(np.diff(off) < 0):
        raise ValueError("offsets must start at 0, not decrease, and end at len(points)")
    seg_start, seg_rec, seg_local, real = _segments(pts, off)
    seg_owner = _owner_per_segment(edge_owner, real)
    if tol is None:
        tol = default_tolerance(pts, tri)
    tol = float(tol)
    allxy = np.concatenate([pts[:, :2], tri[..., :2].reshape(-1, 2)])
    allxy = allxy[np.all(np.isfinite(allxy), axis=1)]
    scale = float(np.abs(allxy).max()) if len(allxy) else 1.0
    scale = max(scale, 1e-300)
    eps_xy = _REL_EPS * scale
    zs = np.concatenate([pts[:, 2], tri[..., 2].reshape(-1)])
    eps_z = _REL_EPS * max(float(np.abs(zs[np.isfinite(zs)]).max(initial=0.0)), scale)
    empty_i = np.zeros(0, dtype=np.int64)
    ms, ma, mb = empty_i, np.zeros(0), np.zeros(0)
    if len(tri) and len(seg_start):
        tr = _prepare_tris(tri, eps_xy, closed)
        if len(tr.ids):
            rules, fc, rec_obj = build_rules(
                pts, off, tri, tr.ids, seg_start, seg_rec, real, tol, scale, contour=contour,
                facing=facing, line_obj=line_obj, tri_obj=tri_obj, tri_dev=tri_dev,
                edge_on=edge_on, line_uv=line_uv, tri_uv=tri_uv, tri_free=tri_free,
                tri_period=tri_period, line_normal=line_normal)
            s, a, b = _hidden_intervals(pts, seg_start, real, seg_owner, tr, rules, eps_xy,
                                        eps_z)
            seglen = np.hypot(*(pts[seg_start + real, :2] - pts[seg_start, :2]).T)
            eps_t = np.minimum(_PARAM_EPS * scale / np.maximum(seglen, 1e-300), 1e-3)
            eps_t = np.where(real, eps_t, 0.0)
            ms, ma, mb = _merge(s, a, b, eps_t)
            if behind is not None:
                bh = np.asarray(behind, dtype=bool).reshape(-1)
                if bh.shape != (len(off) - 1,):
                    raise ValueError(f"behind must be ({len(off) - 1},) bool, got {bh.shape}")
                whole = np.flatnonzero(bh[seg_rec] & real)
                ms, ma, mb = _merge(np.concatenate([ms, whole]),
                                    np.concatenate([ma, np.zeros(len(whole))]),
                                    np.concatenate([mb, np.ones(len(whole))]), eps_t)
            if fc is not None:
                fs, fa, fb = fold_fill(pts, off, seg_start, seg_rec, real, fc, ms, ma, mb,
                                       FOLD_REACH * facet_size(longest_edges(tri)),
                                       rec_obj)
                if len(fs):
                    ms, ma, mb = _merge(np.concatenate([ms, fs]), np.concatenate([ma, fa]),
                                        np.concatenate([mb, fb]), eps_t)
            # a point (degenerate segment) counts as covered when any interval exists
            ms_pt = ~real[ms]
            mb = np.where(ms_pt, 1.0, mb)
            ma = np.where(ms_pt, 0.0, ma)
    return _split(pts, off, seg_start, seg_rec, seg_local, real, ms, ma, mb)


def apply_to_set(ps: PolylineSet, vis: Visibility) -> PolylineSet:
    """The pieces of ``vis`` as a PolylineSet carrying the object index and flags of
    the records they came from; haloing's trim flags stay only on ends that were
    the record's own ends (cuts made by visibility are not halo trims)."""
    flags = ps.flags[vis.record].copy()
    flags = np.where(vis.first, flags, flags & ~FLAG_DTYPE(FLAG_TRIM_START)).astype(FLAG_DTYPE)
    flags = np.where(vis.last, flags, flags & ~FLAG_DTYPE(FLAG_TRIM_END)).astype(FLAG_DTYPE)
    out = PolylineSet(vis.points, vis.offsets, ps.obj[vis.record], flags)
    # the pieces of a record tile it in order: each starts where the ones before it end
    from .polylines import arc_lengths_2d
    arc = arc_lengths_2d(out)
    plen = arc[np.maximum(out.offsets[1:] - 1, 0)] if out.n_points else np.zeros(out.n_records)
    csum = np.cumsum(plen) - plen
    first_of_rec = np.zeros(out.n_records, dtype=bool)
    if out.n_records:
        first_of_rec[0] = True
        first_of_rec[1:] = vis.record[1:] != vis.record[:-1]
    run_base = csum[np.maximum.accumulate(np.where(first_of_rec, np.arange(out.n_records), 0))]
    out = out.with_phase(ps.phases()[vis.record] + (csum - run_base))
    if ps.ends is not None:
        # a piece keeping one of its record's ends keeps that end's offset
        e = ps.ends[vis.record]
        out = out.with_ends(np.stack([np.where(vis.first, e[:, 0], 0.0),
                                      np.where(vis.last, e[:, 1], 0.0)], axis=1))
    return out


def classify_set(ps: PolylineSet, tris: np.ndarray, *, closed: np.ndarray | None = None,
                 tol: float | None = None, contour: np.ndarray | None = None
                 ) -> tuple[PolylineSet, np.ndarray]:
    """Stage 4 on a PolylineSet in view space: every line and point record is split by
    visibility against ``tris``; fills and no-process records pass through.  Record
    order is kept (pieces replace their record in place).  Mesh edges are matched
    to the triangles they bound by coordinates (``mesh_edge_owner``); ``contour``
    (per record of ``ps``) marks silhouette records.  Returns the new set and a
    per-record hidden mask."""
    work = (ps.flags & (FLAG_FILL | FLAG_NOPROCESS)) == 0
    idx = np.flatnonzero(work)
    if len(idx) == 0 or len(tris) == 0:
        return ps, np.zeros(ps.n_records, dtype=bool)
    sub = ps.take(idx)
    owner = mesh_edge_owner(sub.points, sub.offsets, tris)
    cmask = None if contour is None else np.asarray(contour, dtype=bool)[idx]
    vis = classify_visibility(sub.points, sub.offsets, tris, edge_owner=owner, tol=tol,
                              closed=closed, contour=cmask)
    pieces = apply_to_set(sub, vis)
    rest = np.flatnonzero(~work)
    both = concat([pieces, ps.take(rest)])
    # place pieces where their records were: sort by original record, stable
    key = np.concatenate([idx[vis.record], rest])
    order = np.argsort(key, kind="stable")
    hidden = np.concatenate([vis.hidden, np.zeros(len(rest), dtype=bool)])[order]
    return both.take(order), hidden
