"""Isocurves where IRIT's illustrt puts them: ends first, then C1 discontinuities."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.geom import tessellate as ts
from irilike.model.transform import rot_axis, transform, translate


def _rule(t0: float, t1: float, c: list[float], n: int) -> list[float]:
    """The rule as the issue states it, written out plainly."""
    m = len(c)
    out = [t0]
    if m == n - 2:
        out += c
    elif m > n - 2:
        s = (m - 1) / (n - 2) - 1e-10 if n > 2 else 0.0
        out += [c[math.floor(i * s)] for i in range(n - 2)]
    else:
        ends = [t0] + c + [t1]
        q = (n - 2 - m) // (m + 1)
        extra = (n - 2 - m) - q * (m + 1)
        out = []
        for i in range(m + 1):
            k = q + 1 + (1 if i < extra else 0)
            a, b = ends[i], ends[i + 1]
            out += [a] + [a + (b - a) * j / k for j in range(1, k)]
    return out + [t1]


def _torus():
    # the profile circle stands in the XZ plane at x = 2
    prof = transform(ff.circle([0.0, 0.0, 0.0], 0.5), rot_axis(0, 90.0) @ translate([2.0, 0.0, 0.0]))
    return ff.surfrev(prof)


def test_torus_of_revolution_four_and_twelve_meridians():
    srf = _torus()
    (ku, _), tu, _, p = nb.surface_arrays(srf)
    br = ts.c1_breaks(tu, ku, p.shape[1])
    assert np.allclose(br, [1, 2, 3])
    assert np.allclose(ts.isoline_params(0, 4, br, 4), [0, 1, 1, 4])      # 0, 90, 90, 360 degrees
    t12 = ts.isoline_params(0, 4, br, 12)
    want = [0, 1 / 3, 2 / 3, 1, 4 / 3, 5 / 3, 2, 7 / 3, 8 / 3, 3, 3.5, 4]   # 3, 3, 3, 2 per quarter
    assert np.allclose(t12, want)
    # drawn: each distinct curve once, the seam once
    uu, vv, _, _ = ts._isocurve_values(srf, 4, 12, 8)
    assert np.allclose(uu, [0, 1])
    assert len(vv) == 11


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(0.01, 0.99), max_size=9, unique=True), st.integers(2, 20))
def test_placement_follows_the_rule(breaks, n):
    c = sorted(breaks)
    got = ts.isoline_params(0.0, 1.0, np.array(c), n)
    want = _rule(0.0, 1.0, c, n)
    assert len(got) == n
    assert np.allclose(got, want, rtol=0, atol=1e-12)
    assert np.all(np.diff(got) >= 0)


def test_breaks_need_multiplicity_order_minus_one():
    # cubic with a double knot at 0.5 (C1 there) and a triple one at 0.75 (C0)
    kn = np.array([0, 0, 0, 0, 0.25, 0.5, 0.5, 0.75, 0.75, 0.75, 1, 1, 1, 1], float)
    assert np.allclose(ts.c1_breaks(kn, 4, len(kn) - 4), [0.75])
    # linear: every interior knot is a corner
    kl = np.array([0, 0, 0.3, 0.6, 1, 1], float)
    assert np.allclose(ts.c1_breaks(kl, 2, 4), [0.3, 0.6])
