"""maxedgelen: triangles split until no edge is longer than a bound (IRIT's MAXEDGELEN)."""
from __future__ import annotations

import math
from typing import Any

from ..geom.edge_split import MAX_TRIANGLES, TooManyTriangles, split_long_edges
from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import POLYGONS, PolyObj


@builtin("maxedgelen", P("poly", PolyObj), P("maxlen", NUM), group="polygons",
         help="maxedgelen(pl, maxLen): the triangles of pl split (each across its longest edge, "
              "at the midpoint, again and again) until no edge is longer than maxLen; new "
              "edges are internal. pl must hold triangles only (see triangl).")
def _maxedgelen(st: Any, pl: PolyObj, max_len: float) -> PolyObj:
    if not (max_len > 0) or math.isinf(max_len):
        raise IritError(f"maxedgelen: the length must be a positive number, got {max_len:g}",
                        arg=1)
    if pl.kind != POLYGONS:
        raise IritError(f"maxedgelen: expected polygons, got {pl.kind}", arg=0)
    if not pl.is_triangles():
        raise IritError("maxedgelen: the object must hold triangles only (triangl(pl, 1) "
                        "makes them)", arg=0)
    try:
        return split_long_edges(pl, max_len)
    except TooManyTriangles:
        raise IritError(f"maxedgelen: a length of {max_len:g} would make more than "
                        f"{MAX_TRIANGLES} triangles; use a longer one", arg=1) from None
