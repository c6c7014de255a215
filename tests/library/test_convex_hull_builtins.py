"""cnvxhull: the XY hull of a polygon's vertices (IRIT 11: the square (+-0.495, +-0.495)
of the manual's star, listed clockwise in the file)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom.hull2d import convex_hull_2d
from irilike.io.itd import dumps_itd
from irilike.lang.errors import IritError

STAR = """Pts2 = nil();
for (i = 0, 1, 7,
    R = 0.2 + fmod(i, 2) / 2:
    snoc(point(R * cos(i * 2 * pi / 8), R * sin(i * 2 * pi / 8), 0), Pts2));
"""


def test_cnvxhull_of_a_star(run):
    st = run(STAR + "h = cnvxhull(poly(Pts2, 0), 0); l = cnvxhull(poly(Pts2, 1), 0);")
    h, ln = st.get("h"), st.get("l")
    r = 0.7 * np.sqrt(0.5)
    assert h.n_records == 1 and len(h.index) == 4
    corners = h.verts[h.index]
    assert np.allclose(np.abs(corners[:, :2]), r) and not corners[:, 2].any()
    assert "[PLANE 0 0 -1 0]" in dumps_itd(h)         # clockwise in the file, as IRIT
    assert ln.kind == "polylines" and len(ln.index) == 4
    with pytest.raises(IritError, match="not supported yet"):
        run("h = cnvxhull(circle(vector(0, 0, 0), 1), 10);")


@settings(max_examples=40, deadline=None)
@given(hs.lists(hs.tuples(hs.floats(-10, 10), hs.floats(-10, 10)), min_size=1, max_size=60))
def test_hull_contains_all_points_and_is_convex(pts):
    p = np.array(pts)
    h = convex_hull_2d(p)
    q = p[h]
    if len(q) < 3:
        return
    e = np.roll(q, -1, axis=0) - q
    for i in range(len(q)):    # (a test: every point is left of every edge)
        c = e[i, 0] * (p[:, 1] - q[i, 1]) - e[i, 1] * (p[:, 0] - q[i, 0])
        assert c.min() >= -1e-9 * max(1.0, np.abs(p).max()) ** 2
