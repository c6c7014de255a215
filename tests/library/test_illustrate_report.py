"""illustrate: the line saying what was written, and the warning for ignored matrices."""
from __future__ import annotations

import io
import re

import pytest

from irilike.library.illustrate import ignored_matrices
from irilike.session import Session


@pytest.fixture()
def shell(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s = Session(out=io.StringIO(), err=io.StringIO(), preview=False)
    s.state.interactive = True
    s.run("b = box(point(0, 0, 0), 1, 1, 1); m = rotx(30);")
    return s


def test_the_shell_says_what_illustrate_wrote(shell, tmp_path):
    shell.run('illustrate(list(view_mat, b), "d.ps", "-t 0.03", "-W 0.02");')
    line = shell.state.err.getvalue().strip()
    size = (tmp_path / "d.ps").stat().st_size
    # a box's 12 edges chain into 4 to 6 polylines (8 corners of odd degree: 4 at least)
    assert line.startswith("illustrate: wrote d.ps (EPS, ") and re.search(r"1 object, [4-6] polylines", line)
    assert f"{size / 1000:.1f} kB" in line or f"{size} bytes" in line
    shell.run('illustrate(list(view_mat, b), "d.svg");')
    assert "illustrate: wrote d.svg (SVG, " in shell.state.err.getvalue()


def test_a_script_says_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s = Session(out=io.StringIO(), err=io.StringIO(), preview=False)
    s.run('b = box(point(0, 0, 0), 1, 1, 1); illustrate(list(view_mat, b), "d.ps");')
    assert s.state.err.getvalue() == "" and (tmp_path / "d.ps").exists()


def test_matrices_other_than_view_mat_are_named_once_per_call(shell):
    shell.run('illustrate(list(m, b), "a.ps");')
    err = shell.state.err.getvalue()
    assert err.count("warning:") == 1
    assert "ignored the matrix 'm' (item 1)" in err and "(view_mat = m;)" in err
    shell.run('illustrate(list(view_mat * scale(vector(2, 2, 2)), b, list(m)), "b.ps");')
    err = shell.state.err.getvalue()
    assert err.count("warning:") == 2
    assert "an unnamed one (item 1); 'm' (item 3, item 1)" in err
    shell.run('illustrate(list(view_mat, prsp_mat, b), "c.ps");')
    assert shell.state.err.getvalue().count("warning:") == 2     # the view's own: no warning


def test_ignored_matrices_of_values():
    s = Session(load_init=False)
    s.run("m = rotx(3); v = view_mat;")
    assert ignored_matrices(s.get("view_mat")) == []
    # a copy of the view in another variable takes that variable's name: no longer the view
    assert ignored_matrices(s.get("v")) == [("v", "the object drawn")]
    assert ignored_matrices(s.get("m")) == [("m", "the object drawn")]


def test_a_script_says_what_it_wrote_when_asked(tmp_path, monkeypatch):
    import subprocess
    import sys
    monkeypatch.chdir(tmp_path)
    s = Session(out=io.StringIO(), err=io.StringIO(), preview=False)
    s.run('iritstate("ReportFiles", on); b = box(point(0, 0, 0), 1, 1, 1); save("p", b);'
          'iritstate("ReportFiles", off); save("q", b);')
    lines = s.state.err.getvalue().splitlines()
    assert len(lines) == 1 and lines[0].startswith("save: wrote p.itd (")
    (tmp_path / "w.irs").write_text('b = box(point(0, 0, 0), 1, 1, 1);\nillustrate(list(view_mat, b), "w.svg");\n')
    quiet = subprocess.run([sys.executable, "-m", "irilike", "w.irs"], capture_output=True, text=True,
                           timeout=120)
    told = subprocess.run([sys.executable, "-m", "irilike", "--report-files", "w.irs"], capture_output=True,
                          text=True, timeout=120)
    assert quiet.returncode == told.returncode == 0 and quiet.stderr == ""
    assert told.stderr.startswith("illustrate: wrote w.svg (SVG, ") and told.stderr.count("\n") == 1
