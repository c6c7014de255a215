"""Decorations: speed lines (Algorithm 4), heat waves, seeded and reproducible."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom.primitives import box
from irilike.illustrate.decorations import heat_waves, object_decorations, speed_lines
from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.scene import build_scene
from irilike.lang.errors import IritError
from irilike.model.values import Vector


def test_speed_lines_follow_algorithm_4():
    anchors = np.random.default_rng(0).random((2000, 3))
    pts, off = speed_lines(anchors, 0.25, np.array([2.0, 0, 0]), 0.5, 0.2, 0.1, 0.05,
                           np.random.default_rng(1))
    k = len(off) - 1
    assert 400 < k < 600                                 # about a quarter of the anchors
    p1, p2 = pts[0::2], pts[1::2]
    d = p2 - p1
    assert np.allclose(d[:, 1:], 0) and np.all(d[:, 0] >= 0.4 - 1e-12) and np.all(d[:, 0] <= 0.6 + 1e-12)
    again = speed_lines(anchors, 0.25, np.array([2.0, 0, 0]), 0.5, 0.2, 0.1, 0.05,
                        np.random.default_rng(1))
    assert np.array_equal(again[0], pts)


def test_heat_waves_rise_along_z():
    anchors = np.zeros((50, 3))
    pts, off = heat_waves(anchors, 1.0, 1.0, 0.2, 0.0, 0.0, np.random.default_rng(2))
    assert len(off) == 51
    for i in range(3):
        r = pts[off[i]:off[i + 1]]
        # it rises six tenths of its length from 0.2 above the anchor, flickering from side
        # to side (not round and round: a helix would come back over its start)
        assert np.all(np.diff(r[:, 2]) > 0) and np.isclose(r[0, 2], 0.2) and np.isclose(r[-1, 2], 0.8)
        assert 0.04 < np.ptp(r[:, 0]) < 0.15
        dx = np.diff(r[:, 0])
        assert np.sum(np.diff(np.sign(dx[np.abs(dx) > 1e-9])) != 0) >= 2    # turns at least twice


def test_waves_rise_from_the_drawn_lines_of_a_freeform():
    # as in IRIT's illustrt: a surface's waves rise from the points of its isocurves as
    # sampled, and from its control points once more when IllustrtShadeBG copies it
    from irilike.geom import freeform as ff
    from irilike.model.values import CtlPt
    srf = ff.surfrev(ff.cbspline(2, [CtlPt("E3", [0.2, 0, 0]), CtlPt("E3", [0.6, 0, 0.3])], "open"))
    srf.set_attr("HeatWave", "1,0.1,0.03,0,0,0.002")
    opts = IllustrtOptions(isolines=(4, 4, 4), samples=10)
    sc = build_scene(srf, opts, np.eye(4))
    assert sc.waves.n_records == sc.main.n_points
    srf.set_attr("IllustrtShadeBG", 0.5)
    sc = build_scene(srf, opts, np.eye(4))
    assert sc.waves.n_records == sc.main.n_points + srf.ctlpts.shape[0] * srf.ctlpts.shape[1]


def test_wave_attributes_become_scene_waves_with_their_width():
    b = box([0, 0, 0], 1, 1, 1)
    b.set_attr("SpeedWave", "1,1,0,0,0.5,0.1,0,0,0.02")
    sc = build_scene(b, IllustrtOptions(), np.eye(4))
    assert sc.waves.n_records == 24                      # one per polygon corner
    assert sc.styles.styles[int(sc.waves.obj[0])].width == 0.02
    b.set_attr("SpeedWave", "1,2,3")
    with pytest.raises(IritError, match="SpeedWave"):
        build_scene(b, IllustrtOptions(), np.eye(4))
    b.del_attr("SpeedWave")
    b.set_attr("speed", Vector(1, 0, 0))
    out = object_decorations(b, b.attrs, "b", np.random.default_rng(0))
    pts = out[0][0]
    assert len(pts) > 0 and np.all(pts[1::2, 0] < pts[0::2, 0])   # trailing behind the motion
