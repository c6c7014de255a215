"""Undo steps and the log of statements, through a session (lang/journal.py)."""
from __future__ import annotations

import io

from irilike.lang.journal import PENDING, UNDO_STEPS
from irilike.session import Session


def _session(undo: bool = True) -> Session:
    s = Session(load_init=False, out=io.StringIO(), err=io.StringIO())
    if undo:
        s.enable_undo()
    return s


def test_undo_takes_back_the_last_statement_that_changed_variables():
    s = _session()
    s.run("a = 1; b = 2;")
    s.run("a = 10: c = 3;")
    s.run('printf("%d\\n", list(a));')          # changes nothing: no step
    s.run("undo();")
    assert s.get("a") == 1.0 and s.get("b") == 2.0 and s.get("c") is None
    s.run("undo();")
    assert s.get("b") is None and s.get("a") == 1.0
    assert "undo: b restored" in s.state.out.getvalue()


def test_undo_keeps_references_not_copies_and_is_bounded():
    s = _session()
    s.run("b = box(point(0, 0, 0), 1, 1, 1);")
    first = s.get("b")
    s.run("b = box(point(0, 0, 0), 2, 2, 2);")
    s.run("undo();")
    assert s.get("b") is first                  # the very object, not a copy
    for i in range(UNDO_STEPS + 5):
        s.run(f"n = {i};")
    s.run(f"undo({UNDO_STEPS + 5});")
    assert "nothing to undo" not in s.state.err.getvalue()
    assert s.get("n") == 4.0                    # only UNDO_STEPS steps were kept
    s.run("undo();")
    assert "undo: nothing to undo" in s.state.err.getvalue()


def test_undo_restores_objects_changed_in_place():
    s = _session()
    s.run('b = box(point(0, 0, 0), 1, 1, 1); l = list(1);')
    s.run('attrib(b, "width", 0.5): snoc(2, l);')
    assert s.get("b").get_attr("width") == 0.5 and len(s.get("l").items) == 2
    s.run("undo();")
    assert s.get("b").get_attr("width") is None and len(s.get("l").items) == 1
    # an item reached through nref is restored in place too
    s.run("m = list(box(point(0, 0, 0), 1, 1, 1));")
    s.run('attrib(nref(m, 1), "gray", 0.5);')
    s.run("undo();")
    assert s.get("m").items[0].get_attr("gray") is None


def test_a_failed_statement_is_undone_too_and_the_log_keeps_successes_only():
    s = _session()
    s.run("a = 1;")
    s.run("a = 2: nope;")                       # fails after changing a
    assert s.get("a") == 2.0
    log = s.state.journal.log
    assert log[0] == "a = 1;" and log[1].startswith("# failed after changing a")
    s.run("undo();")
    assert s.get("a") == 1.0
    assert log[-1].startswith("#")              # that undo is no step of the replay


def test_a_script_keeps_no_journal_unless_it_undoes():
    s = _session(undo=False)
    s.run("a = 1; b = 2;")
    assert s.state.journal is None
    s.run("a = 5; undo(); c = a;")
    assert s.get("c") == 1.0


def test_statements_of_an_included_file_are_one_step(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "inc.irs").write_text("p = 1;\nq = 2;\n")
    s = _session()
    s.run('include("inc.irs");')
    assert s.state.journal.log == ['include("inc.irs");']
    s.run("undo();")
    assert s.get("p") is None and s.get("q") is None


def test_the_journal_leaves_the_predefined_matrices_unmade_and_undo_restores_them():
    s = _session()
    view = s.state.cells["view_mat"]
    s.run("a = 1;")
    assert view.peek() is PENDING               # noting the variables made nothing
    s.run("m = view_mat;")                      # a first read makes it: not a change of view_mat
    assert view.at_start() and [c.name for c, _ in s.state.journal.steps[-1].cells] == ["m"]
    s.run("view_mat = rotx(30);")
    assert not view.at_start() and not s.state.at_start("view_mat")
    s.run("undo();")
    assert view.at_start() and s.get("view_mat").name == "VIEW_MAT"
    prsp = s.state.cells["prsp_mat"]
    s.run("prsp_mat = rotx(10);")               # assigned without ever being read
    s.run("undo();")
    assert prsp.peek() is PENDING and s.get("prsp_mat").name == "PRSP_MAT"
