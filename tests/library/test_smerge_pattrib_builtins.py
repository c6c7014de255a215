"""smerge and pattrib as the scripts call them (IRIT's bezier.irt and cube.irt use them)."""
import numpy as np
import pytest

from irilike.lang.builtins import lookup
from irilike.lang.errors import IritError
from irilike.model.geom import PolyObj, Surface
from irilike.model.values import UNDEF, CtlPt

PATCHES = """
s1 = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0.5), ctlpt(E3, 2, 0, 0)),
                  list(ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 1, 1), ctlpt(E3, 2, 1, 0.2))));
s2 = sbezier(list(list(ctlpt(E3, 2, 0, 0), ctlpt(E3, 3, 0, -0.5), ctlpt(E3, 4, 0, 0)),
                  list(ctlpt(E3, 2, 1, 0.2), ctlpt(E3, 3, 1, 1), ctlpt(E3, 4, 1, 0))));
"""


def _xyz(v):
    return np.asarray(v.coords if isinstance(v, CtlPt) else v.xyz)


def test_smerge_col_same_edge_mesh_and_evaluation(run):
    st = run(PATCHES + """attrib(s1, "tag", 7);
m = smerge(s1, s2, col, true);
a = seval(m, 0.3, 0.6); b = seval(s1, 0.3, 0.6);
c = seval(m, 1.7, 0.2); d = seval(s2, 0.7, 0.2);
kv = ffkntvec(m);""")
    m = st.get("m")
    assert isinstance(m, Surface) and m.orders == (3, 2) and m.size == (5, 2)
    np.testing.assert_allclose(m.ctlpts[0, :, 0], [0, 1, 2, 3, 4])
    np.testing.assert_allclose(_xyz(st.get("a")), _xyz(st.get("b")), atol=1e-12)
    np.testing.assert_allclose(_xyz(st.get("c")), _xyz(st.get("d")), atol=1e-12)
    assert [x for x in st.get("kv").items[0].items] == [0, 0, 0, 1, 1, 2, 2, 2]
    assert m.get_attr("tag") == 7.0


def test_smerge_row_without_same_edge_keeps_both_edges(run):
    st = run(PATCHES + """m = smerge(s1, s2 * trans(vector(0, 2, 0)), row, false);
a = seval(m, 0.4, 0.25); b = seval(s1, 0.4, 0.25);
c = seval(m, 0.4, 2.75); d = seval(s2 * trans(vector(0, 2, 0)), 0.4, 0.75);""")
    m = st.get("m")
    assert m.size == (3, 4) and m.orders == (3, 2)
    np.testing.assert_allclose(m.knots_v, [0, 0, 1, 2, 3, 3])
    np.testing.assert_allclose(_xyz(st.get("a")), _xyz(st.get("b")), atol=1e-12)
    np.testing.assert_allclose(_xyz(st.get("c")), _xyz(st.get("d")), atol=1e-12)


@pytest.mark.parametrize("src, msg", [
    ("m = smerge(s1, s2, 5, true);", "smerge: argument 3 must be ROW or COL"),
    ("m = smerge(s1, circle(vector(0, 0, 0), 1), col, true);", "argument 2 (srf2) must be surface"),
    ("m = smerge(s1, srefine(s2, row, false, list(0.5)), col, true);",
     "srf1 has 2 control points along v, srf2 has 3"),
])
def test_smerge_errors(run, src, msg):
    with pytest.raises(IritError) as e:
        run(PATCHES + src)
    assert msg in e.value.format(caret=False)


def test_smerge_and_pattrib_have_help_and_signatures():
    assert lookup("smerge").signature() == "smerge(srf1, srf2, dir, same_edge)"
    assert lookup("pattrib").signature() == "pattrib(poly, index, name, value)"
    assert "ruled" in lookup("smerge").help and "nil()" in lookup("pattrib").help


TRI = 'f = poly(list(vector(0, 0, 0), vector(1, 0, 0), vector(1, 1, 0)), false);\n'


def test_pattrib_sets_exactly_that_vertex_in_place(run):
    st = run(TRI + """old = f;
a = pattrib(f, 1, "rgb", "255,0,0");
b = pattrib(f, 2, "Weight", 0.5);
q1 = pattrib(f, 1, "RGB", nil()); q2 = pattrib(f, 2, "weight", nil());
q3 = pattrib(f, 0, "rgb", nil()); q4 = pattrib(a, 2, "weight", nil());""")
    f = st.get("f")
    assert f.corner_attrs == {1: {"rgb": ("rgb", "255,0,0")}, 2: {"weight": ("Weight", 0.5)}}
    assert st.get("q1") == "255,0,0" and st.get("q2") == 0.5
    assert st.get("q3") is UNDEF
    assert st.get("q4") is UNDEF                 # a was copied before "Weight" was set
    assert isinstance(st.get("a"), PolyObj)
    assert not st.get("old").corner_attrs        # copies made earlier are not changed


def test_pattrib_counts_vertices_of_all_polygons(run):
    st = run("""b = box(vector(0, 0, 0), 1, 1, 1);
x = pattrib(b, 5, "mark", 1);""")
    b = st.get("b")
    assert b.corner_attrs == {5: {"mark": ("mark", 1.0)}}
    rec = int(np.searchsorted(b.offsets, 5, side="right") - 1)
    assert rec == 1 and b.offsets[1] <= 5 < b.offsets[2]   # a vertex of exactly one polygon
    assert not b.rec_attrs


def test_pattrib_survives_save_and_load(run, tmp_path):
    path = str(tmp_path / "tri").replace("\\", "/")
    st = run(TRI + f"""a = pattrib(f, 1, "rgb", "255,0,0");
a = pattrib(f, 2, "w", 3);
save("{path}", f);
g = load("{path}");
r = pattrib(g, 1, "rgb", nil()); w = pattrib(g, 2, "w", nil()); z = pattrib(g, 0, "w", nil());""")
    assert st.get("r") == "255,0,0" and st.get("w") == 3.0 and st.get("z") is UNDEF


@pytest.mark.parametrize("src, msg", [
    (TRI + 'a = pattrib(f, 3, "rgb", "1");', "pattrib: vertex index 3 is out of range (0..2)"),
    (TRI + 'a = pattrib(f, 0.5, "rgb", "1");', "vertex index 0.5 is out of range"),
    (TRI + 'a = pattrib(f, 0, "rgb", vector(1, 2, 3));', "must be a number or a string"),
    (TRI + 'a = pattrib(f, 0, "", 1);', "pattrib: the attribute name is empty"),
    ('a = pattrib(circle(vector(0, 0, 0), 1), 0, "x", 1);', "argument 1 (poly) must be poly"),
])
def test_pattrib_errors(run, src, msg):
    with pytest.raises(IritError) as e:
        run(src)
    assert msg in e.value.format(caret=False)
