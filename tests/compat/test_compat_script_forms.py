"""Forms IRIT's own scripts use that irilike once refused (our own small scripts,
expected values checked against IRIT's behaviour)."""
from __future__ import annotations

import pytest

from irilike.lang.errors import IritError
from support import run


def test_numbers_join_strings_by_float_format():
    # IRIT's default FloatFrmt is "%-16.14lg": a number is padded to 16 columns
    out = run('a = 0.5 ^ "|"; b = "x" ^ 3; printf("[%s][%s]\\n", list(a, b));')
    assert out == "[0.5             |][x" + "3".ljust(16) + "]\n"
    out = run('o = iritstate("FloatFrmt", "%-.4g"); a = (1 / 3) ^ " " ^ 2;'
              'printf("[%s]\\n", list(a));')
    assert out == "[0.3333 2]\n"
    with pytest.raises(IritError, match="FloatFrmt"):
        run('o = iritstate("FloatFrmt", "%s"); a = 1 ^ "";')


def test_bezier_of_one_point_is_a_constant_curve():
    out = run('r = cbezier(list(ctlpt(E1, 2.5))); printf("%g %g\\n",'
              ' list(coord(ceval(r, 0), 1), coord(ceval(r, 0.7), 1)));')
    assert out == "2.5 2.5\n"
    with pytest.raises(IritError, match="at least one control point"):
        run("r = cbezier(nil());")


def test_mergepoly_of_nothing_is_an_empty_object():
    assert run('m = mergepoly(nil()); printf("%d\\n", list(sizeof(m)));') == "0\n"


def test_ruledsrf_of_polygons_is_their_side_walls():
    # a square and a smaller square above it, joined: with both caps a closed frustum
    out = run("""
f1 = poly(list(point(0, 0, 0), point(2, 0, 0), point(2, 2, 0), point(0, 2, 0)), false);
f2 = f1 * sc(0.5) * trans(vector(0.5, 0.5, 1));
walls = ruledsrf(f2, f1);
solid = walls ^ f1 ^ -f2;
printf("%d %.6f\\n", list(sizeof(walls), volume(solid)));
open = ruledsrf(poly(list(point(0, 0, 0), point(1, 0, 0), point(1, 1, 0)), true),
                poly(list(point(0, 0, 1), point(1, 0, 1), point(1, 1, 1)), true));
printf("%d\\n", list(sizeof(open)));
""")
    # frustum of squares 2 and 1 over height 1: h/3 (A1 + A2 + sqrt(A1 A2)) = 7/3
    assert out == "4 2.333333\n2\n"
    with pytest.raises(IritError, match="3 and 4 vertices"):
        run("r = ruledsrf(poly(list(point(0, 0, 0), point(1, 0, 0), point(1, 1, 0)), false),"
            " poly(list(point(0, 0, 0), point(1, 0, 0), point(1, 1, 0), point(0, 1, 0)), false));")
    with pytest.raises(IritError, match="two curves or two polygonal"):
        run("r = ruledsrf(poly(list(point(0, 0, 0), point(1, 0, 0)), true),"
            " cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0))));")


def test_coord_of_a_matrix_reads_row_by_row():
    out = run('m = tx(10) * ty(20); printf("%g %g %g\\n", list(coord(m, 12), coord(m, 13), coord(m, 15)));')
    assert out == "10 20 1\n"
    with pytest.raises(IritError, match=r"out of range \(0..15\)"):
        run("x = coord(tx(1), 16);")


def test_spheresrf_domain_and_poles_as_in_irit():
    # IRIT's spheresrf(r): u in [0, 4] around Z, v in [0, 2] from the south pole up
    out = run('s = spheresrf(2); d = pdomain(s);'
              'printf("%g %g %g %g\\n", list(nth(d, 1), nth(d, 2), nth(d, 3), nth(d, 4)));'
              'p = coerce(seval(s, 1, 0.5), point_type);'
              'printf("%.4f %.4f %.4f %.4f\\n", list(coord(coerce(seval(s, 0, 0), point_type), 2),'
              ' coord(p, 1), coord(p, 2), coord(coerce(seval(s, 3, 2), point_type), 2)));')
    assert out == "0 4 0 2\n-2.0000 -1.4142 -1.4142 2.0000\n"


def test_sweep_along_an_axis_that_starts_with_a_repeated_point():
    # the axis leaves its first point along +z although its first derivative there is 0:
    # the swept circle's first row must lie in the plane z = 0, around the start
    out = run("""
ax = cbspline(3, list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 0, 1),
                      ctlpt(E3, 1, 0, 2)), list(kv_open));
s = swpsclsrf(circle(point(0, 0, 0), 0.5), ax, 1, off, 0);
c = csurface(s, row, nth(pdomain(s), 3));
b = bbox(c);
printf("%.6f %.6f %.6f %.6f\\n", list(nth(b, 5), nth(b, 6), nth(b, 1), nth(b, 2)));
""")
    assert out == "0.000000 0.000000 -0.500000 0.500000\n"


def test_load_of_a_list_defines_its_named_objects(tmp_path, monkeypatch):
    # as IRIT's load: the named items of a loaded list become variables again
    monkeypatch.chdir(tmp_path)
    out = run("""
aa = box(vector(0, 0, 0), 1, 2, 3);
bb = 7;
cc = sphere(vector(0, 0, 0), 1);
save("parts", list(aa, cc));
free(aa);
free(cc);
x = load("parts");
printf("%d %d %g %d\\n", list(thisobj("aa") == poly_type, thisobj("cc") == poly_type,
                              volume(aa), sizeof(x)));
""")
    assert out == "1 1 6 2\n"


def test_union_of_polylines_holds_them_all():
    # IRIT: polyline + polyline is both polylines in one object (plotter.irt's axes)
    out = run("""
a = poly(list(vector(0, 0, 0), vector(1, 0, 0)), true) + poly(list(vector(0, 0, 0), vector(0, 1, 0)), true);
b = a + poly(list(point(0, 0, 0), point(0, 0, 1)), true) + poly(list(point(1, 1, 1), point(2, 2, 2)), true);
printf("%d %d\\n", list(sizeof(a), sizeof(b)));
""")
    assert out == "2 4\n"
    with pytest.raises(IritError, match="polyline object, not a closed solid"):
        run("c = box(point(0, 0, 0), 1, 1, 1) + poly(list(point(0, 0, 0), point(1, 1, 1)), true);")


def test_cut_keeps_the_first_operands_boundary_outside_the_second():
    # IRIT's a / b: a's faces outside b, b's faces left out (an open result)
    out = run("""
a = box(vector(0, 0, 0), 2, 2, 2);
b = box(vector(1, 1, 1), 2, 2, 2);
c = a / b;
printf("%.6f %.6f\\n", list(area(c), area(a - b)));
""")
    assert out == "21.000000 24.000000\n"


def test_boolean_of_two_boolean_results():
    # both operands still in the Boolean engine's form (no plain polygon operand at all)
    out = run("""
a = box(vector(0, 0, 0), 1, 1, 1) + box(vector(0.5, 0, 0), 1, 1, 1);
c = box(vector(0.2, 0.2, 0.2), 0.3, 0.3, 3) + box(vector(0.7, 0.2, 0.2), 0.3, 0.3, 3);
x = a - c;
y = a / c;
printf("%.6f %.6f\\n", list(volume(x), area(y)));
""")
    # 1.5 - 2 * 0.3 * 0.3 * 0.8; the union's area 8 less the two holes in its top, 0.09 each
    assert out == "1.356000 7.820000\n"


def test_cut_of_an_open_object_by_convex_cutters():
    # a cut result is open; cutting it again clips its faces (lj8000's chains of cuts)
    out = run("""
a = box(vector(0, 0, 0), 2, 2, 2);
c1 = a / box(vector(1, 1, 1), 2, 2, 2);
c2 = c1 / box(vector(-1, -1, -1), 1.5, 1.5, 1.5);
c3 = c1 / (box(vector(-1, -1, -1), 1.5, 1.5, 1.5) ^ box(vector(1.5, -1, -1), 1, 1.5, 1.5));
c4 = a / (box(vector(1, 1, 1), 2, 2, 2) + box(vector(-1, -1, -1), 1.5, 1.5, 1.5));
printf("%.6f %.6f %.6f\\n", list(area(c2), area(c3), area(c4)));
""")
    # c2: three 0.5 x 0.5 squares less; c3: the second box also takes three unit-corner
    # squares of 0.5 x 0.5 from the faces at y = 0, z = 0 and x = 2 near (2, 0, 0)
    assert out == "20.250000 19.500000 20.250000\n"
    # a cutter that is not convex: the open object is closed for the cut instead (its hole
    # is far from the cutter), and the same three squares go
    out = run("a = box(vector(0, 0, 0), 2, 2, 2) / box(vector(1, 1, 1), 2, 2, 2);"
              "b = a / (box(vector(-1, -1, -1), 1.5, 1.5, 1.5) + box(vector(-1, -1, -1), 3, 0.5, 0.5));"
              'printf("%.6f\\n", list(area(b)));')
    assert out == "20.250000\n"


def test_uniform_knot_vectors_span_zero_to_one_as_in_irit():
    out = run("""
l = list(ctlpt(E1, 0), ctlpt(E1, 1), ctlpt(E1, 2), ctlpt(E1, 3), ctlpt(E1, 4));
a = cbspline(3, l, list(kv_open));
b = cbspline(3, l, list(kv_float));
c = cbspline(3, l, list(kv_periodic));
ka = nth(ffkntvec(a), 1);
kb = nth(ffkntvec(b), 1);
printf("%.4f %.4f %.4f %.4f\\n", list(nth(ka, 4), nth(ka, 5), nth(kb, 1), nth(kb, 8)));
printf("%g %g %g %g %g %g\\n", list(nth(pdomain(a), 1), nth(pdomain(a), 2), nth(pdomain(b), 1),
                                   nth(pdomain(b), 2), nth(pdomain(c), 1), nth(pdomain(c), 2)));
""")
    assert out == "0.3333 0.6667 -0.6667 1.6667\n0 1 0 1 0 1\n"


def test_sfromcrvs_keeps_the_domain_its_curves_share():
    # a closed polyline curve of 5 points runs over [0, 4]; so does the surface along it
    out = run("""
c = ctlpt(E3, 0, 0, 0) + ctlpt(E3, 1, 0, 0) + ctlpt(E3, 1, 1, 0) + ctlpt(E3, 0, 1, 0) + ctlpt(E3, 0, 0, 0);
s = sfromcrvs(list(c, c * tz(1), c * tz(2), c * tz(3)), 3, kv_open);
d = pdomain(s);
printf("%g %g %g %g\\n", list(nth(d, 1), nth(d, 2), nth(d, 3), nth(d, 4)));
""")
    assert out == "0 4 0 1\n"


def test_divide_at_a_domain_end_opens_a_floating_knot_vector():
    # IRIT divides at an end of the domain: the whole curve or surface, now clamped
    # there, and a piece that is only the end point (curve) or boundary curve (surface)
    out = run("""
c = cbspline(3, list(ctlpt(E1, 0), ctlpt(E1, 1), ctlpt(E1, 2), ctlpt(E1, 4)), list(0, 1, 2, 3, 4, 5, 6));
d = cdivide(c, 2);
a = nth(d, 2);
k = nth(ffkntvec(a), 1);
printf("%g %g %g %g\\n", list(coord(ceval(a, 2), 1), coord(ceval(nth(d, 1), 0.3), 1),
                              nth(k, 1), nth(k, 3)));
s = sbspline(3, 3, list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 1), ctlpt(E3, 2, 0, 0)),
                        list(ctlpt(E3, 0, 1, 1), ctlpt(E3, 1, 1, 2), ctlpt(E3, 2, 1, 1)),
                        list(ctlpt(E3, 0, 2, 0), ctlpt(E3, 1, 2, 1), ctlpt(E3, 2, 2, 0)),
                        list(ctlpt(E3, 0, 3, 1), ctlpt(E3, 1, 3, 0), ctlpt(E3, 2, 3, 1))),
             list(list(kv_open), list(1, 2, 3, 4, 5, 6, 7)));
e = sdivide(s, row, 4);
w = nth(e, 2);
p = coerce(seval(w, 0.5, 4), point_type);
q = coerce(seval(s, 0.5, 4), point_type);
printf("%g %g\\n", list(coord(p, 1) - coord(q, 1), coord(p, 2) - coord(q, 2)));
""")
    assert out == "0.5 0.5 2 2\n0 0\n"


def test_cylinsrf_is_irits_closed_cylinder():
    # bottom centre, two rims, top centre; v spaced 1, len / r, 1 (checked against IRIT)
    out = run("""
c = cylinsrf(2, 0.5);
d = pdomain(c);
p = coerce(seval(c, 1.3, 1.7), point_type);
b = coerce(seval(c, 0.7, 0), point_type);
printf("%g %g %g %g | %.6f %.6f %.6f | %g %g %g\\n", list(nth(d, 1), nth(d, 2), nth(d, 3), nth(d, 4),
       coord(p, 0), coord(p, 1), coord(p, 2), coord(b, 0), coord(b, 1), coord(b, 2)));
""")
    assert out == "0 4 0 6 | -0.220634 0.448688 0.350000 | 0 0 0\n"
