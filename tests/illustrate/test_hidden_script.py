"""End to end: objects made by a script, then silhouettes and visibility on them."""
from __future__ import annotations

import io

import numpy as np

from hidden_helpers import IRIT_VIEW
from irilike.illustrate.hidden import classify_set
from irilike.illustrate.occluders import scene_occluders
from irilike.illustrate.polylines import PolylineSet
from irilike.illustrate.silhouette import leaf_silhouette, view_direction


def _run(src: str):
    from irilike.lang.state import State
    from irilike.library.setup import new_interpreter
    out = io.StringIO()
    interp = new_interpreter(State(out=out, err=out), load_init=False)
    interp.run_text(src, "<test>")
    return interp.state


def test_script_box_silhouette_and_hidden_edges():
    st = _run("b = box(point(0, 0, 0), 1, 1, 1);\ns = sphere(point(0, 0, 3), 0.5);\n")
    b, s = st.get("b"), st.get("s")
    d = view_direction(IRIT_VIEW)
    pts, off = leaf_silhouette(b, d)
    assert len(off) == 2 and len(pts) == 7            # the hexagon, closed
    spts, soff = leaf_silhouette(s, d)
    assert len(soff) >= 2 and np.all(np.linalg.norm(spts - [0, 0, 3], axis=1) < 0.5 + 1e-9)
    # the silhouette in view space, against the box's own triangles: all visible
    occ = scene_occluders(b, IRIT_VIEW)
    tris, closed = occ.tris, occ.closed
    ps = PolylineSet.from_csr(pts @ IRIT_VIEW[:3, :3], off)
    out, hid = classify_set(ps, tris, closed=closed)
    assert not hid.any() and out.n_records == 1
