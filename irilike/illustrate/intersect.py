"""All crossings of 2D segments with a uniform grid, in numpy.

The grid's cell is near the typical segment length, so a segment touches a few
cells and a cell holds a few segments: candidate pairs are the pairs sharing a
cell, tested exactly, and each crossing is reported once, by the one cell that
holds its point (clamped to the cells both segments cover, so rounding cannot
lose or double it).  Cost is about (n + k) log n for n segments and k crossings
on inputs of even density.
"""
from __future__ import annotations

import numpy as np

_PAIR_CHUNK = 1 << 17  # candidate pairs tested per batch: their temporaries stay in cache


def _cross(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray) -> np.ndarray:
    return ax * by - ay * bx


def choose_cell(a: np.ndarray, b: np.ndarray) -> float:
    """Cell size: four median segment extents (measured: the x sweep inside a cell prunes
    well, and larger cells meet a pair in fewer cells; 1.4-1.5x faster than one extent on
    the teapot's isocurves and on random segments), raised so the grid stays near n cells."""
    ext = np.maximum(np.abs(b[:, 0] - a[:, 0]), np.abs(b[:, 1] - a[:, 1]))
    med = float(np.median(ext)) if len(ext) else 1.0
    lo = np.minimum(a, b).min(axis=0)
    hi = np.maximum(a, b).max(axis=0)
    span = np.maximum(hi - lo, 1e-12)
    floor = float(np.sqrt(span[0] * span[1] / max(len(a), 1)))
    h = max(4.0 * med, 0.5 * floor, float(span.max()) / 4096.0, 1e-12)
    return h


def find_crossings(a: np.ndarray, b: np.ndarray, cell: float | None = None,
                   chained: np.ndarray | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Every pair of segments a[i]b[i], a[j]b[j] (i < j) that cross in the plane.

    Returns (i, j, ti, tj): the crossing is a[i] + ti (b[i] - a[i]) = a[j] + tj (b[j] - a[j]),
    with 0 <= ti, tj <= 1.  Parallel (and collinear) pairs are not reported.
    ``chained[i]`` true means segment i + 1 continues segment i along a polyline:
    that pair (which only touches at the shared vertex) is skipped unseen.
    """
    a = np.ascontiguousarray(a[:, :2], dtype=np.float64)
    b = np.ascontiguousarray(b[:, :2], dtype=np.float64)
    n = len(a)
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros(0))
    if n < 2:
        return empty
    lo = np.minimum(a, b)
    hi = np.maximum(a, b)
    origin = lo.min(axis=0)
    h = cell if cell is not None else choose_cell(a, b)
    for _ in range(8):
        c0 = np.floor((lo - origin) / h).astype(np.int64)
        c1 = np.floor((hi - origin) / h).astype(np.int64)
        nx = c1[:, 0] - c0[:, 0] + 1
        ny = c1[:, 1] - c0[:, 1] + 1
        per = nx * ny
        total = int(per.sum())
        if total <= 16 * n + 1024:
            break
        h *= 2.0  # a few long segments would cover too many cells: coarsen
    gx = int(c1[:, 0].max()) + 1
    seg = np.repeat(np.arange(n, dtype=np.int64), per)
    local = np.arange(total, dtype=np.int64) - np.repeat(np.cumsum(per) - per, per)
    nxs = nx[seg]
    cx = c0[seg, 0] + local % nxs
    cy = c0[seg, 1] + local // nxs
    key = cy * gx + cx
    # within a cell only the parts of segments inside it can cross there: each entry's
    # x-interval clipped to its cell, entries sorted by (cell, clipped x start); an entry
    # then pairs only with the later entries of its cell that start before it ends (a
    # sweep in x per cell), which cuts the candidates of dense cells several times over
    cell_x0 = origin[0] + cx * h
    elo = np.maximum(lo[seg, 0], cell_x0) - cell_x0
    ehi = np.minimum(hi[seg, 0], cell_x0 + h) - cell_x0
    cell_y0 = origin[1] + cy * h
    eylo = np.maximum(lo[seg, 1], cell_y0) - cell_y0
    eyhi = np.minimum(hi[seg, 1], cell_y0 + h) - cell_y0
    # one monotone float per entry, cells 2h apart (an entry's clipped x lies in [0, h]):
    # sorting it sorts by (cell, x start), and one searchsorted finds, for every entry,
    # the end of its sweep, never past its own cell; the slack only adds candidates
    kb = (key - key.min()).astype(np.float64) * (2.0 * h)
    comp = kb + elo
    order = np.argsort(comp)
    key, seg, comp = key[order], seg[order], comp[order]
    kb, ehi = kb[order], ehi[order]
    # clipped y-intervals as float32 with the slack added: a cheap first test of a pair
    ylo32 = (eylo[order] - 1e-6 * h).astype(np.float32)
    yhi32 = (eyhi[order] + 1e-6 * h).astype(np.float32)
    slack = 1e-7 * h + 8.0 * np.finfo(np.float64).eps * float(kb[-1] + h)
    end = np.searchsorted(comp, kb + ehi + slack, side="right")
    cnt = np.maximum(end - np.arange(total) - 1, 0)
    if not np.any(cnt):
        return empty
    geo = (a[:, 0].copy(), a[:, 1].copy(), b[:, 0] - a[:, 0], b[:, 1] - a[:, 1])
    out_i: list[np.ndarray] = []
    out_j: list[np.ndarray] = []
    out_ti: list[np.ndarray] = []
    out_tj: list[np.ndarray] = []
    # batch entries so that one batch's candidate pairs stay bounded
    ent = np.flatnonzero(cnt)
    cum = np.cumsum(cnt[ent])
    cuts = np.searchsorted(cum, np.arange(_PAIR_CHUNK, int(cum[-1]), _PAIR_CHUNK), side="right")
    for e0, e1 in zip(np.concatenate([[0], cuts]).tolist(),
                      np.concatenate([cuts, [len(ent)]]).tolist()):   # one step per batch
        if e1 <= e0:
            continue
        res = _pairs_of_entries(ent[e0:e1], cnt[ent[e0:e1]], key, seg, geo, c0, c1, gx,
                                origin, h, chained, (ylo32, yhi32))
        if res is not None:
            for out, part in zip((out_i, out_j, out_ti, out_tj), res):
                out.append(part)
    if not out_i:
        return empty
    return (np.concatenate(out_i), np.concatenate(out_j), np.concatenate(out_ti),
            np.concatenate(out_tj))


def _pairs_of_entries(ent, cnt, key, seg, g, c0, c1, gx, origin, h, chained=None, yiv=None):
    """Test entry ent[k] against the cnt[k] entries after it (same cell) exactly."""
    p = np.repeat(ent, cnt)
    q = p + 1 + (np.arange(int(cnt.sum())) - np.repeat(np.cumsum(cnt) - cnt, cnt))
    if yiv is not None:
        ylo, yhi = yiv
        ok = (ylo[q] <= yhi[p]) & (ylo[p] <= yhi[q])
        p, q = p[ok], q[ok]
    return _test_pairs(p, q, key, seg, g, c0, c1, gx, origin, h, chained)


def _test_pairs(p, q, key, seg, g, c0, c1, gx, origin, h, chained=None):
    """Exact crossing test of the segments of entries p, q; each crossing kept by the one
    cell that holds its point."""
    s1, s2 = seg[p], seg[q]
    if chained is not None:
        lo = np.minimum(s1, s2)
        nb = (np.abs(s1 - s2) == 1) & chained[lo]
        if np.any(nb):
            keep = ~nb
            s1, s2, p = s1[keep], s2[keep], p[keep]
    ax, ay, rx, ry = g
    a1x, a1y, r1x, r1y = ax[s1], ay[s1], rx[s1], ry[s1]
    dx, dy = ax[s2] - a1x, ay[s2] - a1y
    r2x, r2y = rx[s2], ry[s2]
    den = r1x * r2y - r1y * r2x
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (dx * r2y - dy * r2x) / den
        u = (dx * r1y - dy * r1x) / den
    hit = (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)  # NaN/inf (parallel) fail these tests
    hit &= den != 0
    idx = np.flatnonzero(hit)
    if len(idx) == 0:
        return None
    s1, s2, t, u = s1[idx], s2[idx], t[idx], u[idx]
    # report each crossing from the one cell holding its point
    xx = a1x[idx] + t * r1x[idx]
    yy = a1y[idx] + t * r1y[idx]
    kx = np.clip(np.floor((xx - origin[0]) / h).astype(np.int64),
                 np.maximum(c0[s1, 0], c0[s2, 0]), np.minimum(c1[s1, 0], c1[s2, 0]))
    ky = np.clip(np.floor((yy - origin[1]) / h).astype(np.int64),
                 np.maximum(c0[s1, 1], c0[s2, 1]), np.minimum(c1[s1, 1], c1[s2, 1]))
    own = (ky * gx + kx) == key[p[idx]]
    s1, s2, t, u = s1[own], s2[own], t[own], u[own]
    swap = s1 > s2
    return (np.where(swap, s2, s1), np.where(swap, s1, s2), np.where(swap, u, t),
            np.where(swap, t, u))
