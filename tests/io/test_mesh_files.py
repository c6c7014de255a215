"""Mesh files through trimesh: round trips keep geometry and closedness."""
import os

import pytest

from irilike.geom import booleans as boo
from irilike.geom import polyops
from irilike.geom import primitives as prim
from irilike.io.mesh import load_mesh, save_mesh
from irilike.lang.errors import IritError
from irilike.model.values import IritList


@pytest.mark.parametrize("ext", ["stl", "obj", "ply"])
def test_round_trip_keeps_a_closed_solid(tmp_path, ext):
    s = boo.boolean(prim.box((0, 0, 0), 1, 1, 1), prim.sphere((1, 1, 1), 0.6, 16), boo.UNION)
    path = str(tmp_path / f"part.{ext}")
    save_mesh(path, s)
    back = load_mesh(path)
    assert back.name == "part"
    assert back.n_records == s.n_records
    assert polyops.edge_stats(back) == (0, 0)
    # STL stores float32: compare to single precision.
    assert polyops.volume(back) == pytest.approx(polyops.volume(s), rel=1e-6)
    assert back.planes.shape == (back.n_records, 4)
    assert not [f for f in os.listdir(tmp_path) if f.startswith(".tmp-")]


def test_quads_are_triangulated_and_lists_merged(tmp_path):
    path = str(tmp_path / "two.ply")
    save_mesh(path, IritList([prim.box((0, 0, 0), 1, 1, 1), prim.box((2, 0, 0), 1, 2, 1)]))
    back = load_mesh(path)
    assert back.is_triangles() and back.n_records == 24
    assert polyops.volume(back) == pytest.approx(3.0)


def test_non_mesh_objects_are_refused(tmp_path):
    line = prim.poly([(0, 0, 0), (1, 0, 0)], True)
    with pytest.raises(IritError, match="polygons only, not a polyline"):
        save_mesh(str(tmp_path / "x.stl"), line)
    with pytest.raises(IritError, match="polygons only, not a number"):
        save_mesh(str(tmp_path / "x.stl"), 3.0)
    with pytest.raises(IritError, match="not a mesh file"):
        save_mesh(str(tmp_path / "x.txt"), prim.box((0, 0, 0), 1, 1, 1))
    assert not os.path.exists(tmp_path / "x.stl")


def test_load_errors(tmp_path):
    with pytest.raises(IritError, match="cannot read"):
        load_mesh(str(tmp_path / "missing.stl"))
    bad = tmp_path / "bad.obj"
    bad.write_text("this is not a mesh\n")
    with pytest.raises(IritError):
        load_mesh(str(bad))
