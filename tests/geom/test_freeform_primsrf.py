"""The primitives as surfaces (irilike/geom/freeform/primsrf.py), checked against their
analytic shapes; the library test runs them through iritstate("PrimType", 1)."""
from __future__ import annotations

import numpy as np
import pytest
from tests.compat.compat_helpers import run_vars

from irilike.geom import nurbs as nb
from irilike.geom.freeform import primsrf as ps
from irilike.model.geom import PolyObj, Surface
from irilike.model.values import IritList


def _grid(s, n: int = 41) -> np.ndarray:
    u0, u1, v0, v1 = nb.surface_domain(s)
    return nb.surface_grid(s, np.linspace(u0, u1, n), np.linspace(v0, v1, n)).reshape(-1, 3)


def _axis_distance(p: np.ndarray, c: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    d = d / np.linalg.norm(d)
    q = p - c
    along = q @ d
    return np.linalg.norm(q - along[:, None] * d, axis=1), along


@pytest.mark.parametrize("rational, tol", [(True, 1e-12), (False, 1e-3)])
def test_a_tilted_cylinder_is_round_and_as_long_as_its_direction(rational, tol) -> None:
    c, d = np.array([-0.8, 0, 0]), np.array([-0.5, 0.3, 0.3])
    s = ps.cylinder(c, d, 0.3, 0, rational)
    rho, h = _axis_distance(_grid(s), c, d)
    assert np.abs(rho - 0.3).max() < tol * 0.3
    assert h.min() == pytest.approx(0, abs=1e-12) and h.max() == pytest.approx(np.linalg.norm(d))


def test_caps_are_rows_down_to_the_axis() -> None:
    c, d = np.zeros(3), np.array([0, 0, 2.0])
    for caps, rows in ((0, 2), (1, 3), (2, 3), (3, 4)):
        s = ps.cylinder(c, d, 0.5, caps, True)
        assert s.ctlpts.shape[0] == rows
    rho, h = _axis_distance(_grid(ps.cylinder(c, d, 0.5, 3, True)), c, d)
    assert rho.min() < 1e-12 and rho.max() == pytest.approx(0.5)


def test_cones() -> None:
    c, d = np.array([1.0, 2, 3]), np.array([0, 0, 0.7])
    rho, h = _axis_distance(_grid(ps.cone(c, d, 0.5, 0, True)), c, d)
    # the radius falls linearly to the apex at c + d
    assert np.allclose(rho, 0.5 * (1 - h / 0.7), atol=1e-12)
    rho, h = _axis_distance(_grid(ps.con2(c, d, 0.5, 0.1, 0, True)), c, d)
    assert np.allclose(rho, 0.5 + (0.1 - 0.5) * h / 0.7, atol=1e-12)


@pytest.mark.parametrize("rational, tol", [(True, 1e-12), (False, 1e-3)])
def test_sphere_and_torus(rational, tol) -> None:
    p = _grid(ps.sphere((8, 0, 0), 0.5, rational))
    assert np.abs(np.linalg.norm(p - [8, 0, 0], axis=1) - 0.5).max() < tol * 0.5
    c, n = np.array([10.0, 0, 0]), np.array([0.1, 0.2, 1.0])
    rho, h = _axis_distance(_grid(ps.torus(c, n, 0.5, 0.2, rational)), c, n)
    assert np.abs(np.hypot(rho - 0.5, h) - 0.2).max() < tol * 0.5


def test_box_faces_cover_the_box() -> None:
    faces = ps.box((-3, -0.2, -0.3), 0.5, 0.9, 1.7)
    assert len(faces) == 6
    p = np.concatenate([_grid(f, 5) for f in faces])
    assert np.allclose(p.min(axis=0), [-3, -0.2, -0.3]) and np.allclose(p.max(axis=0), [-2.5, 0.7, 1.4])


def test_primtype_one_makes_surfaces() -> None:
    _, v = run_vars('a = iritstate("PrimType", 1);\n'
                    's = sphere(vector(0, 0, 0), 1);\nb = box(vector(0, 0, 0), 1, 1, 1);\n'
                    'r = iritstate("PrimRatSrfs", off);\nt = cylin(vector(0, 0, 0), vector(0, 0, 1), 1, 3);\n'
                    'z = iritstate("PrimType", 0);\ng = sphere(vector(0, 0, 0), 1);', "s", "b", "t", "g")
    assert isinstance(v["s"], Surface) and v["s"].ptype == "P3"        # rational by default
    assert isinstance(v["b"], IritList) and len(v["b"].items) == 6
    assert isinstance(v["t"], Surface) and v["t"].ptype == "E3"        # PrimRatSrfs off
    assert isinstance(v["g"], PolyObj)                                 # polygons again


def test_pcircle_forms_are_the_same_curve() -> None:
    from irilike.geom import freeform as ff
    c1 = ff.pcircle((0, 0, 0), 2.0)
    c3 = ff.pcircle((0, 0, 0), 2.0, joints=True)
    # IRIT's pcircle: ten control points, double knots; the surfaces' form keeps the joints
    assert c1.ctlpts.shape == (10, 3) and np.allclose(c1.knots, [0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4, 4])
    assert c3.ctlpts.shape == (13, 3)
    t = np.linspace(0, 4, 97)
    assert np.allclose(nb.curve_eval(c1, t), nb.curve_eval(c3, t), atol=1e-14)
