"""Algorithm 2: split segments to pieces no longer than tau; Z sort of pieces and points.

Splitting keeps each polyline one record (with more points).  Sorting breaks
the lines into their pieces, orders pieces and points by the z of their
middles, farthest (smallest z) first, and joins consecutive pieces that follow
each other along the same polyline back into one record, so the writer can
still emit paths.
"""
from __future__ import annotations

import numpy as np

from ..lang.errors import IritError
from .polylines import FLAG_DTYPE, FLAG_FILL, FLAG_POINT, FLAG_TRIM_END, FLAG_TRIM_START, PolylineSet, arc_lengths_2d

# How far (projected arc length, view units: the page is 2 wide) a sorted piece keeps
# the mark of the trimmed end it belongs to: -w ramps longer than this are cut here.
TRIM_CARRY = 0.2


# pieces -l may split a drawing into (the heaviest figures make about 135 000); checked
# before anything is allocated: a tiny tau would otherwise fill memory and the disk
MAX_SPLIT_PIECES = 4_000_000


def split_long(ps: PolylineSet, tau: float) -> PolylineSet:
    """Every segment longer than tau becomes ceil(len / tau) equal pieces."""
    if ps.n_points == 0 or tau <= 0:
        return ps
    starts = ps.segment_starts()
    if len(starts) == 0:
        return ps
    seg = ps.points[starts + 1] - ps.points[starts]
    ln = np.sqrt(np.einsum("ij,ij->i", seg, seg))
    want = float(np.sum(np.maximum(1.0, np.ceil(ln / tau - 1e-9))))
    if want > MAX_SPLIT_PIECES:
        raise IritError(f"illustrt -l {tau:g} would split the drawing into {want:.3g} pieces, more "
                        f"than the limit of {MAX_SPLIT_PIECES:.3g}: use a larger -l (the lines "
                        f"here are {float(ln.sum()):.3g} long in all)")
    n = np.maximum(1, np.ceil(ln / tau - 1e-9)).astype(np.int64)
    if np.all(n == 1):
        return ps
    e = np.ones(ps.n_points, dtype=np.int64)
    e[starts] = n
    src = np.repeat(np.arange(ps.n_points), e)
    k = np.arange(int(e.sum())) - np.repeat(np.cumsum(e) - e, e)
    frac = (k / e[src])[:, None]
    nxt = np.minimum(src + 1, ps.n_points - 1)
    pts = ps.points[src] + frac * (ps.points[nxt] - ps.points[src])
    cum = np.concatenate([[0], np.cumsum(e)]).astype(np.int64)
    return PolylineSet(pts, cum[ps.offsets], ps.obj, ps.flags, ps.ends, ps.phase)


def sort_by_depth(ps: PolylineSet) -> PolylineSet:
    """Pieces and points ordered by middle z, farthest first; fills keep their place first."""
    starts = ps.segment_starts()
    srec = ps.segment_records()
    # every piece keeps its record's trim flags; the arc length from a run of pieces
    # to its record's ends goes into the new records' end offsets (see polylines)
    sflags = ps.flags[srec]
    zseg = 0.5 * (ps.points[starts, 2] + ps.points[starts + 1, 2])
    prec = np.flatnonzero(ps.flags & FLAG_POINT)
    zpt = ps.points[ps.offsets[:-1][prec], 2] if len(prec) else np.zeros(0)
    frec = np.flatnonzero(ps.flags & FLAG_FILL)
    ns = len(starts)
    z = np.concatenate([zseg, zpt])
    order = np.argsort(z, kind="stable")
    is_seg = order < ns
    # consecutive pieces along the same record join into one record
    o_seg = np.where(is_seg, order, 0)
    rec_of = np.where(is_seg, srec[o_seg] if ns else 0, -1)
    cont = np.zeros(len(order), dtype=bool)
    if len(order) > 1:
        cont[1:] = (is_seg[1:] & is_seg[:-1] & (rec_of[1:] == rec_of[:-1])
                    & (o_seg[1:] == o_seg[:-1] + 1))
    run = np.cumsum(~cont) - 1
    n_runs = int(run[-1]) + 1 if len(run) else 0
    run_first = np.flatnonzero(~cont)
    run_last = np.append(run_first[1:], len(order)) - 1
    run_is_seg = is_seg[run_first]
    run_len = run_last - run_first + 1
    npts = np.where(run_is_seg, run_len + 1, 1)
    off = np.concatenate([[0], np.cumsum(npts)]).astype(np.int64)
    pts = np.empty((off[-1], 3))
    # segment runs: start point of every piece, then the end point of the last one
    seg_items = np.flatnonzero(is_seg)
    pos = off[run[seg_items]] + (seg_items - run_first[run[seg_items]])
    pts[pos] = ps.points[starts[order[seg_items]]]
    sr = np.flatnonzero(run_is_seg)
    pts[off[sr] + run_len[sr]] = ps.points[starts[order[run_last[sr]]] + 1]
    # point runs (one point each)
    pr = np.flatnonzero(~run_is_seg)
    pts[off[pr]] = ps.points[ps.offsets[:-1][prec[order[run_first[pr]] - ns]]]
    obj = np.empty(n_runs, dtype=np.int32)
    flags = np.empty(n_runs, dtype=FLAG_DTYPE)
    so = order[run_first[sr]]
    obj[sr] = ps.obj[srec[so]]
    flags[sr] = sflags[so]
    po = prec[order[run_first[pr]] - ns]
    obj[pr] = ps.obj[po]
    flags[pr] = ps.flags[po]
    phase = None
    if ps.phase is not None or np.any(run_len[sr] < ps.counts()[srec[so]] - 1):
        # a run that starts inside its record carries on the record's dash pattern
        arc = arc_lengths_2d(ps)
        phase = np.zeros(n_runs)
        phase[sr] = ps.phases()[srec[so]] + arc[starts[so]]
        phase[pr] = ps.phases()[po]
        phase = np.round(phase, 7)
    ends = None
    trimmed = (sflags & (FLAG_TRIM_START | FLAG_TRIM_END)) != 0
    if np.any(trimmed) or ps.ends is not None:
        arc = arc_lengths_2d(ps)
        e = ps.end_offsets()
        total = arc[ps.offsets[1:] - 1]
        so_last = order[run_last[sr]]
        r = srec[so]
        ends = np.zeros((n_runs, 2))
        ends[sr, 0] = e[r, 0] + arc[starts[so]]
        ends[sr, 1] = e[r, 1] + total[r] - arc[starts[so_last] + 1]
        ends[pr] = e[po]
        # round as the drawing's points are (pipeline.OUTPUT_DECIMALS): the pipe then
        # carries the same numbers as the one-process path
        ends = np.round(ends, 7)
        # a run farther than TRIM_CARRY from a trimmed end drops that end's flag: no
        # usable -w ramp reaches it, and every flagged record costs attributes in the
        # data file illustrt writes
        far_s = (ends[:, 0] > TRIM_CARRY) & ((flags & FLAG_TRIM_START) != 0)
        far_e = (ends[:, 1] > TRIM_CARRY) & ((flags & FLAG_TRIM_END) != 0)
        flags = np.where(far_s, flags & ~FLAG_DTYPE(FLAG_TRIM_START), flags).astype(FLAG_DTYPE)
        flags = np.where(far_e, flags & ~FLAG_DTYPE(FLAG_TRIM_END), flags).astype(FLAG_DTYPE)
    out = PolylineSet(pts, off, obj, flags, ends if ends is not None and np.any(ends) else None,
                      phase if phase is not None and np.any(phase) else None)
    if len(frec):
        from .polylines import concat
        out = concat([ps.take(frec), out])
    return out
