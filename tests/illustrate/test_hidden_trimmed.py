"""Trimmed surfaces in illustrations: isocurves cut at the trimming loops, the loops
drawn on the surface, and hidden lines seen through the holes, against a ray cast
(raycast_ref, whose reference keeps the grid cells the loops wind around)."""
from __future__ import annotations

import io

import numpy as np
import pytest

from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.pipeline import illustrt_stage
from irilike.model.transform import rot_axis, scale
from irilike.model.values import IritList, Matrix
from irilike.session import Session
from raycast_ref import errors

PLATE = """
plate = sbspline(2, 2, list(list(ctlpt(E3, -1, -1, 0.3), ctlpt(E3, -1, 1, 0.3)),
                            list(ctlpt(E3, 1, -1, 0.3), ctlpt(E3, 1, 1, 0.3))),
                 list(list(KV_OPEN), list(KV_OPEN)));
hole = circle(vector(0.3, 0.5, 0), 0.18);
win = cbspline(2, list(ctlpt(E2, 0.55, 0.3), ctlpt(E2, 0.85, 0.3), ctlpt(E2, 0.85, 0.7),
                       ctlpt(E2, 0.55, 0.7), ctlpt(E2, 0.55, 0.3)), list(KV_OPEN));
a = trimsrf(plate, list(hole, win), false);
b = box(vector(-0.6, -0.5, -0.6), 1.2, 1.0, 0.5);
"""
# a tube with a window cut in its wall: its inside seen through the window
TUBE = """
wall = surfrev(ctlpt(E3, 0.5, 0, -0.6) + ctlpt(E3, 0.5, 0, 0.6));
pd = pdomain(wall);
u0 = nth(pd, 1); u1 = nth(pd, 2); v0 = nth(pd, 3); v1 = nth(pd, 4);
du = u1 - u0; dv = v1 - v0;
w = cbspline(2, list(ctlpt(E2, u0 + 0.05 * du, v0 + 0.25 * dv), ctlpt(E2, u0 + 0.3 * du, v0 + 0.25 * dv),
                     ctlpt(E2, u0 + 0.3 * du, v0 + 0.75 * dv), ctlpt(E2, u0 + 0.05 * du, v0 + 0.75 * dv),
                     ctlpt(E2, u0 + 0.05 * du, v0 + 0.25 * dv)), list(KV_OPEN));
a = trimsrf(wall, w, false);
b = sphere(vector(0, 0, 0), 0.25);
"""


def _scene(src: str, z: float, x: float) -> IritList:
    s = Session(out=io.StringIO(), err=io.StringIO())
    out = s.run(src)
    assert out.ok, out
    vm = Matrix(rot_axis(2, z) @ rot_axis(0, x) @ scale([0.9, 0.9, 0.9]))
    vm.name = "VIEW_MAT"
    return IritList([vm, s.get("a"), s.get("b")])


@pytest.mark.parametrize("src,z,x", [(PLATE, 30, -55), (PLATE, -20, -70), (TUBE, 60, -70),
                                     (TUBE, 10, -40)])
def test_hidden_lines_through_holes_agree_with_a_ray_cast(src, z, x):
    e = errors(_scene(src, z, x), IllustrtOptions(isolines=(10, 10, 10), samples=96, trim=0))
    assert e.wrong_visible <= 0.01, str(e)
    assert e.missing_visible <= 0.015, str(e)
    assert e.visible_length > 3 and e.hidden_length > 1


def test_isocurves_stop_at_the_loops_and_the_loops_are_drawn():
    sc = _scene(PLATE, 0, 0)
    d = illustrt_stage(IritList([sc.items[0], sc.items[1]]), IllustrtOptions(isolines=(10, 10, 10),
                                                                            samples=64, trim=0))
    pts = d.ps.points / 0.9  # (the scene matrix scales by 0.9)
    # the plate is z = 0.3 over [-1, 1]^2 with u -> y, v -> x (a row of the mesh runs
    # along u); no point lies in the holes (the rims are drawn: their points lie on them)
    y, x = pts[:, 0], pts[:, 1]
    hole = np.hypot(x - (-1 + 2 * 0.3), y - (-1 + 2 * 0.5)) < 2 * 0.18 - 1e-3
    win = (x > -1 + 2 * 0.55 + 1e-3) & (x < -1 + 2 * 0.85 - 1e-3) \
        & (y > -1 + 2 * 0.3 + 1e-3) & (y < -1 + 2 * 0.7 - 1e-3)
    assert not hole.any() and not win.any()
    # the rim is there: points on the circle all the way round
    on = np.abs(np.hypot(x + 0.4, y) - 0.36) < 1e-3
    ang = np.arctan2(y[on], x[on] + 0.4)
    assert on.sum() > 50
    assert np.histogram(ang, bins=12, range=(-np.pi, np.pi))[0].min() > 0
