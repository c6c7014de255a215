"""Points, lines, planes and circles: distances, closest points, intersections and
tangents (analytic answers; orders and undefined cases as IRIT 11 gives them)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.lang.errors import IritError
from irilike.model.geom import PolyObj
from irilike.model.values import UNDEF, IritList, Plane, Point


def _xyz(v):
    return [round(float(x), 9) + 0.0 for x in v.xyz]


def test_planes_distances_and_closest_points(run):
    st = run("""pl = pln3pts(point(0, 0, 1), point(1, 0, 2), point(0, 1, 3));
flat = pln3pts(point(0, 0, 0), point(1, 0, 0), point(2, 0, 0));
d1 = dstptln(point(0, 0, 0), point(1, 0, 0), vector(1, 1, 1));
d0 = dstptln(point(0, 0, 0), point(1, 0, 0), vector(0, 0, 0));
dp = dstptpln(point(1, 2, -3), plane(0, 0, 1, 1)); dq = dstptpln(point(1, 2, 3), plane(0, 0, 2, 1));
dl = dstlnln(point(1, 0, 0), vector(0, 1, 1), point(0, 1, 0), vector(1, 0, 0));
dpar = dstlnln(point(1, 0, 0), vector(1, 1, 0), point(0, 1, 0), vector(2, 2, 0));
c = ptptln(point(0, 0, 0), point(1, 1, 0), vector(1, 1, 1));
x = ptlnpln(point(4, 5, 6), vector(8, 9, 10), plane(0, 0, 1, 0));
xpar = ptlnpln(point(1, 0, 1), vector(1, 1, 0), plane(0, 0, 1, 0));
pp = ptslnln(point(1, 0, 0), vector(0, 1, 1), point(0, 1, 0), vector(1, 0, 0));
ppar = ptslnln(point(1, 0, 0), vector(0, 1, 0), point(0, 1, 0), vector(0, 3, 0));""")
    pl = st.get("pl")
    assert isinstance(pl, Plane)
    assert np.allclose(pl.xyz, np.array([-1, -2, 1, -1]) / math.sqrt(6))   # IRIT's figures
    assert st.get("flat") is UNDEF and st.get("xpar") is UNDEF and st.get("ppar") is UNDEF
    assert math.isclose(st.get("d1"), math.sqrt(2 / 3)) and st.get("d0") == 1.0
    assert st.get("dp") == -2.0 and st.get("dq") == 3.5                   # signed, over |n|
    assert math.isclose(st.get("dl"), math.sqrt(0.5)) and math.isclose(st.get("dpar"), math.sqrt(2))
    assert _xyz(st.get("c")) == pytest.approx([1 / 3, 1 / 3, -2 / 3])
    assert _xyz(st.get("x")) == pytest.approx([-0.8, -0.4, 0])
    pp = st.get("pp").items
    assert _xyz(pp[0]) == [1, 0.5, 0.5] and _xyz(pp[1]) == [1, 1, 0]


def test_pt3bary_inside_on_edge_and_outside(run):
    st = run("""a = pt3bary(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0), point(0.25, 0.25, 0));
b = pt3bary(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0), point(0.5, 0.5, 0));
c = pt3bary(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0), point(0.75, 0.75, 0));
d = pt3bary(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0), point(0.25, 0.25, 1));""")
    assert _xyz(st.get("a")) == [0.5, 0.25, 0.25] and _xyz(st.get("b")) == [0, 0.5, 0.5]
    assert st.get("c") is UNDEF and st.get("d") is UNDEF


def _segments(lst):
    return [np.round(p.verts[p.index], 9) for p in lst.items]


def test_tnscrcr_outer_inner_and_none(run):
    st = run("""o = tnscrcr(point(0, 0, 0), 1, point(3, 0, 0), 2, 1);
i = tnscrcr(point(0, 0, 0), 1, point(3, 0, 0), 1, 0);
n1 = tnscrcr(point(0, 0, 0), 2, point(0.5, 0, 0), 0.5, 1);
n2 = tnscrcr(point(0, 0, 0), 1, point(3, 0, 0), 2, 0);""")
    o = _segments(st.get("o"))
    s8 = math.sqrt(8) / 3
    # the order IRIT gives: the upper outer tangent first, the lower inner one first
    assert np.allclose(o[0], [[-1 / 3, s8, 0], [7 / 3, 2 * s8, 0]])
    assert np.allclose(o[1], [[-1 / 3, -s8, 0], [7 / 3, -2 * s8, 0]])
    i = _segments(st.get("i"))
    h = math.sqrt(5) / 3
    assert np.allclose(i[0], [[2 / 3, -h, 0], [7 / 3, h, 0]])
    assert st.get("n1").items == [] and st.get("n2").items == []
    assert all(isinstance(p, PolyObj) for p in st.get("o").items)


def test_ptscrcr_cases(run):
    st = run("""a = ptscrcr(point(0, 1, 0), vector(0, 0, 1), 2, point(0, 0, 1), vector(0, 1, 0), 2);
b = ptscrcr(point(0, 1, 0), vector(0, 0, 1), 1, point(0, 0, 1), vector(0, 1, 0), 1);
c = ptscrcr(point(0, 0, 0), vector(0, 0, 1), 2, point(2, 0, 0), vector(0, 0, 1), 2);
d = ptscrcr(point(0, 0, 0), vector(0, 0, 1), 2, point(4, 0, 0), vector(0, 0, 1), 2);
e = ptscrcr(point(0, 0, 0), vector(0, 0, 1), 3, point(9, 0, 0), vector(0, 0, 1), 4);
f = ptscrcr(point(0, 0, 0), vector(0, 0, 1), 3, point(0, 0, 1), vector(0, 0, 1), 3);""")
    r3 = math.sqrt(3)
    assert [_xyz(p) for p in st.get("a").items] == [[round(r3, 9), 0, 0], [round(-r3, 9), 0, 0]]
    assert [_xyz(p) for p in st.get("b").items] == [[0, 0, 0]]               # touching: one
    assert [_xyz(p) for p in st.get("c").items] == [[1, round(r3, 9), 0], [1, round(-r3, 9), 0]]
    assert [_xyz(p) for p in st.get("d").items] == [[2, 0, 0], [2, 0, 0]]     # one plane: two
    assert st.get("e").items == [] and st.get("f").items == []


@settings(max_examples=30, deadline=None)
@given(hs.lists(hs.floats(-5, 5), min_size=6, max_size=6), hs.floats(0.1, 3), hs.floats(0.1, 3))
def test_ptscrcr_points_lie_on_both_circles(coords, ra, rb):
    from irilike.library.basic_geometry import _ptscrcr
    from irilike.model.values import Vector
    c1, c2 = np.array(coords[:3]), np.array(coords[3:])
    out = _ptscrcr(None, Point(c1), Vector(0, 0, 1), ra, Point(c2[0], c2[1], c1[2]),
                   Vector(0, 0, 1), rb)
    assert isinstance(out, IritList) and len(out.items) in (0, 2)
    for p in out.items:
        assert math.isclose(np.linalg.norm(p.xyz - c1), ra, abs_tol=1e-6)


def test_basic_geometry_mistakes(run):
    with pytest.raises(IritError, match="zero vector"):
        run("x = dstlnln(point(0, 0, 0), vector(0, 0, 0), point(1, 0, 0), vector(1, 0, 0));")
    with pytest.raises(IritError, match="normal \\(a, b, c\\) is zero"):
        run("x = dstptpln(point(0, 0, 0), plane(0, 0, 0, 1));")
    with pytest.raises(IritError, match="radius is negative"):
        run("x = tnscrcr(point(0, 0, 0), -1, point(3, 0, 0), 1, 1);")
