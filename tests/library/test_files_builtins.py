"""save / load built-ins: extensions, lists, view matrices, meshes, errors."""
from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np
import pytest

from irilike.lang.builtins import lookup
from irilike.lang.errors import IritError
from irilike.lang.state import State
from irilike.library.files import load_path, save_path
from irilike.library.setup import new_interpreter
from irilike.model.geom import PolyObj
from irilike.model.values import IritList, Matrix, Point

DATA = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"


@pytest.fixture()
def interp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    it = new_interpreter(State(out=out, err=out), load_init=False)
    it.out = out
    return it


def run(it, src: str) -> State:
    it.run_text(src, "<test>")
    return it.state


def test_save_adds_extension_and_load_reads_back(interp, tmp_path):
    st = run(interp, """p = point(1, 2.5, -3);
attrib(p, "color", 4);
save("pt", p);
q = load("pt");""")
    assert (tmp_path / "pt.itd").is_file()
    q = st.get("q")
    assert isinstance(q, Point) and list(q.xyz) == [1, 2.5, -3] and q.get_attr("color") == 4.0


def test_multi_object_file_gives_named_list(interp, tmp_path):
    (tmp_path / "two.itd").write_text("[OBJECT A [NUMBER 1]]\n[OBJECT B [POINT 1 2 3]]\n"
                                      "[OBJECT C [VECTOR 0 0 1]]\n")
    st = run(interp, 'l = load("two"); n = sizeof(l);')
    lst = st.get("l")
    assert isinstance(lst, IritList) and st.get("n") == 3.0
    assert lst.items[0] == 1.0 and lst.items[1].name == "B" and lst.items[2].name == "C"


def test_gz_both_ways(interp, tmp_path):
    st = run(interp, 'save("box.itd.gz", list(point(0, 0, 0), 7)); b = load("box.itd.gz");')
    assert (tmp_path / "box.itd.gz").read_bytes()[:2] == b"\x1f\x8b"
    b = st.get("b")
    assert isinstance(b, IritList) and b.items[1] == 7.0


def test_gz_found_without_extension(interp, tmp_path):
    run(interp, 'save("z.itd.gz", 5);')
    st = run(interp, 'v = load("z");')
    assert st.get("v") == 5.0


def test_loading_view_matrices_sets_the_view(interp):
    if not DATA.is_dir():
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"IRIT sample data missing at {DATA}")
        print(f"skipping: IRIT sample data not found at {DATA}")
        pytest.skip("IRIT sample data not found")
    path = str((DATA / "il_icsdr").resolve())
    st = run(interp, f'v0 = view_mat; ico = load("{path}");')
    vm, pm = st.get("view_mat"), st.get("prsp_mat")
    assert isinstance(vm, Matrix) and vm.m[0, 0] == -0.267437669
    assert isinstance(pm, Matrix) and pm.m[2, 3] == -0.35
    ico = st.get("ico")
    assert isinstance(ico, IritList) and [getattr(i, "name", None) for i in ico.items] == \
        ["VIEW_MAT", "PRSP_MAT", None]


def test_printf_data_format(interp):
    run(interp, 'printf("%Df", list(point(1, 2, 3)));')
    text = interp.out.getvalue()
    # IRIT's layout: a header line, then the data-file form with %f numbers sans trailing zeros
    assert text == "\nNONE       (2) - Point     type\n[OBJECT NONE\n    [POINT 1. 2. 3.]\n]\n"


def test_errors_are_user_errors(interp, tmp_path):
    with pytest.raises(IritError, match="no such file 'missing.itd'"):
        run(interp, 'x = load("missing");')
    (tmp_path / "bad.itd").write_text("[OBJECT A\n [POINT 1 2]]\n")
    with pytest.raises(IritError, match=r"bad.itd:2: point: expected 3 numbers"):
        run(interp, 'y = load("bad");')
    assert not interp.state.is_defined("y")
    run(interp, 'save("a.ibd", list(1, 2)); z = load("a.ibd");')
    assert [float(x) for x in interp.state.get("z").items] == [1.0, 2.0]
    with pytest.raises(IritError, match="file name is empty"):
        run(interp, 'save("", 1);')


def test_unsupported_objects_warn_and_the_rest_loads(interp, tmp_path):
    (tmp_path / "m.itd").write_text("[OBJECT T\n [MODEL 1 1]]\n[OBJECT A [NUMBER 3]]\n")
    st = run(interp, 'a = load("m");')
    assert st.get("a") == 3.0
    assert "m.itd:2: model objects are not supported yet" in interp.out.getvalue()


def test_paths():
    assert save_path("a") == "a.itd" and save_path("a.ITD") == "a.ITD"
    assert save_path("m.stl") == "m.stl" and save_path("x.itd.gz") == "x.itd.gz"


def test_load_path_beside_script(tmp_path):
    (tmp_path / "near.itd").write_text("[OBJECT A [NUMBER 1]]")
    assert load_path("near", str(tmp_path)) == os.path.join(str(tmp_path), "near.itd")


def test_builtins_directly(tmp_path):
    st = State(out=io.StringIO(), err=io.StringIO())
    p = PolyObj.from_records("polygons", [np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.]])])
    path = str(tmp_path / "tri")
    lookup("save").func(st, path, p)
    q = lookup("load").func(st, path)
    assert isinstance(q, PolyObj) and np.array_equal(q.verts, p.verts)


def test_mesh_extension_dispatches(tmp_path):
    pytest.importorskip("trimesh")
    st = State(out=io.StringIO(), err=io.StringIO())
    p = PolyObj.from_triangles(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.]]),
                               [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    path = str(tmp_path / "tet.stl")
    lookup("save").func(st, path, p)
    assert os.path.getsize(path) > 0
    q = lookup("load").func(st, path)
    assert isinstance(q, PolyObj) and q.n_records == 4


def test_objects_take_their_variable_names_and_the_view_survives(interp, tmp_path):
    interp.run_text('part = box(point(0, 0, 0), 1, 1, 1);\n'
                    'view_mat = view_mat * scale(vector(0.2, 0.2, 0.2));\n'
                    'save("scene", list(view_mat, part));\ncopy = part;', "<t>")
    text = (tmp_path / "scene.itd").read_text()
    assert "[OBJECT view_mat" in text and "[OBJECT part" in text
    assert interp.state.get("copy").name == "copy" and interp.state.get("part").name == "part"
    from irilike.illustrate.view import find_view_matrices
    from irilike.io.itd import load_itd
    view, _ = find_view_matrices(IritList(load_itd(str(tmp_path / "scene.itd"))))
    assert view is not None and abs(view[0, 0] - 0.2 * -0.707107) < 1e-6
