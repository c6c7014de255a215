"""Plane sections (IRIT's contour) of meshes, surfaces and curves."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import contour as ct
from irilike.geom.freeform import cbspline, sbezier
from irilike.geom.primitives import box, sphere
from irilike.model.values import CtlPt

WAVE = [(0.7, 0.6), (0.17, -0.13), (-0.03, 0.7), (-0.8, 0.7), (-0.8, -0.7), (-0.03, -0.7),
        (0.17, 0.13), (0.7, -0.6)]


def _wave():
    return cbspline(4, [CtlPt("E2", np.array(p)) for p in WAVE], "open")


def test_box_section_is_one_closed_square():
    cut = ct.section_polygons(box((0, 0, 0), 1, 1, 1), np.array([0, 0, 1, -0.5]))
    assert len(cut.offsets) == 2
    pts = cut.verts
    np.testing.assert_allclose(pts[0], pts[-1])
    assert len(pts) == 5
    np.testing.assert_allclose(pts[:, 2], 0.5)
    # IRIT runs the cut counter-clockwise seen along the plane normal
    signed = np.sum(pts[:-1, 0] * pts[1:, 1] - pts[1:, 0] * pts[:-1, 1])
    assert signed > 0


@settings(max_examples=20, deadline=None)
@given(hs.floats(-0.9, 0.9))
def test_sphere_sections_lie_on_plane_and_sphere(level):
    n = np.array([1.0, 1.0, 1.0]) / np.sqrt(3.0)
    cut = ct.section_polygons(sphere((0, 0, 0), 1.0, 16), np.append(n, -level))
    assert len(cut.offsets) == 2  # one closed loop
    np.testing.assert_allclose(cut.verts @ n, level, atol=1e-12)
    r = np.linalg.norm(cut.verts, axis=1)
    assert np.all(r <= 1.0 + 1e-12) and np.all(r > 0.9 * np.sqrt(1 - level ** 2) - 1e-9)
    np.testing.assert_allclose(cut.verts[0], cut.verts[-1])


def test_plane_missing_the_mesh_gives_nothing():
    cut = ct.section_polygons(box((0, 0, 0), 1, 1, 1), np.array([0, 0, 1, -5.0]))
    assert len(cut.verts) == 0


def test_curve_crossings_largest_first():
    # IRIT 11: x = -0.2 is crossed at t = 0.76769819195467 and 0.23230180804533
    t = ct.curve_plane_params(_wave(), np.array([1.0, 0, 0, 0.2]))
    np.testing.assert_allclose(t, [0.76769819195467, 0.23230180804533], atol=1e-12)
    t3 = ct.curve_plane_params(_wave(), np.array([0.0, 1, 0, 0.3]))
    assert len(t3) == 3 and np.all(np.diff(t3) < 0)
    assert len(ct.curve_plane_params(_wave(), np.array([0.0, 1, 0, 5]))) == 0


def test_rational_curve_crossing():
    c = cbspline(3, [CtlPt("P2", np.array(p)) for p in [(1, 0, 0), (2, 2, 2), (1, 1, 0)]], "open")
    (t,) = ct.curve_plane_params(c, np.array([1.0, 0, 0, -0.5]))
    # x(t) = 0.5 solved by hand: t = (3 - sqrt 5) / 4 (IRIT 11 gives 0.19098300562505)
    assert t == pytest.approx((3 - np.sqrt(5)) / 4, abs=1e-12)


def test_scalar_field_contour_maps_through_surface():
    geo = sbezier([[CtlPt("E3", np.array([0.0, 0, 0])), CtlPt("E3", np.array([2.0, 0, 0]))],
                   [CtlPt("E3", np.array([0.0, 3, 0])), CtlPt("E3", np.array([2.0, 3, 1]))]])
    field = sbezier([[CtlPt("E1", np.array([0.0])), CtlPt("E1", np.array([1.0]))],
                     [CtlPt("E1", np.array([0.0])), CtlPt("E1", np.array([1.0]))]])  # f = u
    cut = ct.section_scalar_field(field, np.array([0, 0, 1.0, -0.25]), 8, geo)
    np.testing.assert_allclose(cut.verts[:, 0], 0.5, atol=1e-12)   # u = 1/4 maps to x = 0.5
    assert cut.verts[:, 1].min() == pytest.approx(0) and cut.verts[:, 1].max() == pytest.approx(3)
