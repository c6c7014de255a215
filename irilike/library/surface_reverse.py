"""sreverse: a surface with its u and v directions exchanged (IRIT's SREVERSE)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..lang.builtins import P, builtin
from ..model.geom import Curve, Surface, TrimSurface


def transpose_surface(s: Surface) -> Surface:
    """``s`` with u and v exchanged: the same points, S'(v, u) = S(u, v)."""
    out = s.copy()
    out.orders = (s.orders[1], s.orders[0])
    out.ctlpts = np.ascontiguousarray(np.swapaxes(s.ctlpts, 0, 1))
    out.knots_u, out.knots_v = s.knots_v, s.knots_u
    out.periodic_u, out.periodic_v = s.periodic_v, s.periodic_u
    return out


def _swap_uv(c: Curve) -> Curve:
    """A trimming curve with its (u, v) coordinates exchanged (weights stay first)."""
    out = c.copy()
    p = c.ctlpts.copy()
    first = 1 if c.ptype.startswith("P") else 0
    p[:, [first, first + 1]] = p[:, [first + 1, first]]
    out.ctlpts = p
    return out


@builtin("sreverse", P("surface", (Surface, TrimSurface)), group="freeform",
         help="sreverse(srf): the surface with its u and v directions exchanged (the "
              "control mesh transposed: the same shape, the normal flipped); a trimmed "
              "surface's trimming curves have their (u, v) exchanged too, so it keeps its "
              "shape.")
def _sreverse(st: Any, srf: Any) -> Any:
    if isinstance(srf, TrimSurface):
        out = TrimSurface(transpose_surface(srf.surface),
                          [[_swap_uv(c) for c in loop] for loop in srf.loops])
        out.attrs = dict(srf.attrs)
        return out
    return transpose_surface(srf)
