"""Mesh files (.stl, .obj, .ply) through trimesh.

``save_mesh`` triangulates the polygons (mesh formats hold triangles), writes
the bytes atomically and refuses anything that is not a polygon object.
``load_mesh`` reads the triangles back as a polygonal object with its
vertices welded, so a closed mesh is a closed solid again (STL stores three
separate corners per triangle).
"""
from __future__ import annotations

import io
import os
from typing import Any

import numpy as np

from ..lang.builtins import type_name
from ..lang.errors import IritError
from ..model.geom import POLYGONS, PolyObj
from ..model.values import IritList, walk
from .atomic import atomic_write

MESH_EXTENSIONS = (".stl", ".obj", ".ply")


def _extension(path: str) -> str:
    ext = os.path.splitext(path)[1].lower()
    if ext not in MESH_EXTENSIONS:
        raise IritError(f"'{path}': not a mesh file (use {', '.join(MESH_EXTENSIONS)})")
    return ext


def _polygons_of(obj: Any) -> list[PolyObj]:
    """The polygon objects to write: one object, or every leaf of a list."""
    leaves = [leaf for leaf, _ in walk(obj)] if isinstance(obj, IritList) else [obj]
    polys = []
    for leaf in leaves:
        if not isinstance(leaf, PolyObj) or leaf.kind != POLYGONS:
            what = type_name(leaf)
            if isinstance(leaf, PolyObj):
                what = {"polylines": "polyline object", "points": "point list"}[leaf.kind]
            raise IritError(f"a mesh file holds polygons only, not a {what} "
                            "(save it as .itd, or convert freeforms with gpolygon first)", arg=1)
        polys.append(leaf)
    if not polys or all(p.n_records == 0 for p in polys):
        raise IritError("nothing to save: the object has no polygons", arg=1)
    return polys


def to_trimesh(obj: Any) -> Any:
    """A trimesh.Trimesh of a polygon object (or a list of them), triangulated."""
    import trimesh

    from ..geom import polyops

    tris_v, tris_f, base = [], [], 0
    for p in _polygons_of(obj):
        corners, _ = polyops.triangle_corners(p)
        tris_v.append(p.verts)
        tris_f.append(p.index[corners] + base)
        base += len(p.verts)
    return trimesh.Trimesh(vertices=np.concatenate(tris_v), faces=np.concatenate(tris_f), process=False)


def save_mesh(path: str, obj: Any) -> None:
    """Write ``obj`` (polygons) to ``path``; the format follows the extension."""
    ext = _extension(path)
    mesh = to_trimesh(obj)
    data = mesh.export(file_type=ext[1:])
    if isinstance(data, str):
        data = data.encode("utf-8")
    try:
        atomic_write(path, data)
    except OSError as e:
        raise IritError(f"cannot write '{path}': {e.strerror or e}") from None


def load_mesh(path: str) -> PolyObj:
    """Read a mesh file as one polygonal object (vertices welded, planes filled)."""
    import trimesh

    from ..geom import polyops

    ext = _extension(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise IritError(f"cannot read '{path}': {e.strerror or e}") from None
    try:
        loaded = trimesh.load(io.BytesIO(data), file_type=ext[1:], process=False, force="mesh")
    except Exception as e:  # trimesh raises many kinds on malformed files
        raise IritError(f"'{path}' is not a readable {ext[1:].upper()} mesh: {e}") from None
    faces = np.asarray(getattr(loaded, "faces", np.zeros((0, 3))), dtype=np.int64).reshape(-1, 3)
    verts = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))), dtype=np.float64).reshape(-1, 3)
    if len(faces) == 0:
        raise IritError(f"'{path}' holds no triangles")
    obj = polyops.weld(PolyObj.from_triangles(verts, faces))
    obj = polyops.fill_planes(obj)
    obj.name = os.path.splitext(os.path.basename(path))[0]
    return obj
