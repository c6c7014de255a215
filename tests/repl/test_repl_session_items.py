"""The interactive session's items through the real shell (prompt_toolkit's pipe input):
input that can never become valid, did you mean, help, undo, completion inside strings,
the pager, what save and illustrate wrote."""
from __future__ import annotations

import io

from repl_helpers import drive

from irilike.lang.state import State
from irilike.library.setup import new_interpreter
from irilike.session import Session


def test_a_statement_that_can_never_be_valid_is_reported_at_once():
    status, out, err, s, _ = drive("a = (1 + * 2;\nb = 1;\nexit();\n")
    assert status == 0
    assert "<stdin>:1:10: syntax error: expected an expression, found '*'" in err
    # the shell did not wait for more lines: the next input ran on its own
    assert s.get("b") == 1.0 and err.count("error") == 1


def test_did_you_mean_and_help_say_what_a_name_is():
    keys = ('sphre(point(0, 0, 0), 1);\ncylinder(point(0,0,0), vector(0,0,1), 1);\nmyval = 2;\n'
            'y = myvall;\nhelp("p2");\nhelp("myval");\np2 = load("x");\nexit();\n')
    _, out, err, _, _ = drive(keys)
    assert "undefined function 'sphre' (did you mean sphere?)" in err
    assert "undefined function 'cylinder' (did you mean cylin?)" in err
    assert "undefined variable 'myvall' (did you mean myval?)" in err
    assert "P2: a constant" in out and "myval: a variable, now a number (2)" in out
    assert "'p2' is a constant and cannot be assigned" in err


def test_undo_after_a_boolean_an_assignment_and_a_function_definition():
    keys = ("b = box(point(-1, -1, -1), 2, 2, 2);\nc = sphere(point(0, 0, 0), 1.2);\nd = b;\n"
            "d = b - c;\nundo();\n"
            "x = 1;\nx = 2;\nundo();\n"
            "f = function(n): return = n * 2;\nf = function(n): return = n * 3;\nundo();\ny = f(5);\n"
            "undo();\nexit();\n")
    status, out, err, s, _ = drive(keys)
    assert status == 0 and err == ""
    d = s.get("d")                                   # d was b again after the Boolean's undo
    assert d.source is None and d.n_records == s.get("b").n_records == 6
    assert s.get("x") == 1.0
    assert s.get("y") is None and s.get("f").source == "function(n): return = n * 2"
    assert "undo: d restored (undid `d = b - c;`" in out
    assert "undo: f restored" in out


def test_tab_completes_attribute_and_file_names_inside_strings(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "uniquepart.itd").write_text("[OBJECT u [NUMBER 7]]\n")
    keys = ['b = box(point(0, 0, 0), 1, 1, 1);\nattrib(b, "HeatW\t', '", "0.1,0.1,0.1,0,0,0.01");\n'
            'u = load("uniq\t', '");\nexit();\n']
    status, _, err, s, _ = drive(keys)
    assert status == 0 and err == ""
    assert s.get("b").get_attr("heatwave") == "0.1,0.1,0.1,0,0,0.01" and s.get("u") == 7.0


def test_long_output_goes_through_the_pager_and_short_output_does_not():
    many = "".join(f"v{i} = {i};\n" for i in range(60))
    status, out, err, s, screen = drive([many + "varlist();\n", ("lines 1-23 of", " "),
                                         ("lines 24-46 of", "q" + "help(\"sphere\");\nexit();\n")])
    assert status == 0 and err == ""
    assert "v59" not in out                          # the lines went to the pager
    # a 24-line screen: 23 lines and the status bar; Space turned a page
    assert "lines 1-23 of" in screen and "Space: on, b: back, q: leave" in screen
    assert "lines 24-46 of" in screen
    assert "sphere(center, r)" in out                # a short help is written plainly
    assert s.get("v59") == 59.0


def test_pipes_and_scripts_never_page():
    out, err = io.StringIO(), io.StringIO()
    s = Session(interp=new_interpreter(State(out=out, err=err)))
    from irilike.repl.shell import run_lines
    run_lines(s, io.StringIO("".join(f"v{i} = {i};\n" for i in range(60)) + "varlist();\n"))
    assert "v59" in out.getvalue()


def test_the_shell_says_what_it_wrote_and_an_included_script_does_not(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "many.irs").write_text('for (i = 1, 1, 3, save("m" + "x", b));\n')
    keys = ('b = box(point(0, 0, 0), 1, 1, 1);\nsave("part", b);\n'
            'illustrate(list(view_mat, b), "d.svg");\ninclude("many.irs");\nexit();\n')
    status, _, err, _, _ = drive(keys)
    assert status == 0
    lines = err.strip().splitlines()
    assert lines[0].startswith("save: wrote part.itd (") and lines[0].endswith("1 object: 6 polygons")
    assert lines[1].startswith("illustrate: wrote d.svg (SVG, ")
    assert len(lines) == 2 and (tmp_path / "mx.itd").exists()


def test_help_for_and_the_ignored_matrix_warning_in_the_shell(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    keys = ('help("for");\nb = box(point(0, 0, 0), 1, 1, 1);\nm = rotx(30);\n'
            'illustrate(list(m, b), "a.svg");\nillustrate(list(view_mat, b), "b.svg");\nexit();\n')
    status, out, err, _, _ = drive(keys)
    assert status == 0
    assert "separated by ':'" in out and "separated by ';'" not in out
    assert err.count("warning:") == 1 and "ignored the matrix 'm' (item 1)" in err
    assert "(view_mat = m;)" in err and (tmp_path / "a.svg").exists()


def test_help_index_and_a_big_list_are_paged_too():
    # (a list shows its first 12 items: a long one is a list of lists)
    keys = ['help("");\n', "q", "l = nil();\n"
            "for (j = 1, 1, 5, r = nil(): for (i = 1, 1, 10, snoc(i * j, r)): snoc(r, l));\nl;\n",
            "G", "q", 'printf("%d\\n", list(sizeof(l)));\nexit();\n']
    status, out, err, s, screen = drive(keys)
    assert status == 0 and err == ""
    assert screen.count("Space: on, b: back, q: leave") >= 2 and "(END)" in screen
    assert "defined in the language:" not in out and "[10] 50" not in out
    assert out.strip().endswith("5")
