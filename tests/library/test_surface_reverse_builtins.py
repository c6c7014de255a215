"""sreverse: u and v exchanged, the same points; trimmed surfaces keep their shape."""
import numpy as np

from irilike.geom import nurbs as nb
from irilike.model.geom import Surface, TrimSurface

SRF = """s = sbspline(3, 2, list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0), ctlpt(E3, 2, 0, 1)),
                             list(ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 1, 2), ctlpt(E3, 2, 1, 1))),
             list(list(kv_open), list(kv_open)));
"""


def test_sreverse_transposes(run):
    st = run(SRF + "r = sreverse(s); rr = sreverse(r);")
    s, r = st.get("s"), st.get("r")
    assert isinstance(r, Surface) and r.orders == (2, 3) and r.ctlpts.shape == (3, 2, 3)
    # IRIT's rows of the reversed mesh: (0 0 0) (0 1 0) / (1 0 0) (1 1 2) / ...
    assert np.array_equal(r.ctlpts[1], [[1, 0, 0], [1, 1, 2]])
    u, v = np.array([0.1, 0.4, 0.9]), np.array([0.3, 0.5, 0.2])
    assert np.allclose(nb.surface_eval(s, u, v), nb.surface_eval(r, v, u))
    assert st.get("rr") == s


def test_sreverse_trimmed_swaps_trimming_coordinates(run):
    st = run(SRF + """c = cbspline(2, list(ctlpt(E2, 0.2, 0.1), ctlpt(E2, 0.8, 0.2),
                                       ctlpt(E2, 0.5, 0.9), ctlpt(E2, 0.2, 0.1)), list(kv_open));
t = trimsrf(s, c, false); r = sreverse(t);""")
    r = st.get("r")
    assert isinstance(r, TrimSurface)
    assert np.allclose(r.loops[1][0].ctlpts[:, :2], [[0.1, 0.2], [0.2, 0.8], [0.9, 0.5], [0.1, 0.2]])
