"""svolume and smoments: analytic values on a flat patch, the sphere's volume and
moments (IRIT 11 gives the same figures, signs included: -1, -1/3, -0.5 ... below)."""
import math

import pytest

from irilike.lang.errors import IritError

PATCH = """s = ruledsrf(ctlpt(E3, 0, 0, 1) + ctlpt(E3, 1, 0, 1), ctlpt(E3, 0, 1, 1) + ctlpt(E3, 1, 1, 1));
t = s * trans(vector(1, 2, 0.5));
"""


def test_flat_patch_volumes_and_moments(run):
    st = run(PATCH + """v1 = svolume(s, 1, 1); v2 = svolume(s, 2, 1); w1 = svolume(t, 1, 1);
m1 = smoments(t, 1, 1, 1, 1); m3 = smoments(t, 1, 3, 3, 1); m12 = smoments(t, 2, 1, 2, 1);
m33 = smoments(t, 2, 3, 3, 1); m13 = smoments(t, 2, 1, 3, 1);""")
    got = [st.get(n) for n in ("v1", "v2", "w1", "m1", "m3", "m12", "m33", "m13")]
    # the unit square at height z over x in [1, 2], y in [2, 3] (t), and at z = 1 (s)
    want = [-1, -1 / 3, -1.5, -1.5 * 1.5, -1.5 ** 2 / 2, -1.5 * 2.5 * 1.5, -1.5 ** 3 / 3,
            -1.5 * 1.5 ** 2 / 2]
    assert got == pytest.approx(want, rel=1e-12)


def test_closed_surface_volume_and_second_moments(run):
    # an exact rational sphere: volume 4 pi / 3, moment of x^2 4 pi / 15, the same by
    # either method (the surface is closed)
    st = run("""sp = surfrev(cregion(circle(vector(0, 0, 0), 1), 0, 2) * roty(90));
a = svolume(sp, 1, 1); b = svolume(sp, 2, 1);
xx = smoments(sp, 2, 1, 1, 1); zz = smoments(sp, 2, 3, 3, 1); x = smoments(sp, 1, 1, 1, 1);""")
    assert abs(st.get("a")) == pytest.approx(4 * math.pi / 3, rel=1e-9)
    assert st.get("a") == pytest.approx(st.get("b"), rel=1e-9)
    assert abs(st.get("xx")) == pytest.approx(4 * math.pi / 15, rel=1e-9)
    assert st.get("zz") == pytest.approx(st.get("xx"), rel=1e-9)
    assert abs(st.get("x")) < 1e-12


def test_surface_integral_mistakes(run):
    with pytest.raises(IritError, match="not supported yet"):
        run(PATCH + "v = svolume(s, 1, 0);")
    with pytest.raises(IritError, match="method must be a whole number from 1 to 2"):
        run(PATCH + "v = svolume(s, 3, 1);")
    with pytest.raises(IritError, match="axis1 must be"):
        run(PATCH + "v = smoments(s, 2, 4, 1, 1);")
