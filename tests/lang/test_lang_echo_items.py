"""What a top-level statement shows, as IRIT shows it: each bare expression of an
'a : b' sequence, no assignment, no setting procedure (viewstate with a value)."""
from __future__ import annotations

import io

from irilike.lang.state import State
from irilike.library.setup import new_interpreter


def _shown(src: str) -> list[str]:
    out = io.StringIO()
    it = new_interpreter(State(out=out, err=io.StringIO()), load_init=False)
    it.run_text(src, "<t>", echo=True)
    return [ln for ln in out.getvalue().splitlines() if ln.strip()]


def test_a_sequence_shows_each_bare_expression_and_no_assignment():
    assert _shown("a = 1: b = 2;") == []
    assert _shown("x = 5: x;") == ["5"]
    assert _shown("y = 7; y: 3 + 4: z = 1;") == ["7", "7"]
    assert _shown("q = 2: q * 10: q + 1;") == ["20", "3"]


def test_viewstate_shows_a_setting_only_when_asked():
    assert _shown('viewstate("DepthCue", "gray");') == []
    assert _shown('viewstate("DepthCue", "gray"); viewstate("DepthCue");') == ['"gray"']


def test_the_sequence_is_still_one_statement_with_the_last_value():
    out = io.StringIO()
    it = new_interpreter(State(out=out, err=io.StringIO()), load_init=False)
    assert it.run_text("a = 1: a + 1;", "<t>", echo=False) == 2.0
