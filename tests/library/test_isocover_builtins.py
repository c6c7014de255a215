"""adapiso and splitlst as IRIT's adap_iso.irt calls them (splitlst: splitting.py)."""
import numpy as np
import pytest

from irilike.geom import nurbs as nb
from irilike.lang.errors import IritError
from irilike.model.geom import Curve, PolyObj

SRF = """srf1 = sbezier(list(list(ctlpt(E3, -0.5, -1.0, 0.0), ctlpt(E3, 0.4, 0.0, 0.1),
                             ctlpt(E3, -0.5, 1.0, 0.0)),
                        list(ctlpt(E3, 0.0, -0.7, 0.1), ctlpt(E3, 0.0, 0.0, 0.0),
                             ctlpt(E3, 0.0, 0.7, -0.2)),
                        list(ctlpt(E3, 0.5, -1.0, 0.1), ctlpt(E3, -0.4, 0.0, 0.0),
                             ctlpt(E3, 0.5, 1.0, -0.2))));"""


def test_adapiso_counts_as_irit_and_covers(run):
    # IRIT 11 gives 65 isocurves (COL, 0.05) and 9 (ROW, 0.2) on this surface; its
    # second COL curve starts at (-0.47231445312498, -0.96875, 0.0030761718750019)
    st = run(SRF + """a = adapiso(srf1, true, COL, 0.05, false, false, nil());
b = adapiso(srf1, true, ROW, 0.2, true, false, nil());""")
    a, b = st.get("a").items, st.get("b").items
    assert len(a) == 65 and len(b) == 9 and all(isinstance(c, Curve) for c in a)
    np.testing.assert_allclose(a[1].ctlpts[0], [-0.47231445312498, -0.96875, 0.0030761718750019],
                               atol=1e-12)
    t = np.linspace(0, 1, 33)
    pts = np.stack([nb.curve_eval(c, t) for c in b])
    assert np.linalg.norm(np.diff(pts, axis=0), axis=2).max() <= 0.2


@pytest.mark.parametrize("call, what", [
    ("adapiso(srf1, false, ROW, 0.35, 3, 10, nil())", "quadrilateral tiling"),
    ("adapiso(srf1, true, ROW, 0.05, false, true, nil())", "single path"),
    ("adapiso(srf1, true, ROW, 0.5, false, false, list(point(0, 1, 0), 5000, 100))",
     "weighting by a point"),
])
def test_adapiso_unsupported_options(run, call, what):
    with pytest.raises(IritError, match=what):
        run(SRF + f"a = {call};")


def test_splitlst_one_object_per_record(run):
    st = run("""b = box(vector(0, 0, 0), 1, 1, 1); color(b, red);
s = splitlst(b); c = splitlst(circle(vector(0, 0, 0), 1));""")
    parts = st.get("s").items
    assert len(parts) == 6 and all(isinstance(p, PolyObj) and p.n_records == 1 for p in parts)
    assert all(p.get_attr("color") == st.get("b").get_attr("color") for p in parts)
    assert len(st.get("c").items) == 1 and isinstance(st.get("c").items[0], Curve)


def test_adapiso_partial_isocurves_cover_as_well(run):
    # IRIT 11: 62 isocurves (ROW, 0.05, fulliso false) where the full ones are 33
    st = run(SRF + """a = adapiso(srf1, true, ROW, 0.05, false, false, nil());
b = adapiso(srf1, true, ROW, 0.05, true, false, nil());""")
    a, b = st.get("a").items, st.get("b").items
    assert len(b) == 33 and 50 <= len(a) <= 70
    doms = [nb.curve_domain(c) for c in a]
    assert any(d1 - d0 < 0.99 for d0, d1 in doms)   # some span only part of the domain


def test_splitlst_of_a_number_or_string(run):
    # IRIT 11 prints an empty object list for both
    st = run('a = splitlst(3); b = splitlst("x");')
    assert st.get("a").items == [] and st.get("b").items == []
