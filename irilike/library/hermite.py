"""hermite: the cubic Hermite curve between two points, or surface between two curves,
with prescribed end tangents (IRIT's HERMITE)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..geom import nurbs as nb
from ..geom.freeform.base import FreeformError
from ..geom.freeform.ops import make_compatible
from ..lang.builtins import P, builtin, type_name
from ..lang.errors import IritError
from ..model.geom import Curve, Surface
from ..model.values import Point, Vector


def _cubic(p0: np.ndarray, p1: np.ndarray, t0: np.ndarray, t1: np.ndarray) -> np.ndarray:
    """The Bezier control points of the cubic from p0 (leaving along t0) to p1 (arriving
    along t1); the last axis stacks them."""
    return np.stack([p0, p0 + t0 / 3.0, p1 - t1 / 3.0, p1], axis=-2)


@builtin("hermite", P("bndry1", (Point, Curve)), P("bndry2", (Point, Curve)),
         P("tan1", (Vector, Curve)), P("tan2", (Vector, Curve)), group="freeform",
         help="hermite(p1, p2, t1, t2): the cubic Bezier curve from point p1 to point p2 "
              "whose derivatives there are the vectors t1 and t2; hermite(c1, c2, d1, d2): "
              "the surface that is such a cubic across (u, order 4) between the curves c1 "
              "and c2 (v), its cross derivatives given by the curves d1 and d2 (the four "
              "curves made compatible first). A Bezier surface for Bezier curves, else a "
              "B-spline.")
def _hermite(st: Any, b1: Any, b2: Any, d1: Any, d2: Any) -> Any:
    args = (b1, b2, d1, d2)
    if all(isinstance(a, (Point, Vector)) for a in args):
        if not isinstance(b1, Point) or not isinstance(b2, Point):
            raise IritError("hermite: the two ends must be points", arg=0)
        pts = _cubic(b1.xyz, b2.xyz, d1.xyz, d2.xyz)
        return Curve(4, "E3", pts)
    bad = next((i for i, a in enumerate(args) if not isinstance(a, Curve)), None)
    if bad is not None:
        raise IritError(f"hermite: give four points and vectors or four curves; argument "
                        f"{bad + 1} is a {type_name(args[bad])}", arg=bad)
    try:
        c1, c2, t1, t2 = make_compatible(list(args))
    except FreeformError as e:
        raise IritError(f"hermite: {e}") from None
    pts = _cubic(c1.ctlpts, c2.ctlpts, t1.ctlpts, t2.ctlpts)   # (n, 4, w): u across
    if c1.knots is None:
        out = Surface((4, c1.order), c1.ptype, pts)
    else:
        out = Surface((4, c1.order), c1.ptype, pts, nb.knots_open(4, 4), c1.knots,
                      False, c1.periodic)
    out.attrs = dict(c1.attrs)
    return out
