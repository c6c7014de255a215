"""sweepsrf's default frame starts where IRIT's does (checked against IRIT's own sweeps)."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.model.values import CtlPt


def E3(x: float, y: float, z: float) -> CtlPt:
    return CtlPt("E3", [x, y, z])


def _bbox(s) -> list[float]:
    u0, u1, v0, v1 = nb.surface_domain(s)
    g = nb.surface_grid(s, np.linspace(u0, u1, 21), np.linspace(v0, v1, 21)).reshape(-1, 3)
    return [float(x) for pair in zip(g.min(axis=0), g.max(axis=0)) for x in pair]


# an L-shaped cross-section: 1 along its x, 0.5 along its y
CROSS = [E3(0, 0, 0), E3(1, 0, 0), E3(1, 0.5, 0)]


@pytest.mark.parametrize("axis, want", [
    # a straight axis: the cross-section's x against z x T (against x along z), its y against
    # T x that; IRIT gives these boxes
    ([E3(0, 0, 0), E3(5, 0, 0)], [0, 5, -1, 0, -0.5, 0]),
    ([E3(0, 0, 0), E3(0, 5, 0)], [0, 1, 0, 5, -0.5, 0]),
    ([E3(0, 0, 0), E3(0, 0, 5)], [-1, 0, -0.5, 0, 0, 5]),
    # a bent axis: the cross-section's x against the curvature normal
    ([E3(0, 0, 0), E3(5, 0, 0), E3(5, -5, 0)], [0, 6, -5, 1, 0, 0.5]),
    ([E3(0, 0, 0), E3(5, 0, 0), E3(5, 0, 5)], [0, 6, 0, 0.5, -1, 5]),
])
def test_default_frame_matches_irit(axis, want) -> None:
    cross = ff.cbspline(2, CROSS, "open")
    s = ff.sweepsrf(cross, ff.cbspline(min(len(axis), 3), axis, "open"), None)
    assert _bbox(s) == pytest.approx(want, abs=1e-9)
