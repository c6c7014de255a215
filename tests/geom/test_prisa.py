"""Flat layouts (IRIT's prisa): ruled pieces and their unfolding."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import nurbs as nb
from irilike.geom.freeform import DIR_U, DIR_V, sbspline
from irilike.geom.freeform import prisa as pr
from irilike.model.values import CtlPt

S45 = np.sqrt(0.5)
HALF = [(1, 0, 0, 1), (S45, -S45, 0, S45), (1, -1, 0, 0), (S45, -S45, 0, -S45), (1, 0, 0, -1)]


def _sphere():
    from irilike.geom.freeform import cbspline, surfrev
    c = cbspline(3, [CtlPt("P3", np.array(p, dtype=float)) for p in HALF],
                 np.array([0, 0, 0, 1, 1, 2, 2, 2], dtype=float))
    return surfrev(c)


def _cylinder_patch(a: float, b: float):
    """z = a v^2 over y = b v: a parabolic cylinder, developable."""
    rows = [[(0, 0, 0), (1, 0, 0)], [(0, 0.5 * b, 0), (1, 0.5 * b, 0)], [(0, b, a), (1, b, a)]]
    return sbspline(2, 3, [[CtlPt("E3", np.array(p, dtype=float)) for p in r] for r in rows],
                    ["open", "open"])


@pytest.mark.parametrize("eps, pieces", [(0.6, 2), (0.3, 4), (0.1, 8), (0.01, 16)])
def test_sphere_gores_as_irit(eps, pieces):
    # IRIT 11 cuts its unit sphere into these many gores at these tolerances
    spans = pr.ruled_pieces(_sphere(), eps)
    assert len(spans) == pieces
    np.testing.assert_allclose(np.diff([a for a, _ in spans] + [2.0]), 2.0 / pieces)


def test_ruled_pieces_in_3d_keep_the_boundaries():
    s = _sphere()
    out = pr.prisa(s, 16, -0.3, DIR_U, (0, 0.1), False)
    assert len(out) == 4
    for p in out:
        assert p.orders[1] == 2
        v0, v1 = p.knots_v[0], p.knots_v[-1]
        u = np.linspace(0, 4, 9)
        np.testing.assert_allclose(nb.surface_grid(p, u, [v0, v1]),
                                   nb.surface_grid(s, u, [v0, v1]), atol=1e-12)


@settings(max_examples=15, deadline=None)
@given(hs.floats(0.2, 3.0), hs.floats(0.3, 2.0))
def test_developable_strip_unfolds_isometrically(a, b):
    # a cylinder unrolls exactly: rulings and the sampled boundaries keep their lengths
    srf = _cylinder_patch(a, b)
    (flat,) = pr.prisa(srf, 5, 10.0, DIR_V, (0, 0), False)
    pts = flat.ctlpts                      # (2, n, 3): the two boundaries x = 0 and x = 1
    np.testing.assert_allclose(pts[..., 2], 0.0)
    np.testing.assert_allclose(np.linalg.norm(pts[1] - pts[0], axis=1), 1.0, atol=1e-9)
    v = flat.knots_u[1:-1]
    prof = nb.pad3(nb.surface_grid(srf, [0.0], v))[:, 0]
    np.testing.assert_allclose(np.linalg.norm(np.diff(pts[0], axis=0), axis=1),
                               np.linalg.norm(np.diff(prof, axis=0), axis=1), atol=1e-9)


def test_flat_layout_of_a_quad_matches_irit():
    # IRIT 11 lays the twisted quad (0,0,0) (2,0,0) / (0,1,0) (2,1,1) out as these corners
    rows = [[(0, 0, 0), (2, 0, 0)], [(0, 1, 0), (2, 1, 1)]]
    srf = sbspline(2, 2, [[CtlPt("E3", np.array(p, dtype=float)) for p in r] for r in rows],
                   ["open", "open"])
    (flat,) = pr.prisa(srf, 4, 1.0, DIR_U, (0, 0), False)
    np.testing.assert_allclose(flat.ctlpts.reshape(-1, 3)[:, :2],
                               [[-2, 0], [0, 0], [-2.1937129433614, 0.98105825289545],
                                [0, 1.4142135623731]], atol=1e-12)


def test_strips_stack_up_y_with_the_space_between():
    srf = _cylinder_patch(1.0, 1.0)
    out = pr.prisa(srf, 3, 0.2, DIR_U, (0.3, 0.5), False)
    assert len(out) == 2
    first, second = out[1], out[0]   # last piece first, as IRIT lists them
    top = first.ctlpts[..., 1].max()
    assert second.ctlpts[..., 1].min() == pytest.approx(top + 0.5)
    assert first.ctlpts[..., 0].max() == pytest.approx(0.3)


def test_cross_sections_are_flat_and_stacked():
    out = pr.prisa(_sphere(), 16, 0.3, DIR_U, (0, 0.2), True)
    assert len(out) == 5
    for c in out:
        e = nb.euclidean_ctlpts(c.ptype, c.ctlpts)
        np.testing.assert_allclose(e[:, 2], 0.0, atol=1e-12)


def test_trimmed_pieces_keep_the_holes_inside_their_bands():
    from irilike.geom.freeform import cbspline as cbs
    from irilike.geom.trim import inside, loop_polygons
    from irilike.model.geom import Curve, TrimSurface
    srf = _cylinder_patch(1.0, 1.0)
    box = Curve(2, "E2", np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0.0]]),
                np.array([0, 0, 1, 2, 3, 4, 4.0]))
    hole = cbs(2, [CtlPt("E2", np.array(p, dtype=float)) for p in
                   [(0.3, 0.3), (0.7, 0.3), (0.7, 0.45), (0.3, 0.45), (0.3, 0.3)]], "open")
    ts = TrimSurface(srf, [[box], [hole]])
    for eps in (-0.05, 0.05):
        pieces = pr.prisa_trimmed(ts, 5, eps, DIR_U, (0, 0))
        assert pieces and all(isinstance(p, TrimSurface) for p in pieces)
        for p in pieces:
            rings = loop_polygons(p)
            v0, v1 = p.surface.knots_v[0], p.surface.knots_v[-1]
            vm = 0.5 * (v0 + v1)
            probe = np.array([[0.1, vm], [0.5, vm]])
            got = inside(probe, rings)
            assert got[0]                              # outside the hole: kept
            assert got[1] == (not 0.3 < vm < 0.45)     # in the hole's rows: cut out
