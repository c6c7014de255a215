"""Algorithm 2: split to pieces <= tau, then Z sort of pieces and points."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as hst

from irilike.illustrate.polylines import FLAG_POINT, FLAG_TRIM_END, FLAG_TRIM_START, PolylineSet, concat
from irilike.illustrate.split_sort import sort_by_depth, split_long


def _random_set(seed: int, n: int) -> PolylineSet:
    rng = np.random.default_rng(seed)
    recs = [np.cumsum(rng.normal(0, 0.3, (int(rng.integers(2, 8)), 3)), axis=0) for _ in range(n)]
    return PolylineSet.from_records(recs, obj=list(range(n)))


@settings(max_examples=30, deadline=None)
@given(seed=hst.integers(0, 5000), n=hst.integers(1, 12), tau=hst.floats(0.01, 0.5))
def test_split_pieces_no_longer_than_tau_and_shape_kept(seed, n, tau):
    ps = _random_set(seed, n)
    out = split_long(ps, tau)
    s = out.segment_starts()
    ln = np.linalg.norm(out.points[s + 1] - out.points[s], axis=1)
    assert np.all(ln <= tau * (1 + 1e-9))
    assert out.n_records == ps.n_records
    # same ends, same total length, each segment split into ceil(len / tau) pieces
    for i in range(ps.n_records):
        a, b = ps.record(i), out.record(i)
        assert np.allclose(a[[0, -1]], b[[0, -1]])
        la = np.linalg.norm(np.diff(a, axis=0), axis=1)
        lb = np.linalg.norm(np.diff(b, axis=0), axis=1)
        assert np.isclose(la.sum(), lb.sum())
        assert len(lb) == int(np.sum(np.maximum(1, np.ceil(la / tau - 1e-9))))


@settings(max_examples=30, deadline=None)
@given(seed=hst.integers(0, 5000), n=hst.integers(1, 12))
def test_sort_orders_pieces_and_points_farthest_first(seed, n):
    ps = split_long(_random_set(seed, n), 0.1)
    rng = np.random.default_rng(seed)
    pts = PolylineSet.from_csr(rng.normal(0, 1, (7, 3)), np.arange(8), 99, FLAG_POINT)
    out = sort_by_depth(concat([ps, pts]))
    # drawing order: every segment (by its middle) and every point, z never decreasing
    zs = []
    for i in range(out.n_records):
        r = out.record(i)
        if out.flags[i] & FLAG_POINT:
            zs.append(r[0, 2])
        else:
            zs.extend(0.5 * (r[:-1, 2] + r[1:, 2]))
    assert np.all(np.diff(zs) >= -1e-12)
    assert out.n_segments() == ps.n_segments()
    assert int(np.sum(out.flags & FLAG_POINT != 0)) == 7


def test_sort_joins_consecutive_pieces_of_one_polyline():
    # a polyline rising steadily in z stays one record after sorting
    line = np.stack([np.linspace(0, 1, 11), np.zeros(11), np.linspace(-1, 1, 11)], axis=1)
    ps = PolylineSet.from_records([line], flags=FLAG_TRIM_START | FLAG_TRIM_END)
    out = sort_by_depth(ps)
    assert out.n_records == 1 and np.allclose(out.record(0), line)
    assert out.flags[0] == FLAG_TRIM_START | FLAG_TRIM_END
    assert out.ends is None
    # falling in z: ten separate pieces; each keeps the trim flags, and its end offsets
    # say how far along the polyline the trimmed ends are
    out = sort_by_depth(PolylineSet.from_records([line[::-1]], flags=FLAG_TRIM_START | FLAG_TRIM_END))
    assert out.n_records == 10
    # drawn farthest first: the old last piece comes first, 0.9 after the start
    e = out.end_offsets()
    assert np.allclose(e[0], [0.9, 0.0]) and np.allclose(e[-1], [0.0, 0.9])
    assert np.allclose(e.sum(axis=1), 0.9)       # each piece is 0.1 of a 1.0 polyline
    # a piece keeps an end's mark only within TRIM_CARRY of that end
    from irilike.illustrate.split_sort import TRIM_CARRY
    want = (np.where(e[:, 0] <= TRIM_CARRY + 1e-9, FLAG_TRIM_START, 0)
            | np.where(e[:, 1] <= TRIM_CARRY + 1e-9, FLAG_TRIM_END, 0))
    assert np.array_equal(out.flags, want)
    assert out.flags[0] == FLAG_TRIM_END and out.flags[-1] == FLAG_TRIM_START
    assert np.sum(out.flags != 0) == 6           # 3 pieces of 0.1 from each end


def test_a_tiny_tau_is_refused_before_anything_is_made():
    import pytest

    from irilike.illustrate import split_sort
    from irilike.lang.errors import IritError
    ps = PolylineSet.from_csr(np.array([[0.0, 0, 0], [12.0, 0, 0]]), np.array([0, 2]))
    n = split_sort.MAX_SPLIT_PIECES
    with pytest.raises(IritError, match="more than the limit"):
        split_sort.split_long(ps, 12.0 / (n + 1))
    assert split_sort.split_long(ps, 0.5).n_points == 25
