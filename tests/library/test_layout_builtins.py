"""prisa as IRIT's prisa.irt, prisanim.irt and corkplug.irt call it."""
import pytest

from irilike.lang.errors import IritError
from irilike.model.geom import Curve, Surface, TrimSurface

CORK = """Cork = ruledSrf(pcircle(vector(0, 0, 0), 1),
                 pcircle(vector(0, 0, 0), 1) * scale(vector(0, 1, 1))
                 * trans(vector(0, 0, 2)));"""


def test_prisa_layout_3d_pieces_and_cross_sections(run):
    st = run(CORK + """a = prisa(Cork, 32, 1, COL, vector(0, 0, 0), false);
b = prisa(Cork, 32, -1, COL, vector(0, 0, 0), false);
c = nth(prisa(Cork, 32, 1, COL, vector(0, 0, 0), true), 1);""")
    (flat,) = st.get("a").items
    assert isinstance(flat, Surface) and abs(flat.ctlpts[..., 2]).max() == 0.0
    assert flat.ctlpts[..., 1].min() == pytest.approx(0.0, abs=1e-12)
    (piece,) = st.get("b").items
    assert piece.orders[1] == 2
    assert isinstance(st.get("c"), Curve)


def test_prisa_of_two_surfaces_puts_them_side_by_side(run):
    st = run(CORK + "a = prisa(list(Cork, Cork), 16, 1, COL, vector(0.5, 0, 0), false);")
    s1, s2 = st.get("a").items
    assert s2.ctlpts[..., 0].min() > s1.ctlpts[..., 0].min()


def test_prisa_bad_input(run):
    trim = (CORK + "t = trimsrf(Cork, ctlpt(E2, 0.1, 0.1) + ctlpt(E2, 0.9, 0.1) + "
            "ctlpt(E2, 0.5, 0.9) + ctlpt(E2, 0.1, 0.1), false);")
    st = run(trim + "a = prisa(t, 16, 1, COL, vector(0, 0, 0), false);")
    assert st.get("a").items and all(isinstance(x, TrimSurface) for x in st.get("a").items)
    with pytest.raises(IritError, match="cross sections of trimmed surfaces"):
        run(trim + "a = prisa(t, 16, 1, COL, vector(0, 0, 0), true);")
    with pytest.raises(IritError, match="non-zero"):
        run(CORK + "a = prisa(Cork, 16, 0, COL, vector(0, 0, 0), false);")
    with pytest.raises(IritError, match="ROW or COL"):
        run(CORK + "a = prisa(Cork, 16, 1, 7, vector(0, 0, 0), false);")
