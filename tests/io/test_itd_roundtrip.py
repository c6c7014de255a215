"""Round trips through the IRIT data-file writer and reader: every object kind, bit exact."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from irilike.io.itd import dumps_itd, format_numbers, load_itd, loads_itd, save_itd
from irilike.model.geom import Curve, PolyObj, Surface
from irilike.model.values import CtlPt, IritList, Matrix, Plane, Point, Vector
from support import as_read_back


def bits(a) -> np.ndarray:
    return np.asarray(a, dtype=np.float64).view(np.int64)


def same_bits(a, b) -> bool:
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(bits(a), bits(b))


def once(obj):
    out = loads_itd(dumps_itd(obj))
    assert len(out) == 1
    return out[0]


finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@given(st.lists(finite, min_size=1, max_size=50))
@settings(max_examples=200, deadline=None)
def test_numbers_format_exactly(xs):
    back = np.array([float(s) for s in format_numbers(xs)])
    assert same_bits(back, xs)


def test_number_format_is_short_and_plain():
    assert format_numbers([0.0, -0.0, 1.0, 0.5, 1.61803, 1e-7, 100.0, -7.071068e-05]) == \
        ["0", "-0", "1", "0.5", "1.61803", "0.0000001", "100", "-0.00007071068"]
    assert format_numbers([1 / 3], digits=6) == ["0.333333"]
    # digits rounds the fraction only: the integer part is always written whole
    assert format_numbers([123456.789, 12.3456], digits=4) == ["123457", "12.35"]


def test_non_finite_numbers_are_refused():
    from irilike.lang.errors import IritError
    with pytest.raises(IritError, match="not finite"):
        dumps_itd(Point(0, float("nan"), 0))


@given(finite)
@settings(max_examples=100, deadline=None)
def test_number_object(x):
    assert same_bits(once(x), x)


def test_string_object():
    assert once("hello world [x] # not a comment") == "hello world [x] # not a comment"
    assert once("") == ""


@given(st.tuples(finite, finite, finite), st.sampled_from([Point, Vector]))
@settings(max_examples=60, deadline=None)
def test_point_vector(xyz, cls):
    v = cls(*xyz)
    v.name = "P1"
    w = once(v)
    assert type(w) is cls and w.name == "P1" and same_bits(w.xyz, v.xyz)


def test_plane_ctlpt_matrix():
    pl = once(Plane(0.1, 0.2, 0.3, -4.5))
    assert isinstance(pl, Plane) and same_bits(pl.xyz, [0.1, 0.2, 0.3, -4.5])
    for pt, coords in (("E2", [1.5, -2.25]), ("P3", [0.5, 0.1, 0.2, 0.3]), ("E1", [7.0])):
        c = once(CtlPt(pt, coords))
        assert isinstance(c, CtlPt) and c.ptype == pt and same_bits(c.coords, coords)
    m = np.arange(16, dtype=float).reshape(4, 4) / 7.0
    mm = once(Matrix(m))
    assert isinstance(mm, Matrix) and same_bits(mm.m, m)


@given(hnp.arrays(np.float64, st.tuples(st.integers(1, 6), st.just(3)), elements=finite),
       st.booleans(), st.booleans())
@settings(max_examples=60, deadline=None)
def test_polygons_with_planes_normals_internal(v, with_normals, with_internal):
    n = len(v)
    counts = [n]
    kw = {}
    kw["planes"] = np.array([[0.25, -0.5, 1.0 / 3.0, 2.0]])
    if with_normals:
        kw["normals"] = v[::-1].copy()
    if with_internal:
        kw["internal"] = np.arange(n) % 2 == 0
    p = PolyObj("polygons", v, np.cumsum([0] + counts), np.arange(n), **kw)
    q = once(p)
    want = as_read_back(p)
    assert q.kind == "polygons" and same_bits(q.verts, want.verts)
    assert same_bits(q.offsets, p.offsets.astype(float))
    assert same_bits(q.planes, kw["planes"])
    if with_normals:
        assert same_bits(q.normals, want.normals)
    else:
        assert q.normals is None
    if with_internal and kw["internal"].any():
        assert np.array_equal(q.internal, want.internal)
    else:
        assert q.internal is None or not q.internal.any()


def test_shared_vertices_are_written_per_corner():
    p = PolyObj.from_triangles(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.]]),
                               [[0, 1, 2], [1, 3, 2]])
    q = once(p)
    assert q.n_records == 2 and len(q.verts) == 6
    assert same_bits(q.verts, p.verts[p.index])


def test_polylines_and_pointlists_and_record_attributes():
    pl = PolyObj.from_records("polylines", [np.zeros((2, 3)), np.ones((3, 3)) * 0.1])
    pl.rec_attrs = {1: {"dash": ("Dash", "5 5"), "w": ("w", 0.5)}}
    pl.corner_attrs = {0: {"uvvals": ("uvvals", "0.5 0.25")}}
    q = once(pl)
    assert q.kind == "polylines" and list(q.counts()) == [2, 3]
    assert q.rec_attrs == {1: {"dash": ("Dash", "5 5"), "w": ("w", 0.5)}}
    assert q.corner_attrs == {0: {"uvvals": ("uvvals", "0.5 0.25")}}
    pts = PolyObj.from_records("points", [np.array([[1, 2, 3.]])])
    r = once(pts)
    assert r.kind == "points" and same_bits(r.verts, [[1, 2, 3]])


def test_bezier_and_bspline_curves():
    cb = Curve(3, "E2", [[0, 0], [0.5, 1], [1, 0.1]])
    c = once(cb)
    assert c.is_bezier and c.order == 3 and same_bits(c.ctlpts, cb.ctlpts)
    kv = [0, 0, 0, 0.25, 0.5, 1, 1, 1]
    bs = Curve(3, "P3", np.arange(20, dtype=float).reshape(5, 4) / 3 + 1, kv)
    c = once(bs)
    assert c.order == 3 and c.ptype == "P3" and not c.periodic
    assert same_bits(c.knots, kv) and same_bits(c.ctlpts, bs.ctlpts)
    per = Curve(3, "E3", np.eye(3) * 0.7, np.arange(3 + 2 * 3 - 1, dtype=float), periodic=True)
    c = once(per)
    assert c.periodic and same_bits(c.knots, per.knots) and same_bits(c.ctlpts, per.ctlpts)
    assert "[KVP" in dumps_itd(per)


def test_surfaces():
    rng = np.random.default_rng(3)
    bz = Surface((3, 2), "E3", rng.standard_normal((2, 3, 3)))
    s = once(bz)
    assert s.is_bezier and s.orders == (3, 2) and same_bits(s.ctlpts, bz.ctlpts)
    bs = Surface((2, 3), "P3", rng.standard_normal((4, 3, 4)), [0, 0, 0.5, 1, 1],
                 np.arange(4 + 2 * 3 - 1, dtype=float), periodic_v=True)
    s = once(bs)
    assert s.orders == (2, 3) and s.size == (3, 4) and s.periodic_v and not s.periodic_u
    assert same_bits(s.ctlpts, bs.ctlpts) and same_bits(s.knots_u, bs.knots_u)
    assert same_bits(s.knots_v, bs.knots_v)


def test_nested_lists_names_and_attribute_kinds():
    inner = IritList([Point(1, 2, 3), 4.0, "str"])
    inner.name = "inner"
    inner.set_attr("Color", 4.0)
    sub = Vector(1, 0, 0)
    sub.name = "arrow"
    top = IritList([inner, IritList(), sub])
    top.name = "top"
    top.set_attr("label", "a \"quoted\" word")
    top.set_attr("empty", "")
    top.set_attr("speed", Vector(0.5, 0.25, 0))
    t = once(top)
    assert isinstance(t, IritList) and t.name == "top" and len(t.items) == 3
    assert t.get_attr("label") == "a 'quoted' word"  # the format cannot hold '"'
    assert t.get_attr("empty") == ""
    sp = t.get_attr("speed")
    assert isinstance(sp, Vector) and same_bits(sp.xyz, [0.5, 0.25, 0])
    i = t.items[0]
    assert i.name == "inner" and i.get_attr("color") == 4.0
    assert [n for n, _ in i.attr_items()] == ["Color"]
    assert isinstance(i.items[0], Point) and i.items[1] == 4.0 and i.items[2] == "str"
    assert isinstance(t.items[1], IritList) and t.items[1].items == []
    assert t.items[2].name == "arrow"


@pytest.mark.parametrize("name", ["model.itd", "model.itd.gz"])
def test_save_load_files_atomic(tmp_path, name):
    p = PolyObj.from_records("polygons", [np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.]])])
    p.name = "TRI"
    path = str(tmp_path / name)
    save_itd(path, p)
    raw = open(path, "rb").read()
    assert (raw[:2] == b"\x1f\x8b") == name.endswith(".gz")
    q = load_itd(path)
    assert len(q) == 1 and q[0].name == "TRI" and same_bits(q[0].verts, p.verts)
    assert sorted(f.name for f in tmp_path.iterdir()) == [name]  # no temporary left


def test_unwritable_value_and_path(tmp_path):
    from irilike.lang.errors import IritError
    with pytest.raises(IritError, match="cannot write a value"):
        dumps_itd(object())
    with pytest.raises(IritError, match="cannot write"):
        save_itd(str(tmp_path / "no" / "such" / "dir.itd"), 1.0)


def test_big_polyline_set_writes_fast_enough():
    import time
    rng = np.random.default_rng(0)
    n = 200_000
    p = PolyObj("polylines", rng.standard_normal((n, 3)), np.arange(0, n + 1, 2), np.arange(n))
    t = time.perf_counter()
    text = dumps_itd(p, digits=6)
    dt = time.perf_counter() - t
    q = once(p) if False else loads_itd(text)[0]
    assert q.n_records == n // 2
    assert np.allclose(q.verts, p.verts, rtol=1e-5, atol=1e-6)
    assert dt < 5.0, f"writing {n} vertices took {dt:.2f} s"


@st.composite
def poly_objects(draw):
    kind = draw(st.sampled_from(["polygons", "polylines", "points"]))
    counts = draw(st.lists(st.integers(0 if kind != "polygons" else 1, 5), min_size=1,
                           max_size=6))
    K = sum(counts)
    coords = st.floats(-1e6, 1e6, allow_nan=False, width=64)
    v = np.array(draw(st.lists(coords, min_size=3 * K, max_size=3 * K))).reshape(K, 3)
    kw = {}
    if kind == "polygons" and draw(st.booleans()):
        kw["planes"] = np.array(draw(st.lists(coords, min_size=4 * len(counts),
                                              max_size=4 * len(counts)))).reshape(-1, 4)
    if draw(st.booleans()):
        kw["normals"] = v[::-1] * 0.5
    if draw(st.booleans()):
        kw["internal"] = np.array(draw(st.lists(st.booleans(), min_size=K, max_size=K)), bool)
    p = PolyObj(kind, v, np.cumsum([0] + counts), np.arange(K), **kw)
    if draw(st.booleans()):
        p.rec_attrs = {draw(st.integers(0, len(counts) - 1)): {"tag": ("Tag", draw(coords))}}
    if K and draw(st.booleans()):
        p.corner_attrs = {draw(st.integers(0, K - 1)): {"uv": ("uv", "0.5 %d")}}
    return p


@given(poly_objects())
@settings(max_examples=150, deadline=None)
def test_any_poly_object_round_trips(p):
    q = once(p)
    p = as_read_back(p)
    assert q.kind == p.kind and np.array_equal(q.offsets, p.offsets)
    assert same_bits(q.verts, p.verts)
    for name in ("planes", "normals"):
        a, b = getattr(p, name), getattr(q, name)
        if a is not None and a.size == 0:
            a = None  # no vertices: nothing to write
        assert (a is None) == (b is None) and (a is None or same_bits(a, b))
    want = p.internal if p.internal is not None and p.internal.any() else None
    got = q.internal if q.internal is not None and q.internal.any() else None
    assert (want is None) == (got is None) and (want is None or np.array_equal(want, got))
    assert (q.rec_attrs or {}) == (p.rec_attrs or {})
    assert (q.corner_attrs or {}) == (p.corner_attrs or {})


def test_many_small_objects_batch_decoded_in_order():
    rng = np.random.default_rng(5)
    objs = []
    for i in range(300):
        kind = ["polygons", "polylines", "points"][i % 3]
        recs = [np.round(rng.standard_normal((3 + i % 2, 3)), 3) for _ in range(1 + i % 3)]
        p = PolyObj.from_records(kind, recs)
        p.name = f"O{i}"
        p.set_attr("idx", float(i))
        objs.append(p)
    inner = PolyObj.from_records("polylines", [np.ones((2, 3))])
    objs[7].rec_attrs = {0: {"sub": ("sub", inner)}}
    lst = IritList([IritList(objs[:100]), *objs[100:]])
    back = once(lst)
    flat = back.items[0].items + back.items[1:]
    assert len(flat) == 300
    for i, (p, q) in enumerate(zip(objs, flat)):
        assert q.name == f"O{i}" and q.get_attr("idx") == float(i) and q.kind == p.kind
        assert same_bits(q.verts, p.verts) and np.array_equal(q.offsets, p.offsets)
    sub = flat[7].rec_attrs[0]["sub"][1]
    assert isinstance(sub, PolyObj) and sub.kind == "polylines" and same_bits(sub.verts, np.ones((2, 3)))


def test_attributes_spelled_like_body_keywords():
    c = Curve(2, "E2", [[0, 0], [1, 1]])
    c.name = "C"
    for key in ("curve", "Plane", "object", "polygon", "number", "trimsrf"):
        c.set_attr(key, 1.5)
    c.set_attr("point", Point(1, 2, 3))
    back = once(c)
    assert isinstance(back, Curve) and back.name == "C"
    assert all(back.get_attr(k) == 1.5 for k in ("curve", "plane", "object", "polygon",
                                                  "number", "trimsrf"))
    assert isinstance(back.get_attr("point"), Point)
    # nameless: the body keyword starts the body
    (v,) = loads_itd("[OBJECT [COLOR 2] [PLANE 0 0 1 0.5]]")
    assert isinstance(v, Plane) and v.get_attr("color") == 2.0


attr_names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,12}", fullmatch=True)
attr_text = st.text(st.characters(blacklist_characters='"', blacklist_categories=("Cs",)),
                    max_size=30)


@given(st.dictionaries(attr_names, st.one_of(finite, attr_text), max_size=6), attr_text)
@settings(max_examples=150, deadline=None)
def test_attributes_and_strings_round_trip(attrs, text):
    v = Vector(1, 2, 3)
    v.name = "V"
    for k, x in attrs.items():
        v.set_attr(k, x)
    w = once(v)
    got = {k.lower(): x for k, x in w.attr_items()}
    want = {k.lower(): x for k, x in v.attr_items()}
    assert got.keys() == want.keys()
    for k, x in want.items():
        if isinstance(x, float):
            assert same_bits(got[k], x)
        else:
            assert got[k] == x
    assert once(text) == text
