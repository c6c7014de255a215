"""planeclip: polygons sorted into (positive, crossing, negative) by a plane."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.compat.compat_helpers import run_vars

from irilike.geom import planeclip as pc
from irilike.geom import primitives as prim
from irilike.lang.errors import IritError
from irilike.model.geom import PolyObj


def test_box_against_a_middle_plane():
    out, v = run_vars('b = box(point(0, 0, 0), 1, 1, 1);\n'
                      'l = planeclip(b, plane(1, 0, 0, -0.5));\n'
                      'printf("%d %d %d %d\\n", list(sizeof(l), sizeof(nth(l, 1)), sizeof(nth(l, 2)), '
                      'sizeof(nth(l, 3))));', "l")
    # one face on each side (a single polygon: sizeof counts its 4 vertices), four crossing
    assert out.split() == ["3", "4", "4", "4"]
    pos, cross, neg = v["l"].items
    assert pos.n_records == 1 and np.allclose(pos.verts[pos.index][:, 0], 1)
    assert neg.n_records == 1 and np.allclose(neg.verts[neg.index][:, 0], 0)
    assert cross.n_records == 4


def test_empty_groups_are_zero():
    _, v = run_vars('l = planeclip(box(point(0, 0, 0), 1, 1, 1), plane(0, 0, 1, 5));', "l")
    pos, cross, neg = v["l"].items
    assert isinstance(pos, PolyObj) and pos.n_records == 6
    assert cross == 0.0 and neg == 0.0


def test_zero_normal_is_a_user_error():
    with pytest.raises(IritError, match="zero normal") as e:
        run_vars('l = planeclip(box(point(0, 0, 0), 1, 1, 1), plane(0, 0, 0, 1));')
    assert e.value.arg == 1


@settings(max_examples=40, deadline=None)
@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1), st.floats(-1.5, 1.5))
def test_groups_partition_the_polygons(a, b, c, d):
    if abs(a) + abs(b) + abs(c) < 1e-3:
        return
    s = prim.sphere((0, 0, 0), 1, 12)
    plane = np.array([a, b, c, d])
    parts = pc.plane_clip(s, plane)
    sizes = [0 if p is None else p.n_records for p in parts]
    assert sum(sizes) == s.n_records
    n = np.linalg.norm(plane[:3])
    for p, sign in zip(parts, (1, 0, -1)):
        if p is None:
            continue
        dist = (p.verts[p.index] @ plane[:3] + d) / n
        if sign == 1:
            assert dist.min() >= -1e-9
        elif sign == -1:
            assert dist.max() <= 1e-9
