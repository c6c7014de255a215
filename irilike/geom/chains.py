"""Directed edges joined into polylines, by pointer doubling (no loop per edge).

Silhouettes, intersection curves, open boundaries and rejoined pieces all end
as edge lists; this turns them into CSR polylines.
"""
from __future__ import annotations

import numpy as np


def _double_min(nxt: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pointer doubling along ``nxt`` (-1 ends a list): per element, whether it lies on
    a cycle, and the smallest index met going forward (the cycle's minimum on cycles)."""
    n = len(nxt)
    jump = nxt.copy()
    mn = np.arange(n)
    live = jump >= 0
    for _ in range(max(1, int(np.ceil(np.log2(max(n, 2))))) + 1):
        j = np.where(live, jump, 0)
        mn = np.where(live, np.minimum(mn, mn[j]), mn)
        jump = np.where(live, jump[j], -1)
        live = jump >= 0
    return live, mn


def _rank(prv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """List ranking along ``prv`` (acyclic, -1 at heads): (head, distance to head)."""
    n = len(prv)
    head = np.where(prv >= 0, prv, np.arange(n))
    dist = (prv >= 0).astype(np.int64)
    for _ in range(max(1, int(np.ceil(np.log2(max(n, 2))))) + 1):
        # dist counts the steps from e to head[e]; hop on while head[e] has a predecessor
        hp = prv[head]
        more = hp >= 0
        dist = np.where(more, dist + dist[head], dist)
        head = np.where(more, head[head], head)
    return head, dist


def chain_edges(a: np.ndarray, b: np.ndarray, coords: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Join directed edges a[i] -> b[i] (vertex ids into ``coords``) into polylines.

    Chains continue through vertices with exactly one edge in and one edge out;
    closed loops come back to their first point.  Returns (points, offsets).
    """
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    e = len(a)
    if e == 0:
        width = np.asarray(coords).shape[1] if np.ndim(coords) == 2 else 3
        return np.zeros((0, width)), np.zeros(1, dtype=np.int64)
    nv = int(max(a.max(), b.max())) + 1
    outdeg = np.bincount(a, minlength=nv)
    indeg = np.bincount(b, minlength=nv)
    out_edge = np.full(nv, -1, dtype=np.int64)
    out_edge[a] = np.arange(e)
    through = (outdeg[b] == 1) & (indeg[b] == 1)
    nxt = np.where(through, out_edge[b], -1)
    on_cycle, mn = _double_min(nxt)
    # open each loop at its smallest edge
    cut = on_cycle & (mn == np.arange(e))
    prv = np.full(e, -1, dtype=np.int64)
    has = nxt >= 0
    prv[nxt[has]] = np.flatnonzero(has)
    prv[cut] = -1
    head, dist = _rank(prv)
    order = np.lexsort((dist, head))
    hs = head[order]
    starts = np.ones(e, dtype=bool)
    starts[1:] = hs[1:] != hs[:-1]
    # points: the first edge's start, then every edge's end
    per = 1 + starts.astype(np.int64)
    pos = np.cumsum(per) - per
    vid = np.empty(int(per.sum()), dtype=np.int64)
    vid[pos[starts]] = a[order[starts]]
    vid[pos + per - 1] = b[order]
    offsets = np.append(pos[starts], len(vid)).astype(np.int64)
    return np.asarray(coords, dtype=np.float64)[vid], offsets
