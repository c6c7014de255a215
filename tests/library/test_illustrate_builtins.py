"""The illustrate built-in and the display built-ins (view, viewobj, interact, viewclear)."""
from __future__ import annotations

import io
import re

import pytest

from irilike.lang.builtins import lookup
from irilike.lang.errors import IritError
from irilike.lang.state import State
from irilike.library.setup import new_interpreter


@pytest.fixture
def interp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    it = new_interpreter(State(out=out, err=out), load_init=True)
    return it, out


SCENE = """
c = box(vector(0, 0, 0), 1, 1, 1);
s = sphere(vector(0.5, 0.5, 0.5), 0.7);
"""


def test_illustrate_writes_eps_with_both_flag_strings(interp, tmp_path):
    it, _ = interp
    it.run_text(SCENE + 'illustrate(list(view_mat, c, s), "fig.ps", "-s -l 0.02 -t 0.03", "-W 0.04 -d");',
                "<t>")
    text = (tmp_path / "fig.ps").read_text()
    assert text.startswith("%!PS-Adobe-3.0 EPSF-3.0")
    widths = [float(w) for w in re.findall(r" ([\d.]+) [\d.]+ L$", text, re.M)]
    assert len(widths) > 300 and max(widths) <= 0.04 + 1e-6 and min(widths) < 0.01


def test_illustrate_svg_and_display_list(interp, tmp_path):
    it, out = interp
    it.run_text(SCENE + 'view(list(c, s), 1);\nviewobj(c);\nillustrate("d.svg");', "<t>")
    it.state.flush()  # the command line and the REPL do this after every script / input
    assert (tmp_path / "preview.svg").exists()
    assert "preview" in out.getvalue()
    svg = (tmp_path / "d.svg").read_text()
    assert svg.count("<path") > 10
    it.run_text('viewclear();\nillustrate("e.ps");', "<t>")
    assert "%%BoundingBox: 0 0 0 0" in (tmp_path / "e.ps").read_text() or \
        (tmp_path / "e.ps").stat().st_size < 3000


def test_an_empty_drawing_says_so(interp, tmp_path):
    it, out = interp
    it.run_text(SCENE + 'e = c - c;\nillustrate(list(view_mat, e), "e.ps", "-H", "");\n'
                'illustrate(list(view_mat, c), "c.ps", "-H", "");', "<t>")
    text = out.getvalue()
    assert "warning: illustrate: e.ps is empty: the scene has nothing to draw" in text
    assert "c.ps is empty" not in text and (tmp_path / "e.ps").exists()


def test_delayed_clear_waits_for_the_next_object(interp):
    it, _ = interp
    it.run_text(SCENE + "viewobj(c);\nviewobj(s);\nviewdclear();", "<t>")
    assert len(it.state.display) == 2            # nothing cleared yet
    it.run_text("viewobj(s);\nviewobj(c);", "<t>")
    assert [o.name for o in it.state.display] == ["s", "c"]   # cleared once, then kept
    it.run_text("viewdclear();\nviewclear();\nviewobj(c);\nviewobj(s);", "<t>")
    assert len(it.state.display) == 2            # a clear cancels the delayed one


def test_view_file_state_and_interact_never_block(interp, tmp_path):
    it, _ = interp
    it.run_text(SCENE + 'iritstate("ViewFile", "pv.svg");\ninteract(s);\nviewstate("DrawStyle", 1);', "<t>")
    it.state.flush()
    assert (tmp_path / "pv.svg").exists()


def test_bad_flags_are_errors_naming_the_argument(interp):
    it, _ = interp
    with pytest.raises(IritError) as e:
        it.run_text(SCENE + 'illustrate(c, "x.ps", "-s -Q", "");', "<t>")
    assert "-Q" in e.value.message
    with pytest.raises(IritError) as e:
        it.run_text(SCENE + 'illustrate(c, "x.ps", "", "-p z 1");', "<t>")
    assert "-p" in e.value.message
    b = lookup("illustrate")
    st = State()
    with pytest.raises(IritError) as e:
        b.func(st, None, "x.ps", "-l", "")
    assert e.value.arg == 2
    with pytest.raises(IritError) as e:
        b.func(st, None, "x.ps", "", "-W")
    assert e.value.arg == 3


def test_bad_attribute_values_never_reach_postscript(interp, tmp_path):
    it, _ = interp
    with pytest.raises(IritError, match="dash"):
        it.run_text(SCENE + 'attrib(c, "dash", "] 0 setdash (x) show");\nillustrate(c, "y.ps");',
                    "<t>")
    assert not (tmp_path / "y.ps").exists()


def test_seeded_decorations_are_reproducible(interp, tmp_path):
    it, _ = interp
    src = (SCENE + 'attrib(s, "SpeedWave", "0.5,1,0,0,0.5,0.2,0.1,0.05,0.01");\n'
           'attrib(c, "HeatWave", "0.5,0.5,0.1,0.1,0.05,0.01");\n'
           'iritstate("RandomInit", 7);\nillustrate(list(c, s), "{}", "-t 0.02", "-d");')
    it.run_text(src.format("r1.ps"), "<t>")
    it.run_text(src.format("r2.ps"), "<t>")
    a = re.sub("%%Title.*", "", (tmp_path / "r1.ps").read_text())
    b = re.sub("%%Title.*", "", (tmp_path / "r2.ps").read_text())
    assert a == b
    it.run_text(src.replace('"RandomInit", 7', '"RandomInit", 8').format("r3.ps"), "<t>")
    assert re.sub("%%Title.*", "", (tmp_path / "r3.ps").read_text()) != a
    assert a.count(" L\n") > 0


def test_every_display_builtin_has_help():
    for name in ("illustrate", "view", "viewobj", "interact", "viewclear", "viewstate"):
        b = lookup(name)
        assert b is not None and b.help.startswith(name + "(")


def test_freeform_surface_from_the_language(interp, tmp_path):
    it, _ = interp
    it.run_text('c = circle(point(0, 0, 0), 0.2) * rx(90) * tx(0.6);\nt = surfrev(c);\n'
                'illustrate(list(view_mat, t), "t1.ps", "-s -l 0.02 -t 0 -I 6", "-W 0.02 -D");\n'
                'attrib(t, "num_of_isolines", 2);\n'
                'illustrate(list(view_mat, t), "t2.ps", "-s -l 0.02 -t 0 -I 6", "-W 0.02 -D");', "<t>")
    n1 = (tmp_path / "t1.ps").read_text().count(" L\n")
    n2 = (tmp_path / "t2.ps").read_text().count(" L\n")
    # twice the isocurves asked for: 6 a way put 5 distinct ones on the torus, 12 put 11
    # (IRIT's placement, the seam once), so 2.2 times the pieces (no trimming here)
    assert n1 > 500 and abs(n2 / n1 - 2.2) < 0.1
