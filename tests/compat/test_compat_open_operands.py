"""Booleans with IRIT's open operands: uncapped primitives and lone polygons."""
from __future__ import annotations

import numpy as np
import pytest
from tests.compat.compat_helpers import run_vars

from irilike.geom import booleans as boo
from irilike.geom import polyops
from irilike.geom import primitives as prim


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


def test_open_operand_inside_the_other_is_disjoint_as_in_irit():
    # IRIT, for surfaces that never cross: the union is both, intersection and
    # difference are empty (checked against IRIT: 22 polygons, then none)
    box = prim.box((-1, -1, -1), 2, 2, 2)
    short_open = prim.cylin((0, 0, -0.5), (0, 0, 1), 0.5, 0, 16)   # its ends are inside the box
    both = boo.boolean(box, short_open, boo.UNION)
    assert both.n_records == 6 + 16
    assert boo.boolean(box, short_open, boo.INTERSECTION).n_records == 0
    assert boo.boolean(box, short_open, boo.DIFFERENCE).n_records == 0


def _sixteen_gon_side(r: float, h: float) -> float:
    return 16 * 2 * r * np.sin(np.pi / 16) * h


def _sixteen_gon(r: float) -> float:
    return 16 * 0.5 * r * r * np.sin(2 * np.pi / 16)


def test_open_cylinder_with_one_end_inside_the_box():
    # as IRIT gives them (areas 26.3561 and 3.8868 there, 16 sides): the tube's end in
    # the box leaves the result open, the caps that closed it are not in the result
    box = prim.box((-1, -1, -1), 2, 2, 2)
    half_in = prim.cylin((0, 0, 0), (0, 0, 2), 0.5, 0, 16)
    side, disk = _sixteen_gon_side(0.5, 1.0), _sixteen_gon(0.5)
    dif = boo.boolean(box, half_in, boo.DIFFERENCE)
    assert polyops.area(dif) == pytest.approx(24 - disk + side, rel=1e-9)
    assert polyops.area(dif) == pytest.approx(26.3561, abs=1e-4)
    inter = boo.boolean(box, half_in, boo.INTERSECTION)
    assert polyops.area(inter) == pytest.approx(side + disk, rel=1e-9)
    lo, hi = polyops.bbox(inter)
    assert lo[2] == pytest.approx(0.0) and hi[2] == pytest.approx(1.0)
    uni = boo.boolean(box, half_in, boo.UNION)
    assert polyops.area(uni) == pytest.approx(24 - disk + side, rel=1e-9)
    assert polyops.bbox(uni)[1][2] == pytest.approx(2.0)
    out = boo.boolean(half_in, box, boo.DIFFERENCE)    # the tube above the box, the disk under it
    assert polyops.area(out) == pytest.approx(side + disk, rel=1e-9)
    assert polyops.bbox(out)[0][2] == pytest.approx(1.0)


def test_union_with_a_lone_polygon_has_no_prism_faces():
    # IRIT: the box's half behind the polygon and the polygon around it, 24 of area
    out, v = run_vars(
        'b = box(vector(-1, -1, -1), 2, 2, 2);\n'
        'p = poly(list(point(-2, -2, 0), point(2, -2, 0), point(2, 2, 0), point(-2, 2, 0)), false);\n'
        'u = b + p; d = b - p;\n'
        'printf("%.6f %.6f\\n", list(area(u), volume(d)));', "u", "d")
    assert [float(x) for x in out.split()] == pytest.approx([24.0, 4.0])
    lo, hi = polyops.bbox(v["u"])
    assert (lo[2], hi[2]) == pytest.approx((-1.0, 0.0))
    assert polyops.bbox(v["d"])[1][2] == pytest.approx(0.0)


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


def test_open_surface_inside_a_solid_is_merged_by_a_union():
    # IRIT: no crossing, so the union holds both (7 polygons there)
    _, v = run_vars("a = box(point(-1, -1, -1), 2, 2, 2) + planesrf(-0.5, -0.5, 0.5, 0.5);", "a")
    assert polyops.area(v["a"]) == pytest.approx(25.0)
