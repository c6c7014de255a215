"""Classify the polygons of an object against a plane (IRIT's planeclip).

Every polygon (or polyline) goes to one of three groups by the signed
distances of its vertices to the plane a*x + b*y + c*z + d = 0: all on the
positive side, crossing the plane, or all on the negative side.  A polygon
touching the plane within ``eps`` but not crossing it stays on its side;
one lying in the plane counts as crossing.  Polygons are not split.
"""
from __future__ import annotations

import numpy as np

from ..model.geom import POINTS, PolyObj
from . import polyops


def plane_sides(obj: PolyObj, plane: np.ndarray, eps: float = 1e-10) -> np.ndarray:
    """Per record: +1 all on the positive side, -1 all negative, 0 crossing the plane."""
    plane = np.asarray(plane, dtype=np.float64).reshape(4)
    ln = float(np.linalg.norm(plane[:3]))
    if ln == 0.0:
        raise polyops.GeometryError("the plane has a zero normal")
    d = (obj.verts @ plane[:3] + plane[3]) / ln
    counts = obj.counts()
    n = len(counts)
    sides = np.zeros(n, dtype=np.int64)
    nz = counts > 0
    if not nz.any():
        return sides
    dc = d[obj.index]
    starts = obj.offsets[:-1][nz]
    hi = np.maximum.reduceat(dc, starts)
    lo = np.minimum.reduceat(dc, starts)
    s = np.zeros(int(nz.sum()), dtype=np.int64)
    s[(lo >= -eps) & (hi > eps)] = 1
    s[(hi <= eps) & (lo < -eps)] = -1
    sides[nz] = s
    return sides


def plane_clip(obj: PolyObj, plane: np.ndarray) -> tuple[PolyObj | None, PolyObj | None, PolyObj | None]:
    """(positive, crossing, negative) parts of obj; None for an empty group."""
    if obj.kind == POINTS:
        raise polyops.GeometryError("a point list has no polygons to clip")
    sides = plane_sides(obj, plane)
    out = []
    for want in (1, 0, -1):
        mask = sides == want
        out.append(polyops.select_records(obj, mask) if mask.any() else None)
    return out[0], out[1], out[2]
