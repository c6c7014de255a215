"""Numeric record-head attributes: written in bulk with the vertices, read back by the
plain fast path, and both agree with the general (one record at a time) code."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import irilike.io.itd_polys as itd_read
from irilike.io.itd import dumps_itd, loads_itd
from irilike.lang.errors import IritError
from irilike.model.geom import PolyObj
from support import as_read_back

NAMES = ["widenend", "trimstart", "TrimEnd", "hidden", "w", "averyveryverylongname_x"]

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
head = st.lists(st.tuples(st.sampled_from(NAMES), st.one_of(finite, st.integers(-10**6, 10**6))),
                min_size=1, max_size=4)


def _poly(counts: list[int], heads: dict[int, list], kind: str = "polylines",
          planes: bool = False) -> PolyObj:
    rng = np.random.default_rng(len(counts))
    K = sum(counts)
    v = np.round(rng.standard_normal((K, 3)), 6)
    offs = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    ra = {}
    for r, items in heads.items():
        d = {}
        for n, x in items:
            d[n.lower()] = (n, x)
        ra[r] = d
    kw = {}
    if planes:
        kw["planes"] = np.round(rng.standard_normal((len(counts), 4)), 6)
    return PolyObj(kind, v, offs, np.arange(K), rec_attrs=ra or None, **kw)


def _same_attrs(a: dict | None, b: dict | None) -> None:
    a, b = a or {}, b or {}
    assert a.keys() == b.keys()
    for r in a:
        assert list(a[r].items()) == list(b[r].items()) or a[r] == b[r]
        for k, (n, x) in a[r].items():
            n2, y = b[r][k]
            assert n == n2 and np.float64(x).tobytes() == np.float64(y).tobytes()


@given(st.lists(st.integers(1, 4), min_size=20, max_size=80),
       st.dictionaries(st.integers(0, 79), head, max_size=60), st.booleans())
@settings(max_examples=60, deadline=None)
def test_head_attrs_round_trip_and_match_general_path(counts, heads, planes):
    heads = {r: h for r, h in heads.items() if r < len(counts)}
    p = _poly(counts, heads, "polygons" if planes else "polylines", planes)
    text = dumps_itd(p)
    q = loads_itd(text)[0]
    assert np.array_equal(q.offsets, p.offsets) and np.array_equal(q.verts, as_read_back(p).verts)
    want = {r: {k: (n, float(x)) for k, (n, x) in d.items()} for r, d in (p.rec_attrs or {}).items()}
    _same_attrs(want, q.rec_attrs)
    # the general decoder (no plain fast path) reads the very same objects
    old = itd_read._PLAIN_MIN
    try:
        itd_read._PLAIN_MIN = 1 << 60
        g = loads_itd(text)[0]
    finally:
        itd_read._PLAIN_MIN = old
    _same_attrs(g.rec_attrs, q.rec_attrs)
    assert np.array_equal(g.verts, q.verts)


def test_head_attrs_text_and_mixed_values():
    p = _poly([2] * 40, {})
    p = PolyObj("polylines", p.verts, p.offsets, p.index,
                rec_attrs={0: {"widenend": ("widenend", 2.0), "trimstart": ("trimstart", 0.5)},
                           3: {"trimend": ("trimEnd", 7.88e-05)},
                           5: {"label": ("label", "a b"), "w": ("w", 3.0)},
                           6: {"flag": ("flag", True)},
                           39: {"k": ("k", np.float64(-0.0))}})
    text = dumps_itd(p)
    lines = text.splitlines()
    assert lines[1] == "    [POLYLINE [widenend 2] [trimstart 0.5] 2"
    assert "    [POLYLINE [trimEnd 0.0000788] 2" in lines
    assert '    [POLYLINE [label "a b"] [w 3] 2' in lines
    assert "    [POLYLINE [flag 1] 2" in lines
    assert "    [POLYLINE [k -0] 2" in lines
    q = loads_itd(text)[0]
    assert q.rec_attrs[0] == {"widenend": ("widenend", 2.0), "trimstart": ("trimstart", 0.5)}
    assert q.rec_attrs[3] == {"trimend": ("trimEnd", 7.88e-05)}
    assert q.rec_attrs[5] == {"label": ("label", "a b"), "w": ("w", 3.0)}
    assert q.rec_attrs[6] == {"flag": ("flag", 1.0)}
    assert np.signbit(q.rec_attrs[39]["k"][1])
    assert sorted(q.rec_attrs) == [0, 3, 5, 6, 39]


def test_head_attrs_on_empty_and_last_records():
    counts = [3] * 30 + [0, 2, 0]
    heads = {30: [("a", 1.5)], 32: [("b", 2.0), ("c", -3.25)], 31: [("a", 4.0)]}
    p = _poly(counts, heads, "polygons")
    q = loads_itd(dumps_itd(p))[0]
    assert q.counts().tolist() == counts
    assert q.rec_attrs == {30: {"a": ("a", 1.5)}, 31: {"a": ("a", 4.0)},
                           32: {"b": ("b", 2.0), "c": ("c", -3.25)}}


def test_plane_with_one_number_is_still_an_error_on_a_big_body():
    text = dumps_itd(_poly([2] * 40, {}))
    bad = text.replace("[POLYLINE 2", "[POLYLINE [PLANE 1] 2", 1)
    with pytest.raises(IritError, match="plane"):
        loads_itd(bad, "p.itd")


def test_duplicate_names_in_one_head_keep_the_last_value():
    text = dumps_itd(_poly([2] * 40, {}))
    dup = text.replace("[POLYLINE 2", "[POLYLINE [Wid 1] [wid 2] 2", 1)
    fast = loads_itd(dup)[0]
    old = itd_read._PLAIN_MIN
    try:
        itd_read._PLAIN_MIN = 1 << 60
        slow = loads_itd(dup)[0]
    finally:
        itd_read._PLAIN_MIN = old
    assert fast.rec_attrs == slow.rec_attrs
    assert fast.rec_attrs[0]["wid"][1] == 2.0
