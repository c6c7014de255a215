"""The prisa built-in: flat layouts of surfaces as unfolded ruled strips."""
from __future__ import annotations

from typing import Any

from ..geom.freeform import prisa as pr
from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import Surface, TrimSurface
from ..model.values import IritList, Vector
from .freeform import _direction, _int, freeform_errors


@builtin("prisa", P("srfs", (Surface, TrimSurface, IritList)), P("samples", NUM), P("eps", NUM),
         P("dir", NUM), P("space", Vector), P("crosssecs", NUM), group="freeform",
         help="prisa(srfs, samples, eps, dir, space, crosssecs): a flat layout of a surface (or "
              "a list of surfaces) for cutting from paper. The surface is cut across direction "
              "dir (COL: pieces bounded by constant-v isocurves, ROW: by constant-u ones) into "
              "ruled pieces, halving a piece while it strays from the ruled surface between its "
              "boundaries by more than about |eps|. With a negative eps the list of those ruled "
              "pieces in 3D is returned; with a positive one each piece is unfolded into the XY "
              "plane (its boundaries sampled at 'samples' equal parameters, the triangles "
              "between them laid flat with their lengths kept) and the strips are stacked up the "
              "Y axis, space's Y apart (space's X moves them along X, and separates the layouts "
              "of several surfaces); the list holds them last piece first, as IRIT's. With "
              "crosssecs true, the pieces' boundary isocurves are returned instead, each moved "
              "into the XY plane by its best-fit plane, stacked up Y. A trimmed surface gives "
              "trimmed pieces: each cut by the trimming loops clipped to its band of the domain "
              "(pieces the trimming empties are left out). The cuts and layout are irilike's "
              "own, close to IRIT's.")
@freeform_errors("prisa")
def _prisa(st: Any, srfs: Any, samples: float, eps: float, d: float, space: Vector,
           cross: float) -> IritList:
    items = srfs.items if isinstance(srfs, IritList) else [srfs]
    n = _int(samples, "prisa", 1, 2)
    direction = _direction(d, "prisa", 3)
    out: list[Any] = []
    x0 = 0.0
    for s in items:
        gap = (float(space.xyz[0]), float(space.xyz[1]))
        if isinstance(s, TrimSurface):
            if cross:
                raise IritError("prisa: cross sections of trimmed surfaces are not supported "
                                "yet", arg=5)
            got = pr.prisa_trimmed(s, n, eps, direction, gap, x0)
        elif isinstance(s, Surface):
            got = pr.prisa(s, n, eps, direction, gap, bool(cross), x0)
        else:
            raise IritError("prisa: argument 1 must be a surface, a trimmed surface or a list "
                            "of them", arg=0)
        if got and eps > 0 and len(items) > 1:
            # the next surface's layout starts past this one's
            x0 = max(float((g.surface if isinstance(g, TrimSurface) else g).ctlpts[..., 0].max())
                     for g in got)
        out.extend(got)
    return IritList(out)
