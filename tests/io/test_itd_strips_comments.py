"""C comments between objects, and triangle strips (POLYSTRIP), as IRIT writes them."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from irilike.io.itd import dumps_itd, loads_itd
from irilike.lang.errors import IritError
from irilike.model.geom import POLYGONS, PolyObj


def test_comments_after_closing_brackets_and_between_tokens():
    text = """/* a banner */
[OBJECT SQUARE /* the name */
    [POLYGON [PLANE 0 0 1 0] 4
        [0 0 0] [1 0 0] /* two more */ [1 1 0] [0 1 0]
    ]
] /* OBJECT SQUARE */
[OBJECT [COLOR 2] DOT
    [POINT 1 2 3] /* inside, before its bracket closes */
]
"""
    sq, dot = loads_itd(text)
    assert sq.name == "SQUARE" and sq.n_records == 1
    # read in our orientation: IRIT's vertex order reversed (see from_irit_orientation)
    assert np.allclose(sq.record(0), [[0, 1, 0], [1, 1, 0], [1, 0, 0], [0, 0, 0]])
    assert dot.name == "DOT"


def test_comment_marks_inside_strings_are_text():
    (s,) = loads_itd('[OBJECT S [STRING "a /* b */ c # d"]]')
    assert s == "a /* b */ c # d"


def test_unterminated_comment_ends_the_file():
    with pytest.raises(IritError, match="<string>:1"):
        loads_itd("[OBJECT A [POINT 1 2 3] /* no end")


def _strip_text(pts: np.ndarray, normals: bool = True) -> str:
    rows = []
    for p in pts:
        n = "[NORMAL 0 0 1] " if normals else ""
        rows.append(f"[{n}{float(p[0])!r} {float(p[1])!r} {float(p[2])!r}]")
    return f"[OBJECT STRIP [POLYSTRIP {len(pts)} " + " ".join(rows) + "]]"


@given(st.integers(3, 40))
def test_a_strip_is_its_triangles_all_facing_one_way(n: int):
    # a zig-zag strip over a flat band: vertex i at (i // 2, i % 2)
    i = np.arange(n)
    pts = np.stack([i // 2, i % 2, np.zeros(n)], axis=1).astype(float)
    (o,) = loads_itd(_strip_text(pts))
    assert isinstance(o, PolyObj) and o.kind == POLYGONS and o.n_records == n - 2
    tri = o.verts[o.index].reshape(-1, 3, 3)
    # every triangle is j, j+1, j+2 of the strip, in some order
    for j, t in enumerate(tri):
        assert sorted(map(tuple, t)) == sorted(map(tuple, pts[j:j + 3]))
    # all wound the same way: their normals agree with the first strip triangle's
    nz = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2]
    assert np.all(np.sign(nz) == np.sign(nz[0])) and nz[0] != 0
    # the band's area is covered once
    assert np.isclose(np.abs(nz).sum() / 2, (n - 2) / 2)
    # shared edges are internal, the outline is not: 2 outline edges per triangle
    # at the ends, 1 in the middle (n = 3: all three)
    inner = o.internal.reshape(-1, 3).sum(axis=1)
    if n == 3:
        assert inner.tolist() == [0]
    else:
        assert inner[0] == 1 and inner[-1] == 1 and np.all(inner[1:-1] == 2)
    # IRIT's normals point inside, ours outside: read negated
    assert o.normals is not None and np.allclose(o.normals, [0, 0, -1])


def test_strips_round_trip_as_triangles():
    pts = np.array([[0, 0, 0], [0, 1, 0], [1, 0, 0], [1, 1, 0.5], [2, 0, 0]], float)
    (o,) = loads_itd(_strip_text(pts, normals=False).replace("[POLYSTRIP", "[RGB \"1,2,3\"] [POLYSTRIP", 1)
                     .replace("[OBJECT STRIP [RGB \"1,2,3\"]", "[OBJECT [RGB \"1,2,3\"] STRIP"))
    (back,) = loads_itd(dumps_itd(o))
    assert back.n_records == 3
    assert np.allclose(back.verts[back.index], o.verts[o.index])
    assert back.attrs.get("rgb") is not None


def test_two_strips_in_one_object_and_a_short_one():
    two = ("[OBJECT TWO [POLYSTRIP 3 [1 0 0] [0 1 0] [0 0 1]]\n"
           "  [POLYSTRIP 4 [0 0 0] [1 0 0] [0 1 0] [1 1 0]]]")
    (o,) = loads_itd(two)
    assert o.n_records == 1 + 2
    with pytest.raises(IritError, match="<string>:1: a triangle strip needs at least 3"):
        loads_itd("[OBJECT S [POLYSTRIP 2 [0 0 0] [1 0 0]]]")
