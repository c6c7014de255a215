"""Edges chained into polylines: loops close, paths keep their order."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as hst

from irilike.geom.chains import chain_edges


@settings(max_examples=40, deadline=None)
@given(hst.lists(hst.integers(3, 9), min_size=1, max_size=6), hst.integers(0, 2 ** 31 - 1))
def test_chain_edges_rebuilds_loops_and_paths(sizes, seed):
    rng = np.random.default_rng(seed)
    a, b, base, closed = [], [], 0, []
    for k in sizes:
        loop = bool(rng.integers(0, 2))
        ids = base + np.arange(k)
        a.extend(ids[:-1])
        b.extend(ids[1:])
        if loop:
            a.append(ids[-1])
            b.append(ids[0])
        closed.append(loop)
        base += k
    perm = rng.permutation(len(a))
    coords = rng.uniform(-1, 1, (base, 3))
    pts, off = chain_edges(np.array(a)[perm], np.array(b)[perm], coords)
    assert len(off) - 1 == len(sizes)
    assert len(pts) == len(a) + len(sizes)
    lens = sorted(np.diff(off).tolist())
    want = sorted(k + 1 if c else k for k, c in zip(sizes, closed))
    assert lens == want
    # every consecutive point pair is an input edge
    edges = set(zip(a, b))
    lookup = {tuple(c): i for i, c in enumerate(coords)}
    for i in range(len(off) - 1):
        ch = [lookup[tuple(p)] for p in pts[off[i]:off[i + 1]]]
        assert all((x, y) in edges for x, y in zip(ch[:-1], ch[1:]))
