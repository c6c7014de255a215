"""smorph and ffmatch as IRIT's morphing and matching scripts call them."""
import numpy as np
import pytest

from irilike.lang.errors import IritError
from irilike.model.geom import Surface

PATCHES = """
s1 = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 1, 0)),
                  list(ctlpt(E3, 1, 0, 0), ctlpt(E3, 1, 1, 1))));
s2 = sbezier(list(list(ctlpt(E3, 0, 0, 1), ctlpt(E3, 0, 2, 0)),
                  list(ctlpt(E3, 2, 0, 0), ctlpt(E3, 1, 1, 3))));
"""


def test_smorph_blends_control_points_and_extrapolates(run):
    # IRIT 11 gives for blend 0.25 the mesh (0,0,0.25) (0,1.25,0) (1.25,0,0) (1,1,1.5)
    st = run(PATCHES + "color(s1, red); m = smorph(s1, s2, 0.25); e = smorph(s1, s2, 1.5);")
    m = st.get("m")
    assert isinstance(m, Surface) and m.is_bezier
    np.testing.assert_allclose(m.ctlpts.reshape(-1, 3),
                               [[0, 0, 0.25], [0, 1.25, 0], [1.25, 0, 0], [1, 1, 1.5]])
    assert m.get_attr("color") is None  # a new surface, as IRIT's
    np.testing.assert_allclose(st.get("e").ctlpts.reshape(-1, 3)[3], [1, 1, 4])


def test_smorph_ends_are_the_operands_after_ffcompat(run):
    st = run(PATCHES + """s3 = sraise(s2, row, 3) * trans(vector(0, 0, 1));
ffcompat(s1, s3); a = smorph(s1, s3, 0); b = smorph(s1, s3, 1);""")
    np.testing.assert_allclose(st.get("a").ctlpts, st.get("s1").ctlpts)
    np.testing.assert_allclose(st.get("b").ctlpts, st.get("s3").ctlpts)


@pytest.mark.parametrize("other", ["sraise(s2, row, 3)", "coerce(s2, p3)",
                                   "coerce(s2, bspline_type)"])
def test_smorph_refuses_incompatible_surfaces(run, other):
    with pytest.raises(IritError, match="not compatible"):
        run(PATCHES + f"m = smorph(s1, {other}, 0.5);")


LINES = """
c1 = cbspline(3, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0), ctlpt(E2, 2, 0), ctlpt(E2, 3, 0)),
              list(kv_open));
c2 = cbspline(3, list(ctlpt(E2, 0, 1), ctlpt(E2, 0.2, 1), ctlpt(E2, 0.4, 1), ctlpt(E2, 3, 1)),
              list(kv_open));
"""


@pytest.mark.parametrize("norm", [1, 2, 3, 4, -2])
def test_ffmatch_keeps_the_shape_and_ends(run, norm):
    st = run(LINES + f"""m = ffmatch(c1, c2, 6, 40, 3, false, {norm});
a = ceval(m, 0); b = ceval(m, 1); d = pdomain(m);""")
    m = st.get("m")
    assert m.order == 5  # quadratic composed with a quadratic
    np.testing.assert_allclose(st.get("a").coords, [0, 1], atol=1e-9)
    np.testing.assert_allclose(st.get("b").coords, [3, 1], atol=1e-9)
    assert [x for x in st.get("d").items] == [0, 1]
    from irilike.geom import nurbs as nb
    x = nb.curve_eval(m, np.linspace(0, 1, 201))
    np.testing.assert_allclose(x[:, 1], 1.0, atol=1e-9)
    assert np.all(np.diff(x[:, 0]) >= -1e-9)  # monotone: the same line, traversed once


def test_ffmatch_distance_norm_follows_the_first_curve(run):
    # c2's points crowd at its start; matched by distance they spread like c1's
    st = run(LINES + "m = ffmatch(c1, c2, 10, 60, 2, false, 3); p = ceval(m, 0.5);")
    assert abs(st.get("p").coords[0] - 1.5) < 0.35


def test_ffmatch_bad_arguments(run):
    with pytest.raises(IritError, match="not supported yet"):
        run(LINES + "m = ffmatch(c1, c2, 6, 40, 3, true, 1);")
    with pytest.raises(IritError, match="norm"):
        run(LINES + "m = ffmatch(c1, c2, 6, 40, 3, false, 7);")
    with pytest.raises(IritError, match="at most the samples"):
        run(LINES + "m = ffmatch(c1, c2, 60, 40, 3, false, 1);")
