"""Silhouettes of polygonal objects and freeform surfaces."""
from __future__ import annotations

import math

import numpy as np
import pytest

from hidden_helpers import IRIT_VIEW, cube_mesh
from irilike.geom import freeform as ff
from irilike.geom.primitives import sphere
from irilike.illustrate.silhouette import polygon_silhouette, surface_silhouette, view_direction
from irilike.model.geom import PolyObj
from irilike.model.transform import rot_axis, transform, translate


def _cube() -> PolyObj:
    v, quads, _ = cube_mesh()
    return PolyObj("polygons", v, np.arange(0, 25, 4), quads.reshape(-1))


def test_view_direction_maps_to_plus_z():
    d = view_direction(IRIT_VIEW)
    assert np.allclose(d @ IRIT_VIEW[:3, :3], [0, 0, 1], atol=1e-5)
    assert np.allclose(d, np.full(3, 1 / math.sqrt(3)), atol=1e-5)


def test_cube_silhouette_is_the_hexagon():
    pts, off = polygon_silhouette(_cube(), view_direction(IRIT_VIEW))
    assert len(off) == 2 and len(pts) == 7             # one closed loop of six edges
    assert np.array_equal(pts[0], pts[-1])
    corners = {tuple(p) for p in pts[:-1].astype(int)}
    assert corners == {(1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 1, 1), (0, 0, 1), (1, 0, 1)}


def test_cube_face_on_has_no_silhouette_edges_between_front_faces():
    # looking straight down +z: top face front, sides edge-on (not front), bottom back
    pts, off = polygon_silhouette(_cube(), np.array([0.0, 0.0, 1.0]))
    ring = {tuple(p) for p in pts[:-1]}
    assert len(off) == 2 and all(p[2] == 1.0 for p in ring) and len(ring) == 4


def test_sphere_polygon_silhouette_is_a_circle():
    r = 2.0
    s = sphere([0.0, 0.0, 0.0], r, 32)
    d = view_direction(IRIT_VIEW)
    pts, off = polygon_silhouette(s, d)
    assert len(off) == 2 and np.array_equal(pts[0], pts[-1])   # a single closed chain
    proj = pts - np.outer(pts @ d, d)
    rad = np.linalg.norm(proj, axis=1)
    # vertices are on the sphere within one band (pi/16) of the true contour
    assert np.all(rad <= r + 1e-12) and np.all(rad >= r * math.cos(math.pi / 16))
    # and the loop goes once around: its projected winding angle is 2 pi
    u = np.cross(d, [1.0, 0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(d, u)
    ang = np.unwrap(np.arctan2(proj @ v, proj @ u))
    assert abs(abs(ang[-1] - ang[0]) - 2 * math.pi) < 1e-9


def test_sphere_polygon_silhouette_perspective():
    r, dist = 1.0, 5.0
    s = sphere([0.0, 0.0, 0.0], r, 64)
    eye = np.array([0.0, 0.0, dist])
    pts, _ = polygon_silhouette(s, eye=eye)
    # tangent cone from the eye touches the sphere at z = r^2 / dist
    assert np.all(np.abs(pts[:, 2] - r * r / dist) < r * (1 - math.cos(math.pi / 32)) + 0.05)


def _freeform_sphere(r: float):
    # the half circle from (0, 0, -r) through (r, 0, 0) to (0, 0, r): arc() refuses the
    # collinear start / center / end, so the XY arc360 turned into the XZ plane
    from irilike.model.transform import rot_axis, transform
    half = transform(ff.arc360(np.zeros(3), r, -90.0, 90.0), rot_axis(0, 90.0))
    return ff.surfrev(half)


def test_surface_sphere_contour_is_exact():
    r = 1.5
    d = view_direction(IRIT_VIEW)
    pts, off = surface_silhouette(_freeform_sphere(r), d, samples=24)
    assert len(off) == 2 and np.allclose(pts[0], pts[-1], atol=1e-9)   # closed across seams
    assert np.max(np.abs(np.linalg.norm(pts, axis=1) - r)) < 1e-12
    assert np.max(np.abs(pts @ d)) < 1e-9             # on the great circle facing d
    w = pts @ IRIT_VIEW[:3, :3]
    assert np.max(np.abs(np.hypot(w[:, 0], w[:, 1]) - r)) < 1e-5   # the view matrix has 6 digits


def test_surface_torus_contour_normals_perpendicular():
    prof = transform(ff.circle(np.zeros(3), 0.3), rot_axis(0, 90.0) @ translate([1.0, 0.0, 0.0]))
    srf = ff.surfrev(prof)
    d = np.array([0.3, -0.2, 0.9])
    d /= np.linalg.norm(d)
    pts, off = surface_silhouette(srf, d, samples=48)
    # torus normal at p: from the tube centre ring point to p
    rho = np.hypot(pts[:, 0], pts[:, 1])
    c = np.stack([pts[:, 0] / rho, pts[:, 1] / rho, np.zeros(len(pts))], axis=1)
    n = (pts - c) / 0.3
    assert np.max(np.abs(np.linalg.norm(pts - c, axis=1) - 0.3)) < 1e-12
    assert np.max(np.abs(n @ d)) < 1e-8
    # a tilted torus shows an outer and an inner contour: two closed loops
    assert len(off) - 1 == 2
    for i in range(2):
        assert np.allclose(pts[off[i]], pts[off[i + 1] - 1], atol=1e-9)


def test_surface_contour_with_an_eye_point():
    r, dist = 1.0, 4.0
    eye = np.array([0.0, 0.0, dist])
    pts, _ = surface_silhouette(_freeform_sphere(r), eye=eye, samples=24)
    assert np.max(np.abs(pts[:, 2] - r * r / dist)) < 1e-9


def test_bad_view_arguments():
    with pytest.raises(ValueError):
        polygon_silhouette(_cube())
    with pytest.raises(ValueError):
        polygon_silhouette(_cube(), np.array([0, 0, 1.0]), eye=np.zeros(3))


def test_eye_point_of_a_perspective_matrix():
    from irilike.illustrate.silhouette import eye_point
    d = 4.0
    prsp = np.eye(4)
    prsp[2, 3] = -1.0 / d                 # w = 1 - z / d: the eye at z = d in view space
    assert np.allclose(eye_point(prsp), [0, 0, d])
    assert eye_point(IRIT_VIEW) is None
    view = rot_axis(0, 30.0) @ translate([0.5, 0.0, 0.0])
    eye = eye_point(view @ prsp)
    # the eye maps onto the view-space eye
    h = np.append(eye, 1.0) @ view
    assert np.allclose(h[:3], [0, 0, d])
    # and a sphere's contour from there is the tangent circle
    pts, _ = surface_silhouette(_freeform_sphere(1.0), eye=eye, samples=24)
    assert np.max(np.abs(pts @ eye - 1.0)) < 1e-9       # p . e = r^2 on the tangent cone
