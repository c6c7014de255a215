"""cnrmlcrv: the curvature normal vector field of a curve (IRIT's CNRMLCRV)."""
from __future__ import annotations

from typing import Any

from ..geom.freeform.base import FreeformError
from ..geom.freeform.curvature_normal import curvature_normal
from ..lang.builtins import P, builtin
from ..lang.errors import IritError
from ..model.geom import Curve


@builtin("cnrmlcrv", P("curve", Curve), group="freeform",
         help="cnrmlcrv(crv): the curve k N of curvature times unit normal of crv, exactly, as "
              "the rational curve ((C' x C'') x C') / |C'|^4 (P3, one Bezier piece per span "
              "of crv; for a rational crv of degree p the pieces have degree 8p - 8, lower "
              "than IRIT's, the same curve). A straight line gives a zero scalar curve.")
def _cnrmlcrv(st: Any, c: Curve) -> Curve:
    try:
        out = curvature_normal(c)
    except FreeformError as e:
        raise IritError(f"cnrmlcrv: {e}", arg=e.arg) from None
    out.attrs = dict(c.attrs)
    return out
