"""Keeping a session through the real shell: a workspace saved, reloaded in a new process
and compared value by value (geometry included), and a session log that replays to the
same workspace."""
from __future__ import annotations

import io
import subprocess
import sys

from repl_helpers import drive

from irilike.lang.state import State
from irilike.library.setup import new_interpreter
from irilike.library.workspace import workspace_variables
from irilike.session import Session
from support import same_value

SESSION = """resolution = 24;
b = box(point(-1, -0.6, -0.25), 2, 1.2, 0.5);
c = con2(point(0, 0, -1.5), vector(0, 0, 3), 0.7, 0.3, 3);
d = b - c;
attrib(d, "width", 0.02);
fact = function(n): if (n <= 1, return = 1, return = n * fact(n - 1));
s = surfrev(ctlpt(E3, 0.5, 0, 0) + ctlpt(E3, 0.5, 0, 1));
t = gpolygon(s, 1);
note = "say \\"hi\\"\\n";
l = list(1, note, list(point(1, 2, 3)));
snoc(fact(4), l);
view_mat = view_mat * scale(vector(0.5, 0.5, 0.5));
x = nope;
y = 1: bad;
undo();
k = 1;
k = 2;
undo();
"""


def _fresh() -> Session:
    return Session(interp=new_interpreter(State(out=io.StringIO(), err=io.StringIO())))


def _compare(a: Session, b: Session) -> None:
    names = [n for n, _ in workspace_variables(a.state)]
    assert {"d", "fact", "t", "l", "view_mat", "resolution", "k", "s", "note"} <= set(names)
    for n in names:
        assert same_value(a.get(n), b.get(n), n) is None
    assert {n for n, _ in workspace_variables(b.state)} == set(names)


def test_a_workspace_comes_back_in_a_new_process(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, err, a, _ = drive(SESSION + 'savews("ws");\nexit();\n')
    assert status == 0 and "savews: wrote ws.iws" in err
    # a new irilike process: its shell (reading a pipe) loads the workspace, computes with
    # it, and saves it again
    script = ('loadws("ws");\nprintf("%.12f %d %d\\n", list(volume(d), fact(6), sizeof(l)));\n'
              'savews("again");\n')
    r = subprocess.run([sys.executable, "-m", "irilike", "-i"], input=script, capture_output=True,
                       text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    a.run("v = volume(d);")
    vol = a.get("v")
    a.run("free(v);")
    assert r.stdout == f"{vol:.12f} 720 4\n"
    assert "loadws: read ws.iws" in r.stderr and "savews: wrote again.iws" in r.stderr
    c = _fresh()
    assert c.run('loadws("again");').ok
    _compare(a, c)


def test_the_session_log_replays_to_the_same_workspace(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    a = _fresh()
    a.start_log(str(tmp_path / "session.irs"))
    status, out, err, a, _ = drive(SESSION + "exit();\n", session=a)
    assert status == 0 and "undefined variable 'nope'" in err
    log = (tmp_path / "session.irs").read_text()
    assert "x = nope;" not in log and "k = 2;\nundo();\n" in log
    assert "# failed after changing y (not replayed):" in log
    (tmp_path / "tail.irs").write_text('savews("replayed");\n')
    r = subprocess.run([sys.executable, "-m", "irilike", "session.irs", "tail.irs"],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    c = _fresh()
    assert c.run('loadws("replayed");').ok
    assert a.get("y") is None and a.get("k") == 1.0
    _compare(a, c)


def test_irilike_log_writes_the_session_as_a_script(tmp_path):
    # the shell of a new process (reading a pipe), logging: the failed and undone
    # statements are not replayed, the rest replays to the same values
    script = ("a = box(point(0, 0, 0), 1, 2, 3);\nb = a - sphere(point(0, 0, 0), 1);\nz = nope;\n"
              "n = 5;\nn = 6;\nundo();\ng = function(x): return = x * n;\n"
              'printf("%.9f %d\\n", list(volume(b), g(2)));\n')
    r = subprocess.run([sys.executable, "-m", "irilike", "--log", "s.irs", "-i"], input=script,
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 0 and "undefined variable 'nope'" in r.stderr
    log = (tmp_path / "s.irs").read_text()
    assert log.startswith("# irilike session log") and "nope" not in log
    replay = subprocess.run([sys.executable, "-m", "irilike", "s.irs"], capture_output=True, text=True,
                            timeout=120, cwd=tmp_path)
    assert replay.returncode == 0 and replay.stderr == ""
    # (the replay undoes too, and says so, naming the log's line)
    assert replay.stdout.splitlines()[-1] == r.stdout.splitlines()[-1] == "5.497575316 10"
    bad = subprocess.run([sys.executable, "-m", "irilike", "--log", str(tmp_path / "no" / "s.irs"), "-e",
                          "exit();"], capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert bad.returncode == 1 and "cannot write the log" in bad.stderr and "Traceback" not in bad.stderr
