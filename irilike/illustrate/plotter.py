"""Pen-plotter SVG (irit2ps -L page): one layer per pen, paths joined and ordered.

A pen is a line width (in millimetres, the nearest of the ISO pen widths) and a
colour (each channel to a quarter): depth-cued widths and greys fall onto a few
pens.  The drawing becomes segments in micrometres on the page (points become
circles, rings and crosses, dashes become real dashes, the clip box cuts);
zero-length and duplicate segments go, then ``join_segments`` links the
segments that meet end to end into the longest paths (at a vertex where several
meet, each goes on with the straightest of the others) and ``order_paths``
orders each pen's paths to shorten the pen-up travel: mutually nearest free
path ends are linked in rounds (the greedy-edge heuristic, found with stripe
sorts), then 2-opt moves (a run of paths reversed) where they pay.  What a pen
cannot draw (white strokes such as the inside of tubes, fills, the background)
is left out and said.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..lang.errors import IritError
from .emit import assemble, text_cols, text_matrix
from .options import page_size
from .output import write_output
from .polylines import arc_lengths_2d
from .style import MODE_FILL, MODE_PATH, MODE_POINT, Styled

MM_PER_INCH = 25.4
#: pen widths (mm): the ISO 128 series of technical pens; a line gets the nearest (on a
#: log scale), so depth-cued widths fall onto a few pens
PEN_WIDTHS_MM = (0.13, 0.18, 0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0)
COLOR_LEVELS = 4         # colour channels in quarters: a few pens, not one per grey
QUANTUM_MM = 0.001       # coordinates written (and compared for joining) to a micrometre
MARGIN_MM = 10.0         # a drawing larger than its page is scaled to fit inside this margin
CIRCLE_SIDES = 24        # polygon of a point mark


@dataclass
class Pen:
    width_mm: float
    rgb: tuple[int, int, int]

    def label(self) -> str:
        r, g, b = self.rgb
        col = "black" if self.rgb == (0, 0, 0) else f"#{r:02x}{g:02x}{b:02x}"
        return f"{self.width_mm:.2f} mm {col}"


@dataclass
class PlotStats:
    pens: int = 0
    pieces: int = 0           # segments before cleaning
    zero_length: int = 0
    duplicates: int = 0
    paths: int = 0
    drawn_mm: float = 0.0
    travel_before_mm: float = 0.0
    travel_after_mm: float = 0.0
    scale: float = 1.0        # < 1 when the drawing was shrunk to fit its page
    left_out: list[str] = field(default_factory=list)


# ---------------------------------------------------------------------------------------
# joining

def join_segments(a: np.ndarray, b: np.ndarray, key: np.ndarray | None = None,
                  stats: PlotStats | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segments a[i] -> b[i] (integer coordinates, (n, 2) int64) joined into paths.

    Returns (points (P, 2) int64, offsets (k + 1,), path_key (k,)): path j runs over
    points[offsets[j]:offsets[j + 1]] and holds segments of one ``key`` (a pen) only.
    Zero-length segments and repeats of a segment (either direction) are dropped first.
    At a point where d segments meet, they are paired by angle, each with the one
    most nearly opposite, so a path goes straight on; an odd one out ends a path there.
    Closed loops come back to their first point.  All numpy: pairing by a sort of the
    segment ends, the chains by pointer jumping (log n passes).
    """
    a = np.asarray(a, dtype=np.int64).reshape(-1, 2)
    b = np.asarray(b, dtype=np.int64).reshape(-1, 2)
    n0 = len(a)
    key = np.zeros(n0, np.int64) if key is None else np.asarray(key, dtype=np.int64)
    st = stats if stats is not None else PlotStats()
    st.pieces += n0
    if n0 == 0:
        return np.zeros((0, 2), np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64)
    lo = np.minimum(a.min(axis=0), b.min(axis=0))
    # nodes: distinct (key, x, y), numbered
    _, nid = np.unique(np.concatenate([_node_key(a - lo, key), _node_key(b - lo, key)]),
                       return_inverse=True)
    nid = nid.reshape(-1)
    ka, kb = nid[:n0], nid[n0:]
    live = ka != kb
    st.zero_length += int(n0 - live.sum())
    a, b = np.compress(live, a, axis=0), np.compress(live, b, axis=0)
    key, ka, kb = key[live], ka[live], kb[live]
    # a segment and its repeats (either direction): the first one stays
    big = np.int64(len(nid))
    _, first = np.unique(np.minimum(ka, kb) * big + np.maximum(ka, kb), return_index=True)
    first.sort()
    st.duplicates += int(len(a) - len(first))
    a, b = np.take(a, first, axis=0), np.take(b, first, axis=0)
    key, ka, kb = key[first], ka[first], kb[first]
    n = len(a)
    if n == 0:
        return np.zeros((0, 2), np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64)
    # half-edge h = 2 s + e: segment s at its end e (0: a, 1: b)
    end_pt = np.empty((2 * n, 2), np.int64)
    end_pt[0::2] = a
    end_pt[1::2] = b
    node = np.empty(2 * n, np.int64)
    node[0::2] = ka
    node[1::2] = kb
    away = (np.take(end_pt, np.arange(2 * n) ^ 1, axis=0) - end_pt).astype(np.float64)
    ang = np.arctan2(away[:, 1], away[:, 0])              # direction leaving the node
    # by node, then by angle around it: one sort of node + a fraction below one
    order = np.argsort(node + (ang + np.pi) * (0.49 / np.pi))
    sn = node[order]
    start = np.flatnonzero(np.r_[True, sn[1:] != sn[:-1]])
    deg = np.diff(np.r_[start, len(sn)])
    gdeg = np.repeat(deg, deg)
    rank = np.arange(len(sn)) - np.repeat(start, deg)
    half = gdeg // 2
    partner = np.full(2 * n, -1, np.int64)
    m = rank < half
    i = np.flatnonzero(m)
    partner[order[i]] = order[i + half[i]]
    partner[order[i + half[i]]] = order[i]
    # entering a segment at h, leave at h ^ 1 and enter the next one at its partner
    succ = partner[np.arange(2 * n) ^ 1]
    tail, dist = _rank(succ)
    cyc = succ[tail] >= 0
    if np.any(cyc):
        # a closed loop has no end: cut it before its smallest half-edge (the mirror loop,
        # walked the other way, gets cut too; one of the two is dropped below)
        members = np.flatnonzero(cyc)
        mn = _cycle_min(succ, members)
        succ = succ.copy()
        succ[members[succ[members] == mn]] = -1
        tail, dist = _rank(succ)
    # each chain has a mirror (the same segments walked back): keep one of the two
    h = np.arange(2 * n)
    keep = tail < tail[h ^ 1]
    hk = h[keep]
    o = np.argsort(tail[keep] * np.int64(2 * n + 1) - dist[keep])
    hs = hk[o]
    ts = tail[hs]
    head = np.r_[True, ts[1:] != ts[:-1]]
    n_paths = int(head.sum())
    # points: the head's entering end, then the leaving end of every half-edge
    pos = np.arange(len(hs)) + np.cumsum(head)          # where each leaving end goes
    pts = np.empty((len(hs) + n_paths, 2), np.int64)
    pts[pos] = np.take(end_pt, hs ^ 1, axis=0)
    hpos = pos[head] - 1
    pts[hpos] = np.take(end_pt, hs[head], axis=0)
    offsets = np.r_[hpos, len(pts)].astype(np.int64)
    pkey = key[hs[head] >> 1]
    st.paths += n_paths
    return pts, offsets, pkey


def _node_key(p: np.ndarray, key: np.ndarray) -> np.ndarray:
    """One int64 per (key, x, y) with x, y >= 0 below 2^24 (16 m at a micrometre)."""
    if np.any(p >= (1 << 24)):
        raise IritError("plotter output: the drawing is too large to join (over 16 m across)")
    return (key << 48) | (p[:, 0] << 24) | p[:, 1]


def _rank(succ: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pointer jumping: for each element the last one of its chain (itself at an end, or
    an element of a cycle) and the number of steps there.  Only elements not yet at their
    chain's end take part in a pass, so short chains cost little."""
    n = len(succ)
    has = succ >= 0
    jump = np.where(has, succ, np.arange(n))
    dist = has.astype(np.int64)
    active = np.flatnonzero(has)
    active = active[has[jump[active]]]
    for _ in range(max(1, int(math.ceil(math.log2(max(n, 2))))) + 1):
        if len(active) == 0:
            break
        j = jump[active]
        dist[active] += dist[j]
        jump[active] = jump[j]
        active = active[has[jump[active]]]
    return jump, dist


def _cycle_min(succ: np.ndarray, members: np.ndarray) -> np.ndarray:
    """The smallest element of the cycle of each of ``members`` (elements on cycles of
    succ), by pointer jumping over the members only."""
    local = np.full(len(succ), -1, np.int64)
    local[members] = np.arange(len(members))
    jump = local[succ[members]]
    mn = members.copy()
    for _ in range(max(1, int(math.ceil(math.log2(max(len(members), 2))))) + 1):
        mn = np.minimum(mn, mn[jump])
        jump = jump[jump]
    return mn


# ---------------------------------------------------------------------------------------
# ordering

def travel(starts: np.ndarray, ends: np.ndarray) -> float:
    """Pen-up travel from each path's end to the next path's start, in their order."""
    if len(starts) < 2:
        return 0.0
    return float(np.sum(np.hypot(*(starts[1:] - ends[:-1]).T.astype(np.float64))))


def order_paths(starts: np.ndarray, ends: np.ndarray, home: tuple[float, float] = (0.0, 0.0),
                two_opt_rounds: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """An order of paths (start/end points (k, 2)) and which to draw reversed, to shorten
    the pen-up travel: greedy nearest-neighbour linking, then 2-opt rounds.

    The linking is the greedy edge heuristic done in rounds: every free path end finds
    its nearest free end of another run of linked paths, and the pairs that are each
    other's nearest are linked (a pair closing a loop is not); runs grow until one is
    left.  It is at least as short as a walk to the nearest path end (the tests compare),
    and each round is a few sorts over the free ends.  The pen starts at the free end
    nearest ``home``.
    """
    k = len(starts)
    if k == 0:
        return np.zeros(0, np.int64), np.zeros(0, bool)
    # points as complex numbers: gathers of them are fast, abs() is the distance
    s = _complex(starts)
    e = _complex(ends)
    ends2 = np.empty(2 * k, np.complex128)
    ends2[0::2] = s             # end 2 j: path j entered at its start; 2 j + 1: at its end
    ends2[1::2] = e
    link = _greedy_links(ends2)
    free = np.flatnonzero(link < 0)
    first = int(free[np.argmin(np.abs(ends2[free] - complex(home[0], home[1])))])
    # walk: enter a path at e, leave at e ^ 1, enter the next at link[e ^ 1] (one short
    # step per path along the one run: a plain loop beats log n numpy passes here)
    nxt = link[np.arange(2 * k) ^ 1].tolist()
    walk_l = [first]
    cur = first
    for _ in range(k - 1):
        cur = nxt[cur]
        walk_l.append(cur)
    walk = np.array(walk_l, np.int64)
    order = walk >> 1
    rev = (walk & 1).astype(bool)
    if k > 2 and two_opt_rounds > 0:
        order, rev = _two_opt(s, e, order, rev, two_opt_rounds)
    return order, rev


MAX_LINK_ROUNDS = 64


def _complex(p: np.ndarray) -> np.ndarray:
    p = np.asarray(p, np.float64).reshape(-1, 2)
    return p[:, 0] + 1j * p[:, 1]


def _greedy_links(p: np.ndarray) -> np.ndarray:
    """Links between path ends p (complex; ends 2 j and 2 j + 1 of path j) chaining all paths into
    one run: link[e] is the end e is joined to by a pen-up move, -1 at the run's two ends."""
    n2 = len(p)
    link = np.full(n2, -1, np.int64)
    # the runs of linked paths ("fragments"), each by its two free ends
    fa = np.arange(0, n2, 2)
    fb = fa + 1
    for _ in range(MAX_LINK_ROUNDS):
        nf = len(fa)
        if nf <= 1:
            break
        ports = np.empty(2 * nf, np.int64)       # fragment end u belongs to fragment u >> 1
        ports[0::2] = fa
        ports[1::2] = fb
        mate = _nearest_other(p[ports])
        u = np.arange(2 * nf)
        safe = np.maximum(mate, 0)
        mutual = (mate >= 0) & (mate[safe] == u) & (u < mate)
        if not np.any(mutual):
            break
        nl = np.full(2 * nf, -1, np.int64)
        mu = u[mutual]
        nl[mu] = mate[mu]
        nl[mate[mu]] = mu
        # no loops: a ring of fragments loses one link (walked both ways a ring is two
        # cycles of fragment ends; the one whose smallest end is even is cut there)
        succ = nl[u ^ 1]
        tail, _ = _rank(succ)
        cyc = succ[tail] >= 0
        if np.any(cyc):
            members = np.flatnonzero(cyc)
            mn = _cycle_min(succ, members)
            cut = members[(succ[members] == mn) & (mn % 2 == 0)] ^ 1   # link cut - nl[cut] goes
            other = nl[cut]
            nl[cut] = -1
            nl[other[other >= 0]] = -1
            succ = nl[u ^ 1]
            tail, _ = _rank(succ)
        has = nl >= 0
        link[ports[has]] = ports[nl[has]]
        # the new fragments: runs over fragment ends, one of each mirror pair, from its head
        keep = tail < tail[u ^ 1]
        head = np.flatnonzero((nl < 0) & keep)
        fa = ports[head]
        fb = ports[tail[head] ^ 1]
    if len(fa) > 1:
        # what the rounds left apart (rare): runs joined in the order of a Hilbert curve
        pf = p[fa]
        o = np.argsort(_hilbert_rank(np.stack([pf.real, pf.imag], axis=1)), kind="stable")
        link[fb[o[:-1]]] = fa[o[1:]]
        link[fa[o[1:]]] = fb[o[:-1]]
    return link


#: the sorts of _nearest_other: (coordinate along the stripes, across them, stripe shift);
#: vertical stripes as well gave no shorter tours on random paths, at 1.4 times the time
_ORDERS = ((0, 1, 0.0), (0, 1, 0.5))


def _nearest_other(p: np.ndarray, w: int = 2,
                   orders: tuple[tuple[int, int, float], ...] = _ORDERS) -> np.ndarray:
    """For each fragment end (complex p[u], fragment u >> 1) a near end of another fragment,
    -1 if none: the nearest among its w neighbours either way in sorts of the points into
    horizontal stripes two mean spacings high (twice, shifted by half a stripe)."""
    m = len(p)
    best_d = np.full(m, np.inf)
    best = np.full(m, -1, np.int64)
    if m < 2:
        return best
    xy = (p.real, p.imag)
    lo = np.array([xy[0].min(), xy[1].min()])
    span = np.maximum(np.array([xy[0].max(), xy[1].max()]) - lo, 1e-9)
    h = max(2.0 * math.sqrt(float(span[0] * span[1]) / m), float(span.max()) / 1e6)
    frag = np.arange(m) >> 1
    w = min(w, m - 1)
    rows = np.arange(m)
    for along, across, shift in orders:
        band = np.floor((xy[across] - lo[across]) / h + shift)
        perm = np.argsort(band * (float(span[along]) + 1.0) + (xy[along] - lo[along]))
        pp = p[perm]
        fr = frag[perm]
        # the nearest of the w neighbours before and after in this order, in sorted space
        bd = np.full(m, np.inf)
        bn = np.zeros(m, np.int64)
        for t in range(1, w + 1):
            dt = np.abs(pp[t:] - pp[:-t])
            dt[fr[t:] == fr[:-t]] = np.inf
            # (copyto with a mask: elementwise, no index arrays as a masked assignment makes)
            ahead = dt < bd[:-t]                 # position x: neighbour x + t
            np.copyto(bn[:-t], t, where=ahead)
            np.minimum(bd[:-t], dt, out=bd[:-t])
            back = dt < bd[t:]                   # position x + t: neighbour x
            np.copyto(bn[t:], -t, where=back)
            np.minimum(bd[t:], dt, out=bd[t:])
        nb = perm[np.clip(rows + bn, 0, m - 1)]
        better = bd < best_d[perm]
        sel = perm[better]
        best_d[sel] = bd[better]
        best[sel] = nb[better]
    best[~np.isfinite(best_d)] = -1
    return best


def _hilbert_rank(p: np.ndarray, bits: int = 16) -> np.ndarray:
    """Index of each point along a Hilbert curve over the points' box (vectorized)."""
    lo = p.min(axis=0)
    span = max(float((p.max(axis=0) - lo).max()), 1e-12)
    side = 1 << bits
    q = np.minimum(((p - lo) / span * (side - 1)).astype(np.int64), side - 1)
    x, y = q[:, 0].copy(), q[:, 1].copy()
    d = np.zeros(len(p), np.int64)
    s = side >> 1
    while s > 0:
        rx = (x & s) > 0
        ry = (y & s) > 0
        d += s * s * ((3 * rx) ^ ry)
        # rotate the quadrant
        flip = ~ry & rx
        x = np.where(flip, s - 1 - x, x)
        y = np.where(flip, s - 1 - y, y)
        swap = ~ry
        x, y = np.where(swap, y, x), np.where(swap, x, y)
        s >>= 1
    return d


def _two_opt(s: np.ndarray, e: np.ndarray, order: np.ndarray, rev: np.ndarray, rounds: int,
             window: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Windowed 2-opt on complex path ends: reverse a run of up to ``window`` paths where
    the two pen-up moves it replaces are longer than the two it makes; in each round every
    move that is the best of its neighbourhood is made (they touch disjoint runs)."""
    k = len(order)
    nl = k - 1
    pad = window + 1
    for _ in range(rounds):
        S = np.where(rev, e[order], s[order])
        E = np.where(rev, s[order], e[order])
        link = np.abs(S[1:] - E[:-1])                 # link t: path t -> path t + 1
        best_g = np.zeros(nl)
        best_j = np.zeros(nl, np.int64)
        idx = np.arange(nl)
        for w in range(1, min(window, nl - 1) + 1):
            # reverse paths i + 1 .. i + w: links i and i + w are replaced
            n = nl - w
            g = link[:n] + link[w:] - np.abs(E[:n] - E[w:nl]) - np.abs(S[1:n + 1] - S[w + 1:])
            better = g > best_g[:n]
            np.copyto(best_j[:n], idx[:n] + w, where=better)
            np.maximum(best_g[:n], g, out=best_g[:n])
        good = best_g > 1e-9
        if not np.any(good):
            break
        # a move is made when no overlapping move (starting within window + 1) gains more
        gp = np.concatenate([np.full(pad, -1.0), np.where(good, best_g, -1.0), np.full(pad, -1.0)])
        sel = good.copy()
        for d in range(1, pad + 1):
            sel &= best_g > gp[pad - d:pad - d + nl]          # strictly better than earlier ones
            sel &= best_g >= gp[pad + d:pad + d + nl]         # at least as good as later ones
        mi = np.flatnonzero(sel)
        mj = best_j[mi]
        lens = mj - mi
        src = np.arange(k)
        within = np.arange(int(lens.sum())) - np.repeat(np.cumsum(lens) - lens, lens)
        dst = np.repeat(mi + 1, lens) + within
        src[dst] = np.repeat(mj, lens) - within
        flip = np.zeros(k, bool)
        flip[dst] = True
        order = order[src]
        rev = rev[src] ^ flip
    return order, rev


# ---------------------------------------------------------------------------------------
# the drawing as pen segments on the page

def _quant_color(c: np.ndarray) -> np.ndarray:
    q = np.clip(np.rint(np.asarray(c, np.float64) * COLOR_LEVELS), 0, COLOR_LEVELS)
    return np.rint(q * 255.0 / COLOR_LEVELS).astype(np.int64)


def _pen_width(w_mm: np.ndarray) -> np.ndarray:
    """Index into PEN_WIDTHS_MM of the pen nearest each width (on a log scale)."""
    logs = np.log(np.asarray(PEN_WIDTHS_MM))
    mid = 0.5 * (logs[1:] + logs[:-1])
    return np.searchsorted(mid, np.log(np.maximum(np.asarray(w_mm, np.float64), 1e-6))).astype(np.int64)


def _dashes(p0: np.ndarray, p1: np.ndarray, s0: np.ndarray, dash: tuple[tuple[float, ...], float]
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The drawn dashes of segments p0 -> p1 whose dash phase is s0 at p0: (starts, ends,
    the segment each dash is of)."""
    arr, off = dash
    pat = list(arr) * (2 if len(arr) % 2 else 1)
    period = float(sum(pat))
    if period <= 0 or len(p0) == 0:
        return p0, p1, np.arange(len(p0))
    bounds = np.cumsum([0.0] + pat)
    on_lo, on_hi = bounds[0:-1:2], bounds[1::2]              # the "on" runs of one period
    seg_len = np.hypot(*(p1 - p0).T)
    a = s0 + off
    b = a + seg_len
    first = np.floor(a / period).astype(np.int64)
    n_per = np.floor(b / period).astype(np.int64) - first + 1
    m = len(on_lo)
    cnt = n_per * m
    rep = np.repeat(np.arange(len(p0)), cnt)
    within = np.arange(len(rep)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    base = (first[rep] + within // m) * period
    lo = np.maximum(base + on_lo[within % m], a[rep])
    hi = np.minimum(base + on_hi[within % m], b[rep])
    ok = hi > lo
    rep, lo, hi = rep[ok], lo[ok], hi[ok]
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = np.where(seg_len[rep] > 0, (lo - a[rep]) / seg_len[rep], 0.0)
        t1 = np.where(seg_len[rep] > 0, (hi - a[rep]) / seg_len[rep], 0.0)
    d = p1[rep] - p0[rep]
    return p0[rep] + t0[:, None] * d, p0[rep] + t1[:, None] * d, rep


def _clip(p0: np.ndarray, p1: np.ndarray, box: tuple[float, float, float, float]
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Liang-Barsky: segments cut to the box; returns (p0, p1, kept mask)."""
    x1, y1, x2, y2 = box
    d = p1 - p0
    t0 = np.zeros(len(p0))
    t1 = np.ones(len(p0))
    for pk, qk in ((-d[:, 0], p0[:, 0] - x1), (d[:, 0], x2 - p0[:, 0]),
                   (-d[:, 1], p0[:, 1] - y1), (d[:, 1], y2 - p0[:, 1])):
        with np.errstate(divide="ignore", invalid="ignore"):
            r = qk / pk
        par = pk == 0
        t1 = np.where(par & (qk < 0), -1.0, t1)
        t0 = np.where(~par & (pk < 0), np.maximum(t0, r), t0)
        t1 = np.where(~par & (pk > 0), np.minimum(t1, r), t1)
    keep = t0 <= t1
    return p0 + t0[:, None] * d, p0 + t1[:, None] * d, keep


@dataclass
class PenSegments:
    """The drawing as segments in view units, each with a pen width (mm) and colour."""

    p0: np.ndarray
    p1: np.ndarray
    width: np.ndarray      # view units
    color: np.ndarray      # (n, 3) in 0..1
    left_out: list[str]


def pen_segments(st: Styled) -> PenSegments:
    """Every stroke of a styled drawing as one straight segment, in drawing order."""
    ps = st.ps
    styles = st.styles.styles
    left: list[str] = []
    p0s, p1s, ws, cs = [], [], [], []
    obj = ps.obj
    arc = arc_lengths_2d(ps)
    # uniform polylines: each of their segments, with the record's width and colour
    path = st.mode == MODE_PATH
    starts = ps.segment_starts(path)
    rec = ps.segment_records(path)
    seg_start = np.concatenate([starts, st.seg_start])
    seg_rec = np.concatenate([rec, st.seg_rec])
    w = np.concatenate([st.rec_width[rec], st.seg_width])
    c = np.concatenate([st.rec_color[rec], st.seg_color])
    # the dash runs on along the polyline each piece was cut from (see dashes)
    rec_phase = st.rec_phase if st.rec_phase is not None else np.zeros(ps.n_records)
    seg_phase = st.seg_phase if st.seg_phase is not None else np.zeros(len(st.seg_start))
    phase = np.concatenate([rec_phase[rec] + arc[starts], seg_phase])
    where = np.concatenate([np.arange(len(starts)), np.arange(len(st.seg_start))])
    # drawing order: by record, then along it
    o = np.lexsort((where, seg_rec))
    seg_start, seg_rec, w, c, phase = seg_start[o], seg_rec[o], w[o], c[o], phase[o]
    a = np.take(ps.points, seg_start, axis=0)[:, :2]
    b = np.take(ps.points, seg_start + 1, axis=0)[:, :2]
    so = obj[seg_rec] if len(seg_rec) else np.zeros(0, np.int64)
    dashed = [i for i, s in enumerate(styles) if s.dash is not None and len(s.dash[0])]
    if dashed:
        is_d = np.isin(so, dashed)
        keep_a, keep_b, keep_w, keep_c = [a[~is_d]], [b[~is_d]], [w[~is_d]], [c[~is_d]]
        for i in dashed:
            sel = so == i
            if np.any(sel):
                dash = styles[i].dash
                assert dash is not None
                da, db, rep = _dashes(a[sel], b[sel], phase[sel], dash)
                idx = np.flatnonzero(sel)[rep]
                keep_a.append(da)
                keep_b.append(db)
                keep_w.append(w[idx])
                keep_c.append(c[idx])
        a, b = np.concatenate(keep_a), np.concatenate(keep_b)
        w, c = np.concatenate(keep_w), np.concatenate(keep_c)
    p0s.append(a)
    p1s.append(b)
    ws.append(w)
    cs.append(c)
    tub = np.array([s.tubular for s in styles] or [0.0])
    if len(seg_rec) and np.any(tub[so] > 0):
        left.append("the white inner strokes of tubular lines")
    # point marks: circles (rings inward for full points) and crosses, at 0.25 r like the EPS
    pr = np.flatnonzero((st.mode == MODE_POINT) & (st.pt_radius > 0))
    if len(pr):
        ctr = np.take(ps.points, ps.offsets[:-1][pr], axis=0)[:, :2]
        rad = st.pt_radius[pr]
        pw = 0.25 * rad
        col = st.rec_color[pr]
        kind = st.opts.point_type
        if kind == "c":
            d = np.stack([rad, rad], axis=1)
            e = np.stack([rad, -rad], axis=1)
            p0s += [ctr - d, ctr - e]
            p1s += [ctr + d, ctr + e]
            ws += [pw, pw]
            cs += [col, col]
        else:
            # full points: rings from the rim inwards, 0.8 of a pen width apart so the
            # (rounded) pen covers the disc; hollow: the rim
            step = 0.8 * np.maximum(pw, 1e-12)
            n_ring = (np.floor(np.maximum(rad - 0.5 * pw, 0.0) / step).astype(np.int64) + 1
                      if kind == "f" else np.ones(len(pr), np.int64))
            n_ring = np.minimum(n_ring, 64)
            ri = np.repeat(np.arange(len(pr)), n_ring)
            j = np.arange(len(ri)) - np.repeat(np.cumsum(n_ring) - n_ring, n_ring)
            r = (np.maximum(rad[ri] - 0.5 * pw[ri] - step[ri] * j, 0.0) if kind == "f"
                 else rad[ri])
            t = np.linspace(0.0, 2.0 * np.pi, CIRCLE_SIDES + 1)
            cx = ctr[ri, 0][:, None] + r[:, None] * np.cos(t)
            cy = ctr[ri, 1][:, None] + r[:, None] * np.sin(t)
            q0 = np.stack([cx[:, :-1], cy[:, :-1]], axis=2).reshape(-1, 2)
            q1 = np.stack([cx[:, 1:], cy[:, 1:]], axis=2).reshape(-1, 2)
            p0s.append(q0)
            p1s.append(q1)
            ws.append(np.repeat(pw[ri], CIRCLE_SIDES))
            cs.append(np.repeat(col[ri], CIRCLE_SIDES, axis=0))
    if np.any(st.mode == MODE_FILL):
        left.append(f"{int(np.sum(st.mode == MODE_FILL))} filled areas")
    if st.opts.background is not None:
        left.append("the background colour")
    p0 = np.concatenate(p0s) if p0s else np.zeros((0, 2))
    p1 = np.concatenate(p1s) if p1s else np.zeros((0, 2))
    width = np.concatenate(ws) if ws else np.zeros(0)
    color = np.concatenate(cs) if cs else np.zeros((0, 3))
    if st.opts.clip is not None and len(p0):
        p0, p1, keep = _clip(p0, p1, st.opts.clip)
        p0, p1, width, color = p0[keep], p1[keep], width[keep], color[keep]
    return PenSegments(p0, p1, width, color, left)


@dataclass
class PlotDrawing:
    """The plotter drawing: per pen, its paths in drawing order, in micrometres on the page."""

    page_mm: tuple[float, float]
    pens: list[Pen]
    points: np.ndarray       # (P, 2) int64 micrometres, y down (SVG)
    offsets: np.ndarray
    path_pen: np.ndarray     # (k,) pen index of each path, paths grouped by pen
    stats: PlotStats


def plot_drawing(st: Styled, page: str | None = None) -> PlotDrawing:
    """The styled drawing laid on the page (-L) as joined, ordered paths per pen."""
    stats = PlotStats()
    spec = page if page is not None else (st.opts.plotter or "tight")
    segs = pen_segments(st)
    stats.left_out = segs.left_out
    mm = st.opts.size / 2.0 * MM_PER_INCH                   # millimetres per view unit
    pad = float(segs.width.max()) * 0.5 if len(segs.width) else 0.0
    if len(segs.p0):
        allp = np.concatenate([segs.p0, segs.p1])
        lo, hi = allp.min(axis=0) - pad, allp.max(axis=0) + pad
    else:
        lo, hi = np.zeros(2), np.zeros(2)
    size_mm = (hi - lo) * mm
    want = page_size(spec)
    scale = 1.0
    if want is None:
        page_mm = (max(float(size_mm[0]), 1.0), max(float(size_mm[1]), 1.0))
    else:
        page_mm = want
        room = np.array(page_mm) - 2 * MARGIN_MM
        if np.any(size_mm > room):
            scale = float(np.min(room / np.maximum(size_mm, 1e-9)))
    stats.scale = scale
    k = mm * scale
    centre = 0.5 * (lo + hi)
    # page millimetres, y down: the drawing centred on the page
    def to_page(p: np.ndarray) -> np.ndarray:
        x = (p[:, 0] - centre[0]) * k + page_mm[0] / 2
        y = page_mm[1] / 2 - (p[:, 1] - centre[1]) * k
        return np.rint(np.stack([x, y], axis=1) / QUANTUM_MM).astype(np.int64)
    q0, q1 = to_page(segs.p0), to_page(segs.p1)
    wi = _pen_width(segs.width * k)
    ci = _quant_color(segs.color)
    white = np.all(ci == 255, axis=1)
    if np.any(white):
        stats.left_out.append(f"{int(white.sum())} white strokes")
        q0, q1, wi, ci = q0[~white], q1[~white], wi[~white], ci[~white]
    # pens: distinct (width, colour), in order of first use
    pen_key = (wi << 24) | (ci[:, 0] << 16) | (ci[:, 1] << 8) | ci[:, 2]
    uk, first, inv = np.unique(pen_key, return_index=True, return_inverse=True)
    by_use = np.argsort(first, kind="stable")
    remap = np.empty(len(uk), np.int64)
    remap[by_use] = np.arange(len(uk))
    pen_of = remap[inv.reshape(-1)] if len(uk) else np.zeros(0, np.int64)
    pens = [Pen(PEN_WIDTHS_MM[int(uk[i]) >> 24],
                ((int(uk[i]) >> 16) & 255, (int(uk[i]) >> 8) & 255, int(uk[i]) & 255)) for i in by_use]
    stats.pens = len(pens)
    # pen-up travel as drawn: segment after segment, in the draw list's order per pen
    stats.travel_before_mm = _travel_segments(q0, q1, pen_of) * QUANTUM_MM
    pts, off, pkey = join_segments(q0, q1, pen_of, stats)
    # order each pen's paths (a loop over pens; each pen's ordering is one pass)
    first_pt = np.take(pts, off[:-1], axis=0)
    last_pt = np.take(pts, off[1:] - 1, axis=0)
    by_pen = np.argsort(pkey, kind="stable")
    bounds = np.searchsorted(pkey[by_pen], np.arange(len(pens) + 1))
    new_paths, new_pen, after = [], [], 0.0
    for pi in range(len(pens)):
        ids = by_pen[bounds[pi]:bounds[pi + 1]]
        if len(ids) == 0:
            continue
        o, r = order_paths(first_pt[ids], last_pt[ids])
        ids = ids[o]
        sp = np.where(r[:, None], last_pt[ids], first_pt[ids])
        ep = np.where(r[:, None], first_pt[ids], last_pt[ids])
        after += travel(sp, ep)
        new_paths.append((ids, r))
        new_pen.append(np.full(len(ids), pi))
    stats.travel_after_mm = after * QUANTUM_MM
    if new_paths:
        ids = np.concatenate([p for p, _ in new_paths])
        rev = np.concatenate([r for _, r in new_paths])
        path_pen = np.concatenate(new_pen)
        cnt = off[1:] - off[:-1]
        c = cnt[ids]
        within = np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)
        src = np.where(np.repeat(rev, c), np.repeat(off[1:][ids] - 1, c) - within,
                       np.repeat(off[:-1][ids], c) + within)
        points = np.take(pts, src, axis=0)
        offsets = np.r_[0, np.cumsum(c)].astype(np.int64)
    else:
        points, offsets, path_pen = np.zeros((0, 2), np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64)
    seg = np.diff(points, axis=0).astype(np.float64)
    inside = np.ones(len(seg), bool)
    inside[offsets[1:-1] - 1] = False
    stats.drawn_mm = float(np.sum(np.hypot(seg[inside, 0], seg[inside, 1]))) * QUANTUM_MM
    return PlotDrawing(page_mm, pens, points, offsets, path_pen, stats)


def _travel_segments(q0: np.ndarray, q1: np.ndarray, pen: np.ndarray) -> float:
    """Pen-up travel drawing the segments one by one in their order, pen by pen."""
    if len(q0) < 2:
        return 0.0
    o = np.argsort(pen, kind="stable")
    a, b, p = q0[o], q1[o], pen[o]
    d = np.hypot(*(a[1:] - b[:-1]).T.astype(np.float64))
    return float(np.sum(d[p[1:] == p[:-1]]))


# ---------------------------------------------------------------------------------------
# the SVG

def plotter_svg_text(pd: PlotDrawing, title: str = "irilike") -> str:
    """The plotter SVG: the page in millimetres, a top-level layer group per pen."""
    w, h = pd.page_mm
    printable = "".join(ch if ch.isprintable() else "?" for ch in title)[:200]
    safe_title = printable.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    head = ['<?xml version="1.0" encoding="UTF-8"?>',
            f'<svg xmlns="http://www.w3.org/2000/svg" '
            f'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
            f'width="{w:.3f}mm" height="{h:.3f}mm" viewBox="0 0 {w:.3f} {h:.3f}">',
            f"<title>{safe_title}</title>", ""]
    n_pen = len(pd.pens)
    npt = len(pd.points)
    # one line per point (a path's first opens it, its last closes it), a line per layer
    # start and end: formatted in bulk and placed by position
    pen_of_pt = np.repeat(pd.path_pen, np.diff(pd.offsets)) if npt else np.zeros(0, np.int64)
    pt_pos = np.arange(npt) + 1 + 2 * pen_of_pt
    pen_first = np.searchsorted(pen_of_pt, np.arange(n_pen + 1))
    open_pos = pen_first[:-1] + 2 * np.arange(n_pen)
    close_pos = pen_first[1:] + 2 * np.arange(n_pen) + 1
    opens = []
    for i, pen in enumerate(pd.pens):
        r, g, b = pen.rgb
        opens.append(f'<g inkscape:groupmode="layer" inkscape:label="{i + 1}: {pen.label()}" '
                     f'id="layer{i + 1}" fill="none" stroke="rgb({r},{g},{b})" '
                     f'stroke-width="{pen.width_mm:.2f}" stroke-linecap="round" stroke-linejoin="round">')
    blocks = []
    if n_pen:
        blocks.append((open_pos, text_matrix(opens)))
        blocks.append((close_pos, text_matrix(["</g>"] * n_pen)))
    if npt:
        first = np.zeros(npt, bool)
        first[pd.offsets[:-1]] = True
        last = np.zeros(npt, bool)
        last[pd.offsets[1:] - 1] = True
        pre = np.zeros((npt, 10), np.uint8)
        pre[first] = np.frombuffer(b'<path d="M', np.uint8)
        post = np.zeros((npt, 3), np.uint8)
        post[last] = np.frombuffer(b'"/>', np.uint8)
        xy = text_cols([(pd.points[:, 0] * QUANTUM_MM, 3), (pd.points[:, 1] * QUANTUM_MM, 3)], npt)
        blocks.append((pt_pos, np.concatenate([pre, xy, post], axis=1)))
    body = assemble(npt + 2 * n_pen, blocks).decode("ascii")
    return "\n".join(head) + body + "</svg>\n"


def report_lines(stats: PlotStats) -> list[str]:
    """What the plotter output did, for the user (stderr / -m)."""
    lines = [f"plotter: {stats.pens} pen{'s' if stats.pens != 1 else ''}, {stats.pieces} pieces -> "
             f"{stats.paths} paths ({stats.zero_length} zero-length and {stats.duplicates} duplicate "
             f"pieces dropped), {stats.drawn_mm:.1f} mm drawn; pen-up travel "
             f"{stats.travel_before_mm:.1f} mm as drawn -> {stats.travel_after_mm:.1f} mm ordered"]
    if stats.scale < 1.0:
        lines.append(f"plotter: the drawing was scaled by {stats.scale:.3f} to fit its page")
    if stats.left_out:
        lines.append("plotter: left out (a pen cannot draw them): " + ", ".join(stats.left_out))
    return lines


def write_plotter_svg(st: Styled, path: str | None, title: str = "irilike", report: Any = None) -> int:
    """Write the plotter SVG to ``path`` atomically (stdout when None); its size in bytes.
    What it did goes to ``report.notes`` when a Report is given."""
    pd = plot_drawing(st)
    data = plotter_svg_text(pd, title).encode("utf-8")
    write_output(path, data)
    if report is not None:
        report.notes.extend(report_lines(pd.stats))
        report.counts["paths"] = pd.stats.paths
    return len(data)
