"""The front ends' interface: running text, outcomes, the display list and drawing."""
from __future__ import annotations

import io

import pytest

from irilike.session import Session


@pytest.fixture(autouse=True)
def _in_a_temporary_directory(tmp_path, monkeypatch):
    # the session writes its preview file (preview.svg) in the working directory
    monkeypatch.chdir(tmp_path)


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


def test_errors_go_where_the_caller_says_and_nowhere_else():
    s, _, err = _session()
    cell = io.StringIO()
    o = s.run("a = 1;\nb = a + nope;", "<cell 2>", errors=cell)
    assert not o.ok and cell.getvalue().startswith("<cell 2>:2:9: error: undefined variable 'nope'")
    assert o.error in cell.getvalue() and err.getvalue() == ""
    s.run('warn = iritstate("NoSuchState", 1);', errors=cell)    # warnings still go to err
    assert "unknown state" in err.getvalue() and "unknown state" not in cell.getvalue()


def test_without_preview_no_file_is_written(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    s = Session(load_init=False, out=out, err=out, preview=False)
    seen: list[int] = []
    s.on_display(seen.append)
    assert s.run("view(box(point(0, 0, 0), 1, 1, 1), 1);").ok
    s.run('iritstate("ViewFile", "other.svg");\nviewobj(sphere(point(2, 0, 0), 1));\nchdir("..");')
    assert len(seen) == 2 and len(s.display_items()) == 2      # the display list is kept as ever
    assert list(tmp_path.iterdir()) == [] and "preview" not in out.getvalue()
    # and the shell's session (preview on) writes it
    s2 = Session(load_init=False, out=out, err=out)
    monkeypatch.chdir(tmp_path)
    s2.run("view(box(point(0, 0, 0), 1, 1, 1), 1);")
    assert (tmp_path / "preview.svg").exists()


def test_illustrate_listeners_hear_each_file_written(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s, _, err = _session()
    seen = []
    s.on_illustrate(seen.append)
    s.run('b = box(point(-0.5, -0.5, -0.5), 1, 1, 1);\nillustrate(list(b), "b.ps", "-t 0.02", "-d");\n'
          'illustrate(b, "b.svg");')
    assert [i.path for i in seen] == ["b.ps", "b.svg"] and [i.is_svg for i in seen] == [False, True]
    assert seen[0].iflags == "-t 0.02" and seen[0].pflags == "-d"
    # the record draws the file's picture again: the SVG file is what draw gives (but its title)
    again = s.draw("svg", [seen[1].objects], seen[1].iflags, seen[1].pflags, seen[1].view).decode()
    assert "<path" in again or "<line" in again
    assert again.replace("<title>irilike<", "<title>b.svg<") == (tmp_path / "b.svg").read_text()
    # a failing listener is a warning; the statement and the file stand
    s.on_illustrate(lambda ill: 1 / 0)
    assert s.run('illustrate(b, "c.ps");').ok and (tmp_path / "c.ps").exists()
    assert "illustration listener failed: ZeroDivisionError" in err.getvalue()
    # a bad call writes nothing and tells nobody
    assert not s.run('illustrate(b, "d.ps", "-bogus");').ok and len(seen) == 3


def test_find_help_and_is_complete():
    s, _, _ = _session()
    assert "sphere(" in s.find_help("sphere") and s.find_help("no_such_thing") is None
    assert s.find_help("for") and s.find_help("HeatWave")
    assert s.is_complete("a = 1;") and not s.is_complete("a = (1 +") and not s.is_complete('a = "x;')
