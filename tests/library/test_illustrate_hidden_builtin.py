"""illustrate() with our hidden-line and silhouette flags (-H, -h width, -S) and attributes."""
from __future__ import annotations

import io
import re

import pytest

from irilike.lang.errors import IritError
from irilike.lang.state import State
from irilike.library.setup import new_interpreter


@pytest.fixture
def interp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    return new_interpreter(State(out=out, err=out), load_init=True), out


# a unit cube seen from a general direction (no face edge-on), scaled into the page
SCENE = """
view_mat = rotz(27) * rotx(-62) * scale(vector(0.5, 0.5, 0.5));
c = box(vector(-0.5, -0.5, -0.5), 1, 1, 1);
"""


def _strokes(text: str) -> list[tuple[float, int]]:
    """(line width, number of path segments) of every stroked path of a PostScript file."""
    out, width, n = [], None, 0
    for ln in text.splitlines():
        if ln.endswith(" setdash") and "setlinewidth" in ln:
            width = float(ln.split()[0])
        elif ln.endswith(" l") or ln.endswith(" s"):
            n += 1
            if ln.endswith(" s"):
                out.append((width, n))
                n = 0
    return out


def test_H_removes_hidden_edges(interp, tmp_path):
    it, _ = interp
    it.run_text(SCENE + 'illustrate(list(view_mat, c), "all.ps", "-t 0", "");\n'
                'illustrate(list(view_mat, c), "vis.ps", "-H -t 0", "");', "<t>")
    all_segs = sum(n for _, n in _strokes((tmp_path / "all.ps").read_text()))
    vis = _strokes((tmp_path / "vis.ps").read_text())
    assert all_segs == 12
    assert len(vis) == 9 and sum(n for _, n in vis) == 9


def test_h_draws_hidden_edges_thin(interp, tmp_path):
    it, _ = interp
    it.run_text(SCENE + 'illustrate(list(view_mat, c), "thin.ps", "-h 0.002 -t 0", "-W 0.01");', "<t>")
    st = _strokes((tmp_path / "thin.ps").read_text())
    thin = sum(n for w, n in st if abs(w - 0.002) < 1e-9)
    wide = sum(n for w, n in st if abs(w - 0.01) < 1e-9)
    assert thin == 3 and wide == 9


def test_hidden_attribute_per_object(interp, tmp_path):
    it, _ = interp
    it.run_text(SCENE + 'd = box(vector(-0.25, -0.25, -0.25), 0.5, 0.5, 0.5);\n'
                'attrib(d, "hidden", "dashed");\n'
                'illustrate(list(view_mat, c, d), "dash.ps", "-t 0", "");', "<t>")
    text = (tmp_path / "dash.ps").read_text()
    # the small box inside the cube: all 12 edges hidden, drawn dashed (each edge its own
    # record with its own phase; the dash shortened by the width, the period 0.035 kept);
    # the cube untouched
    lines = text.splitlines()
    dashed = [i for i, ln in enumerate(lines)
              if re.search(r"setgray \[([\d.]+) ([\d.]+)\] [\d.]+ setdash", ln)
              and abs(sum(map(float, re.search(r"\[([\d.]+) ([\d.]+)\]", ln).groups())) - 0.035) < 1e-6]
    assert len(dashed) == 12
    assert all(lines[i + 2].endswith(" s") for i in dashed)


def test_S_adds_a_wide_sphere_silhouette(interp, tmp_path):
    it, _ = interp
    it.run_text('view_mat = rotz(27) * rotx(-62) * scale(vector(0.5, 0.5, 0.5));\n'
                's = surfrev(arc360(point(0, 0, 0), 0.8, -90, 90) * rotx(90));\n'
                'illustrate(list(view_mat, s), "s.ps", "-t 0 -H -S", "-W 0.005");\n'
                'illustrate(list(view_mat, s), "n.ps", "-t 0 -H", "-W 0.005");', "<t>")
    with_s = _strokes((tmp_path / "s.ps").read_text())
    without = _strokes((tmp_path / "n.ps").read_text())
    assert not any(abs(w - 0.01) < 1e-9 for w, _ in without)
    sil = [(w, n) for w, n in with_s if abs(w - 0.01) < 1e-9]     # twice the line width
    assert sil and sum(n for _, n in sil) >= 32
    # the contour of a radius 0.8 sphere at scale 0.5: every point at 0.4 from the centre
    text = (tmp_path / "s.ps").read_text().split("0.010000 setlinewidth", 1)[1]
    pts = [tuple(map(float, ln.split()[:2])) for ln in text.splitlines()
           if re.match(r"^-?[\d.]+ -?[\d.]+ [mls]$", ln)][:20]
    assert all(abs((x * x + y * y) ** 0.5 - 0.4) < 2e-4 for x, y in pts)


def test_bad_hidden_flags_are_user_errors(interp):
    it, _ = interp
    it.run_text(SCENE, "<t>")
    from irilike.lang.builtins import lookup
    fn = lookup("illustrate")
    with pytest.raises(IritError) as e:
        fn.func(it.state, it.state.get("c"), "x.ps", "-h", "")
    assert e.value.arg == 2
    with pytest.raises(IritError):
        it.run_text('attrib(c, "hidden", "sideways");\nillustrate(list(view_mat, c), "y.ps");', "<t>")


def test_help_mentions_our_flags(interp):
    it, out = interp
    it.run_text('help("illustrate");', "<t>")
    text = out.getvalue()
    assert "-H" in text and "-h width" in text and "-S" in text and "hidden" in text
