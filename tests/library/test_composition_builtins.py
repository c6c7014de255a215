"""compose: curve of a curve, curve on a surface; exact (the breaks and control points
below match IRIT 11's to 1e-12)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import nurbs as nb
from irilike.geom.freeform.compose import compose_curves
from irilike.lang.errors import IritError
from irilike.model.geom import Curve

C1 = "c1 = cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 10, 6), ctlpt(E2, 4, 5), ctlpt(E2, 8, 12)));\n"
C2 = "c2 = cbezier(list(ctlpt(E1, 0), ctlpt(E1, 0.125), ctlpt(E1, 1)));\n"
SRF = """srf = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 0.5, 1), ctlpt(E3, 0, 1, 0)),
                     list(ctlpt(E3, 0.5, 0, 1), ctlpt(E3, 0.5, 0.5, 0), ctlpt(E3, 0.5, 1, 1)),
                     list(ctlpt(E3, 1, 0, 1), ctlpt(E3, 1, 0.5, 0), ctlpt(E3, 1, 1, 1))));
"""


def _same_curve(a, b, ts):
    return np.allclose(nb.curve_eval(a, ts), b, atol=1e-10)


def test_compose_bezier_and_bspline_curves(run):
    st = run(C1 + C2 + """r1 = compose(c1, c2);
b1 = crefine(coerce(c1, bspline_type), false, list(0.2, 0.33, 0.7));
r2 = compose(b1, c2);""")
    c1, c2, r1, r2 = (st.get(n) for n in ("c1", "c2", "r1", "r2"))
    assert r1.order == 7 and np.allclose(r1.ctlpts[1], [1.25, 0.75])     # IRIT's second point
    ts = np.linspace(0, 1, 17)
    inner = nb.curve_eval(c2, ts)[:, 0]
    want = nb.curve_eval(c1, inner)
    assert _same_curve(r1, want, ts) and _same_curve(r2, want, ts)
    # breaks where c2 reaches c1's knots 0.2, 0.33, 0.7 (IRIT: 0.37596..., 0.51727..., 0.81369...)
    inner_knots = np.unique(r2.knots[(r2.knots > 0) & (r2.knots < 1)])
    assert np.allclose(inner_knots, [0.37596068653666, 0.51727615095611, 0.81369607799018])
    assert np.allclose(nb.curve_eval(c2, inner_knots)[:, 0], [0.2, 0.33, 0.7])


def test_compose_surface_with_circle_and_line(run):
    st = run(SRF + """c = circle(vector(0.5, 0.5, 0), 0.4); r = compose(srf, c);
l = compose(srf, cbezier(list(ctlpt(E2, 0.1, 0.2), ctlpt(E2, 0.9, 0.5))));""")
    r, ln = st.get("r"), st.get("l")
    assert r.order == 9 and r.ptype == "P3" and r.ctlpts.shape == (33, 4)    # as IRIT
    assert ln.knots is None and ln.order == 5                             # a Bezier, as IRIT
    srf = st.get("srf")
    t = np.linspace(0, 4, 13)
    uv = nb.curve_eval(st.get("c"), t)
    assert np.allclose(nb.curve_eval(r, t), nb.surface_eval(srf, uv[:, 0], uv[:, 1]), atol=1e-9)


@settings(max_examples=20, deadline=None)
@given(hs.lists(hs.floats(-2, 2), min_size=8, max_size=8),
       hs.lists(hs.floats(0, 1), min_size=3, max_size=3))
def test_compose_matches_pointwise_evaluation(pts, inner):
    outer = Curve(4, "E2", np.array(pts).reshape(4, 2), np.array([0, 0, 0, 0, 1, 1, 1, 1.0]))
    outer_b = Curve(3, "E2", np.array(pts).reshape(4, 2), np.array([0, 0, 0, 0.4, 1, 1, 1.0]))
    c2 = Curve(3, "E1", np.array(inner).reshape(3, 1))
    ts = np.linspace(0, 1, 11)
    s = nb.curve_eval(c2, ts)[:, 0]
    for o in (outer, outer_b):
        r = compose_curves(o, c2)
        assert np.allclose(nb.curve_eval(r, ts), nb.curve_eval(o, s), atol=1e-9)


def test_compose_past_the_domain_continues_the_end_pieces(run):
    # IRIT's compose goes on where the inner curve leaves the outer domain (symbolic.irt)
    st = run(C1 + "x = compose(c1, cbezier(list(ctlpt(E1, 0), ctlpt(E1, 2))));")
    c1, x = st.get("c1"), st.get("x")
    assert np.allclose(nb.curve_eval(x, [0.0, 0.25, 0.5]), nb.curve_eval(c1, [0.0, 0.5, 1.0]))


def test_compose_mistakes(run):
    with pytest.raises(IritError, match="needs 2 coordinates"):
        run(SRF + "x = compose(srf, cbezier(list(ctlpt(E1, 0), ctlpt(E1, 1))));")
    with pytest.raises(IritError, match="above the 40 supported"):
        run("c = cbezier(list(ctlpt(E1, 0), ctlpt(E1, 1))); c = craise(c, 12);"
            "b = cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1))); b = craise(b, 6); x = compose(b, c);")
