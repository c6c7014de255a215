"""Algorithm 3: the crossing finder and haloed trimming on hand-made cases."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as hst

from irilike.illustrate.halo import HaloStats, halo
from irilike.illustrate.intersect import find_crossings
from irilike.illustrate.polylines import FLAG_TRIM_END, FLAG_TRIM_START, PolylineSet, arc_lengths_2d


def brute_crossings(a: np.ndarray, b: np.ndarray) -> set[tuple[int, int]]:
    """O(n^2) reference (tests only)."""
    out = set()
    for i in range(len(a)):
        for j in range(i + 1, len(a)):
            r, s, d = b[i] - a[i], b[j] - a[j], a[j] - a[i]
            den = r[0] * s[1] - r[1] * s[0]
            if den == 0:
                continue
            t = (d[0] * s[1] - d[1] * s[0]) / den
            u = (d[0] * r[1] - d[1] * r[0]) / den
            if 0 <= t <= 1 and 0 <= u <= 1:
                out.add((i, j))
    return out


@settings(max_examples=40, deadline=None)
@given(seed=hst.integers(0, 10_000), n=hst.integers(2, 120), scale=hst.floats(0.01, 0.6))
def test_grid_finder_matches_brute_force(seed, n, scale):
    rng = np.random.default_rng(seed)
    a = rng.random((n, 2))
    b = a + rng.normal(0.0, scale, (n, 2))
    i, j, ti, tj = find_crossings(a, b)
    got = set(zip(i.tolist(), j.tolist()))
    assert len(got) == len(i)               # each crossing reported once
    assert got == brute_crossings(a, b)
    # the reported parameters give the same point on both segments
    p = a[i] + ti[:, None] * (b[i] - a[i])
    q = a[j] + tj[:, None] * (b[j] - a[j])
    assert np.allclose(p, q, atol=1e-9)


def test_finder_handles_mixed_long_and_short_segments():
    rng = np.random.default_rng(3)
    a = rng.random((300, 2))
    b = a + rng.normal(0, 0.01, (300, 2))
    a[:5] = [[0, 0], [0, 1], [0.5, 0], [0, 0.5], [1, 0]]
    b[:5] = [[1, 1], [1, 0], [0.5, 1], [1, 0.5], [0, 1]]
    i, j, _, _ = find_crossings(a, b)
    assert set(zip(i.tolist(), j.tolist())) == brute_crossings(a, b)


def _line(p, q, n=1):
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return np.asarray(p, float) + t * (np.asarray(q, float) - np.asarray(p, float))


def _pieces(ps, obj):
    return [ps.record(i) for i in range(ps.n_records) if ps.obj[i] == obj]


def test_far_segment_cut_by_two_delta_near_untouched():
    far = _line([-1, 0, 0], [1, 0, 0])
    near = _line([0, -1, 1], [0, 1, 1])
    ps = PolylineSet.from_records([far, near], obj=[0, 1])
    out = halo(ps, 0.1, angular=False)
    f = _pieces(out, 0)
    assert len(f) == 2
    gap = f[1][0, 0] - f[0][-1, 0]
    assert math.isclose(gap, 0.2, abs_tol=1e-12)
    n = _pieces(out, 1)
    assert len(n) == 1 and np.allclose(n[0], near)
    # the new ends are marked, the old ends are not
    fl = out.flags[out.obj == 0]
    assert fl[0] == FLAG_TRIM_END and fl[1] == FLAG_TRIM_START


def test_angular_trim_is_delta_over_sin_and_clamped():
    delta = 0.05
    for deg, expect in ((90, 2 * delta), (30, 2 * delta / math.sin(math.radians(30))),
                        (5, 2 * 4 * delta)):
        th = math.radians(deg)
        far = _line([-1, 0, 0], [1, 0, 0])
        near = _line([-math.cos(th), -math.sin(th), 1], [math.cos(th), math.sin(th), 1])
        out = halo(PolylineSet.from_records([far, near], obj=[0, 1]), delta, angular=True)
        f = _pieces(out, 0)
        assert len(f) == 2
        assert math.isclose(f[1][0, 0] - f[0][-1, 0], expect, rel_tol=1e-9)


def test_equal_depths_within_samez_do_not_cut():
    far = _line([-1, 0, 0], [1, 0, 0])
    near = _line([0, -1, 0.02], [0, 1, 0.02])
    st = HaloStats()
    out = halo(PolylineSet.from_records([far, near], obj=[0, 1]), 0.1, same_z=0.03, stats=st)
    assert out.n_records == 2 and st.crossings == 1 and st.valid == 0
    out = halo(PolylineSet.from_records([far, near], obj=[0, 1]), 0.1, same_z=0.01)
    assert out.n_records == 3


def test_crossing_at_a_shared_vertex_does_not_cut():
    # the near line passes exactly through a vertex of the far polyline
    far = np.array([[-1, 0, 0], [0, 0, 0], [1, 0.5, 0]], float)
    near = _line([0, -1, 1], [0, 1, 1])
    st = HaloStats()
    out = halo(PolylineSet.from_records([far, near], obj=[0, 1]), 0.1, stats=st)
    assert st.valid == 0 and out.n_records == 2
    # and a polyline's own consecutive segments never trim each other
    vee = np.array([[0, 0, 0], [1, 0, 1], [0, 0.001, 0]], float)
    out = halo(PolylineSet.from_records([vee]), 0.1)
    assert out.n_records == 1 and np.array_equal(out.points, vee)
    # but two segments of one polyline that really cross do halo (self occlusion)
    loop = np.array([[0, 0, 0], [1, 1, 0], [1, 0, 1], [0, 1, 1]], float)
    out = halo(PolylineSet.from_records([loop]), 0.1, angular=False)
    assert out.n_records == 2


def test_trim_near_an_end_runs_across_the_segment_boundary():
    # far polyline of short segments; crossing 0.01 past a vertex, delta 0.1
    far = np.array([[0, 0, 0], [0.5, 0, 0], [0.55, 0, 0], [0.6, 0, 0], [1.5, 0, 0]], float)
    near = _line([0.56, -1, 1], [0.56, 1, 1])
    out = halo(PolylineSet.from_records([far, near], obj=[0, 1]), 0.1, angular=False)
    f = _pieces(out, 0)
    assert len(f) == 2
    assert math.isclose(f[0][-1, 0], 0.46, abs_tol=1e-12)   # back across two vertices
    assert math.isclose(f[1][0, 0], 0.66, abs_tol=1e-12)
    assert np.allclose(f[0][:, 0], [0, 0.46])
    assert np.allclose(f[1][:, 0], [0.66, 1.5])


@settings(max_examples=30, deadline=None)
@given(xs=hst.lists(hst.floats(0.05, 1.95), min_size=1, max_size=25, unique=True),
       delta=hst.floats(0.005, 0.2))
def test_many_crossings_remove_exactly_the_union_of_gaps(xs, delta):
    far = _line([0, 0, 0], [2, 0, 0], n=7)            # several segments
    nears = [_line([x, -1, 1], [x, 1, 1]) for x in xs]
    ps = PolylineSet.from_records([far] + nears, obj=[0] + [1] * len(xs))
    out = halo(ps, delta, angular=False)
    ivs = sorted((max(0.0, x - delta), min(2.0, x + delta)) for x in xs)
    union, cur = 0.0, None
    for lo, hi in ivs:
        if cur is None or lo > cur[1]:
            if cur is not None:
                union += cur[1] - cur[0]
            cur = [lo, hi]
        else:
            cur[1] = max(cur[1], hi)
    union += cur[1] - cur[0]
    kept = sum(float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))) for p in _pieces(out, 0))
    assert math.isclose(kept, 2.0 - union, abs_tol=1e-9)
    assert sum(len(p) > 0 for p in _pieces(out, 1)) == len(xs)


def test_polyline_trimmed_everywhere_vanishes_and_halo_attribute_overrides_delta():
    far = _line([0, 0, 0], [1, 0, 0])
    nears = [_line([x, -1, 1], [x, 1, 1]) for x in np.linspace(0.05, 0.95, 10)]
    ps = PolylineSet.from_records([far] + nears, obj=[0] + [1] * 10)
    st = HaloStats()
    out = halo(ps, 0.06, angular=False, stats=st)
    assert not np.any(out.obj == 0) and st.vanished == 1
    # a per-object halo of 0.01 keeps most of it
    out = halo(ps, 0.06, angular=False, obj_delta=np.array([0.01, np.nan]))
    kept = sum(float(np.linalg.norm(p[-1] - p[0])) for p in _pieces(out, 0))
    assert math.isclose(kept, 1.0 - 10 * 0.02, abs_tol=1e-9)


def test_closed_polyline_trim_wraps_around_its_start():
    sq = np.array([[-.5, -.5, 0], [.5, -.5, 0], [.5, .5, 0], [-.5, .5, 0], [-.5, -.5, 0]])
    near = _line([-0.45, -1, 1], [-0.45, 1, 1])
    out = halo(PolylineSet.from_records([sq, near], obj=[0, 1]), 0.1, angular=False)
    f = _pieces(out, 0)
    assert len(f) == 2
    total = sum(float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))) for p in f)
    assert math.isclose(total, 4.0 - 0.4, abs_tol=1e-9)
    # the cut at the bottom edge reaches past the corner (-0.5, -0.5) up the left edge
    ends = np.concatenate([p[[0, -1]] for p in f])
    assert any(np.allclose(e[:2], [-0.5, -0.45]) for e in ends)
    assert all(out.flags[out.obj == 0] == (FLAG_TRIM_START | FLAG_TRIM_END))


def test_arc_lengths_restart_per_record():
    ps = PolylineSet.from_records([_line([0, 0, 0], [1, 0, 0], 2), _line([0, 0, 0], [0, 3, 0], 3)])
    assert np.allclose(arc_lengths_2d(ps), [0, 0.5, 1, 0, 1, 2, 3])


@settings(max_examples=20, deadline=None)
@given(seed=hst.integers(0, 10_000))
def test_chained_neighbours_are_skipped_and_nothing_else(seed):
    rng = np.random.default_rng(seed)
    pts = np.cumsum(rng.normal(0, 0.05, (200, 2)), axis=0)
    a, b = pts[:-1], pts[1:]
    chained = np.ones(len(a), dtype=bool)
    chained[[49, 99, 149]] = False         # four polylines end to end
    i, j, _, _ = find_crossings(a, b, chained=chained)
    ref = {(p, q) for p, q in brute_crossings(a, b) if not (q == p + 1 and chained[p])}
    assert set(zip(i.tolist(), j.tolist())) == ref


def test_a_fold_in_the_projection_stops_the_trim():
    """A line that runs out behind another and comes back over it in front (a meridian of
    a surface of revolution seen down its axis: the bottom, then the shoulder above it,
    the wall between them of no length in the projection) is trimmed only where it is
    behind: the part in front keeps its length."""
    import numpy as np

    from irilike.illustrate.halo import trim_intervals
    from irilike.illustrate.polylines import PolylineSet
    # the record: out along x at z = 0, up the wall at x = 1, back along x at z = 1
    merid = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 1], [0.2, 0, 1]], float)
    # a near line across it at x = 0.9, z = 1 (the shoulder's circle, say)
    cross = np.array([[0.9, -1, 1.0], [0.9, 1, 1.0]])
    ps = PolylineSet.from_csr(np.concatenate([merid, cross]), np.array([0, 4, 6]))
    rec, lo, hi = trim_intervals(ps, 0.3, angular=False)
    assert list(rec) == [0]
    # the bottom is trimmed around x = 0.9 (arc 0.9) up to the wall (arc 1.0), not on
    # into the shoulder (arc 1.0 to 1.2)
    assert abs(lo[0] - 0.6) < 1e-9 and abs(hi[0] - 1.0) < 1e-9
