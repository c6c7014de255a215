"""splitlst: one object per polygon, polyline or point; the box's faces in IRIT's order."""
from __future__ import annotations

import numpy as np

from irilike.model.geom import PolyObj


def test_a_box_splits_into_its_faces_in_irit_s_order(run):
    st = run('b = box(vector(0, 0, 0), 1, 2, 3); attrib(b, "color", 3); l = splitlst(b);'
             " n = sizeof(l); f = nth(l, 2); c = splitlst(ctlpt(E2, 1, 2)); e = splitlst(list(1, 2));")
    assert st.get("n") == 6.0
    f = st.get("f")
    assert isinstance(f, PolyObj) and f.n_records == 1 and f.kind == "polygons"
    # IRIT's second face of this box is y = 2
    assert np.allclose(f.verts[f.index][:, 1], 2.0)
    assert f.attrs["color"][1] == 3.0
    assert len(st.get("c").items) == 1 and len(st.get("e").items) == 0


def test_pieces_keep_their_own_vertices_and_normals(run):
    st = run("p = circpoly(vector(0, 0, 1), vector(0, 0, 0), 1); s = sphere(vector(0, 0, 0), 1);"
             " l = splitlst(s); k = sizeof(l);")
    s, pieces = st.get("s"), st.get("l").items
    assert st.get("k") == float(s.n_records)
    total = sum(len(p.index) for p in pieces)
    assert total == len(s.index)
    first = pieces[0]
    assert np.allclose(first.verts[first.index], s.verts[s.index[:s.offsets[1]]])
    if s.normals is not None:
        assert np.allclose(first.normals, s.normals[:s.offsets[1]])
