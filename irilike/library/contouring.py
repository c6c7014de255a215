"""The contour built-in: plane sections of polygons, surfaces and curves."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..geom import contour as ct
from ..lang.builtins import ANY, P, builtin
from ..lang.errors import IritError
from ..model.geom import Curve, PolyObj, Surface
from ..model.values import UNDEF, Plane, ptype_dim


@builtin("contour", P("obj", (PolyObj, Surface, Curve)), P("plane", Plane),
         P("mapped", ANY, UNDEF), P("validate", ANY, UNDEF), group="freeform",
         help="contour(obj, plane [, mappedsrf]): where a plane cuts obj. Polygons give "
              "polylines (chained through shared edges); a surface is cut through its "
              "triangles at the current resolution; a curve gives a point list whose X "
              "coordinates are the parameters of its crossings, largest first. With a "
              "scalar (E1/P1) surface and mappedsrf, the field is contoured over its "
              "parameter domain (X is u, Y is v, Z the field) and the contour's (u, v) "
              "mapped through mappedsrf (e.g. silhouettes from a normal field). The fourth "
              "argument (filtering by mappedsrf's normal) is not supported yet.")
def _contour(st: Any, obj: Any, plane: Plane, mapped: Any, validate: Any) -> PolyObj:
    if validate is not UNDEF:
        raise IritError("contour: the normal-direction filter (argument 4) is not supported "
                        "yet", arg=3)
    pl = np.asarray(plane.xyz, dtype=float)
    try:
        if mapped is not UNDEF:
            if not isinstance(mapped, Surface):
                raise IritError("contour: argument 3 must be a surface to map the contours "
                                "through", arg=2)
            if not isinstance(obj, Surface) or ptype_dim(obj.ptype) != 1:
                raise IritError("contour: with a mapped surface, argument 1 must be a scalar "
                                "(E1 or P1) surface", arg=0)
            return ct.section_scalar_field(obj, pl, max(1, int(st.resolution)), mapped)
        if isinstance(obj, Curve):
            return ct.param_points(ct.curve_plane_params(obj, pl))
        if isinstance(obj, Surface):
            return ct.section_surface(obj, pl, max(1, int(st.resolution)))
        return ct.section_polygons(obj, pl)
    except ct.ContourError as e:
        raise IritError(f"contour: {e}") from None
