"""cbisector3d and sbisector through the language."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom import nurbs as nb
from irilike.lang.errors import IritError
from irilike.model.geom import Surface

C = ("c1 = cbezier(list(ctlpt(E3, -1, 0, 0), ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 0, 0.5)));"
     " c2 = cbezier(list(ctlpt(E3, -1, 0, 1), ctlpt(E3, 1, 0, -1)));")


def test_the_three_bisectors(run):
    st = run(C + " a = cbisector3d(list(c1, c2), 1); b = cbisector3d(list(c1, point(0, 0, 1)), 0);"
                 " s = sbisector(sbezier(list(list(ctlpt(E3, -1, -1, 0), ctlpt(E3, 1, -1, 0)),"
                 " list(ctlpt(E3, -1, 1, 0), ctlpt(E3, 1, 1, 0)))), point(0, 0, 1));")
    for k in "abs":
        assert isinstance(st.get(k), Surface) and st.get(k).ptype == "P3"
    # a figure seen in IRIT: seval(b, 0.3, 0.2) is (-0.62131, 0.65470, 0.89454)
    assert np.allclose(nb.surface_eval(st.get("b"), [0.3], [0.2])[0], [-0.62131, 0.65470, 0.89454], atol=1e-5)


@pytest.mark.parametrize("src,msg", [
    ("a = cbisector3d(list(c1), 1);", "list of two curves or of a curve and a point"),
    ("a = cbisector3d(list(c1, 3), 1);", "list of two curves"),
    ("a = cbisector3d(list(c1, c2), 4);", "not supported yet"),
    ("a = cbisector3d(list(c1, c2), 2);", "must be 1"),
    ("a = sbisector(c1, point(0, 0, 0));", "sbisector"),
])
def test_bad_input_is_a_clear_error(run, src, msg):
    with pytest.raises(IritError, match=msg):
        run(C + src)
