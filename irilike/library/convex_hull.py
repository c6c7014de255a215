"""cnvxhull: the convex hull, in the XY plane, of a polygon's or polyline's vertices
(IRIT's CNVXHULL)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..geom.hull2d import convex_hull_2d
from ..geom.polyops import fill_planes, merge, select_records
from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import POLYGONS, POLYLINES, Curve, PolyObj


@builtin("cnvxhull", P("object", (PolyObj, Curve)), P("fineness", NUM), group="polygons",
         help="cnvxhull(pl, fineness): the convex hull in the XY plane (z dropped) of the "
              "vertices of pl's first polygon, polyline or point list: a polygon (for "
              "polygons; as in IRIT the object's other polygons are kept after it) or an open "
              "polyline (for polylines and points), clockwise as IRIT lists it. fineness is "
              "ignored. The hull of a curve is not supported yet.")
def _cnvxhull(st: Any, obj: Any, fineness: float) -> PolyObj:
    if isinstance(obj, Curve):
        raise IritError("cnvxhull: the convex hull of a curve is not supported yet", arg=0)
    if obj.n_records == 0:
        raise IritError("cnvxhull: the object has no vertices", arg=0)
    a, b = int(obj.offsets[0]), int(obj.offsets[1])
    xy = obj.verts[obj.index[a:b], :2]
    hull = xy[convex_hull_2d(xy)]
    pts = np.hstack([hull, np.zeros((len(hull), 1))])
    if obj.kind == POLYGONS:
        # irilike's polygons run counter-clockwise (a data file lists them the other way)
        first = PolyObj.from_records(POLYGONS, [pts])
        if obj.n_records == 1:
            out = first
        else:
            keep = np.ones(obj.n_records, dtype=bool)
            keep[0] = False
            rest = select_records(obj, keep)
            rest.planes = None
            out = merge([first, rest], track=False)
        fill_planes(out)
    else:
        out = PolyObj.from_records(POLYLINES, [pts[::-1]])
    out.attrs = dict(obj.attrs)
    return out
