"""illustrt's per-record attributes (itdio._record_attrs): which records carry which
attributes, in which order, and that they survive the data file exactly."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.illustrate.itdio import _record_attrs
from irilike.io.itd import dumps_itd, loads_itd
from irilike.model.geom import PolyObj


def _expected(bits, hidden, sil, ends):
    """The attributes spelled out record by record (the rule the module documents)."""
    out = {}
    for i in range(len(bits)):
        d = {}
        if bits[i]:
            d["widenend"] = ("widenend", float(bits[i]))
            if ends is not None and ends[i][0] > 0:
                d["trimstart"] = ("trimstart", float(ends[i][0]))
            if ends is not None and ends[i][1] > 0:
                d["trimend"] = ("trimend", float(ends[i][1]))
        if hidden[i]:
            d["hidden"] = ("hidden", 1.0)
        if sil[i]:
            d["silhouette"] = ("silhouette", 1.0)
        if d:
            out[i] = d
    return out or None


@given(st.integers(0, 60), st.integers(0, 10 ** 6), st.booleans())
@settings(max_examples=80, deadline=None)
def test_record_attrs_match_the_rule(n, seed, with_ends):
    rng = np.random.default_rng(seed)
    bits = rng.integers(0, 4, n) * (rng.random(n) < 0.5)
    hidden = rng.random(n) < 0.2
    sil = rng.random(n) < 0.2
    ends = (np.round(rng.random((n, 2)), 7) * (rng.random((n, 2)) < 0.6)) if with_ends else None
    got = _record_attrs(bits, hidden, sil, ends)
    want = _expected(bits, hidden, sil, ends)
    assert got == want
    if got:
        assert list(got) == sorted(got)  # record order
        for r in got:
            assert list(got[r]) == list(want[r])  # attribute order


def test_record_attrs_round_trip_through_the_data_file():
    rng = np.random.default_rng(3)
    n = 200
    bits = rng.integers(0, 4, n)
    ends = np.round(rng.random((n, 2)) * 0.2, 7)
    ends[::3, 0] = 0.0
    ra = _record_attrs(bits, np.zeros(n, bool), rng.random(n) < 0.3, ends)
    v = np.round(rng.standard_normal((2 * n, 3)), 7)
    p = PolyObj("polylines", v, np.arange(0, 2 * n + 1, 2), np.arange(2 * n), rec_attrs=ra)
    q = loads_itd(dumps_itd(p))[0]
    assert q.rec_attrs == ra
    assert np.array_equal(q.verts, v)
