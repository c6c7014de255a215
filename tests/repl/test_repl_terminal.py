"""The shell on a real terminal (a pseudo-terminal): the progress line of long work,
Ctrl-C typed during a Boolean and during a loop, the pager."""
from __future__ import annotations

import time

import pytest
from pty_helpers import Terminal

pytestmark = pytest.mark.skipif(not hasattr(__import__("os"), "openpty"), reason="no pseudo-terminals")


@pytest.fixture()
def term(tmp_path):
    t = Terminal(["--no-history"], str(tmp_path))
    t.expect(r"irilike>")
    yield t
    if t.proc.poll() is None:
        t.send("exit();\r")
    status = t.close()
    assert status == 0, t.text[-2000:]


def test_a_long_boolean_shows_progress_and_ctrl_c_stops_it_at_once(term):
    term.send("k = 7;\r")
    # big enough to run past the 2 s a progress line waits for, on any machine
    term.send("resolution = 700; a = sphere(point(0, 0, 0), 1); b = sphere(point(0.5, 0, 0), 1);\r")
    mark = len(term.text)
    term.send("c = a - b;\r")
    term.expect(r"boolean[^\r\n]*\d+\.\d s", timeout=180, start=mark)   # the progress line
    sent = time.monotonic()
    term.send("\x03")                                             # Ctrl-C, as typed
    term.expect(r"<stdin>:1:7: stopped: interrupted", timeout=30, start=mark)
    assert time.monotonic() - sent < 10    # manifold3d cancelled, not finished (minutes)
    mark = len(term.text)
    term.send('printf("k=%d c=%d\\n", list(k, thisobj("c") == undef_type));\r')
    term.expect(r"k=7 c=1", start=mark)      # the variables are as they were


def test_ctrl_c_in_a_loop_and_in_a_builtin_is_one_located_message(term):
    term.send("n = 0;\r")
    mark = len(term.text)
    term.send("while (1, n = n + 1);\r")
    term.expect(r"running\s+\d+\.\d s", timeout=60, start=mark)       # sign of life, 2 s on
    term.send("\x03")
    term.expect(r"<stdin>:1:1: stopped: interrupted", start=mark)
    mark = len(term.text)
    term.send("msleep(8000);\r")
    time.sleep(1.0)
    term.send("\x03")
    term.expect(r"<stdin>:1:1: stopped: interrupted", start=mark)


def test_long_output_is_paged_on_a_terminal(term):
    term.send("".join(f"v{i} = {i}; " for i in range(80)) + "\r")
    mark = len(term.text)
    term.send("varlist();\r")
    term.expect(r"lines 1-23 of \d+", start=mark)
    term.send(" ")
    # the screen is redrawn by difference: "lines " is unchanged and may be skipped over
    term.expect(r"24-46 of \d+", start=mark)
    term.send("q")
    mark = len(term.text)
    term.send('printf("after %d\\n", list(v79));\r')
    term.expect(r"after 79", start=mark)
