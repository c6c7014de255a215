"""Bad data files: clear 'file:line: what' errors, skipped unsupported objects, fuzzing."""
from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from irilike.io.itd import dumps_itd, load_itd, loads_itd
from irilike.lang.errors import IritError
from irilike.model.geom import Curve, PolyObj, Surface
from irilike.model.values import CtlPt, IritList, Matrix, Point


def err(text: str) -> str:
    with pytest.raises(IritError) as e:
        loads_itd(text, "f.itd")
    return e.value.message


GOOD = """Some banner text (C) 1994, ignored
[OBJECT [COLOR 4] TRI
    [POLYGON [PLANE 0 0 1 0] 3
        [[NORMAL 0 0 1] 0 0 0]
        [[NORMAL 0 0 1] 1 0 0]
        [[NORMAL 0 0 1] 0 1 0]
    ]
]
"""


def test_good_text_loads():
    (tri,) = loads_itd(GOOD)
    assert tri.name == "TRI" and tri.n_records == 1 and tri.normals.shape == (3, 3)


@pytest.mark.parametrize("text, line, what", [
    (GOOD.replace("1] 1 0 0]", "1] 1 0]"), 5, "expected 3 numbers in a vertex, found 2"),
    (GOOD.replace("] 3\n", "] 4\n"), 3, "vertex count says 4 but 3 vertices follow"),
    (GOOD.replace("1] 1 0 0]", "1] 1 x 0]"), 5, "unexpected 'x'"),
    (GOOD.replace("1] 0 1 0]", "1] 0 1.2.3 0]"), 6, "'1.2.3' is not a number"),
    (GOOD[:-3], 7, "unexpected end of file"),
    (GOOD + "]\n", 9, "unexpected ']'"),
    (GOOD.replace("POLYGON", "POLYGUN"), 3, "unknown object type 'POLYGUN'"),
    ("[OBJECT A [NUMBER]]", 1, "expected 1 numbers, found 0"),
    ("[OBJECT A [POINT 1 2]]", 1, "point: expected 3 numbers, found 2"),
    ("[OBJECT A [CTLPT Q3 1 2 3]]", 1, "expected a point type"),
    ("[OBJECT A\n [MATRIX 1 2 3]]", 2, "matrix: expected 16 numbers, found 3"),
    ("[OBJECT A [STRING \"abc]]", 1, "unterminated string"),
    ("[POINT 1 2 3]", 1, "expected '[OBJECT'"),
    ("[OBJECT C\n [CURVE BSPLINE 3 2 E2\n  [KV 0 0 1 1]\n  [0 0] [1 1] [2 0]]]", 3,
     "curve knot vector: expected 5 numbers, found 4"),
    ("[OBJECT C\n [CURVE BSPLINE 3 2 E2\n  [KV 0 0 0.5 1 1]\n  [0 0] [1 1]]]", 4,
     "curve: expected 3 control points, found 2"),
    ("[OBJECT C\n [CURVE BSPLINE 2 2 E2\n  [KV 0 0 1 1]\n  [0 0]\n [1 1 1]]]", 5,
     "curve control point 2: expected 2 numbers, found 3"),
    ("[OBJECT C [CURVE BEZIER 2 E2 [0 0] [1 1]] [POINT 0 0 0]]", 1, "among freeform shapes"),
    ("[OBJECT L [OBJECT A [NUMBER 1]] [POINT 0 0 0]]", 1, "a list object holds objects"),
    ("[OBJECT P [POLYGON 3 [0 0 0] [1 0 0] [0 1 0]] [POLYLINE 2 [0 0 0] [1 1 1]]]", 1,
     "like the records before it"),
])
def test_errors_carry_file_and_line(text, line, what):
    msg = err(text)
    assert msg.startswith(f"f.itd:{line}: "), msg
    assert what in msg, msg


def test_unsupported_objects_are_skipped_with_a_warning():
    text = ("[OBJECT A [NUMBER 1]]\n"
            "[OBJECT T\n  [TRISRF BEZIER 2 E3 [0 0 0] [1 0 0] [0 1 0]]]\n"
            "[OBJECT L [OBJECT V [MULTIVAR BEZIER 1 2 E1 [0] [1]]] [OBJECT B [NUMBER 2]]]\n")
    warns: list[str] = []
    objs = loads_itd(text, "m.itd", warns)
    assert objs[0] == 1.0 and isinstance(objs[1], IritList) and objs[1].items == [2.0]
    assert len(warns) == 2
    assert warns[0].startswith("m.itd:3: trisrf") and "not supported yet" in warns[0]
    assert warns[1].startswith("m.itd:4: multivar")


def test_comments_names_and_loose_spellings():
    text = """# a comment [OBJECT X [NUMBER 1]]
[object none [number 2]] # trailing
[OBJECT [color 1] "quoted name" [point 1 2 3]]
[OBJECT 12abc [VECTOR 1 2 3]]
[OBJECT [NUMBER 1] NAMED [STRING "s # t"]]
"""
    a, b, c, d = loads_itd(text)
    assert a == 2.0
    assert isinstance(b, Point) and b.name == "quoted name" and b.get_attr("color") == 1.0
    assert c.name == "12abc"
    assert d == "s # t"


def test_empty_and_banner_only():
    assert loads_itd("") == []
    assert loads_itd("Irit Version 4.0\nno objects here\n") == []


def test_missing_and_bad_gzip_file(tmp_path):
    with pytest.raises(IritError, match="cannot read"):
        load_itd(str(tmp_path / "none.itd"))
    p = tmp_path / "bad.itd.gz"
    p.write_bytes(b"\x1f\x8b\x08\x00garbage")
    with pytest.raises(IritError, match="bad gzip data"):
        load_itd(str(p))


def _corpus() -> str:
    rng = np.random.default_rng(0)
    p = PolyObj.from_records("polygons", [rng.standard_normal((3, 3)), rng.standard_normal((4, 3))],
                             planes=[[0, 0, 1, 0], [0, 1, 0, 0.5]],
                             normals=rng.standard_normal((7, 3)), internal=[1, 0, 0, 0, 1, 0, 0])
    p.rec_attrs = {0: {"a": ("a", "x y")}}
    p.name = "P"
    c = Curve(3, "P2", rng.standard_normal((4, 3)), [0, 0, 0, 0.5, 1, 1, 1])
    s = Surface((2, 2), "E3", rng.standard_normal((2, 2, 3)))
    lst = IritList([p, c, s, CtlPt("E2", [1, 2]), Matrix(), 3.5, "text"])
    lst.set_attr("rgb", "1,2,3")
    lst.name = "ALL"
    return dumps_itd(lst) + GOOD


CORPUS = _corpus()
LOC = re.compile(r"^fz\.itd:\d+: ")


def _check(text: str) -> None:
    try:
        loads_itd(text, "fz.itd")
    except IritError as e:
        assert LOC.match(e.message), e.message


@given(st.integers(0, len(CORPUS)))
@settings(max_examples=300, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
def test_truncation_gives_only_our_error(cut):
    _check(CORPUS[:cut])


@given(st.lists(st.tuples(st.integers(0, len(CORPUS) - 1),
                          st.sampled_from(["[", "]", "x", "1", "-", ".", "e", '"', "#", "\n", " ",
                                           "", "E3", "[OBJECT", "[KVP", "99", "[POLYGON"])),
                min_size=1, max_size=4))
@settings(max_examples=400, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
def test_corruption_gives_only_our_error(edits):
    text = CORPUS
    for pos, rep in edits:
        text = text[:pos] + rep + text[pos + 1:]
    _check(text)


def test_very_deep_nesting_is_an_error_not_a_crash():
    deep = "[OBJECT A " * 5000 + "[NUMBER 1]" + "]" * 5000
    msg = err(deep)
    assert "nested too deeply" in msg and msg.startswith("f.itd:1: ")
    v = 1.0
    for _ in range(5000):
        v = IritList([v])
    with pytest.raises(IritError, match="nested too deeply"):
        dumps_itd(v)
