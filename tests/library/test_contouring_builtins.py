"""contour as IRIT's contours.irt calls it."""
import numpy as np
import pytest

from irilike.lang.errors import IritError
from irilike.model.geom import PolyObj


def test_contour_of_polygons_surface_and_curve(run):
    st = run("""resolution = 8;
a = contour(sphere(vector(0, 0, 0), 1), plane(0, 0, 1, -0.5));
s = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0)),
                 list(ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 1, 1))));
b = contour(s, plane(1, 0, 0, -0.5));
c = cbspline(3, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1), ctlpt(E2, 2, 0)), list(kv_open));
p = contour(c, plane(1, 0, 0, -1));
t = coord(coord(p, 0), 0);""")
    a, b, p = st.get("a"), st.get("b"), st.get("p")
    assert isinstance(a, PolyObj) and a.kind == "polylines"
    np.testing.assert_allclose(a.verts[:, 2], 0.5)
    assert b.kind == "polylines" and np.allclose(b.verts[:, 0], 0.5)
    assert p.kind == "points" and st.get("t") == pytest.approx(0.5)


def test_contour_refuses_the_normal_filter_and_bad_mapping(run):
    with pytest.raises(IritError, match="not supported yet"):
        run("s = sbezier(list(list(ctlpt(E1, 0), ctlpt(E1, 1)), list(ctlpt(E1, 0), ctlpt(E1, 1))));"
            "g = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0)),"
            " list(ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 1, 0))));"
            "c = contour(s, plane(0, 0, 1, -0.5), g, list(vector(0, 0, 1), 30));")
    with pytest.raises(IritError, match="scalar"):
        run("g = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0)),"
            " list(ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 1, 0))));"
            "c = contour(g, plane(0, 0, 1, -0.5), g);")
