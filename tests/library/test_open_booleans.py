"""Booleans with open operands at the language level, against IRIT's answers."""
from __future__ import annotations

import pytest

from irilike.geom import polyops
from irilike.lang.errors import IritError

BOX = "b = box(vector(-1, -1, -1), 2, 2, 2);"


def test_circpoly_bounds_the_half_space_its_normal_points_to(run):
    # IRIT: box * circpoly(+z ...) keeps z >= 0, box - it keeps z <= 0, and its negation flips
    st = run(BOX + "resolution = 12; c = circpoly(vector(0, 0, 1), vector(0, 0, 0), 3);"
             "i = b * c; d = b - c; n = b * -c; m = c * b;")
    for name, (lo, hi) in {"i": (0, 1), "d": (-1, 0), "n": (-1, 0), "m": (0, 1)}.items():
        a, z = polyops.bbox(st.get(name))
        assert (a[2], z[2]) == pytest.approx((lo, hi)), name
        assert polyops.volume(st.get(name)) == pytest.approx(4.0)


def test_open_tube_through_a_box(run):
    # IRIT gives these the same: the tube's inside is the solid cylinder, no cap shows
    st = run(BOX + "resolution = 16; t = cylin(vector(0, 0, -2), vector(0, 0, 4), 0.5, 0);"
             "i = b * t; d = b - t; u = b + t; o = t - b;")
    gon = 16 * 0.5 * 0.25 * 0.3826834323650898        # the 16-gon's area (r 0.5)
    side = 16 * 2 * 0.5 * 0.19509032201612825        # its perimeter
    assert polyops.volume(st.get("i")) == pytest.approx(2 * gon, rel=1e-9)
    assert polyops.volume(st.get("d")) == pytest.approx(8 - 2 * gon, rel=1e-9)
    # the union and the tube's outside are open: the tube's ends stay open
    assert polyops.area(st.get("u")) == pytest.approx(24 - 2 * gon + 2 * side, rel=1e-9)
    assert polyops.area(st.get("o")) == pytest.approx(2 * gon + 2 * side, rel=1e-9)
    assert polyops.bbox(st.get("u"))[1][2] == pytest.approx(2.0)


def test_open_operand_whose_curves_do_not_close_is_an_error(run):
    with pytest.raises(IritError, match="not closed"):
        run(BOX + "p = poly(list(point(-0.5, -0.5, 0), point(2, -0.5, 0), point(2, 2, 0), "
            "point(-0.5, 2, 0)), false); r = b - p;")
