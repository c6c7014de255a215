"""compose: a curve of a curve, or a curve on a surface (IRIT's COMPOSE)."""
from __future__ import annotations

from typing import Any

from ..geom.freeform import compose as cp
from ..lang.builtins import P, builtin
from ..model.geom import Curve, Surface
from .freeform import freeform_errors


@builtin("compose", P("outer", (Curve, Surface)), P("inner", Curve), group="freeform",
         help="compose(crv1, crv2): the curve crv1(crv2(t)), crv2's first coordinate taken "
              "as crv1's parameter; compose(srf, crv): the curve srf(crv(t)) on the surface, "
              "crv's first two coordinates as (u, v). Exact (a B-spline of order "
              "(k1-1)(k2-1)+1, resp. ((ku-1)+(kv-1))(k-1)+1, rational when either is), over "
              "the inner curve's domain; where the inner curve leaves the outer shape's domain "
              "the outer shape's end pieces are continued (as IRIT goes on there).")
@freeform_errors("compose")
def _compose(st: Any, outer: Any, inner: Curve) -> Curve:
    out = cp.compose_surface(outer, inner) if isinstance(outer, Surface) else cp.compose_curves(outer, inner)
    out.attrs = dict(outer.attrs)
    return out
