"""Curve composition and matching (ffmatch's kernel)."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import nurbs as nb
from irilike.geom.freeform import cbspline, ffmatch
from irilike.geom.freeform import compose_by as compose
from irilike.model.values import CtlPt


def _circle_arc():
    s = np.sqrt(0.5)
    pts = [(1, 1, 0), (s, s, s), (1, 0, 1), (s, -s, s), (1, -1, 0)]
    return cbspline(3, [CtlPt("P2", np.array(p, dtype=float)) for p in pts], np.array(
        [0, 0, 0, 1, 1, 2, 2, 2], dtype=float))


@settings(max_examples=15, deadline=None)
@given(hs.lists(hs.floats(0.05, 1.0), min_size=3, max_size=6), hs.integers(2, 4))
def test_compose_is_exact(steps, order):
    crv = _circle_arc()
    n = max(order, len(steps))
    c = np.concatenate([[0.0], np.cumsum(steps[:n - 1])])
    c = 2.0 * c / c[-1]                                   # monotone onto [0, 2]
    kr = nb.knots_open(n, order) / (n - order + 1)
    out = compose(crv, kr, order, c)
    t = np.linspace(0, 1, 97)
    s = nb.eval_raw(kr, order, c[:, None], t)[:, 0]
    np.testing.assert_allclose(nb.curve_eval(out, t), nb.curve_eval(crv, s), atol=1e-9)
    # still on the unit circle
    np.testing.assert_allclose(np.linalg.norm(nb.curve_eval(out, t), axis=1), 1.0, atol=1e-9)


def test_matching_identical_curves_is_nearly_the_identity():
    crv = _circle_arc()
    m = ffmatch(crv, crv, 8, 50, 2, 3)
    t = np.linspace(0, 2, 41)
    np.testing.assert_allclose(nb.curve_eval(m, t), nb.curve_eval(crv, t), atol=0.03)
