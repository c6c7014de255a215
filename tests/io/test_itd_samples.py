"""IRIT's own sample data files load with the right objects, names and attributes."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from irilike.io.itd import dumps_itd, load_itd, loads_itd
from irilike.model.geom import PolyObj, Surface
from irilike.model.values import IritList, Matrix

DATA = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"


def data(name: str) -> str:
    if not DATA.is_dir():
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"IRIT sample data missing at {DATA} (required under CI)")
        print(f"skipping: IRIT sample data not found at {DATA}")
        pytest.skip(f"IRIT sample data not found at {DATA}")
    return str(DATA / name)


def load(name: str) -> list:
    warns: list[str] = []
    objs = load_itd(data(name), warns)
    assert warns == []
    return objs


def test_every_sample_loads_and_round_trips():
    files = sorted(p for p in os.listdir(data("")) if p.endswith(".itd"))
    assert len(files) >= 5
    for f in files:
        objs = load(f)
        assert objs, f
        for o in objs:
            back = loads_itd(dumps_itd(o))
            assert len(back) == 1 and getattr(back[0], "name", None) == o.name


def test_dish():
    objs = load("il_dish.itd")
    assert [o.name for o in objs] == ["VIEW_MAT", "DISH"]
    vm, dish = objs
    assert isinstance(vm, Matrix) and vm.m[0, 0] == -1.964186111 and vm.m[3, 3] == 1.0
    assert isinstance(dish, Surface) and dish.ptype == "P3" and dish.orders == (3, 3)
    assert dish.size == (9, 9)
    assert list(dish.knots_u) == [0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4]
    assert list(dish.knots_v) == [0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 7, 7]
    assert dish.get_attr("heatwave") == "0.015,0.1,0.03,0.06,0.03,0.002"
    assert dish.get_attr("color") == 5.0 and dish.get_attr("rgb") == "200,0,200"
    assert dish.get_attr("IllustrtShadeBg") == 0.7
    # second control point of the first row: weight first
    assert list(dish.ctlpts[0, 1]) == [0.707107, 0.530401, 7.071068e-005, 0.709228]


def test_icosahedron():
    objs = load("il_icsdr.itd")
    assert [o.name for o in objs] == ["VIEW_MAT", "PRSP_MAT", None]
    assert objs[1].m[2, 3] == -0.35
    lst = objs[2]
    assert isinstance(lst, IritList) and len(lst.items) == 1
    ico = lst.items[0]
    assert isinstance(ico, PolyObj) and ico.name == "ICOSA" and ico.get_attr("color") == 4.0
    assert ico.n_records == 20 and ico.is_triangles() and len(ico.verts) == 60
    # IRIT's planes point inside (d = +1.51152 with the origin inside); ours outside
    assert ico.planes.shape == (20, 4) and np.allclose(ico.planes[:, 3], -1.51152)
    from irilike.geom import polyops
    assert polyops.volume(ico) > 0
    assert np.allclose(np.linalg.norm(ico.normals, axis=1), 1, atol=1e-5)
    # every vertex lies on its polygon's plane (the file's planes are a.x + d = 0)
    rec = np.repeat(np.arange(20), 3)
    resid = np.einsum("ij,ij->i", ico.verts, ico.planes[rec, :3]) + ico.planes[rec, 3]
    assert np.allclose(resid, 0, atol=1e-4)


def test_solid_internal_edges():
    objs = load("il_sold1.itd")
    final = objs[2]
    assert final.name == "FINAL" and final.n_records == 30
    assert final.get_attr("width") == 0.05 and final.get_attr("illustrtshadebg") == 0.5
    assert final.internal is not None and int(final.internal.sum()) == 24
    # second polygon: 5 vertices, its last one starts an internal edge to its first; read
    # in our orientation (the file's order reversed) that edge runs from the last vertex,
    # (-1, 1, -1), to the first, (-0.5, 1, -1)
    assert list(final.counts()[:2]) == [4, 5]
    assert list(final.internal[4:9]) == [False, False, False, False, True]
    assert list(final.verts[8]) == [-1, 1, -1] and list(final.verts[4]) == [-0.5, 1, -1]


def test_wiggle_and_saddle():
    vm, wig = load("il_wiggl.itd")
    assert wig.name == "WIGGLE" and wig.orders == (3, 3) and wig.size == (3, 5)
    assert list(wig.knots_u) == [0, 0, 0, 1, 1, 1]
    assert list(wig.knots_v) == [0, 0, 0, 1, 2, 3, 3, 3]
    assert wig.get_attr("rgb") == "255,0,0" and wig.get_attr("color") == 3.0
    assert list(wig.ctlpts[4, 2]) == [0.085433, -0.490614, 1.17204]
    vm, sad = load("pl_saddl.itd")
    assert sad.is_bezier and sad.orders == (3, 3) and sad.size == (3, 3)
    assert sad.get_attr("rgb") == "55, 255, 255" and sad.get_attr("width") == 0.05
    assert list(sad.ctlpts[1, 0]) == [0.1, -0.2, 0]


def test_irit_distribution_data_files_load_and_round_trip():
    # IRIT's own data/ (fetched IRIT source, outside the repository): IRILIKE_IRIT_DATA
    where = os.environ.get("IRILIKE_IRIT_DATA")
    if not where or not os.path.isdir(where):
        pytest.skip("set IRILIKE_IRIT_DATA to IRIT's data/ directory to run this")
    files = sorted(p for p in os.listdir(where) if p.endswith(".itd"))
    assert files
    for f in files:
        warns: list[str] = []
        objs = load_itd(os.path.join(where, f), warns)
        assert objs, f
        # only the kinds not modelled yet are skipped, with a warning naming them
        assert all(any(k in w for k in ("model", "trisrf", "multivar", "instance")) for w in warns), (f, warns)
        for o in objs:
            (back,) = loads_itd(dumps_itd(o))
            if hasattr(o, "__eq__") and not isinstance(o, (IritList, PolyObj)):
                assert back == o, f
