"""trimsrf, strimsrf and ctrimsrf, and trimmed surfaces through the language."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom import nurbs as nb
from irilike.lang.errors import IritError
from irilike.model.geom import Curve, Surface, TrimSurface

SRF = ("s = sbspline(2, 2, list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 2, 0)),"
       " list(ctlpt(E3, 3, 0, 0), ctlpt(E3, 3, 2, 1))), list(list(KV_OPEN), list(KV_OPEN)));"
       " c = circle(vector(0.5, 0.5, 0), 0.2);")


def test_trimsrf_adds_the_domain_loop_unless_told_there_is_one(run):
    st = run(SRF + " a = trimsrf(s, c, false); b = trimsrf(s, list(c, c * trans(vector(0.1, 0, 0))), true);"
                   " ta = thisobj(\"a\"); tt = TRIMSRF_TYPE;")
    a, b = st.get("a"), st.get("b")
    assert isinstance(a, TrimSurface) and len(a.loops) == 2 and len(b.loops) == 2
    assert st.get("ta") == st.get("tt") == 12.0
    # the added loop is the boundary of the domain
    outer = a.loops[0][0]
    u0, u1, v0, v1 = nb.surface_domain(a.surface)
    p = nb.curve_eval(outer, np.linspace(*nb.curve_domain(outer), 5))
    assert np.allclose(p, [[u0, v0], [u1, v0], [u1, v1], [u0, v1], [u0, v0]])


def test_strimsrf_and_ctrimsrf_take_it_apart(run):
    st = run(SRF + " a = trimsrf(s, c, false); s2 = strimsrf(a); uv = ctrimsrf(a, true);"
                   " xyz = ctrimsrf(a, false); m = a * trans(vector(0, 0, 1));")
    assert isinstance(st.get("s2"), Surface) and st.get("s2") == st.get("s")
    uv, xyz = st.get("uv").items, st.get("xyz").items
    assert len(uv) == len(xyz) == 2 and all(isinstance(c, Curve) for c in uv + xyz)
    # the Euclidean circle lies on the surface at the parameters of the (u, v) one
    circ, on = uv[1], xyz[1]
    t = np.linspace(*nb.curve_domain(circ), on.n)
    q = nb.curve_eval(circ, t)
    expect = nb.surface_eval(st.get("s"), q[:, 0], q[:, 1])
    assert np.allclose(on.ctlpts, expect, atol=1e-12)
    assert isinstance(st.get("m"), TrimSurface)
    assert np.allclose(st.get("m").surface.ctlpts[..., 2], st.get("s").ctlpts[..., 2] + 1)


@pytest.mark.parametrize("src,msg", [
    ("a = trimsrf(s, 1, false);", "argument 2 must be a curve or a list of curves"),
    ("a = trimsrf(s, list(), false);", "no trimming curves"),
    ("a = trimsrf(s, cbezier(list(ctlpt(E1, 0), ctlpt(E1, 1))), false);", "needs \\(u, v\\)"),
    ("a = strimsrf(s);", "strimsrf"),
])
def test_mistakes_are_named(run, src, msg):
    with pytest.raises(IritError, match=msg):
        run(SRF + " " + src)


def test_a_trimmed_surface_saves_and_loads(run, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    st = run(SRF + ' a = trimsrf(s, c, false); save("t", a); b = load("t");')
    assert st.get("b") == st.get("a")
