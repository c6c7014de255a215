"""The data-file fast paths agree bit for bit with the general ones."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.io.itd import dumps_itd, loads_itd, read_bytes_itd
from irilike.io.itd_numbers import _itoa8, fast_decimals, fixed_rows
from irilike.model.geom import PolyObj


def _tokens(texts: list[str]) -> tuple[bytes, np.ndarray, np.ndarray]:
    data = " ".join(texts).encode()
    lens = np.array([len(t) for t in texts], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(lens + 1)[:-1]]).astype(np.int64)
    return data, starts, lens


def _float_or_none(t: str) -> float | None:
    try:
        return float(t)
    except ValueError:
        return None


number_text = st.one_of(
    st.builds(lambda x, d: "%.*f" % (d, x), st.floats(-1e8, 1e8, allow_nan=False), st.integers(0, 10)),
    st.integers(-10 ** 9, 10 ** 9).map(str),
    st.text(alphabet="0123456789.+-eE", min_size=1, max_size=18),
)


@given(st.lists(number_text, min_size=1, max_size=40))
@settings(max_examples=300, deadline=None)
def test_fast_decimals_match_float_bit_for_bit(texts):
    data, starts, lens = _tokens(texts)
    vals, ok = fast_decimals(data, starts, lens)
    for t, v, good in zip(texts, vals, ok):
        if good:
            ref = _float_or_none(t)
            assert ref is not None, t
            assert np.float64(ref).tobytes() == np.float64(v).tobytes(), t


def test_fast_decimals_shapes():
    texts = ["0", "-0", "1.5", "-0.4368758", "134656", "1234567", ".5", "-.5", "5.", "+5",
             "12345678", "0.123456789", "1e5", "-", ".", "1.2.3", "--1", "1-2", "9999999.99999999"]
    data, starts, lens = _tokens(texts)
    vals, ok = fast_decimals(data, starts, lens)
    assert ok.tolist() == [True] * 10 + [False] * 8 + [True]
    assert vals[3] == -0.4368758 and np.signbit(vals[1]) and vals[18] == 9999999.99999999
    assert fast_decimals(b"", np.zeros(0, np.int64), np.zeros(0, np.int64))[0].shape == (0,)


def test_itoa8_all_digit_patterns():
    x = np.concatenate([np.arange(0, 10 ** 8, 99991), [0, 9, 10, 99, 100, 9999, 10000, 99999999]])
    got = [bytes(r).decode() for r in _itoa8(x).view(np.uint8).reshape(-1, 8)]
    assert got == ["%08d" % v for v in x]


def test_fixed_rows_text_and_limits():
    m = np.array([0, 0, 1, 5, 161803, 1, 100, 7071068])
    dec = np.array([0, 0, 0, 1, 5, 7, 0, 11])
    neg = np.array([0, 1, 0, 0, 0, 0, 0, 1], dtype=bool)
    assert fixed_rows(neg, m, dec) is None  # 11 decimals: not this renderer's job
    rows = fixed_rows(neg[:7], m[:7], dec[:7])
    assert [bytes(r[r != 0]).decode() for r in rows] == ["0", "-0", "1", "0.5", "1.61803",
                                                         "0.0000001", "100"]
    assert fixed_rows(np.zeros(1, bool), np.array([10 ** 8]), np.array([0])) is None


def _plain_file(counts: list[int], coords: np.ndarray, kw: str = "POLYLINE") -> str:
    lines, j = ["[OBJECT P"], 0
    for c in counts:
        lines.append(f"    [{kw} {c}")
        for _ in range(c):
            lines.append("        [%s %s %s]" % tuple(repr(float(x)) for x in coords[j]))
            j += 1
        lines.append("    ]")
    lines.append("]")
    return "\n".join(lines) + "\n"


def test_plain_body_fast_path_equals_general_path():
    rng = np.random.default_rng(5)
    counts = rng.integers(0, 6, 300).tolist()
    coords = np.round(rng.standard_normal((sum(counts), 3)), 7)
    text = _plain_file(counts, coords)
    fast = loads_itd(text)[0]
    # one attribute on one record sends the body to the general decoder
    slow_text = text.replace("[POLYLINE", "[POLYLINE [w 1]", 1)
    slow = loads_itd(slow_text)[0]
    assert np.array_equal(fast.verts, coords) and np.array_equal(slow.verts, coords)
    assert np.array_equal(fast.offsets, slow.offsets)
    assert fast.n_records == 300 and fast.rec_attrs is None and slow.rec_attrs == {0: {"w": ("w", 1.0)}}


def test_plain_body_errors_still_name_the_line():
    coords = np.zeros((40, 3))
    text = _plain_file([4] * 10, coords).replace("    [POLYLINE 4", "    [POLYLINE 5", 1)
    try:
        loads_itd(text, "f.itd")
    except Exception as e:  # noqa: BLE001 - the type is checked below
        from irilike.lang.errors import IritError
        assert isinstance(e, IritError)
        assert "f.itd:2:" in str(e) and "vertex count" in str(e)
    else:  # pragma: no cover
        raise AssertionError("a wrong vertex count was accepted")
    bad = _plain_file([4] * 10, coords).replace("[POLYLINE", "[POLYGON", 1)
    try:
        read_bytes_itd(bad.encode(), "g.itd")
    except Exception as e:  # noqa: BLE001
        assert "g.itd:" in str(e)
    else:  # pragma: no cover
        raise AssertionError("mixed record keywords were accepted")


@given(st.lists(st.integers(0, 5), min_size=1, max_size=60), st.integers(0, 3), st.booleans())
@settings(max_examples=60, deadline=None)
def test_poly_writer_round_trip_with_attributes(counts, n_attr, normals):
    rng = np.random.default_rng(len(counts) * 7 + n_attr)
    K = sum(counts)
    v = rng.standard_normal((K, 3))
    offs = np.concatenate([[0], np.cumsum(counts)])
    kw = {}
    if normals and K:
        kw["normals"] = rng.standard_normal((K, 3))
    recs = {int(r): {"a": ("a", float(r))} for r in rng.integers(0, len(counts), n_attr)}
    corners = {int(c): {"c": ("c", "x%s")} for c in rng.integers(0, K, n_attr)} if K else {}
    p = PolyObj("polylines", v, offs, np.arange(K), rec_attrs=recs or None,
                corner_attrs=corners or None, **kw)
    q = loads_itd(dumps_itd(p))[0]
    assert np.array_equal(q.verts.view(np.int64), v.view(np.int64))
    assert np.array_equal(q.offsets, offs)
    assert (q.rec_attrs or {}) == recs
    assert (q.corner_attrs or {}) == corners
    if normals and K:
        assert np.array_equal(q.normals, kw["normals"])


def test_objects_inside_record_attributes_are_decoded():
    inner = PolyObj("polygons", np.eye(3), [0, 3], np.arange(3))
    inner.name = "tri"
    v = np.arange(300, dtype=np.float64).reshape(100, 3) / 7
    p = PolyObj("polylines", v, np.arange(0, 101, 2), np.arange(100),
                rec_attrs={3: {"shape": ("shape", inner)}, 7: {"trimstart": ("trimstart", 0.25)}})
    q = loads_itd(dumps_itd(p))[0]
    got = q.rec_attrs[3]["shape"][1]
    assert isinstance(got, PolyObj) and got.name == "tri" and np.array_equal(got.verts, np.eye(3))
    assert q.rec_attrs[7] == {"trimstart": ("trimstart", 0.25)}
    assert np.array_equal(q.verts, v)


def test_many_record_attributes_keep_names_case_and_order():
    v = np.zeros((40, 3))
    recs = {r: {"widenend": ("WidenEnd", float(r % 3)), "trimstart": ("trimStart", r / 8)}
            for r in range(20)}
    recs[5]["averyveryverylongattributename"] = ("averyveryverylongattributename", 2.0)
    p = PolyObj("polylines", v, np.arange(0, 41, 2), np.arange(40), rec_attrs=recs)
    q = loads_itd(dumps_itd(p))[0]
    assert q.rec_attrs == recs


@given(st.text(alphabet='ab "#\n[]1', max_size=60), st.integers(0, 5))
@settings(max_examples=400, deadline=None)
def test_strings_and_comments_match_a_regular_expression(text, pos):
    import re

    from irilike.io.itd_tokens import _strings_and_comments
    data = text.encode()
    ref = [(m.start(), m.end()) for m in re.finditer(rb'"[^"]*"|"[^"]*\Z|#[^\n]*', data[pos:])]
    got = [(a - pos, b - pos) for a, b in _strings_and_comments(data, min(pos, len(data)))]
    if pos <= len(data):
        assert got == ref


def test_lowest_flag_byte_without_popcount_agrees():
    # numpy < 2.0 takes the frexp path; every flag pattern of a word's 8 bytes
    from irilike.io import itd_numbers as nb
    pats = np.arange(256, dtype=np.uint64)
    z = np.zeros(256, np.uint64)
    for k in range(8):
        z |= ((pats >> np.uint64(k)) & np.uint64(1)) << np.uint64(8 * k + 7)
    want = np.array([next((k for k in range(8) if p >> k & 1), 8) for p in range(256)])
    assert np.array_equal(nb._lowest_flag_byte_frexp(z), want)
    if hasattr(np, "bitwise_count"):
        assert np.array_equal(nb._lowest_flag_byte_popcount(z), want)
