"""A display device's helpers in the pipeline: drawing from a segment budget, and the
isocurves of surfaces kept for the next view (by the identity of their arrays)."""
from __future__ import annotations

import numpy as np

from irilike.illustrate import scene
from irilike.illustrate.options import IllustrtOptions, Irit2psOptions
from irilike.illustrate.pipeline import Report, illustrt_stage, render_bytes, within_budget
from irilike.illustrate.polylines import PolylineSet
from irilike.model.values import IritList


def test_within_budget_keeps_every_kth_record_whole():
    ps = PolylineSet.from_records([np.zeros((3, 3)) + i for i in range(10)])    # 20 segments
    assert within_budget(ps, 20) is ps
    half = within_budget(ps, 10)
    assert half.n_records == 5 and half.n_segments() == 10
    assert [float(half.points[half.offsets[i], 0]) for i in range(5)] == [0, 2, 4, 6, 8]


def test_a_budget_draws_fewer_segments_and_says_how_many():
    from irilike.geom.primitives import sphere
    s = sphere(np.zeros(3), 1.0, 80)
    rep = Report()
    d = illustrt_stage(IritList([s]), IllustrtOptions(trim=0.0), None, rep, budget=1000)
    assert rep.counts["scene segments"] > 4000 and rep.counts["budget segments"] <= 1000
    assert d.ps.n_segments() <= 1000
    full = render_bytes(IritList([s]), "svg", IllustrtOptions(trim=0.0), Irit2psOptions())
    part = render_bytes(IritList([s]), "svg", IllustrtOptions(trim=0.0), Irit2psOptions(), budget=1000)
    assert len(part) < len(full) / 2


def test_isocurves_are_kept_for_the_same_arrays_and_only_for_them():
    from irilike.model.geom import Surface
    ctl = np.array([[[x, y, (x - 1) * (y - 1) * 0.3] for x in range(3)] for y in range(3)], dtype=float)
    a = Surface((3, 3), "E3", ctl)
    p1, o1 = scene._isocurves(a, 4, 4, 8)
    p2, o2 = scene._isocurves(a.copy(), 4, 4, 8)          # a copy shares the arrays: the same curves
    assert p2 is p1 and o2 is o1 and not p1.flags.writeable
    b = Surface((3, 3), "E3", ctl * 2)                     # other arrays: drawn anew
    p3, _ = scene._isocurves(b, 4, 4, 8)
    assert p3 is not p1 and np.allclose(p3, p1 * 2)
    p4, _ = scene._isocurves(a, 5, 4, 8)                   # other counts: drawn anew
    assert len(p4) != len(p1)


def test_isocurves_of_surfaces_no_value_holds_are_dropped():
    # a long session replaces its surfaces: the cache must not keep the old ones' curves (nor
    # the surfaces' arrays) until its bound in points is reached (the live view's soak crept so)
    from irilike.model.geom import Surface
    cache = scene._IsocurveCache()
    ctl = np.array([[[x, y, (x - 1) * (y - 1) * 0.3] for x in range(3)] for y in range(3)], dtype=float)
    kept = Surface((3, 3), "E3", ctl)
    p_kept, _ = cache.get(kept, 4, 4, 8)
    for k in range(50):
        s = Surface((3, 3), "E3", ctl + k)
        cache.get(s.copy(), 4, 4, 8)          # (a copy shares the arrays: they go with s)
        del s
    assert cache.held() == (1, len(p_kept))
    assert cache.get(kept, 4, 4, 8)[0] is p_kept
    # a key noted dead whose entry is alive (new arrays at the old addresses) stays
    cache._dead.extend(cache._items.keys())
    assert cache.held() == (1, len(p_kept))
