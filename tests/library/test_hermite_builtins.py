"""hermite: ends and end derivatives as prescribed (IRIT 11 gives the same control points)."""
import numpy as np
import pytest

from irilike.geom import nurbs as nb
from irilike.lang.errors import IritError

CRVS = """c1 = ctlpt(e3, 0, 0, 0) + ctlpt(e3, 0, 1, 0);
c3 = cbspline(3, list(ctlpt(e3, 1, 0, 0), ctlpt(e3, 1, 0.5, 0.3), ctlpt(e3, 1, 1, 0)), list(kv_open));
d1 = ctlpt(e3, 1, 0, 1) + ctlpt(e3, 1, 0, 0.1);
d2 = ctlpt(e3, 1, 0, -0.1) + ctlpt(e3, 1, 0, -1);
"""


def test_hermite_curve_ends_and_derivatives(run):
    st = run("h = hermite(point(0, 0, 0), point(1, 1, 0), vector(1, 0, 0), vector(2, 0, 0));")
    h = st.get("h")
    assert h.knots is None and h.order == 4
    p, d = nb.curve_derivs(h, np.array([0.0, 1.0]), 1)
    assert np.allclose(p, [[0, 0, 0], [1, 1, 0]]) and np.allclose(d, [[1, 0, 0], [2, 0, 0]])


def test_hermite_surface_between_curves(run):
    st = run(CRVS + """s = hermite(c1, c3, d1, d2);
e = cbezier(list(ctlpt(e3, 0, 0, 0), ctlpt(e3, 0, 1, 0)));
b = hermite(e, e * trans(vector(1, 0, 0)), e, e);""")
    s = st.get("s")
    assert s.orders == (4, 3) and s.ctlpts.shape == (3, 4, 3)
    assert np.allclose(s.ctlpts[1], [[0, 0.5, 0], [1 / 3, 0.5, 0.55 / 3], [2 / 3, 0.5, 0.3 + 0.55 / 3],
                                     [1, 0.5, 0.3]])           # IRIT's middle row
    v = np.linspace(0, 1, 5)
    _, su, _ = nb.surface_partials(s, np.zeros(5), v)
    assert np.allclose(su, nb.curve_eval(st.get("d1"), v))      # the cross derivative at u = 0
    assert st.get("b").knots_u is None                          # Bezier curves: a Bezier


def test_hermite_mistakes(run):
    with pytest.raises(IritError, match="four points and vectors or four curves"):
        run(CRVS + "s = hermite(c1, c3, d1, vector(1, 0, 0));")
