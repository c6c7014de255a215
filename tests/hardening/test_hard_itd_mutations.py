"""The .itd loader on mutated real IRIT files: objects or our error, nothing else;
what loads has finite coordinates."""
from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hard_helpers import memory_cap
from irilike.io.itd import read_bytes_itd
from irilike.lang.errors import IritError
from irilike.model.values import walk
from support import need_shared_data

_FILES: dict[str, bytes] = {}

NASTY = [b"nan", b"inf", b"-inf", b"1e999", b"]", b"[", b"[OBJECT", b"\x00", b"\"", b"\xff\xfe",
         b"[POLYGON 99999999999", b"[CURVE BSPLINE 3 2 E3", b"[KV", b"1e308", b"-0", b"E9",
         b"P3", b"[SURFACE BEZIER 2 2 P1", b"\n", b"[OBJECT NONE\n", b"[ATTR \"x\" \"y\"]"]


def _data() -> dict[str, bytes]:
    if not _FILES:
        d = need_shared_data()
        for p in sorted(d.glob("*.itd")):
            raw = p.read_bytes()
            _FILES[p.name] = raw[:60000]  # a prefix keeps each example fast
    return _FILES


@st.composite
def mutated(draw):
    files = _data()
    name = draw(st.sampled_from(sorted(files)))
    data = bytearray(files[name])
    for _ in range(draw(st.integers(1, 6))):
        kind = draw(st.integers(0, 4))
        pos = draw(st.integers(0, max(0, len(data) - 1)))
        if kind == 0:      # overwrite one byte
            data[pos:pos + 1] = bytes([draw(st.integers(0, 255))])
        elif kind == 1:    # insert a nasty token
            data[pos:pos] = b" " + draw(st.sampled_from(NASTY)) + b" "
        elif kind == 2:    # delete a run
            del data[pos:pos + draw(st.integers(1, 200))]
        elif kind == 3:    # duplicate a run elsewhere
            seg = data[pos:pos + draw(st.integers(1, 400))]
            at = draw(st.integers(0, len(data)))
            data[at:at] = seg
        else:              # truncate
            del data[pos:]
    return name, bytes(data)


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutated())
def test_mutated_real_files_load_or_raise_our_error(case):
    name, data = case
    try:
        with memory_cap(2 << 30):
            objs = read_bytes_itd(data, name, [])
    except IritError as e:
        assert e.message and "internal error" not in e.message
        return
    for leaf, _ in walk(objs):
        for attr in ("xyz", "coords", "verts", "ctlpts", "knots", "knots_u", "knots_v"):
            a = getattr(leaf, attr, None)
            if isinstance(a, np.ndarray) and a.dtype.kind == "f":
                assert np.isfinite(a).all(), (name, type(leaf).__name__, attr)


def test_unmutated_files_load():
    for name in _data():
        full = (need_shared_data() / name).read_bytes()
        assert read_bytes_itd(full, name, []), name
