"""Constructors: circles and arcs, surfaces of revolution, ruled/extruded/swept surfaces, joining."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.model.geom import Curve
from irilike.model.transform import rot_axis, transform, translate
from irilike.model.values import CtlPt


def E3(x: float, y: float, z: float) -> CtlPt:
    return CtlPt("E3", [x, y, z])


def samples(c: Curve, n: int = 1000) -> np.ndarray:
    t0, t1 = nb.curve_domain(c)
    return nb.curve_eval(c, np.linspace(t0, t1, n))


def test_circle_is_exact() -> None:
    c = ff.circle((1.0, -2.0, 0.5), 3.0)
    assert c.n == 9 and c.order == 3 and c.ptype == "P3"
    assert c.knots.tolist() == [0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4]
    p = samples(c)
    r = np.linalg.norm(p[:, :2] - [1.0, -2.0], axis=1)
    assert np.abs(r - 3.0).max() < 1e-12
    assert np.allclose(p[:, 2], 0.5)
    # the rational parametrization is not uniform, but the full turn is covered
    ang = np.unwrap(np.arctan2(p[:, 1] + 2.0, p[:, 0] - 1.0))
    assert ang[-1] - ang[0] == pytest.approx(2 * math.pi, abs=1e-12)


def test_pcircle_is_close_and_polynomial() -> None:
    c = ff.pcircle((0, 0, 0), 2.0)
    assert c.ptype == "E3"
    r = np.linalg.norm(samples(c)[:, :2], axis=1)
    assert np.abs(r - 2.0).max() < 2.0 * 3e-4
    # as IRIT's (seen in its saved files): 10 control points, double knots (C1 joints)
    assert c.n == 10 and list(c.knots) == [0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4, 4]


@settings(max_examples=40, deadline=None)
@given(a0=hs.floats(-360, 360), sweep=hs.floats(1, 360), r=hs.floats(0.1, 10))
def test_arc360_angles_and_radius(a0: float, sweep: float, r: float) -> None:
    c = ff.arc360((0.5, 0.25, 0), r, a0, a0 + sweep)
    p = samples(c, 200)
    rad = np.linalg.norm(p[:, :2] - [0.5, 0.25], axis=1)
    assert np.abs(rad - r).max() < 1e-12 * max(1.0, r) * 10
    ang = np.unwrap(np.arctan2(p[:, 1] - 0.25, p[:, 0] - 0.5))
    assert math.degrees(ang[0]) % 360 == pytest.approx(a0 % 360, abs=1e-7) or \
        abs((math.degrees(ang[0]) - a0 + 180) % 360 - 180) < 1e-7
    assert math.degrees(ang[-1] - ang[0]) == pytest.approx(sweep, abs=1e-7)
    assert np.all(np.diff(ang) > 0)            # counter-clockwise, no back-tracking


def test_arc_start_center_end() -> None:
    c = ff.arc((1, 0, 0), (0, 0, 0), (0, 1, 0))
    p = samples(c)
    assert np.allclose(p[0], [1, 0, 0]) and np.allclose(p[-1], [0, 1, 0])
    assert np.abs(np.linalg.norm(p, axis=1) - 1).max() < 1e-12
    ang = np.arctan2(p[:, 1], p[:, 0])
    assert ang.max() == pytest.approx(math.pi / 2) and ang.min() == pytest.approx(0, abs=1e-15)
    # a 3D arc in a tilted plane
    c2 = ff.arc((0, 0, 2), (0, 0, 0), (0, 2, 0))
    q = samples(c2)
    assert np.abs(np.linalg.norm(q, axis=1) - 2).max() < 1e-12 and np.allclose(q[:, 0], 0)


def test_surfrev_of_a_segment_is_an_exact_cylinder() -> None:
    seg = ff.join_ctlpt(E3(2, 0, -1), E3(2, 0, 3))
    s = ff.surfrev(seg)
    u0, u1, v0, v1 = nb.surface_domain(s)
    g = nb.surface_grid(s, np.linspace(u0, u1, 200), np.linspace(v0, v1, 30))
    assert np.abs(np.linalg.norm(g[..., :2], axis=-1) - 2).max() < 1e-12
    assert np.allclose(g[:, :, 2], np.linspace(-1, 3, 30)[:, None])


def test_surfrev_of_a_circle_is_a_torus() -> None:
    c = transform(transform(ff.circle((0, 0, 0), 0.5), rot_axis(0, 90)), translate([2, 0, 0]))
    s = ff.surfrev(c)
    u0, u1, v0, v1 = nb.surface_domain(s)
    g = nb.surface_grid(s, np.linspace(u0, u1, 60), np.linspace(v0, v1, 60)).reshape(-1, 3)
    rho = np.linalg.norm(g[:, :2], axis=1)
    assert np.abs(np.hypot(rho - 2, g[:, 2]) - 0.5).max() < 1e-12


def test_surfprev_approximates_revolution() -> None:
    seg = ff.join_ctlpt(E3(1, 0, 0), E3(1, 0, 1))
    s = ff.surfprev(seg)
    assert s.ptype == "E3"
    g = nb.surface_grid(s, np.linspace(0, 4, 100), [0.0, 0.5, 1.0])
    assert np.abs(np.linalg.norm(g[..., :2], axis=-1) - 1).max() < 3e-4


def test_ruled_and_extruded_surfaces() -> None:
    a = ff.cbezier([E3(0, 0, 0), E3(1, 1, 0), E3(2, 0, 0)])
    b = ff.cbspline(2, [E3(0, 0, 1), E3(1, 0, 1), E3(2, 0, 1), E3(3, 0, 1)], "open")
    r = ff.ruledsrf(a, b)
    u = np.linspace(0, 1, 11)
    g0 = nb.surface_grid(r, u, [0.0])[0]
    g1 = nb.surface_grid(r, u, [1.0])[0]
    assert np.abs(g0 - nb.curve_eval(a, u)).max() < 1e-12
    assert np.abs(g1 - nb.curve_eval(ff.creparam(b, 0, 1), u)).max() < 1e-12
    e = ff.extrude(ff.circle((0, 0, 0), 1), (0, 0, 2))
    g = nb.surface_grid(e, np.linspace(0, 4, 50), [0, 0.25, 1])
    assert np.abs(np.linalg.norm(g[..., :2], axis=-1) - 1).max() < 1e-12
    assert np.allclose(g[..., 2], np.array([0, 0.5, 2])[:, None])


@pytest.mark.parametrize("frame", [None, (0.0, 0.0, 1.0)])
def test_sweepsrf_straight_axis_is_a_cylinder(frame) -> None:
    axis = ff.join_ctlpt(E3(0, 0, 0), E3(5, 0, 0))
    s = ff.sweepsrf(ff.circle((0, 0, 0), 0.5), axis, frame)
    u0, u1, v0, v1 = nb.surface_domain(s)
    g = nb.surface_grid(s, np.linspace(u0, u1, 80), np.linspace(v0, v1, 9)).reshape(-1, 3)
    assert np.abs(np.linalg.norm(g[:, 1:], axis=1) - 0.5).max() < 1e-12
    assert g[:, 0].min() == pytest.approx(0) and g[:, 0].max() == pytest.approx(5)


def test_sweepsrf_along_a_curved_axis_stays_near_the_tube() -> None:
    axis = ff.arc((3, 0, 0), (0, 0, 0), (0, 3, 0))
    s = ff.sweepsrf(ff.circle((0, 0, 0), 0.2), axis, None)
    g = nb.surface_grid(s, np.linspace(0, 4, 40), np.linspace(*nb.surface_domain(s)[2:], 40))
    rho = np.linalg.norm(g[..., :2], axis=-1)
    tube = np.hypot(rho - 3, g[..., 2])
    assert np.abs(tube - 0.2).max() < 0.02
    orient = ff.join_ctlpt(E3(0, 0, 1), E3(0, 0, 1.0001))
    s2 = ff.sweepsrf(ff.circle((0, 0, 0), 0.2), axis, orient)
    assert s2.ctlpts.shape == s.ctlpts.shape


def test_sfromcrvs_rows_are_the_curves() -> None:
    cs = [ff.circle((0, 0, z), 1 + z) for z in (0.0, 1.0, 2.0, 3.0)]
    s = ff.sfromcrvs(cs, 3, nb.KV_OPEN)
    assert s.orders == (3, 3) and s.ctlpts.shape[:2] == (4, 9)
    g = nb.surface_grid(s, np.linspace(0, 4, 20), [0.0])[0]
    assert np.abs(np.linalg.norm(g[:, :2], axis=1) - 1).max() < 1e-12
    with pytest.raises(ff.FreeformError) as e:
        ff.sfromcrvs(cs, 5, nb.KV_OPEN)
    assert e.value.arg == 1


def test_joining_curves() -> None:
    line = ff.join_ctlpt(E3(0, 0, 0), E3(1, 0, 0))
    assert line.order == 2 and line.n == 2
    quarter = ff.arc((1, 0, 0), (1, 1, 0), (2, 1, 0))
    j = ff.join_ctlpt(line, quarter)
    assert j.ptype == "P3" and j.order == 3 and not j.is_bezier
    p = samples(j, 2001)
    assert np.allclose(p[0], [0, 0, 0]) and np.allclose(p[-1], [2, 1, 0])
    # the line part then the arc part, both exactly
    on_line = np.abs(p[:, 1]) < 1e-13
    on_arc = np.abs(np.linalg.norm(p - [1, 1, 0], axis=1) - 1) < 1e-12
    assert np.all(on_line | on_arc)
    # distinct end points are bridged by a straight segment
    j2 = ff.join_ctlpt(line, ff.join_ctlpt(E3(2, 0, 0), E3(3, 0, 0)))
    q = samples(j2, 301)
    assert np.abs(q[:, 1]).max() < 1e-14 and q[:, 0].max() == pytest.approx(3)
    j3 = ff.join_ctlpt(j2, E3(3, 1, 0))
    assert np.allclose(samples(j3, 2)[-1], [3, 1, 0])
    j4 = ff.join_ctlpt(E3(-1, 0, 0), j2)
    assert np.allclose(samples(j4, 2)[0], [-1, 0, 0])


def test_point_type_mixing_and_conversion() -> None:
    c = ff.cbezier([CtlPt("E2", [0, 0]), CtlPt("P3", [2, 2, 2, 2]), CtlPt("E1", [3])])
    assert c.ptype == "P3"
    assert np.allclose(c.ctlpts, [[1, 0, 0, 0], [2, 2, 2, 2], [1, 3, 0, 0]])
    e = ff.with_ptype(c, "E2")
    assert np.allclose(e.ctlpts, [[0, 0], [1, 1], [3, 0]])


def test_bad_input_names_the_argument() -> None:
    pts = [E3(0, 0, 0), E3(1, 0, 0), E3(2, 1, 0)]
    with pytest.raises(ff.FreeformError) as e:
        ff.cbspline(4, pts, nb.KV_OPEN)
    assert e.value.arg == 0
    with pytest.raises(ff.FreeformError) as e:
        ff.cbspline(2, pts, [0, 0, 1, 1])
    assert e.value.arg == 2 and "expected 5" in str(e.value)
    per = ff.cbspline(2, pts, [0, 1, 2, 3, 4, 5])    # n + 2k - 1 knots: periodic
    assert per.periodic
    with pytest.raises(ff.FreeformError) as e:
        ff.arc((0, 0, 0), (0, 0, 0), (1, 0, 0))
    assert e.value.arg == 0
    with pytest.raises(ff.FreeformError):
        ff.sbezier([[E3(0, 0, 0), E3(1, 0, 0)], [E3(0, 1, 0)]])
