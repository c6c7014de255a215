"""Built-ins for morphing and matching freeforms: smorph (surface blends) and
ffmatch (reparametrising one curve to match another)."""
from __future__ import annotations

from typing import Any

from ..geom import freeform as ff
from ..lang.builtins import NUM, P, builtin
from ..model.geom import Surface
from .freeform import _wrap


@builtin("smorph", P("srf1", Surface), P("srf2", Surface), P("blend", NUM), group="freeform",
         help="smorph(s1, s2, blend): the surface (1 - blend) s1 + blend s2, blended control "
              "point by control point. The two surfaces must be compatible already (same point "
              "type, orders, mesh size and knot vectors: use ffcompat first); a blend outside "
              "[0, 1] extrapolates. Useful for morphing sequences.")
@_wrap("smorph")
def _smorph(st: Any, a: Surface, b: Surface, blend: float) -> Surface:
    return ff.smorph(a, b, blend)
