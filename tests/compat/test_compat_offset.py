"""offset of polygons (in their plane) next to the freeform offsets, cmorph, ffcompat."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.compat.compat_helpers import run_vars

from irilike.geom import polyoffset, polyops
from irilike.geom import primitives as prim
from irilike.lang.errors import IritError

LETTER_I = ("poly(list(vector(0, 0, 0), vector(0.3, 0, 0), vector(0.3, 0.1, 0), vector(0.2, 0.1, 0), "
            "vector(0.2, 0.5, 0), vector(0.3, 0.5, 0), vector(0.3, 0.6, 0), vector(0, 0.6, 0), "
            "vector(0, 0.5, 0), vector(0.1, 0.5, 0), vector(0.1, 0.1, 0), vector(0, 0.1, 0)), false)")


def test_letter_outline_shell_volume():
    out, _ = run_vars(f"i = {LETTER_I}; o = offset(i, -0.02, 0, 0);\n"
                      "s = extrude(i, vector(0, 0, 1), 3) - extrude(o, vector(0, 0, 1.2), 3) * tz(-0.1);\n"
                      'printf("%.6f %.6f %.6f\\n", list(area(i), area(o), volume(s)));')
    a, b, v = map(float, out.split())
    inner = 2 * 0.26 * 0.06 + 0.06 * 0.44        # two bars and the stem, 0.02 thinner all round
    assert a == pytest.approx(0.1) and b == pytest.approx(inner, abs=1e-6)
    assert v == pytest.approx(0.1 - inner, abs=1e-6)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.2, 3.0), st.floats(0.2, 3.0), st.floats(-0.09, 0.5), st.floats(-180, 180))
def test_rectangle_offset_is_a_rectangle(w, h, d, ang):
    r = prim.poly([(0, 0, 0), (w, 0, 0), (w, h, 0), (0, h, 0)], False)
    from irilike.model import transform as tf
    r = tf.transform(r, tf.rot_axis(0, ang))     # any plane through the x axis
    o = polyoffset.offset_polys(r, d)
    assert polyops.area(o) == pytest.approx((w + 2 * d) * (h + 2 * d), rel=1e-9)


def test_polyline_offset_and_errors():
    _, v = run_vars("l = offset(poly(list(point(0, 0, 0), point(1, 0, 0), point(1, 1, 0)), true), 0.1, 0, 0);",
                    "l")
    p = v["l"].verts[v["l"].index]
    assert np.allclose(p, [[0, -0.1, 0], [1.1, -0.1, 0], [1.1, 1, 0]])
    with pytest.raises(IritError, match="offset:") as e:
        run_vars("l = offset(poly(list(point(0, 0, 0), point(1, 0, 0), point(2, 0, 0)), false), 0.1, 0, 0);")
    assert e.value.arg == 0


def test_freeform_cmorph_and_ffcompat_still_work():
    out, v = run_vars("c1 = circle(point(0, 0, 0), 1); c2 = circle(point(0, 0, 0), 3);\n"
                      "m = cmorph(c1, c2, 0, 0.5);\n"
                      "o = offset(c1, 0.5, 0.001, off);\n"
                      "a = cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 1), ctlpt(E2, 2, 0)));\n"
                      "b = cbspline(2, list(ctlpt(E2, 0, 1), ctlpt(E2, 1, 1), ctlpt(E2, 2, 1)), list(KV_OPEN));\n"
                      "ffcompat(a, b);\n"
                      'printf("%d %d\\n", list(sizeof(a), sizeof(b)));', "m", "o")
    from irilike.geom import nurbs as nb
    t = np.linspace(*nb.curve_domain(v["m"]), 9)
    assert np.allclose(np.linalg.norm(nb.pad3(nb.curve_eval(v["m"], t)), axis=1), 2)
    t = np.linspace(*nb.curve_domain(v["o"]), 9)
    r = np.linalg.norm(nb.pad3(nb.curve_eval(v["o"], t)), axis=1)
    assert np.allclose(r, 1.5, atol=2e-3) or np.allclose(r, 0.5, atol=2e-3)
    a, b = out.split()
    assert a == b
