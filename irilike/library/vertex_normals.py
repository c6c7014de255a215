"""Vertex normals of polygons: pnormal reads or sets one (IRIT's PNORMAL), smoothnrml
averages them over the polygons meeting at each vertex (IRIT's SMOOTHNRML).

irilike keeps polygons counter-clockwise seen from outside with outward planes and
normals; IRIT's files (and its vertex numbers and normal values) have the opposite
order and sign, so both built-ins speak IRIT's convention at the boundary.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..geom import polyops
from ..lang.builtins import ANY, NUM, P, builtin, type_name
from ..lang.errors import IritError
from ..model.geom import POLYGONS, PolyObj
from ..model.values import IritList, Vector


def _planes(p: PolyObj) -> np.ndarray:
    """Unit outward plane normals (M, 3) of the polygons (zero rows for degenerate ones)."""
    pl = p.planes if p.planes is not None and len(p.planes) == p.n_records else polyops.compute_planes(p)
    n = pl[:, :3]
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, ln, out=np.zeros_like(n), where=ln > 0)


def _corner_normals(p: PolyObj) -> np.ndarray:
    """A normal per corner: the stored ones, or each polygon's plane normal."""
    if p.normals is not None and len(p.normals) == len(p.index):
        return p.normals.copy()
    rec, _, _ = polyops.corner_layout(p)
    return _planes(p)[rec]


def smooth_normals(p: PolyObj, max_degrees: float) -> PolyObj:
    """A copy of ``p`` whose corners get the average of the unit normals of all the
    polygons meeting at their vertex (matched by position), where their own polygon's
    normal turns from that average by less than ``max_degrees``; the other corners keep
    their normals. A negative angle drops the vertex normals and recomputes the planes."""
    out = p.copy()
    if p.kind != POLYGONS or p.n_records == 0:
        return out
    if max_degrees < 0:
        out.normals = None
        out.planes = polyops.compute_planes(p)
        return out
    rec, _, _ = polyops.corner_layout(p)
    own = _planes(p)[rec]
    vid = polyops.position_ids(p.verts)[p.index]
    nv = int(vid.max()) + 1
    sums = np.stack([np.bincount(vid, weights=own[:, k], minlength=nv) for k in range(3)], axis=1)
    avg = sums[vid]
    ln = np.linalg.norm(avg, axis=1, keepdims=True)
    avg = np.divide(avg, ln, out=np.zeros_like(avg), where=ln > 0)
    cos = np.einsum("ij,ij->i", own, avg)
    usable = (ln[:, 0] > 0) & (np.einsum("ij,ij->i", own, own) > 0)
    if max_degrees >= 180.0:
        turn_ok = usable
    else:
        turn_ok = usable & (cos > math.cos(math.radians(max_degrees)))
    if p.normals is None and not turn_ok.any():
        return out   # (no normals to write where none were given and none changed)
    normals = _corner_normals(p)
    normals[turn_ok] = avg[turn_ok]
    out.normals = normals
    return out


def _smooth_value(v: Any, max_degrees: float) -> Any:
    if isinstance(v, IritList):
        out = IritList(_smooth_value(x, max_degrees) for x in v.items)
        out.attrs, out.name = dict(v.attrs), v.name
        return out
    if isinstance(v, PolyObj):
        return smooth_normals(v, max_degrees)
    return v.copy() if hasattr(v, "copy") else v


@builtin("smoothnrml", P("object", ANY), P("maxangle", NUM), group="polygons",
         help="smoothnrml(obj, maxAngle): a copy of the polygonal object (or of each one in a "
              "list) with vertex normals averaged over the polygons that share each vertex "
              "(by position, in each object on its own): a polygon's corner takes the average "
              "when its polygon's normal is less than maxAngle degrees from it, else keeps its "
              "normal. A negative maxAngle removes all vertex normals and recomputes the "
              "polygons' planes.")
def _smoothnrml(st: Any, obj: Any, max_degrees: float) -> Any:
    if not isinstance(obj, (PolyObj, IritList)):
        raise IritError(f"smoothnrml: expected a polygonal object or a list of them, got a "
                        f"{type_name(obj)}", arg=0)
    if max_degrees != max_degrees:
        raise IritError("smoothnrml: the angle is not a number", arg=1)
    return _smooth_value(obj, max_degrees)


@builtin("pnormal", P("poly", PolyObj), P("index", NUM), P("normal", ANY), group="polygons",
         help="pnormal(poly, i, normal): the normal of vertex i (0-based, in the order a data "
              "file lists them) of the first polygon of poly; when normal is a vector it "
              "becomes that vertex's normal, in place (the normal before is returned). A "
              "vertex without a normal of its own answers its polygon's plane normal. Normals "
              "are in IRIT's convention: the opposite of the outward direction.")
def _pnormal(st: Any, poly: PolyObj, index: float, normal: Any) -> Vector:
    if poly.kind != POLYGONS or poly.n_records == 0:
        raise IritError(f"pnormal: vertex normals belong to polygons; this poly object holds "
                        f"{poly.n_records} {poly.kind}", arg=0)
    n = int(poly.offsets[1] - poly.offsets[0])
    i = int(index) if index == index and abs(index) < 2 ** 62 else -1
    if i != index or not 0 <= i < n:
        raise IritError(f"pnormal: vertex index {index:g} is out of range 0..{n - 1} (the "
                        "vertices of the object's first polygon)", arg=1)
    # irilike's corner order is a data file's reversed (see the module's docstring)
    corner = int(poly.offsets[0]) + n - 1 - i
    if poly.normals is not None and len(poly.normals) == len(poly.index):
        before = poly.normals[corner].copy()
    else:
        before = _planes(poly)[0]
    if isinstance(normal, Vector):
        if not np.all(np.isfinite(normal.xyz)):
            raise IritError("pnormal: the normal's coordinates are not finite numbers", arg=2)
        normals = _corner_normals(poly)
        normals[corner] = 0.0 - normal.xyz
        st.changing(poly)
        poly.normals = normals
    return Vector(0.0 - before)
