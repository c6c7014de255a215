"""The front ends' interface: running text, outcomes, the display list and drawing."""
from __future__ import annotations

import io

from irilike.session import Session


def _session():
    out, err = io.StringIO(), io.StringIO()
    return Session(load_init=False, out=out, err=err), out, err


def test_run_reports_errors_located_and_keeps_going():
    s, out, err = _session()
    assert s.run("a = 2;").ok
    o = s.run("b = a + nope;", "<cell 3>")
    assert not o.ok and o.error.startswith("<cell 3>:1:9: error: undefined variable 'nope'")
    assert o.error in err.getvalue()
    assert s.get("a") == 2.0 and s.get("b") is None
    assert s.run("exit(5);").exit_status == 5


def test_display_listeners_hear_changes_only():
    s, _, _ = _session()
    seen: list[int] = []
    s.on_display(seen.append)
    s.run("a = 1;")
    assert seen == []
    s.run("view(box(point(0, 0, 0), 1, 1, 1), 1);")
    assert len(seen) == 1 and len(s.display_items()) == 1
    s.run("viewclear();")
    assert len(seen) == 2 and s.display_items() == []


def test_draw_gives_the_display_list_as_svg_and_eps():
    s, _, _ = _session()
    s.run("view(box(point(-0.5, -0.5, -0.5), 1, 1, 1), 1);")
    svg = s.draw("svg").decode()
    assert svg.startswith("<?xml") and svg.count("<line") >= 9      # a box: at least 9 edges seen
    eps = s.draw("eps").decode()
    assert eps.startswith("%!PS-Adobe") and "%%BoundingBox" in eps
    pdf = s.draw("pdf")
    assert pdf.startswith(b"%PDF-1.4") and b"/MediaBox" in pdf      # the live view's PDF export
    # another view turns the same box: the drawing changes
    from irilike.model.transform import rot_axis
    assert s.draw("svg", view=rot_axis(0, 40.0) @ rot_axis(1, 30.0)) != s.draw("svg")


def test_help_text_and_completion_through_the_session():
    s, _, _ = _session()
    assert "sphere(" in s.help_text("sphere")
    start, words = s.completions("x = sph")
    assert start == 4 and "sphere" in words
    assert "not a built-in" in s.help_text("no_such_thing")
