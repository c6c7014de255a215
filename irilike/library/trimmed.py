"""Built-ins of trimmed surfaces: trimsrf makes one, strimsrf and ctrimsrf take it
apart (IRIT's names and arguments)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..geom import nurbs as nb
from ..lang.builtins import ANY, NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import Curve, Surface, TrimSurface
from ..model.values import IritList, ptype_dim

#: points a Euclidean trimming curve is sampled at (ctrimsrf(t, FALSE)), per segment
_EUCLID_SAMPLES = 129


def _trim_curves(v: Any) -> list[Curve]:
    items = v.items if isinstance(v, IritList) else [v]
    out = []
    for i, c in enumerate(items):
        if not isinstance(c, Curve):
            what = getattr(c, "TYPE_NAME", "number")
            raise IritError(f"trimsrf: argument 2 must be a curve or a list of curves; item {i + 1} "
                            f"is a {what}", arg=1)
        if ptype_dim(c.ptype) < 2:
            raise IritError(f"trimsrf: trimming curve {i + 1} has point type {c.ptype}; it needs "
                            "(u, v) coordinates (E2 or more)", arg=1)
        out.append(c)
    if not out:
        raise IritError("trimsrf: argument 2 holds no trimming curves", arg=1)
    return out


def domain_loop(srf: Surface) -> Curve:
    """The boundary of a surface's parameter domain as a closed linear E2 curve."""
    u0, u1, v0, v1 = nb.surface_domain(srf)
    pts = np.array([[u0, v0], [u1, v0], [u1, v1], [u0, v1], [u0, v0]], dtype=np.float64)
    return Curve(2, "E2", pts, np.array([0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 4.0]))


@builtin("trimsrf", P("surface", Surface), P("trimcrvs", ANY), P("hasupper", NUM), group="freeform",
         help="trimsrf(srf, crvs, hasUpper): srf trimmed by the closed curves crvs (one curve or a "
              "list) of its parameter space, (u, v) in their first coordinates: what lies inside "
              "an odd number of them stays.  With hasUpper FALSE the boundary of the whole domain "
              "is added (the curves cut holes).")
def _trimsrf(st: Any, srf: Surface, crvs: Any, upper: float) -> TrimSurface:
    loops = [[c] for c in _trim_curves(crvs)]
    if not upper:
        loops.insert(0, [domain_loop(srf)])
    out = TrimSurface(srf, loops)
    out.attrs = dict(srf.attrs)
    return out


@builtin("strimsrf", P("tsrf", TrimSurface), group="freeform",
         help="strimsrf(tsrf): the (untrimmed) surface of the trimmed surface tsrf.")
def _strimsrf(st: Any, ts: TrimSurface) -> Surface:
    out = ts.surface.copy()
    out.attrs = dict(ts.attrs)
    return out


@builtin("ctrimsrf", P("tsrf", TrimSurface), P("parametric", NUM), group="freeform",
         help="ctrimsrf(tsrf, parametric): the trimming curves of tsrf, a list with a curve per "
              "segment of each loop: with parametric TRUE in (u, v) as stored, else on the surface "
              f"in space (linear curves through {_EUCLID_SAMPLES} points of it per segment).")
def _ctrimsrf(st: Any, ts: TrimSurface, parametric: float) -> IritList:
    from ..geom.trim import on_surface
    out = []
    for loop in ts.loops:
        for seg in loop:
            if parametric:
                out.append(seg.copy())
                continue
            t0, t1 = nb.curve_domain(seg)
            uv = np.asarray(nb.curve_eval(seg, np.linspace(t0, t1, _EUCLID_SAMPLES)))[:, :2]
            p = on_surface(ts.surface, uv)
            n = len(p)
            kv = np.concatenate([[0.0], np.arange(n, dtype=np.float64), [n - 1.0]])
            out.append(Curve(2, "E3", p, kv))
    return IritList(out)
