"""sweepsrf / swpsclsrf: IRIT's placement of the cross-sections (irilike/geom/freeform/sweep.py).

The numbers marked "IRIT" were read from IRIT 11's output for the same calls
(sweepsrf / swpsclsrf saved to .itd files and compared control point by control point).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.model.geom import Curve

# the polyline (0.1, 0) - (0, 0.2) - (-0.1, 0): its points tell N (x) and B (y) apart
CROSS = Curve(2, "E3", np.array([[0.1, 0, 0], [0, 0.2, 0], [-0.1, 0, 0]]), nb.knots_open(3, 2))


def _bez(*pts: tuple[float, ...]) -> Curve:
    return Curve(len(pts), "E3", np.array(pts, dtype=np.float64))


def _rows(s) -> np.ndarray:
    return nb.euclidean_ctlpts(s.ptype, s.ctlpts)


@pytest.mark.parametrize("end, n_first", [
    ((0, 0, 1), (-1, 0, 0)),      # IRIT: T = z gives N = -x
    ((1, 0, 0), (0, -1, 0)),      # T = x gives N = -y
    ((0, 1, 3), (0, 3, -1)),      # the least coordinate of T is x: N = T x X
    ((1, 1, 1), (1, -1, 0)),      # a tie: the last axis (Z)
])
def test_a_straight_axis_starts_perpendicular_to_the_least_axis(end, n_first) -> None:
    s = ff.sweepsrf(CROSS, _bez((0, 0, 0), end), None)
    p = _rows(s)
    n = (p[0, 0] - p[0, 2]) / 0.2
    want = np.array(n_first, dtype=np.float64)
    assert np.allclose(n, want / np.linalg.norm(want), atol=1e-12)
    t = np.array(end, dtype=np.float64) / np.linalg.norm(end)
    b = p[0, 1] / 0.2
    assert np.allclose(b, np.cross(t, n), atol=1e-12)


def test_off_frame_matches_irit_on_a_cubic_axis() -> None:
    axis = _bez((0, 0, 0), (1, 0, 0), (2, 1, 0), (3, 1, 1))
    p = _rows(ff.sweepsrf(CROSS, axis, None))
    assert p.shape == (4, 3, 3)      # one row per axis control point, no refinement
    # IRIT: the second row (normal carried from the start, 1/cos(22.5 deg) mitre)
    assert np.allclose(p[1], [[1.043835165307, -0.098956995785618, 0.0013114953793616],
                              [1.0194496787106, 0.0059787774182647, -0.19896221806825],
                              [0.95616483469299, 0.098956995785618, -0.0013114953793616]], atol=1e-10)
    assert np.allclose(p[3, 0], [3.0173131319904, 0.90304376801171, 0.98268686800961], atol=1e-10)


def test_a_frame_vector_is_the_binormal() -> None:
    axis = _bez((0, 0, 0), (1, 0, 0), (2, 1, 0), (3, 1, 1))
    p = _rows(ff.sweepsrf(CROSS, axis, (0.0, 0.0, 1.0)))
    # IRIT: rows 0 and 1
    assert np.allclose(p[0], [[0, 0.1, 0], [0, 0, 0.2], [0, -0.1, 0]], atol=1e-12)
    assert np.allclose(p[1, 0], [0.9560398892105, 0.098910249276368, 0], atol=1e-10)
    assert np.allclose(p[1, 1], [0.9815382187784, -0.0082052360984884, 0.19897697538834], atol=1e-10)


def test_a_circle_swept_along_a_rational_circle_is_the_exact_torus() -> None:
    big, r = 2.0, 0.3
    s = ff.sweepsrf(ff.circle((0, 0, 0), r), ff.circle((0, 0, 0), big), None)
    u0, u1, v0, v1 = nb.surface_domain(s)
    g = nb.surface_grid(s, np.linspace(u0, u1, 41), np.linspace(v0, v1, 53)).reshape(-1, 3)
    tube = np.hypot(np.hypot(g[:, 0], g[:, 1]) - big, g[:, 2])
    assert np.abs(tube - r).max() < 1e-12


def test_refine_cuts_every_span_including_the_empty_ones() -> None:
    axis = Curve(3, "E3", np.arange(18, dtype=np.float64).reshape(6, 3),
                 np.array([0, 0, 0, 1, 3, 4, 10, 10, 10], dtype=np.float64))
    # IRIT's knot vector after swpsclsrf(..., 2)
    s = ff.swpsclsrf(CROSS, axis, 1.0, None, 2)
    assert np.allclose(s.knots_v, [0, 0, 0, 0.5, 1, 1, 2, 3, 3, 3.5, 4, 4, 7, 10, 10, 10])
    bez = _bez((0, 0, 0), (1, 0, 0), (2, 0, 0))
    assert len(ff.refine_knots(bez, 1)) == 0            # IRIT: one span, refine 1 adds nothing
    assert np.allclose(ff.refine_knots(bez, 3), [1 / 3, 2 / 3])
    dbl = Curve(3, "E3", np.zeros((6, 3)), np.array([0, 0, 0, 1, 1, 4, 5, 5, 5], dtype=np.float64))
    assert np.allclose(ff.refine_knots(dbl, 1), [1, 1, 4])


def test_the_scale_curve_is_read_at_the_greville_parameters() -> None:
    axis = Curve(3, "E3", np.array([[0, 0, 0], [1, 0, 0], [2, 1, 0], [3, 1, 1], [3, 2, 2], [2, 3, 2.0]]),
                 np.array([0, 0, 0, 1, 3, 4, 10, 10, 10], dtype=np.float64))
    scale = Curve(3, "E2", np.array([[0, 1], [0.9, 2], [1, 3.0]]))   # y = 1 + 2 t
    p = _rows(ff.swpsclsrf(CROSS, axis, scale, None, 0))
    ys = np.linalg.norm(p[:, 1] - (p[:, 0] + p[:, 2]) / 2, axis=1) / 0.2
    assert np.allclose(ys, [1.0, 1.1, 1.4, 1.7, 2.4, 3.0])   # IRIT's scales


def test_the_mitre_stretches_the_cross_section_x_at_a_corner() -> None:
    p = _rows(ff.sweepsrf(CROSS, _bez((0, 0, 0), (1, 0, 0), (1, 0, 1)), None))
    # IRIT: a 90 degree turn of the control polygon stretches x by sqrt(2)
    assert np.linalg.norm(p[1, 0] - p[1, 2]) / 0.2 == pytest.approx(math.sqrt(2))
    assert np.linalg.norm(p[1, 1] - (p[1, 0] + p[1, 2]) / 2) == pytest.approx(0.2)


_coord = st.floats(-3, 3, allow_nan=False)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(_coord, _coord, _coord), min_size=4, max_size=4),
       st.tuples(_coord, _coord, _coord), st.floats(0, 2 * math.pi))
def test_a_fixed_frame_sweep_follows_rigid_motions(pts, shift, ang) -> None:
    a = np.array(pts, dtype=np.float64)
    a[:, 0] += 10 * np.arange(4)                     # a tangent that never meets the frame
    frame = np.array([0.0, 0.0, 1.0])
    axis = Curve(4, "E3", a)
    rot = np.array([[math.cos(ang), -math.sin(ang), 0], [math.sin(ang), math.cos(ang), 0], [0, 0, 1]])
    try:
        s = ff.sweepsrf(CROSS, axis, frame)
    except ff.FreeformError:
        return                                       # the frame met the tangent somewhere
    moved = Curve(4, "E3", a @ rot.T + np.array(shift))
    s2 = ff.sweepsrf(CROSS, moved, rot @ frame)
    assert np.allclose(_rows(s) @ rot.T + np.array(shift), _rows(s2), atol=1e-9)
    # a frame left OFF is at least unmoved by a translation
    off1 = ff.sweepsrf(CROSS, axis, None)
    off2 = ff.sweepsrf(CROSS, Curve(4, "E3", a + np.array(shift)), None)
    assert np.allclose(_rows(off1) + np.array(shift), _rows(off2), atol=1e-9)
