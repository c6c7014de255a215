"""Built-ins for morphing and matching freeforms: smorph (surface blends) and
ffmatch (reparametrising one curve to match another)."""
from __future__ import annotations

from typing import Any

from ..geom import freeform as ff
from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import Curve, Surface
from .freeform import _int, freeform_errors


@builtin("smorph", P("srf1", Surface), P("srf2", Surface), P("blend", NUM), group="freeform",
         help="smorph(s1, s2, blend): the surface (1 - blend) s1 + blend s2, blended control "
              "point by control point. The two surfaces must be compatible already (same point "
              "type, orders, mesh size and knot vectors: use ffcompat first); a blend outside "
              "[0, 1] extrapolates. Useful for morphing sequences.")
@freeform_errors("smorph")
def _smorph(st: Any, a: Surface, b: Surface, blend: float) -> Surface:
    return ff.smorph(a, b, blend)


@builtin("ffmatch", P("crv1", Curve), P("crv2", Curve), P("reduce", NUM), P("samples", NUM),
         P("order", NUM), P("rotate", NUM), P("norm", NUM), group="freeform",
         help="ffmatch(crv1, crv2, reduce, samples, order, rotate, norm): crv2 reparametrised on "
              "crv1's domain so that equal parameters match well: both curves are sampled "
              "(samples points each, uniform in the parameter), the best monotone "
              "correspondence under the norm is found, and a reparametrisation of order "
              "'order' with 'reduce' control points (order <= reduce <= samples) fitted to it "
              "is composed with crv2 (same shape, new speed). Norms: 1 short rulings (for "
              "ruledsrf), 2 agreeing tangent directions (for cmorph), 3 the smallest largest "
              "distance (walking the dog), 4 equal angles of the chord with both tangents "
              "(bisector feet); a negative norm is taken as its absolute value (these costs are "
              "never negative). rotate (for closed curves) is not supported yet. The "
              "correspondence is irilike's own; IRIT's parametrisation may differ.")
@freeform_errors("ffmatch")
def _ffmatch(st: Any, c1: Curve, c2: Curve, reduce: float, samples: float, order: float,
             rotate: float, norm: float) -> Curve:
    if rotate:
        raise IritError("ffmatch: rotate (matching closed curves from any start) is not "
                        "supported yet", arg=5)
    return ff.ffmatch(c1, c2, _int(reduce, "ffmatch", 2, 2), _int(samples, "ffmatch", 3, 2),
                      _int(order, "ffmatch", 4, 2), int(norm) if norm == int(norm) else 0)
