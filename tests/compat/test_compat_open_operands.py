"""Booleans with IRIT's open operands: uncapped primitives and lone polygons."""
from __future__ import annotations

import numpy as np
import pytest
from tests.compat.compat_helpers import run_vars

from irilike.geom import booleans as boo
from irilike.geom import polyops
from irilike.geom import primitives as prim
from irilike.lang.errors import IritError


def test_uncapped_cylinder_through_a_box_acts_as_the_solid_cylinder():
    box = prim.box((-1, -1, -1), 2, 2, 2)
    open_cyl = prim.cylin((0, 0, 2), (0, 0, -4), 0.5, 0, 32)
    capped = prim.cylin((0, 0, 2), (0, 0, -4), 0.5, 3, 32)
    for op in (boo.INTERSECTION, boo.DIFFERENCE):
        a = polyops.volume(boo.boolean(box, open_cyl, op))
        b = polyops.volume(boo.boolean(box, capped, op))
        assert a == pytest.approx(b, rel=1e-12)
    assert polyops.volume(boo.boolean(box, open_cyl, boo.INTERSECTION)) == pytest.approx(
        2 * 32 / 2 * 0.25 * np.sin(2 * np.pi / 32), rel=1e-9)   # the inscribed 32-gon prism


def test_hole_that_would_show_is_still_an_error():
    box = prim.box((-1, -1, -1), 2, 2, 2)
    short_open = prim.cylin((0, 0, -0.5), (0, 0, 1), 0.5, 0, 16)   # its ends are inside the box
    with pytest.raises(boo.BooleanError, match="right operand is not a closed solid: 32 boundary edges"):
        boo.boolean(box, short_open, boo.UNION)


def test_lone_polygon_cuts_like_a_half_space():
    out, v = run_vars(
        'p = poly(list(point(0, -2, -2), point(0, -2, 2), point(0, 2, 2), point(0, 2, -2)), false);\n'
        's = sphere(point(0, 0, 0), 1);\n'
        'a = s * p; b = s - p;\n'
        'printf("%.6f %.6f %.6f\\n", list(volume(a), volume(b), volume(s)));', "a", "b")
    va, vb, vs = map(float, out.split())
    assert va == pytest.approx(vs / 2, rel=1e-6) and vb == pytest.approx(vs / 2, rel=1e-6)
    # as in IRIT (checked against it): the vertices turn counter-clockwise seen from -x, so
    # the solid the polygon bounds is x < 0
    assert v["a"].verts[v["a"].index][:, 0].max() <= 1e-12
    assert v["b"].verts[v["b"].index][:, 0].min() >= -1e-12


def test_open_surface_that_would_show_is_an_error():
    with pytest.raises(IritError, match="not a closed solid"):
        run_vars("a = box(point(-1, -1, -1), 2, 2, 2) + planesrf(-0.5, -0.5, 0.5, 0.5);")
