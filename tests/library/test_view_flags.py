"""The flags the display list is drawn with: viewstate "Illustrt" / "Irit2ps", the toggles
that edit them, iritstate's names for them, and the preview drawn with them."""
from __future__ import annotations

import io

import pytest

from irilike.lang.errors import IritError
from irilike.lang.state import State
from irilike.library.illustrate import view_flags, view_toggles
from irilike.library.setup import new_interpreter


@pytest.fixture
def it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    return new_interpreter(State(out=out, err=out), load_init=False)


def test_defaults_are_the_preview_s_flags(it):
    assert view_flags(it.state) == ("-t 0.02", "-d")
    assert view_toggles(it.state) == {"depthcue": "width", "halo": "on", "hiddenlines": "off", "silhouettes": "off"}


def test_toggles_edit_the_flags_and_keep_the_rest(it):
    it.run_text('viewstate("Illustrt", "-I 4 -t 0.05 -s"); viewstate("Irit2ps", "-W 0.01 -d 0 1");', "<t>")
    it.run_text('viewstate("HiddenLines", "thin"); viewstate("DepthCue", "grey"); viewstate("Silhouettes", on);', "<t>")
    assert view_flags(it.state) == ("-I 4 -t 0.05 -s -h 0.002 -S", "-W 0.01 -D")
    it.run_text('viewstate("Halo", 1); viewstate("HiddenLines", "dashed");', "<t>")   # on stays at its gap
    assert view_flags(it.state)[0] == "-I 4 -t 0.05 -s -S -h dashed"
    it.run_text('viewstate("Halo", off); viewstate("HiddenLines", 1); viewstate("DepthCue", 0);', "<t>")
    assert view_flags(it.state) == ("-I 4 -s -S -t 0 -H", "-W 0.01")
    it.run_text('viewstate("Halo", on); viewstate("Silhouettes", "off"); viewstate("HiddenLines", "gray");', "<t>")
    assert view_flags(it.state)[0] == "-I 4 -s -t 0.02 -h gray"
    assert view_toggles(it.state) == {"depthcue": "off", "halo": "on", "hiddenlines": "gray", "silhouettes": "off"}


def test_old_values_come_back_and_iritstate_names_the_same_flags(it):
    it.run_text('a = viewstate("DepthCue", "gray"); b = viewstate("DepthCue");'
                'c = iritstate("ViewIrit2ps", "-d -W 0.02"); d = viewstate("Irit2ps");', "<t>")
    assert [it.state.get(n) for n in "abcd"] == ["width", "gray", "-D", "-d -W 0.02"]


def test_bad_flags_and_values_are_errors_and_change_nothing(it):
    for bad in ('viewstate("Illustrt", "-q");', 'viewstate("Irit2ps", "-d -D");', 'viewstate("Illustrt", 3);',
                'viewstate("HiddenLines", "sometimes");', 'viewstate("Halo", 2);',
                'iritstate("ViewIllustrt", "-h x");'):
        with pytest.raises(IritError) as e:
            it.run_text(bad, "<t>")
        assert e.value.arg == 1 or "viewstate" in e.value.message
    assert view_flags(it.state) == ("-t 0.02", "-d")


def test_other_viewstate_names_are_kept_as_before(it):
    it.run_text('viewstate("DrawStyle", 1); x = viewstate("DrawStyle");', "<t>")
    assert it.state.get("x") == 1.0


def test_the_preview_is_drawn_with_the_view_flags(it, tmp_path):
    src = "b = box(point(-0.5, -0.5, -0.5), 1, 1, 1); view(b, 1);"
    it.run_text(src, "<t>")
    it.state.flush()
    plain = (tmp_path / "preview.svg").read_text()
    it.run_text('viewstate("HiddenLines", "dashed");', "<t>")      # a flag change redraws it
    it.state.flush()
    dashed = (tmp_path / "preview.svg").read_text()
    assert "stroke-dasharray" in dashed and "stroke-dasharray" not in plain
