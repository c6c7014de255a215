"""maxedgelen: every edge ends at most the bound long, area and outline kept (the
triangle counts 8, 96 and 9 below are IRIT 11's too)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from irilike.geom import polyops
from irilike.geom.edge_split import split_long_edges
from irilike.lang.errors import IritError
from irilike.model.geom import PolyObj


def _max_edge(p):
    t = p.verts[p.index.reshape(-1, 3)]
    return float(np.linalg.norm(np.roll(t, -1, axis=1) - t, axis=2).max())


def test_maxedgelen_counts_and_bounds(run):
    st = run("""t = poly(list(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0)), false);
m = maxedgelen(t, 0.5);
b = maxedgelen(triangl(box(vector(0, 0, 0), 1, 1, 1), 1), 0.6);
s = maxedgelen(poly(list(point(0, 0, 0), point(3, 0, 0), point(0, 0.2, 0)), false), 1);""")
    m, b, s = st.get("m"), st.get("b"), st.get("s")
    assert (m.n_records, b.n_records, s.n_records) == (8, 96, 9)
    assert _max_edge(m) <= 0.5 and _max_edge(b) <= 0.6 and _max_edge(s) <= 1
    assert np.isclose(polyops.area(m), 0.5) and np.isclose(polyops.volume(b), 1.0)
    assert np.allclose(polyops.compute_planes(b)[:, :3], b.planes[:, :3])   # planes kept
    assert m.internal is not None and m.internal.any()


@settings(max_examples=25, deadline=None)
@given(hs.lists(hs.floats(-3, 3), min_size=9, max_size=9), hs.floats(0.2, 2))
def test_split_keeps_area_and_bounds_edges(coords, bound):
    tri = np.array(coords).reshape(3, 3)
    p = PolyObj.from_records("polygons", [tri])
    out = split_long_edges(p, bound)
    assert _max_edge(out) <= bound * (1 + 1e-12)
    assert np.isclose(polyops.area(out), polyops.area(p), rtol=1e-9, atol=1e-12)
    assert np.allclose(polyops.newell_vectors(out).sum(axis=0), polyops.newell_vectors(p)[0])


def test_maxedgelen_mistakes(run):
    with pytest.raises(IritError, match="triangles only"):
        run("x = maxedgelen(box(vector(0, 0, 0), 1, 1, 1), 0.5);")
    with pytest.raises(IritError, match="positive number"):
        run("x = maxedgelen(triangl(box(vector(0, 0, 0), 1, 1, 1), 1), 0);")
    with pytest.raises(IritError, match="more than"):
        run("x = maxedgelen(triangl(box(vector(0, 0, 0), 1, 1, 1), 1), 1e-5);")
