"""savews / loadws / savelog / undo as a script uses them (library/workspace.py)."""
from __future__ import annotations

import io

import pytest

from irilike.session import Session
from support import same_value


def _session(**kw) -> Session:
    return Session(out=io.StringIO(), err=io.StringIO(), **kw)


def test_savews_keeps_what_differs_from_start_up_and_loadws_gives_it_back(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    a = _session()
    assert a.run('resolution = 32; x = 3; f = function(n): return = n * x; b = box(point(0, 0, 0), 1, 2, 3);'
                 'attrib(b, "width", 0.1); savews("ws");').ok
    assert (tmp_path / "ws.iws").exists()
    b = _session()
    assert b.run('x = 100; kept = 7; loadws("ws"); y = f(2);').ok
    assert b.get("y") == 6.0 and b.get("kept") == 7.0 and b.get("resolution") == 32.0
    for name in ("x", "b", "f"):
        assert same_value(a.get(name), b.get(name), name) is None
    names = {n for n, _ in __import__("irilike.library.workspace", fromlist=["x"]).workspace_variables(a.state)}
    assert names == {"resolution", "x", "f", "b"}    # not axes, view_mat, the stdlib's functions


def test_loadws_is_one_undo_step(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    a = _session()
    a.run("x = 1; savews();")                       # the default name: irilike.iws
    b = _session()
    b.enable_undo()
    b.run("x = 2;")
    b.run('loadws("irilike");')
    assert b.get("x") == 1.0
    b.run("undo();")
    assert b.get("x") == 2.0


def test_a_workspace_function_must_be_one_definition(tmp_path, monkeypatch):
    from irilike.io.workspace import write_workspace
    monkeypatch.chdir(tmp_path)

    class Fake:
        TYPE_NAME = "function"
        name = "f"
        source = 'function(x): return = x; system("rm -rf /")'
    write_workspace("bad.iws", [("f", Fake())])
    s = _session()
    out = s.run('loadws("bad");')
    assert not out.ok and "does not hold one function definition" in out.error
    assert s.get("f") is None


def test_loadws_errors_name_the_file_and_set_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "junk.iws").write_text("not a zip")
    s = _session()
    s.run("x = 5;")
    for src in ('loadws("junk");', 'loadws("missing");'):
        out = s.run(src)
        assert not out.ok and "loadws:" in out.error and ".iws" in out.error
    assert s.get("x") == 5.0


def test_savelog_writes_the_statements_that_succeeded(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s = _session()
    out = s.run('savelog("s.irs");')
    assert not out.ok and "keeps no log" in out.error        # a script keeps none
    s.enable_undo()
    s.run("a = 1;")
    s.run("b = nope;")
    s.run('c = a + 1; savelog("s.irs");')
    text = (tmp_path / "s.irs").read_text()
    assert text.startswith("# irilike session log") and "a = 1;\nc = a + 1;\n" in text
    assert "nope" not in text


@pytest.mark.parametrize("src,report", [
    ('save("p", box(point(0, 0, 0), 1, 1, 1));', "save: wrote p.itd ("),
    ('savews("w");', "savews: wrote w.iws ("),
])
def test_files_written_are_reported_in_the_shell_only_unless_asked(tmp_path, monkeypatch, src, report):
    monkeypatch.chdir(tmp_path)
    quiet = _session()
    quiet.run(src)
    assert report not in quiet.state.err.getvalue()          # a script: quiet
    asked = _session()
    asked.run('old = iritstate("ReportFiles", on);' + src)
    assert report in asked.state.err.getvalue()
    shell = _session()
    shell.state.interactive = True
    shell.run(src)
    assert report in shell.state.err.getvalue()
    shell.run('old = iritstate("ReportFiles", off);' + src)
    assert shell.state.err.getvalue().count(report) == 1
