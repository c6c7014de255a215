"""The shell's live view: started by the first display call or --view, said in one line,
never a server otherwise, a browser opened only when asked, gone when the shell ends."""
from __future__ import annotations

import os
import re
import subprocess
import sys
import time

import numpy as np
import pytest

from view_helpers import BOX, WSClient, get, live_session

URL = re.compile(r"view: live view at (http://127\.0\.0\.1:(\d+)/\?token=([\w-]+))")


def test_no_server_without_a_display_call(tmp_path, monkeypatch):
    s, lv, err = live_session(tmp_path, monkeypatch, start=False)
    s.run(BOX + "c = b * trans(vector(1, 0, 0));")
    assert lv.server is None and "live view" not in err.getvalue()


def test_the_first_display_call_starts_it_and_says_where_once(tmp_path, monkeypatch):
    s, lv, err = live_session(tmp_path, monkeypatch, start=False)
    try:
        assert s.run(BOX + "view(b, 1); viewobj(b); interact(b);").ok
        lines = [ln for ln in err.getvalue().splitlines() if "live view" in ln]
        assert len(lines) == 1 and URL.fullmatch(lines[0]) and lv.url in lines[0]
        assert get(lv.url)[0] == 200
        assert (tmp_path / "preview.svg").exists()          # the preview file goes on as before
        s.run("viewclear();")
        assert err.getvalue().count("live view at") == 1
    finally:
        lv.stop()


def test_the_preview_s_picture_is_the_page_s_own(tmp_path, monkeypatch):
    # the page at the session's view shows the preview's bytes: drawn once, not twice
    s, lv, _ = live_session(tmp_path, monkeypatch)
    try:
        c = WSClient(lv.server.port, lv.server.token)
        c.until(lambda h: h["t"] == "wire")
        before = lv.server.stats["pictures"]
        s.run(BOX + "view(b, 1);")
        _, svg = c.until(lambda h: h["t"] == "svg" and h["ver"] == s.display_version)
        assert svg == (tmp_path / "preview.svg").read_bytes()
        assert lv.server._pictures and before <= lv.server.stats["pictures"]
        c.close()
    finally:
        lv.stop()


def test_interact_in_the_shell_takes_the_page_s_view_but_not_in_scripts(tmp_path, monkeypatch):
    import json
    s, lv, _ = live_session(tmp_path, monkeypatch)
    try:
        s.run(BOX + "view(b, 1);")
        c = WSClient(lv.server.port, lv.server.token)
        c.until(lambda h: h["t"] == "wire")
        turned = np.array([[0, 0.5, 0, 0], [-0.5, 0, 0, 0], [0, 0, 0.5, 0], [0, 0.2, 0, 1]], dtype=float)
        c.send(json.dumps({"t": "view", "m": turned.reshape(-1).tolist(), "vseq": 1}))
        c.until(lambda h: h["t"] == "svg" and h["vseq"] == 1)
        before = s.get("view_mat").m.copy()
        s.run("interact(b);")                     # a script: view_mat stays
        assert np.allclose(s.get("view_mat").m, before)
        s.state.interactive = True                # the shell (run_repl sets it)
        s.run("interact(b);")
        assert np.allclose(s.get("view_mat").m, turned)
        c.close()
    finally:
        lv.stop()


def test_display_options_set_by_viewstate_reach_the_page(tmp_path, monkeypatch):
    s, lv, _ = live_session(tmp_path, monkeypatch)
    try:
        s.run(BOX + "view(b, 1);")
        c = WSClient(lv.server.port, lv.server.token)
        c.until(lambda h: h["t"] == "wire")
        s.run('viewstate("DepthCue", "gray"); viewstate("Silhouettes", on);')
        st, _ = c.until(lambda h: h["t"] == "state" and h["toggles"]["depthcue"] == "gray")
        assert st["toggles"]["silhouettes"] == "on" and st["flags"] == ["-t 0.02 -S", "-D"]
        c.until(lambda h: h["t"] == "svg" and h["ver"] == st["ver"])
        c.close()
    finally:
        lv.stop()


def _irilike(*args: str, stdin: str = "", env: dict | None = None, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "irilike", "--no-init", *args], input=stdin, text=True,
                          capture_output=True, timeout=timeout, env=env)


def test_a_script_with_display_calls_never_blocks_and_the_server_ends_with_it(tmp_path):
    script = tmp_path / "s.irs"
    script.write_text(BOX + "for (i = 1, 1, 5, viewobj(b * trans(vector(i, 0, 0))));\ninteract(b);\n"
                      "printf(\"done\\n\", list());\n")
    t = time.monotonic()
    r = _irilike(str(script), timeout=60)
    assert r.returncode == 0 and "done" in r.stdout, r.stderr
    assert time.monotonic() - t < 30
    m = URL.search(r.stderr)
    assert m and r.stderr.count("live view at") == 1
    with pytest.raises(OSError):      # the shell has ended: nobody answers
        get(m.group(1))


def test_no_view_keeps_only_the_preview_file(tmp_path):
    r = subprocess.run([sys.executable, "-m", "irilike", "--no-init", "--no-view", "-e", BOX + "view(b, 1);"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "live view" not in r.stderr and (tmp_path / "preview.svg").exists()
    bad = _irilike("--no-view", "--view", "-e", "1;")
    assert bad.returncode == 2 and "--no-view" in bad.stderr


def test_view_flag_starts_it_before_any_display_call_and_open_runs_the_browser(tmp_path):
    # $BROWSER is how Python's webbrowser picks the program: a script noting the address
    note = tmp_path / "opened.txt"
    fake = tmp_path / "browser.py"
    fake.write_text(f"import sys\nopen({str(note)!r}, 'a').write(sys.argv[1] + '\\n')\n")
    env = dict(os.environ, BROWSER=f"{sys.executable} {fake} %s")
    r = _irilike("--view", "--open", "-e", "1 + 1;", env=env)
    assert r.returncode == 0 and URL.search(r.stderr), r.stderr
    for _ in range(100):
        if note.exists():
            break
        time.sleep(0.05)
    assert note.read_text().strip() == URL.search(r.stderr).group(1)
    # iritstate("ViewOpen", on) asks for it from the language, at the first display call
    note.unlink()
    r = _irilike("-e", 'iritstate("ViewOpen", on);\n' + BOX + "view(b, 1);", env=env)
    assert r.returncode == 0 and "unknown state" not in r.stderr
    for _ in range(100):
        if note.exists():
            break
        time.sleep(0.05)
    assert note.read_text().strip() == URL.search(r.stderr).group(1)
    # and nothing opens unless asked
    note.unlink()
    r = _irilike("-e", BOX + "view(b, 1);", env=env)
    time.sleep(0.5)
    assert URL.search(r.stderr) and not note.exists()


def test_the_shell_on_a_pipe_serves_while_it_runs(tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "irilike", "--no-init", "-i"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    try:
        assert proc.stdin is not None and proc.stderr is not None
        proc.stdin.write(BOX + "\nview(b, 1);\n")
        proc.stdin.flush()
        line = proc.stderr.readline()
        while "live view" not in line and line:
            line = proc.stderr.readline()
        m = URL.search(line)
        assert m, line
        c = WSClient(int(m.group(2)), m.group(3))
        c.until(lambda h: h["t"] == "svg")
        proc.stdin.write("viewobj(b * trans(vector(2, 0, 0)));\n")
        proc.stdin.flush()
        h, _ = c.until(lambda h: h["t"] == "svg" and h["ver"] >= 2)
        c.close()
        proc.stdin.close()
        assert proc.wait(timeout=30) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
