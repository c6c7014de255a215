"""cnrmlcrv: k N of a curve, exactly (IRIT 11's control points for the parabola below:
weights 1 1 7/3 5 25, x 0 -1 -2 -3 -4, y 2)."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import nurbs as nb
from irilike.geom.freeform.curvature_normal import curvature_normal
from irilike.model.geom import Curve


def _kn(c, t):
    _, d1, d2 = (nb.pad3(np.asarray(v)) for v in nb.curve_derivs(c, t, 2))
    return np.cross(np.cross(d1, d2), d1) / (np.einsum("ij,ij->i", d1, d1) ** 2)[:, None]


def test_cnrmlcrv_parabola_as_irit(run):
    st = run("c = cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 0.5, 0), ctlpt(E2, 1, 1))); n = cnrmlcrv(c);"
             "l = cnrmlcrv(cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1))));")
    n = st.get("n")
    assert n.ptype == "P3" and n.order == 5 and n.knots is None
    assert np.allclose(n.ctlpts, [[1, 0, 2, 0], [1, -1, 2, 0], [7 / 3, -2, 2, 0], [5, -3, 2, 0],
                                  [25, -4, 2, 0]])
    assert st.get("l").ptype == "E1" and not st.get("l").ctlpts.any()


@settings(max_examples=20, deadline=None)
@given(hs.lists(hs.floats(-2, 2), min_size=15, max_size=15))
def test_cnrmlcrv_is_curvature_times_normal(coords):
    pts = np.array(coords).reshape(5, 3)
    c = Curve(4, "E3", pts, np.array([0, 0, 0, 0, 0.5, 1, 1, 1, 1.0]))
    t = np.linspace(0.03, 0.97, 9)
    _, d1, _ = nb.curve_derivs(c, t, 2)
    ok = np.linalg.norm(d1, axis=1) > 1e-2     # away from cusps
    r = curvature_normal(c)
    assert r.order == 9 and len(r.ctlpts) == 18          # two pieces kept apart, as IRIT
    with np.errstate(invalid="ignore", divide="ignore"):  # (0 / 0 where the curve stops)
        got, want = nb.curve_eval(r, t), _kn(c, t)
    assert np.allclose(got[ok], want[ok], rtol=1e-6, atol=1e-6)


def test_cnrmlcrv_of_a_circle_points_to_its_centre(run):
    st = run("c = circle(vector(1, 2, 0), 2); n = cnrmlcrv(c);")
    c, n = st.get("c"), st.get("n")
    assert n.order == 9 and n.ptype == "P3"        # degree 8p - 8 for the rational quadratic
    t = np.linspace(0, 4, 23)
    p = nb.curve_eval(c, t)
    kn = nb.curve_eval(n, t)
    assert np.allclose(kn, (np.array([1, 2, 0]) - p) / 4, atol=1e-9)   # 1/r toward the centre
