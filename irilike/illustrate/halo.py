"""Algorithm 3: haloed lines.

Every valid crossing in the projection (interior of both segments, depths
apart by more than ``same_z``) cuts the far polyline and trims it by delta
(or delta / sin(theta), clamped) on both sides, measured along the far
polyline in the projection.  Trims run across segment boundaries, overlapping
trims merge, and a polyline trimmed everywhere disappears.  New ends are
flagged (FLAG_TRIM_START / FLAG_TRIM_END) for widening or darkening.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .intersect import find_crossings
from .polylines import FLAG_DTYPE, FLAG_TRIM_END, FLAG_TRIM_START, PolylineSet, arc_lengths_2d, concat

_T_EPS = 1e-9      # a crossing this close to a segment end is at a vertex
_MIN_PIECE = 1e-9  # pieces shorter than this (projected) are dropped
_JOIN_EPS = 1e-7   # a far line's end this close (in 3D, relative to the scene) to the near line meets it
# segments either side of the near one searched for that end (of its object: a polygonal
# solid's edges are records of their own, neighbours in the segment order)
_JOIN_REACH = 8


@dataclass
class HaloStats:
    segments: int = 0
    crossings: int = 0
    valid: int = 0
    trimmed_polylines: int = 0
    vanished: int = 0
    extra: dict = field(default_factory=dict)


def trim_intervals(ps: PolylineSet, delta: float, angular: bool = True, same_z: float = 0.03,
                   max_factor: float = 4.0, obj_delta: np.ndarray | None = None,
                   stats: HaloStats | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The trims the crossings ask for: (record, lo, hi) in projected arc length."""
    starts = ps.segment_starts()
    recs = ps.segment_records()
    if stats is not None:
        stats.segments = len(starts)
    empty = (np.zeros(0, np.int64), np.zeros(0), np.zeros(0))
    if len(starts) < 2:
        return empty
    a = ps.points[starts]
    b = ps.points[starts + 1]
    chained = np.zeros(len(starts), dtype=bool)
    chained[:-1] = recs[1:] == recs[:-1]
    i, j, ti, tj = find_crossings(a[:, :2], b[:, :2], chained=chained)
    if stats is not None:
        stats.crossings = len(i)
    inside = (ti > _T_EPS) & (ti < 1 - _T_EPS) & (tj > _T_EPS) & (tj < 1 - _T_EPS)
    zi = a[i, 2] + ti * (b[i, 2] - a[i, 2])
    zj = a[j, 2] + tj * (b[j, 2] - a[j, 2])
    valid = inside & (np.abs(zi - zj) > same_z)
    i, j, ti, tj, zi, zj = i[valid], j[valid], ti[valid], tj[valid], zi[valid], zj[valid]
    if stats is not None:
        stats.valid = len(i)
    if len(i) == 0:
        return empty
    far_i = zi < zj  # larger z is nearer the viewer
    far = np.where(far_i, i, j)
    near = np.where(far_i, j, i)
    tf = np.where(far_i, ti, tj)
    far_rec = recs[far]
    d = np.full(len(far), float(delta))
    if obj_delta is not None:
        od = obj_delta[ps.obj[far_rec]]
        d = np.where(np.isnan(od), d, od)
    if angular:
        df = b[far, :2] - a[far, :2]
        dn = b[near, :2] - a[near, :2]
        cr = np.abs(df[:, 0] * dn[:, 1] - df[:, 1] * dn[:, 0])
        ln = np.hypot(df[:, 0], df[:, 1]) * np.hypot(dn[:, 0], dn[:, 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            sin = np.where(ln > 0, cr / ln, 1.0)
        d = np.minimum(d / np.maximum(sin, 1e-12), max_factor * d)
    arc = arc_lengths_2d(ps)
    s0 = arc[starts[far]]
    s = s0 + tf * (arc[starts[far] + 1] - s0)
    keep = (d > 0) & ~_at_junction(ps, starts, recs, far, near, s, d, arc)
    z_near = np.maximum(zi, zj)
    lo, hi = _behind_only(ps, arc, far_rec[keep], s[keep], (s - d)[keep], (s + d)[keep],
                          z_near[keep] - same_z)
    return far_rec[keep], lo, hi


def _behind_only(ps: PolylineSet, arc: np.ndarray, rec: np.ndarray, s: np.ndarray,
                 lo: np.ndarray, hi: np.ndarray, z_front: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Trims clipped to the stretch of the far line around the crossing that stays behind
    the near line's depth there: a far line that comes forward to it (a meridian seen
    down the axis of a surface of revolution runs out along the bottom and back along
    the shoulder above it, the turn between them of no length in the projection) keeps
    the part in front; the trim stops at its first point there either way."""
    if len(rec) == 0:
        return lo, hi
    counts = ps.counts()
    total = arc[np.maximum(ps.offsets[1:] - 1, 0)]
    # one increasing key over all records' points: arc plus the lengths of those before
    shift = np.concatenate([[0.0], np.cumsum(total + 1.0)[:-1]])
    key = arc + np.repeat(shift, counts)
    i0 = np.searchsorted(key, lo + shift[rec], side="left")
    i1 = np.searchsorted(key, hi + shift[rec], side="right")
    i0 = np.maximum(i0, ps.offsets[:-1][rec])
    i1 = np.minimum(i1, ps.offsets[1:][rec])
    n = np.maximum(i1 - i0, 0)
    if n.sum() == 0:
        return lo, hi
    k = np.repeat(np.arange(len(rec)), n)
    pt = np.repeat(i0 - np.cumsum(n) + n, n) + np.arange(int(n.sum()))
    front = ps.points[pt, 2] >= z_front[k]
    a = arc[pt]
    before = front & (a < s[k])
    after = front & (a > s[k])
    new_lo = lo.copy()
    new_hi = hi.copy()
    np.maximum.at(new_lo, k[before], a[before])
    np.minimum.at(new_hi, k[after], a[after])
    return new_lo, new_hi


def _at_junction(ps: PolylineSet, starts: np.ndarray, recs: np.ndarray, far: np.ndarray,
                 near: np.ndarray, s: np.ndarray, d: np.ndarray, arc: np.ndarray) -> np.ndarray:
    """Per crossing: the far line ends on the near line within its trim of the crossing.
    Such lines meet (an outline drawn over the facets ending on a rim it runs nearly
    along); the near one passes over the far one only in the projection, just by the
    junction, and a trim there (long at a shallow angle) would cut the far line off
    the junction instead of haloing a crossing."""
    rec = recs[far]
    first, last = ps.offsets[:-1][rec], ps.offsets[1:][rec] - 1
    to_start = s - arc[first]
    to_end = arc[last] - s
    pts = ps.points
    scale = float(np.abs(pts).max()) if len(pts) else 1.0
    tol = _JOIN_EPS * max(scale, 1e-300)
    out = np.zeros(len(far), dtype=bool)
    for end_pt, dist in ((first, to_start), (last, to_end)):
        cand = np.flatnonzero(dist <= d)
        if len(cand) == 0:
            continue
        e = pts[end_pt[cand]]
        best = np.full(len(cand), np.inf)
        for k in range(-_JOIN_REACH, _JOIN_REACH + 1):
            seg = near[cand] + k
            ok = (seg >= 0) & (seg < len(starts))
            seg = np.clip(seg, 0, len(starts) - 1)
            ok &= ps.obj[recs[seg]] == ps.obj[recs[near[cand]]]
            a, b = pts[starts[seg]], pts[starts[seg] + 1]
            ab = b - a
            t = np.clip(np.einsum("ij,ij->i", e - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300),
                        0.0, 1.0)
            dist3 = np.linalg.norm(a + t[:, None] * ab - e, axis=1)
            best = np.where(ok, np.minimum(best, dist3), best)
        out[cand] |= best <= tol
    return out


def _merge(rec: np.ndarray, lo: np.ndarray, hi: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Union of intervals per record: sorted, overlapping ones merged."""
    if len(rec) == 0:
        return rec, lo, hi
    order = np.lexsort((lo, rec))
    rec, lo, hi = rec[order], lo[order], hi[order]
    # running maximum of hi within each record: offset records apart so one
    # accumulate serves them all
    span = float(np.max(hi) - np.min(lo)) + 1.0
    base = (rec - rec[0]).astype(np.float64) * span
    run_hi = np.maximum.accumulate(hi - np.min(lo) + base) - base + np.min(lo)
    new = np.ones(len(rec), dtype=bool)
    new[1:] = (rec[1:] != rec[:-1]) | (lo[1:] > run_hi[:-1])
    first = np.flatnonzero(new)
    last = np.append(first[1:], len(rec)) - 1
    return rec[first], lo[first], run_hi[last]


def apply_trims(ps: PolylineSet, rec: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                stats: HaloStats | None = None) -> PolylineSet:
    """Cut the records by the (record, lo, hi) intervals; untouched records pass as they are."""
    if len(rec) == 0:
        return ps
    arc = arc_lengths_2d(ps)
    counts = ps.counts()
    last_pt = ps.offsets[1:] - 1
    total = arc[last_pt]
    pts = ps.points
    closed = (counts >= 3) & np.all(pts[ps.offsets[:-1]] == pts[last_pt], axis=1)
    # closed records: fold trims that run past either end onto the other end
    L = total[rec]
    c = closed[rec]
    wrap_lo = c & (lo < 0)
    wrap_hi = c & (hi > L)
    rec = np.concatenate([rec, rec[wrap_lo], rec[wrap_hi]])
    lo2 = np.concatenate([lo, (lo + L)[wrap_lo], np.zeros(int(wrap_hi.sum()))])
    hi2 = np.concatenate([hi, L[wrap_lo], (hi - L)[wrap_hi]])
    L = total[rec]
    lo2 = np.clip(lo2, 0.0, L)
    hi2 = np.clip(hi2, 0.0, L)
    rec, lo, hi = _merge(rec, lo2, hi2)
    cut = np.unique(rec)
    # pieces: the gaps between a record's merged trims
    first = np.ones(len(rec), dtype=bool)
    first[1:] = rec[1:] != rec[:-1]
    last = np.append(first[1:], True)
    is_closed = closed[rec]
    Lr = total[rec]
    # piece after each trim: from its hi to the next trim's lo (or the record's end)
    nxt_lo = np.append(lo[1:], 0.0)
    first_lo = lo[np.maximum.accumulate(np.where(first, np.arange(len(rec)), 0))]
    p_rec = rec.copy()
    p_lo = hi.copy()
    p_hi = np.where(last, np.where(is_closed, first_lo + Lr, Lr), nxt_lo)
    p_fs = np.ones(len(rec), dtype=bool)                 # starts at a trim
    p_fe = np.where(last, is_closed, True)               # ends at a trim
    # open records also keep the part before their first trim
    lead = first & ~is_closed
    p_rec = np.concatenate([p_rec, rec[lead]])
    p_lo = np.concatenate([p_lo, np.zeros(int(lead.sum()))])
    p_hi = np.concatenate([p_hi, lo[lead]])
    p_fs = np.concatenate([p_fs, np.zeros(int(lead.sum()), dtype=bool)])
    p_fe = np.concatenate([p_fe, np.ones(int(lead.sum()), dtype=bool)])
    # a trimmed end that is the record's own end is not a new end
    p_fe &= ~((~closed[p_rec]) & (p_hi >= total[p_rec]))
    p_fs &= ~((~closed[p_rec]) & (p_lo <= 0))
    good = (p_hi - p_lo) > _MIN_PIECE
    p_rec, p_lo, p_hi, p_fs, p_fe = p_rec[good], p_lo[good], p_hi[good], p_fs[good], p_fe[good]
    pieces = _extract(ps, arc, total, closed, p_rec, p_lo, p_hi)
    pf = ((ps.flags[p_rec] & FLAG_DTYPE(~(FLAG_TRIM_START | FLAG_TRIM_END) & 0xFFFF))
          | np.where(p_fs, FLAG_TRIM_START, 0).astype(FLAG_DTYPE)
          | np.where(p_fe, FLAG_TRIM_END, 0).astype(FLAG_DTYPE))
    pieces = pieces.with_flags(pf.astype(FLAG_DTYPE)).with_phase(ps.phases()[p_rec] + p_lo)
    keep = np.ones(ps.n_records, dtype=bool)
    keep[cut] = False
    if stats is not None:
        stats.trimmed_polylines = len(cut)
        stats.vanished = int(len(cut) - len(np.unique(p_rec)))
    # put pieces where their record was, so drawing order is kept
    untouched = np.flatnonzero(keep)
    out = concat([ps.take(untouched), pieces])
    key = np.concatenate([untouched, p_rec]).astype(np.float64)
    key[len(untouched):] += (p_lo / (total[p_rec] * 2 + 1.0)) * 0.5
    return out.take(np.argsort(key, kind="stable"))


def _extract(ps: PolylineSet, arc: np.ndarray, total: np.ndarray, closed: np.ndarray,
             rec: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> PolylineSet:
    """Sub-polylines [lo, hi] of records (hi may pass the end of a closed record)."""
    if len(rec) == 0:
        return PolylineSet.empty()
    # work on a copy of each involved record, doubled when closed so a piece can wrap
    ur, inv = np.unique(rec, return_inverse=True)
    cnt = ps.counts()[ur]
    dbl = closed[ur]
    wc = np.where(dbl, 2 * cnt - 1, cnt)
    woff = np.concatenate([[0], np.cumsum(wc)]).astype(np.int64)
    wr = np.repeat(np.arange(len(ur)), wc)
    local = np.arange(woff[-1]) - woff[:-1][wr]
    c_r = cnt[wr]
    src_local = np.where(local < c_r, local, local - c_r + 1)
    src = ps.offsets[:-1][ur][wr] + src_local
    wpts = ps.points[src] if ps.uv is None else np.concatenate([ps.points[src], ps.uv[src]], axis=1)
    warc = arc[src] + np.where(local < c_r, 0.0, total[ur][wr])
    # global monotone arc: records laid end to end with a gap
    base = np.concatenate([[0.0], np.cumsum(total[ur] * 2 + 1.0)])[:-1]
    g = warc + base[wr]
    u = lo + base[inv]
    v = hi + base[inv]
    w0 = woff[:-1][inv]
    w1 = woff[1:][inv] - 1
    iu = np.clip(np.searchsorted(g, u, side="right") - 1, w0, w1 - 1)
    iv = np.clip(np.searchsorted(g, v, side="left"), iu + 1, w1)
    n_in = iv - iu - 1                                 # vertices strictly inside
    npts = n_in + 2
    off = np.concatenate([[0], np.cumsum(npts)]).astype(np.int64)
    out = np.empty((off[-1], wpts.shape[1]))

    def interp(k: np.ndarray, x: np.ndarray) -> np.ndarray:
        s0, s1 = g[k], g[k + 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(s1 > s0, (x - s0) / (s1 - s0), 0.0)
        t = np.clip(t, 0.0, 1.0)[:, None]
        return wpts[k] * (1 - t) + wpts[k + 1] * t

    out[off[:-1]] = interp(iu, u)
    out[off[1:] - 1] = interp(iv - 1, v)
    pr = np.repeat(np.arange(len(rec)), n_in)
    loc = np.arange(int(n_in.sum())) - np.repeat(np.cumsum(n_in) - n_in, n_in)
    out[off[:-1][pr] + 1 + loc] = wpts[iu[pr] + 1 + loc]
    uv = out[:, 3:] if ps.uv is not None else None
    return PolylineSet(np.ascontiguousarray(out[:, :3]), off, ps.obj[rec], ps.flags[rec], uv=uv)


def halo(ps: PolylineSet, delta: float, angular: bool = True, same_z: float = 0.03,
         max_factor: float = 4.0, obj_delta: np.ndarray | None = None,
         stats: HaloStats | None = None) -> PolylineSet:
    """Algorithm 3 on a set: trim far polylines at valid crossings."""
    rec, lo, hi = trim_intervals(ps, delta, angular, same_z, max_factor, obj_delta, stats)
    return apply_trims(ps, rec, lo, hi, stats)
