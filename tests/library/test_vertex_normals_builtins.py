"""pnormal and smoothnrml: vertex normals in IRIT's convention (a data file's vertex
order, normals opposite to outward); the figures below were checked with IRIT 11."""
import math

import numpy as np
import pytest

from irilike.io.itd import dumps_itd
from irilike.lang.errors import IritError
from irilike.model.values import Vector

TRI = "t = poly(list(point(0, 0, 0), point(1, 0, 0), point(0, 0, 1)), false);\n"
FAN = """t1 = poly(list(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0)), false);
t2 = poly(list(point(0, 0, 0), point(0, 1, 0), point(-3, 0, 1)), false);
t3 = poly(list(point(0, 0, 0), point(0, -1, 0.5), point(1, 0, 0)), false);
m = mergepoly(list(t1, t2, t3));
"""


def _normal_lines(text):
    return [ln.strip() for ln in text.splitlines() if "NORMAL" in ln]


def test_pnormal_reads_the_plane_then_sets_and_returns_the_old(run):
    st = run(TRI + """a = pnormal(t, 2, 0);
b = pnormal(t, 0, vector(0, 0, 7));
c = pnormal(t, 0, nil());""")
    # as IRIT: the plane normal (its file's PLANE 0 -1 0 0), then the normal given
    assert list(st.get("a").xyz) == [0, -1, 0] and list(st.get("b").xyz) == [0, -1, 0]
    assert isinstance(st.get("c"), Vector) and list(st.get("c").xyz) == [0, 0, 7]
    text = dumps_itd(st.get("t"))
    assert "[[NORMAL 0 0 7] 0 0 0]" in text        # vertex 0 as the file lists it


def test_pnormal_counts_the_first_polygon_only(run):
    with pytest.raises(IritError, match="out of range 0..3"):
        run('b = box(vector(0, 0, 0), 1, 1, 1); n = pnormal(b, 5, vector(0, 0, 1));')
    with pytest.raises(IritError, match="belong to polygons"):
        run('l = poly(list(point(0, 0, 0), point(1, 0, 0)), true); n = pnormal(l, 0, 0);')


def test_smoothnrml_averages_unit_plane_normals_at_shared_vertices(run):
    st = run(FAN + "s = smoothnrml(m, 90);")
    text = dumps_itd(st.get("s"))
    n1, n2, n3 = np.array([0, 0, 1.0]), np.array([1, 0, 3.0]), np.array([0, 1, 2.0])
    avg = n1 + n2 / np.linalg.norm(n2) + n3 / np.linalg.norm(n3)
    avg /= np.linalg.norm(avg)
    assert np.allclose(avg, [0.10921771476885, 0.15445717347751, 0.98194423076976])  # IRIT's
    s = st.get("s")
    at_origin = np.all(s.verts[s.index] == 0, axis=1)
    # irilike's normals point outward: the data file's (IRIT's) are their opposite
    assert np.allclose(-s.normals[at_origin], avg) and at_origin.sum() == 3
    assert len(_normal_lines(text)) == 9


def test_smoothnrml_keeps_corners_that_turn_too_far(run):
    # at 12 degrees only the corners whose polygon is within 12 degrees of the average move
    st = run(FAN + "s = smoothnrml(m, 12); b = smoothnrml(box(vector(0, 0, 0), 1, 1, 1), 30);"
             "c = smoothnrml(box(vector(0, 0, 0), 1, 1, 1), 90);")
    s = st.get("s")
    planes = s.planes[np.repeat(np.arange(3), 3), :3]
    moved = ~np.all(np.isclose(s.normals, planes), axis=1)
    assert moved.sum() == 3   # (0,0,0) of t1, (0,1,0) of t1 and of t2, as IRIT
    assert st.get("b").normals is None                       # 54.7 degrees > 30
    c = st.get("c")
    assert np.allclose(np.abs(c.normals), 1 / math.sqrt(3))


def test_smoothnrml_negative_clears_and_lists_each_object_alone(run):
    st = run(FAN + """s = smoothnrml(m, 90); c = smoothnrml(s, -1);
l = smoothnrml(list(m, box(vector(0, 0, 0), 1, 1, 1)), 90);""")
    assert st.get("c").normals is None and st.get("c").planes is not None
    m2, b2 = st.get("l").items
    corner = np.all(b2.verts[b2.index] == 0, axis=1)
    assert np.allclose(-b2.normals[corner], 1 / math.sqrt(3))   # the box's own average
    with pytest.raises(IritError, match="polygonal object"):
        run("x = smoothnrml(circle(vector(0, 0, 0), 1), 10);")
