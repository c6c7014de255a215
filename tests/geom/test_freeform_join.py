"""curve + curve / curve + ctlpt (irilike/geom/freeform/construct.py join, join_ctlpt):
the parameter length of a straight bridge.  The knot vectors were read from IRIT 11's
output for the same expressions."""
from __future__ import annotations

import numpy as np

from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.model.geom import Curve
from irilike.model.values import CtlPt


def E2(x: float, y: float) -> CtlPt:
    return CtlPt("E2", np.array([x, y], dtype=np.float64))


def test_a_polyline_built_point_by_point_has_chord_length_knots() -> None:
    c = ff.join_ctlpt(ff.join_ctlpt(E2(0, 0), E2(3, 0)), E2(3, 6))
    assert np.allclose(c.knots, [0, 0, 1, 3, 3])            # IRIT: legs 3 and 6
    c = ff.join_ctlpt(c, E2(3, 7))
    assert np.allclose(c.knots, [0, 0, 1, 3, 10 / 3, 10 / 3])


def test_a_bridge_between_curves_goes_at_their_joint_speed() -> None:
    a = ff.join_ctlpt(E2(0, 0), E2(3, 0))                  # domain 1, length 3
    b = ff.join_ctlpt(E2(3, 6), E2(3, 8))                  # domain 1, length 2
    c = ff.join(a, b)                                      # a gap of 6 at 2 / 5 per unit
    assert np.allclose(c.knots, [0, 0, 1, 3.4, 4.4, 4.4])  # IRIT
    assert np.allclose(nb.curve_eval(c, [3.4])[0], [3, 6])


def test_a_point_put_first_leaves_the_curve_its_parameters() -> None:
    a = Curve(4, "E2", np.array([[0, 0], [1, 1], [2, -1], [3, 0], [4, 2.0]]),
              np.array([0, 0, 0, 0, 0.5, 1, 1, 1, 1.0]))
    c = ff.join_ctlpt(E2(4, 5), a)
    length = 2 * np.sqrt(2) + 2 * np.sqrt(5)               # a's control polygon
    span = np.hypot(4, 5) / length
    assert np.allclose(c.knots[:4], -span) and np.allclose(c.knots[4:], a.knots[1:])
    # the same curve's points at the same parameters
    t = np.linspace(0, 1, 7)
    assert np.allclose(nb.curve_eval(c, t), nb.curve_eval(a, t))
