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
