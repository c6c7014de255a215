"""svolume and smoments: the volume and the moments under a surface (IRIT's SVOLUME,
SMOMENTS), as numbers."""
from __future__ import annotations

from typing import Any

from ..geom.freeform import integrals
from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..model.geom import Surface


def _whole(x: float, lo: int, hi: int, what: str, fname: str, arg: int) -> int:
    if x != int(x) or not lo <= x <= hi:
        raise IritError(f"{fname}: {what} must be a whole number from {lo} to {hi}, got {x:g}",
                        arg=arg)
    return int(x)


def _eval_only(ev: float, fname: str, arg: int) -> None:
    if not ev:
        raise IritError(f"{fname}: the integral surface (Eval FALSE) is not supported yet; "
                        "give Eval TRUE for the number", arg=arg)


@builtin("svolume", P("surface", Surface), P("method", NUM), P("eval", NUM), group="freeform",
         help="svolume(srf, method, TRUE): the volume between the surface and the XY plane "
              "(method 1) or the origin (method 2); for a closed surface both are the volume it "
              "bounds. As in IRIT the sign follows the surface's orientation (negative when its "
              "u x v normal points outwards). Eval FALSE (IRIT's integral surface) is not "
              "supported yet.")
def _svolume(st: Any, srf: Surface, method: float, ev: float) -> float:
    m = _whole(method, 1, 2, "the method", "svolume", 1)
    _eval_only(ev, "svolume", 2)
    return integrals.volume(srf, m)


@builtin("smoments", P("surface", Surface), P("moment", NUM), P("axis1", NUM), P("axis2", NUM),
         P("eval", NUM), group="freeform",
         help="smoments(srf, moment, axis1, axis2, TRUE): the first (moment 1, of axis1) or "
              "second (moment 2, of axis1 and axis2) moment of the volume between the surface "
              "and the XY plane; axes 1, 2, 3 are X, Y, Z. For a closed surface, the moment of "
              "the solid it bounds (e.g. moment 2 of axes 1, 1: the integral of x^2). Signed as "
              "svolume. Eval FALSE (IRIT's integral surface) is not supported yet.")
def _smoments(st: Any, srf: Surface, mom: float, a1: float, a2: float, ev: float) -> float:
    order = _whole(mom, 1, 2, "the moment", "smoments", 1)
    ax1 = _whole(a1, 1, 3, "axis1", "smoments", 2)
    ax2 = _whole(a2, 1, 3, "axis2", "smoments", 3) if order == 2 else ax1
    _eval_only(ev, "smoments", 4)
    return integrals.moment(srf, order, ax1 - 1, ax2 - 1)
