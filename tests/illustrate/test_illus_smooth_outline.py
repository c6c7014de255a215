"""The outline of a faceted smooth solid drawn by its creases (-C): it runs over the
facets near the polygonal outline, so neither the hidden-line stage (its neighbours
are a hair in front of it) nor the halo (it ends on the rim it runs nearly along)
may cut it.  A lone cylinder, sphere or torus shows its whole outline."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom.primitives import cylin, sphere, torus
from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.pipeline import illustrt_stage
from irilike.illustrate.polylines import FLAG_HIDDEN, FLAG_SILHOUETTE
from irilike.model.values import IritList, Matrix


def _view() -> Matrix:
    rz, rx = np.radians(-35), np.radians(-62)
    a = np.array([[np.cos(rz), np.sin(rz), 0, 0], [-np.sin(rz), np.cos(rz), 0, 0], [0, 0, 1, 0],
                  [0, 0, 0, 1]])
    b = np.array([[1, 0, 0, 0], [0, np.cos(rx), np.sin(rx), 0], [0, -np.sin(rx), np.cos(rx), 0],
                  [0, 0, 0, 1]])
    m = Matrix(a @ b @ np.diag([0.5, 0.5, 0.5, 1.0]))
    m.name = "view_mat"
    return m


def _outline_length(ps, hidden: bool | None) -> float:
    sil = (ps.flags & FLAG_SILHOUETTE) != 0
    if hidden is not None:
        sil &= ((ps.flags & FLAG_HIDDEN) != 0) == hidden
    total = 0.0
    for r in np.flatnonzero(sil):
        p = ps.points[ps.offsets[r]:ps.offsets[r + 1], :2]
        total += float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())
    return total


@pytest.mark.parametrize("make,convex", [
    (lambda: cylin([0, 0, -0.5], [0, 0, 1], 0.6, 3, 24), True),
    (lambda: sphere([0, 0, 0], 0.5, 24), True),
    (lambda: torus([0, 0, 0], [0, 0, 1], 0.6, 0.2, 24), False),
], ids=["cylinder", "sphere", "torus"])
def test_a_lone_solid_keeps_its_whole_outline(make, convex):
    scene = IritList([_view(), make()])
    full = _outline_length(illustrt_stage(scene, IllustrtOptions(crease=30.0, trim=0.0)).ps, None)
    assert full > 0
    thin = illustrt_stage(scene, IllustrtOptions(crease=30.0, trim=0.0, hidden="thin")).ps
    hidden = _outline_length(thin, True)
    if convex:
        # nothing of a convex solid's outline is hidden (the torus's inner one partly is)
        assert hidden < 1e-6 * full
        # and the default halo trims none of it at the rims it ends on
        haloed = illustrt_stage(scene, IllustrtOptions(crease=30.0)).ps
        assert _outline_length(haloed, None) > 0.999 * full
    else:
        assert hidden < 0.5 * full
