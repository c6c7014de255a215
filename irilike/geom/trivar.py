"""Trivariates (tensor-product volumes): their boundary surfaces."""
from __future__ import annotations

from ..model.geom import Surface, Trivar


def boundary_surfaces(tv: Trivar) -> list[Surface]:
    """The six faces of a trivariate's parameter box, as surfaces: w at its two ends
    (u, v surfaces), then v (u, w), then u (v, w).  A periodic direction has no ends,
    so it gives no faces."""
    ku, kv, kw = tv.orders
    tu, tv_, tw = tv.knots
    pu, pv, pw = tv.periodic
    c = tv.ctlpts                                   # (nw, nv, nu, width)
    out = []
    if not pw:
        for k in (0, -1):
            out.append(Surface((ku, kv), tv.ptype, c[k], tu, tv_, pu, pv))
    if not pv:
        for j in (0, -1):
            out.append(Surface((ku, kw), tv.ptype, c[:, j], tu, tw, pu, pw))
    if not pu:
        for i in (0, -1):
            out.append(Surface((kv, kw), tv.ptype, c[:, :, i], tv_, tw, pv, pw))
    return out
