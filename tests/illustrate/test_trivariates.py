"""Trivariates are drawn (and hide) as their six boundary surfaces."""
from __future__ import annotations

import numpy as np

from irilike.geom import nurbs as nb
from irilike.geom.trivar import boundary_surfaces
from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.pipeline import illustrt_stage
from irilike.model.geom import Trivar
from irilike.model.values import IritList


def _block() -> Trivar:
    g = np.stack(np.meshgrid([0, 1, 2.0], [0, 1.0], [0, 0.5, 1.0], indexing="ij"), -1)  # u, v, w
    c = np.transpose(g, (2, 1, 0, 3)).copy()                                            # w, v, u
    c[..., 2] += 0.3 * np.sin(c[..., 0])
    kv = nb.knots_open(3, 3), nb.knots_open(2, 2), nb.knots_open(3, 3)
    return Trivar((3, 2, 3), "E3", c, kv)


def test_the_six_faces_meet_at_the_corners_of_the_box():
    tv = _block()
    faces = boundary_surfaces(tv)
    assert len(faces) == 6
    corners = {tuple(np.round(tv.ctlpts[k, j, i], 9)) for k in (0, -1) for j in (0, -1) for i in (0, -1)}
    for f in faces:
        c = f.ctlpts
        got = {tuple(np.round(c[j, i], 9)) for j in (0, -1) for i in (0, -1)}
        assert got <= corners and len(got) == 4


def test_a_trivariate_draws_as_its_faces():
    tv = _block()
    tv.set_attr("color", 4.0)
    opts = IllustrtOptions(isolines=(4, 4, 4), trim=0)
    a = illustrt_stage(IritList([tv]), opts, hidden="remove")
    faces = IritList(boundary_surfaces(tv))
    faces.set_attr("color", 4.0)
    b = illustrt_stage(IritList([faces]), opts, hidden="remove")
    assert a.ps.n_points > 100
    assert np.allclose(np.sort(a.ps.points, axis=0), np.sort(b.ps.points, axis=0))
