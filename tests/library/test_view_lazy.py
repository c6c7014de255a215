"""The lazy preview of view/viewobj and viewremove."""
from __future__ import annotations

import io
import subprocess
import sys

import pytest

from irilike.lang.state import State
from irilike.library import illustrate as ill
from irilike.library.setup import new_interpreter


@pytest.fixture
def interp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    return new_interpreter(State(out=out, err=out), load_init=False), out


def test_a_loop_of_viewobj_draws_the_preview_once(interp, tmp_path, monkeypatch):
    it, out = interp
    calls = []
    real = ill.write_preview
    monkeypatch.setattr(ill, "write_preview", lambda *a, **k: calls.append(1) or real(*a, **k))
    it.run_text("for (i = 1, 1, 200, viewobj(box(vector(i, 0, 0), 0.5, 0.5, 0.5)));", "<t>")
    assert len(it.state.display) == 200
    assert not (tmp_path / "preview.svg").exists() and calls == []  # nothing drawn yet
    it.state.flush()
    assert calls == [1] and (tmp_path / "preview.svg").stat().st_size > 1000
    assert out.getvalue().count("preview written to preview.svg") == 1
    it.state.flush()  # nothing pending: no second drawing
    assert calls == [1]


def test_viewremove_by_variable_and_object_name(interp):
    it, out = interp
    it.run_text('a = box(vector(0, 0, 0), 1, 1, 1);\nb = sphere(vector(3, 0, 0), 1);\n'
                'c = list(a, b);\nsetname(c, 1, "ball");\n'
                'view(a, 1);\nviewobj(b);\nviewobj(c);\nviewremove("A");', "<t>")
    d = it.state.display
    assert [o.name for o in d] == ["b", "c"]
    # members keep the names of the variables they came from: 'a' left the list too
    assert [o.name for o in d[1].items] == ["ball"]
    it.run_text('viewremove("ball");', "<t>")
    assert len(d) == 2 and len(d[1].items) == 0          # the named member left the list
    assert len(it.state.get("c").items) == 2               # the variable is untouched
    it.run_text('viewremove("nothing");', "<t>")
    assert "no object called 'nothing'" in out.getvalue() and len(d) == 2


def test_viewclear_blanks_a_drawn_preview(interp, tmp_path):
    it, _ = interp
    it.run_text("view(sphere(vector(0, 0, 0), 1), 1);", "<t>")
    it.state.flush()
    full = (tmp_path / "preview.svg").stat().st_size
    it.run_text("viewclear();", "<t>")
    it.state.flush()
    assert (tmp_path / "preview.svg").stat().st_size < full / 4


def test_changing_the_view_file_mid_script_finishes_the_first(interp, tmp_path):
    it, _ = interp
    it.run_text('view(sphere(vector(0, 0, 0), 1), 1);\niritstate("ViewFile", "second.svg");\n'
                'viewobj(box(vector(0, 0, 0), 1, 1, 1));', "<t>")
    assert (tmp_path / "preview.svg").exists() and not (tmp_path / "second.svg").exists()
    it.state.flush()
    assert (tmp_path / "second.svg").exists()


def test_the_command_line_writes_the_preview_after_the_script(tmp_path):
    script = tmp_path / "v.irs"
    script.write_text("for (i = 1, 1, 30, viewobj(box(vector(i, 0, 0), 0.5, 0.5, 0.5)));\n"
                      "exit(0);\n")
    r = subprocess.run([sys.executable, "-m", "irilike", "--no-init", str(script)], cwd=tmp_path,
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("preview written to") == 1
    assert (tmp_path / "preview.svg").read_text().count("<line") >= 30 * 12  # 12 edges a box


def test_a_png_preview_is_drawn_by_the_png_writer(interp, tmp_path):
    from support import need_gs
    need_gs()
    it, out = interp
    it.run_text('iritstate("ViewFile", "p.png"); view(box(vector(0, 0, 0), 1, 1, 1), 1);', "<t>")
    it.state.flush()
    data = (tmp_path / "p.png").read_bytes()
    assert data.startswith(b"\x89PNG") and "preview written to p.png" in out.getvalue()
    assert [p.name for p in tmp_path.iterdir()] == ["p.png"]     # no temporary left behind
