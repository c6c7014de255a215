"""Polygonal built-ins and Boolean operators, end to end through the interpreter."""
import math

import numpy as np
import pytest

from irilike.geom import polyops
from irilike.lang.builtins import lookup
from irilike.lang.errors import IritError
from irilike.lang.state import State
from irilike.library import primitives as libprim
from irilike.model.geom import PolyObj
from irilike.model.values import Point, Vector


def test_every_builtin_has_help():
    for name in ["box", "gbox", "cone", "con2", "cylin", "sphere", "torus", "poly", "circpoly",
                 "convex", "triangl", "mergepoly", "bbox", "area", "volume"]:
        b = lookup(name)
        assert b is not None and b.help.lower().startswith(name + "(")


def test_primitives_follow_resolution(run):
    st = run("""resolution = 12;
c = cylin(vector(0, 0, 0), vector(0, 0, 1), 1, 3);
s = sphere(point(0, 0, 0), 1);
k = cone(point(0, 0, 0), vector(0, 0, 2), 1, 1);
t = torus(point(0, 0, 0), vector(0, 0, 1), 2, 0.5);
p = circpoly(vector(0, 0, 1), point(0, 0, 0), 1);""")
    assert st.get("c").n_records == 14
    assert len(st.get("s").verts) == 5 * 12 + 2
    assert st.get("k").n_records == 13
    assert st.get("t").n_records == 144
    assert len(st.get("p").verts) == 12


def test_irit_csg_demo_in_the_language(run):
    st = run("""resolution = 32;
b = box(vector(-1, -0.6, -0.25), 2, 1.2, 0.5);
c = con2(vector(0, 0, -1.5), vector(0, 0, 3), 0.7, 0.3, 3);
r1 = b - c; r2 = c - b; r3 = b + c; r4 = b * c;
v = list(volume(r1), volume(r2), volume(r3), volume(r4), volume(b), volume(c));""")
    v1, v2, v3, v4, vb, vc = st.get("v").items
    assert v4 > 0.3 and v1 == pytest.approx(vb - v4) and v2 == pytest.approx(vc - v4)
    assert v3 == pytest.approx(vb + vc - v4)
    for name in ("r1", "r2", "r3", "r4"):
        assert polyops.edge_stats(polyops.weld(st.get(name))) == (0, 0)


def test_transforms_inside_out_and_merge(run):
    st = run("""a = box(vector(0, 0, 0), 1, 1, 1) * trans(vector(0.5, 0, 0)) * rotz(90);
n = -a;
m = a ^ box(vector(5, 5, 5), 1, 1, 1);
x = box(vector(0, 0, 0), 2, 2, 2) * -sphere(point(1, 1, 1), 0.5);
y = box(vector(0, 0, 0), 2, 2, 2) - sphere(point(1, 1, 1), 0.5);""")
    assert polyops.volume(st.get("a")) == pytest.approx(1.0)
    assert polyops.volume(st.get("n")) == pytest.approx(-1.0)
    assert st.get("m").n_records == 12 and set(st.get("m").source) == {0, 1}
    assert polyops.volume(st.get("x")) == pytest.approx(polyops.volume(st.get("y")))


def test_boolean_errors_name_the_operand_and_the_session_goes_on(run):
    run("a = box(vector(0, 0, 0), 1, 1, 1); open = cylin(vector(0, 0, 0), vector(0, 0, 1), 0.2, 0);")
    # a sheet whose edges pass through the box: IRIT's Boolean fails there too
    with pytest.raises(IritError, match="meets the open right operand are not closed"):
        run("c = a - poly(list(point(0.5, 0.5, 0.5), point(2, 0.5, 0.5), point(2, 2, 0.5), "
            "point(0.5, 2, 0.5)), false);")
    with pytest.raises(IritError, match="left operand is a polyline object"):
        run("c = poly(list(point(0, 0, 0), point(1, 1, 1)), true) * a;")
    # an empty result is still an operand, as in IRIT: nothing united with a is a
    st = run("e = a * (a * trans(vector(5, 0, 0))); f = e + a;")
    assert polyops.volume(st.get("f")) == pytest.approx(1.0) and st.get("e").n_records == 0
    st = run("ok = a + a * trans(vector(0.5, 0, 0));")
    assert polyops.volume(st.get("ok")) == pytest.approx(1.5)


def test_poly_builtin_accepts_points_vectors_ctlpts(run):
    st = run("""p = poly(list(point(0, 0, 0), vector(1, 0, 0), ctlpt(E2, 1, 1)), false);
l = poly(list(point(0, 0, 0), point(0, 0, 1)), true);""")
    p = st.get("p")
    assert p.kind == "polygons" and np.allclose(p.planes[0], [0, 0, -1, 0])
    assert st.get("l").kind == "polylines"
    with pytest.raises(IritError, match="item 2 of the list is number"):
        run("q = poly(list(point(0, 0, 0), 3, point(1, 1, 1)), false);")


def test_argument_errors_point_at_the_argument():
    st = State()
    with pytest.raises(IritError) as e:
        lookup("cylin").func(st, Point(0, 0, 0), Vector(0, 0, 0), 1.0, 3.0)
    assert e.value.arg == 1
    with pytest.raises(IritError) as e:
        lookup("con2").func(st, Point(0, 0, 0), Vector(0, 0, 1), 1.0, 1.0, 7.0)
    assert e.value.arg == 4 and "caps" in e.value.message
    with pytest.raises(IritError) as e:
        lookup("sphere").func(st, Point(0, 0, 0), -2.0)
    assert e.value.arg == 1
    with pytest.raises(IritError) as e:
        lookup("torus").func(st, Point(0, 0, 0), Vector(0, 0, 1), 1.0, 2.0)
    assert e.value.arg == 2
    with pytest.raises(IritError) as e:
        lookup("box").func(st, Point(0, 0, 0), 1.0, 0.0, 1.0)
    assert e.value.arg == 2


def test_utilities(run):
    st = run("""b = box(vector(0, 0, 0), 1, 2, 3);
bb = bbox(b);
ar = area(b); vo = volume(b);
t = triangl(b, 0);
L = poly(list(point(0, 0, 0), point(2, 0, 0), point(2, 1, 0), point(1, 1, 0), point(1, 2, 0), point(0, 2, 0)), false);
cx = convex(L);
m = mergepoly(list(b, b * trans(vector(3, 0, 0))));
bl = bbox(list(b, point(-1, 9, 0)));""")
    assert st.get("bb").items == [0.0, 1.0, 0.0, 2.0, 0.0, 3.0]
    assert st.get("ar") == pytest.approx(22.0) and st.get("vo") == pytest.approx(6.0)
    assert st.get("t").n_records == 12 and st.get("t").is_triangles()
    assert st.get("cx").n_records == 2
    assert st.get("m").n_records == 12
    assert st.get("bl").items == [-1.0, 1.0, 0.0, 9.0, 0.0, 3.0]
    with pytest.raises(IritError, match="mergepoly: item 2"):
        run("z = mergepoly(list(b, 4));")
    with pytest.raises(IritError, match="needs a polygonal object"):
        run("z = area(poly(list(point(0, 0, 0), point(1, 1, 1)), true));")


def test_extrude_and_surfrev_helpers():
    st = State()
    st.set("resolution", 16.0)
    tri = PolyObj("polygons", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [0, 3], [0, 1, 2])
    tri.set_attr("color", 3.0)
    e = libprim.extrude_poly(st, tri, Vector(0, 0, 2), 3.0)
    assert polyops.volume(e) == pytest.approx(1.0) and e.get_attr("color") == 3.0
    with pytest.raises(IritError) as err:
        libprim.extrude_poly(st, tri, Vector(1, 0, 0), 3.0)
    assert err.value.arg == 1
    sq = PolyObj("polygons", [[2, 0, 0], [3, 0, 0], [3, 0, 1], [2, 0, 1]], [0, 4], [0, 1, 2, 3])
    r = libprim.surfrev_poly(st, sq)
    assert polyops.volume(r) == pytest.approx(16 * math.sin(2 * math.pi / 16) * 2.5)
    assert polyops.edge_stats(r) == (0, 0)


def test_platonic_solids(run):
    st = run('include("platonic.irs");')
    want = {"tetra": (4, 8 / (9 * math.sqrt(3))), "cube": (6, (2 / math.sqrt(3)) ** 3),
            "octa": (8, 4 / 3), "dodeca": (12, 2.785163863), "icosa": (20, 2.536150710)}
    for name, (faces, v) in want.items():
        o = st.get(name)
        assert o.n_records == faces
        assert polyops.volume(o) == pytest.approx(v, rel=1e-8)
        assert np.allclose(np.linalg.norm(o.verts, axis=1), 1.0)
        assert polyops.edge_stats(polyops.weld(o)) == (0, 0)
    st = run("u = cube + octa; i = cube * octa;")
    assert polyops.volume(st.get("u")) + polyops.volume(st.get("i")) == pytest.approx(
        (2 / math.sqrt(3)) ** 3 + 4 / 3, rel=1e-9)


def test_extrude_surfrev_and_mesh_files_in_the_language(run, tmp_path):
    stl = str(tmp_path / "part.stl")
    st = run(f"""resolution = 16;
t = poly(list(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0)), false);
e = extrude(t, vector(0, 0, 2), 3);
s = surfrev(poly(list(point(2, 0, 0), point(3, 0, 0), point(3, 0, 1), point(2, 0, 1)), false));
both = e + s;
save("{stl}", both);
back = load("{stl}");""")
    assert polyops.volume(st.get("e")) == pytest.approx(1.0)
    want_s = 16 * math.sin(2 * math.pi / 16) * 2.5
    assert polyops.volume(st.get("s")) == pytest.approx(want_s)
    assert polyops.volume(st.get("back")) == pytest.approx(1.0 + want_s, rel=1e-6)
    with pytest.raises(IritError, match="lies in the polygon's plane"):
        run("bad = extrude(t, vector(1, 0, 0), 3);")
    with pytest.raises(IritError, match="polygons only"):
        run(f'save("{tmp_path / "l.stl"}", poly(list(point(0, 0, 0), point(1, 0, 0)), true));')


def test_bbox_of_freeforms_uses_control_points(run):
    st = run("c = cbezier(list(ctlpt(E3, 0, 0, 0), ctlpt(P3, 2, 2, 4, 2), ctlpt(E3, 3, -1, 0)));"
             "b = bbox(c);")
    assert st.get("b").items == [0.0, 3.0, -1.0, 2.0, 0.0, 1.0]
