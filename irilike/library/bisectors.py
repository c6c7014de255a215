"""Built-ins of bisectors in space: cbisector3d (of two curves, or of a curve and a
point) and sbisector (of a surface and a point), as rational surfaces (IRIT's names
and arguments)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..geom import bisector as bis
from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import Curve, Surface
from ..model.values import CtlPt, IritList, Point, Vector
from .freeform import freeform_errors


def _point(v: Any) -> np.ndarray | None:
    """A point's (x, y, z), or None if v is no point."""
    if isinstance(v, (Point, Vector)):
        return np.asarray(v.xyz, dtype=np.float64)
    if isinstance(v, CtlPt):
        e = np.asarray(v.euclidean(), dtype=np.float64)
        out = np.zeros(3)
        out[:min(3, len(e))] = e[:3]
        return out
    return None


@builtin("cbisector3d", P("crvs", IritList), P("bisectfunc", NUM), group="freeform",
         help="cbisector3d(list(c1, c2), 1): the bisector surface of two space curves, the points "
              "equidistant from c1(s) and c2(t) in both their normal planes, a rational surface over "
              "(s, t).  cbisector3d(list(c, pt), f): the bisector surface of a curve and a point "
              "(f is ignored): through each c(s) a line of its normal plane, parametrized by "
              "v in [0, 1].  The zero-set form (bisectfunc 4) is not supported yet.")
@freeform_errors("cbisector3d")
def _cbisector3d(st: Any, crvs: IritList, func: float) -> Surface:
    items = crvs.items
    if len(items) != 2 or not isinstance(items[0], Curve):
        raise IritError("cbisector3d: argument 1 must be a list of two curves or of a curve and a "
                        "point", arg=0)
    pt = _point(items[1])
    if pt is not None:
        return bis.cbisector3d_point(items[0], pt)
    if not isinstance(items[1], Curve):
        raise IritError("cbisector3d: argument 1 must be a list of two curves or of a curve and a "
                        "point", arg=0)
    if func == 4:
        raise IritError("cbisector3d: the zero-set surface (bisectfunc 4) is not supported yet", arg=1)
    if func != 1:
        raise IritError("cbisector3d: argument 2 must be 1 (the bisector surface) for two curves", arg=1)
    return bis.cbisector3d_curves(items[0], items[1])


@builtin("sbisector", P("surface", Surface), P("point", (Point, Vector, CtlPt)), group="freeform",
         help="sbisector(srf, pt): the bisector surface of a surface and a point, the points "
              "equidistant from srf(u, v) and pt along srf's normal there, a rational surface "
              "over srf's domain (running to infinity where the normal is orthogonal to "
              "srf(u, v) - pt).")
@freeform_errors("sbisector")
def _sbisector(st: Any, srf: Surface, pt: Any) -> Surface:
    p = _point(pt)
    assert p is not None  # the parameter accepts points only
    return bis.sbisector(srf, p)
