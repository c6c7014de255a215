"""cnrmlcrv: the curvature normal vector field of a curve (IRIT's CNRMLCRV)."""
from __future__ import annotations

from typing import Any

from ..geom.freeform.curvature_normal import curvature_normal
from ..lang.builtins import P, builtin
from ..model.geom import Curve
from .freeform import freeform_errors


@builtin("cnrmlcrv", P("curve", Curve), group="freeform",
         help="cnrmlcrv(crv): the curve k N of curvature times unit normal of crv, exactly, as "
              "the rational curve ((C' x C'') x C') / |C'|^4 (P3, one Bezier piece per span "
              "of crv; for a rational crv of degree p the pieces have degree 8p - 8, lower "
              "than IRIT's, the same curve). A straight line gives a zero scalar curve.")
@freeform_errors("cnrmlcrv")
def _cnrmlcrv(st: Any, c: Curve) -> Curve:
    out = curvature_normal(c)
    out.attrs = dict(c.attrs)
    return out
