"""adapiso: isocurves that cover a surface (splitlst is in splitting.py)."""
from __future__ import annotations

from typing import Any

from ..geom import freeform as ff
from ..lang.builtins import ANY, NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import Surface
from ..model.values import IritList
from .freeform import _direction, freeform_errors


@builtin("adapiso", P("srf", Surface), P("adaptive", NUM), P("dir", NUM), P("eps", NUM),
         P("fulliso", NUM), P("singlepath", NUM), P("weightpt", ANY), group="freeform",
         help="adapiso(srf, adaptive, dir, eps, fulliso, singlepath, weightpt): isocurves of "
              "srf in direction dir (COL: constant u, ROW: constant v) so dense that "
              "neighbours are never more than eps apart: every point of the surface is then "
              "within about eps of one of them. The gap between two isocurves is halved until "
              "it is small enough; with fulliso true every isocurve spans the whole domain, "
              "with fulliso false an inserted one only spans the stretches where its "
              "neighbours were too far apart. adaptive must be true (IRIT's quadrilateral "
              "tiling, adaptive false, is not supported yet), singlepath false and weightpt "
              "nil() (neither supported yet). A list of curves.")
@freeform_errors("adapiso")
def _adapiso(st: Any, srf: Surface, adaptive: float, d: float, eps: float, fulliso: float,
             singlepath: float, weightpt: Any) -> IritList:
    if not adaptive:
        raise IritError("adapiso: the quadrilateral tiling (argument 2 false) is not supported "
                        "yet", arg=1)
    if singlepath:
        raise IritError("adapiso: a single path through the isocurves (argument 6) is not "
                        "supported yet", arg=5)
    if not (isinstance(weightpt, IritList) and not weightpt.items):
        raise IritError("adapiso: weighting by a point (argument 7) is not supported yet; "
                        "pass nil()", arg=6)
    return IritList(ff.adaptive_isocurves(srf, _direction(d, "adapiso", 2), eps, bool(fulliso)))
