"""The REPL, driven through prompt_toolkit's pipe input."""
from __future__ import annotations

import io
import signal
import subprocess
import sys
import time

from prompt_toolkit.input import create_pipe_input
from prompt_toolkit.output import DummyOutput

from irilike.completion import identifier_words
from irilike.lang.state import State
from irilike.library.setup import new_interpreter
from irilike.repl.shell import run_repl
from irilike.session import Session


def drive(lines: str) -> tuple[int, str, str, object]:
    out, err = io.StringIO(), io.StringIO()
    interp = new_interpreter(State(out=out, err=err))
    with create_pipe_input() as inp:
        inp.send_text(lines.replace("\n", "\r"))  # a terminal sends CR for Enter
        status = run_repl(Session(interp=interp), input=inp, output=DummyOutput(), history=False)
    return status, out.getvalue(), err.getvalue(), interp


def test_repl_survives_errors_and_keeps_variables():
    status, out, err, interp = drive('a = 41;\nb = nope + 1;\nc = (1 +;\n\nx = sqrt("s");\n'
                                     'printf("%d\\n", list(a + 1));\nexit(0);\n')
    assert status == 0
    assert "undefined variable 'nope'" in err
    assert "syntax error" in err
    assert "42\n" in out
    assert interp.state.get("a") == 41.0


def test_repl_multiline_statement_and_echo():
    status, out, err, _ = drive("f = function(x):\nreturn = x * 2;\nf(\n21\n);\nexit();\n")
    assert status == 0 and err == ""
    assert "42" in out


def test_repl_exit_status_and_eof():
    status, *_ = drive("exit(3);\n")
    assert status == 3
    status, *_ = drive("a = 1;\n\x04")  # Ctrl-D on an empty line leaves cleanly
    assert status == 0


def test_identifier_words_case_insensitive_sources():
    interp = new_interpreter(State(out=io.StringIO()))
    interp.run_text("MyThing = 3;", "<t>")
    words = identifier_words(interp.state)
    assert "MyThing" in words and "printf" in words and "function" in words


def test_ctrl_c_interrupts_a_long_loop_and_returns_to_prompt():
    import os
    import select
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    p = subprocess.Popen([sys.executable, "-m", "irilike", "-i"], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        p.stdin.write('k = 7;\nprintf("looping\\n", nil());\nwhile (1, k = k);\n')
        p.stdin.flush()
        # wait until the loop runs (a loaded machine may take seconds to start the shell)
        seen, deadline = "", time.monotonic() + 60
        while "looping" not in seen and time.monotonic() < deadline:
            if select.select([p.stdout], [], [], 0.5)[0]:
                seen += p.stdout.readline()
        time.sleep(0.3)
        p.send_signal(signal.SIGINT)
        time.sleep(0.3)
        p.stdin.write('printf("k=%d\\n", list(k));\nexit();\n')
        p.stdin.flush()
        out, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 0, err
    assert "looping" in seen and "k=7" in out
    assert "interrupted" in err


def test_history_keeps_only_the_newest_entries(monkeypatch):
    from prompt_toolkit.history import InMemoryHistory

    import irilike.repl.shell as shell
    monkeypatch.setattr(shell, "HISTORY_MAX", 50)
    h = shell._bounded(InMemoryHistory)()
    for i in range(120):
        h.append_string(f"a = {i};")
    assert len(h._loaded_strings) == 50 and h._loaded_strings[0] == "a = 119;"
    assert len(h._storage) == 50 and h._storage[-1] == "a = 119;"
    assert list(h.load_history_strings())[0] == "a = 119;"
    assert len(list(h.load_history_strings())) == 50


# keys a user may hit: text, Enter, Tab, Backspace, arrows, Home/End, Ctrl-A/E/K/U/W/L, Escape
_KEYS = ["a", "b", "1", ";", "=", "+", "(", ")", '"', ",", " ", "\r", "\t", "\x7f",
         "\x1b[A", "\x1b[B", "\x1b[C", "\x1b[D", "\x1b[H", "\x1b[F", "\x01", "\x05", "\x0b",
         "\x15", "\x17", "\x0c", "\x1b", "\x03"]


_FUZZ_INTERP = []


def _fuzz_interp():
    if not _FUZZ_INTERP:
        _FUZZ_INTERP.append(new_interpreter(State(out=io.StringIO(), err=io.StringIO())))
    return _FUZZ_INTERP[0]


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@given(st.lists(st.sampled_from(_KEYS), max_size=40))
@settings(max_examples=40, deadline=None)
def test_random_keystrokes_never_break_the_shell(keys):
    interp = _fuzz_interp()
    interp.state.set("keep", 7.0)
    with create_pipe_input() as inp:
        # Ctrl-C drops whatever is half typed; then leave cleanly
        inp.send_text("".join(keys) + "\x03" + "exit(3);\r")
        status = run_repl(Session(interp=interp), input=inp, output=DummyOutput(), history=False)
    assert status == 3                      # the keys cannot spell exit: ours ran
    assert interp.state.get("keep") == 7.0  # nor any name but a and b


def test_shell_without_a_terminal_runs_each_statement_as_it_completes():
    from irilike.repl.shell import run_lines
    out, err = io.StringIO(), io.StringIO()
    interp = new_interpreter(State(out=out, err=err))
    text = ('a = 1;\nb = (2 + ;\nf = function(x):\n\n    return = x + 1;\nc = f(a);\n'
            'd = nope;\nprintf("%d\\n", list(c));\ne = (1 +\n')
    session = Session(interp=interp)
    status = run_lines(session, io.StringIO(text))
    assert status == 0 and "2\n" in out.getvalue()
    e = err.getvalue()
    # each error names its line in the whole input; the rest still ran, and the blank
    # line inside the function body did not cut it
    assert "<stdin>:2:10: syntax error" in e
    assert "<stdin>:7:5: error: undefined variable 'nope'" in e
    assert "<stdin>:10:1: syntax error" in e          # the unfinished last statement
    assert e.count("error") == 3
    assert interp.state.get("c") == 2.0
    assert run_lines(session, io.StringIO("exit(4);\nc = 9;\n")) == 4
    assert interp.state.get("c") == 2.0


def test_shell_on_redirected_stdin(tmp_path):
    p = tmp_path / "s.irs"
    p.write_text('a = 6;\nprintf("%d\\n", list(a * 7));\n')
    r = subprocess.run([sys.executable, "-m", "irilike", "-i"], stdin=open(p), capture_output=True,
                       text=True, timeout=60, cwd=tmp_path)
    assert r.returncode == 0 and r.stdout == "42\n" and r.stderr == ""


def test_the_text_width_cache_stays_bounded(monkeypatch):
    from prompt_toolkit.utils import _CHAR_SIZES_CACHE, get_cwidth

    import irilike.repl.shell as shell
    monkeypatch.setattr(shell, "WIDTH_CACHE_MAX", 100)
    for i in range(400):
        get_cwidth(f"a = {i};")
    assert len(_CHAR_SIZES_CACHE) >= 400
    lines = "".join(f"a{i} = {i};\r" for i in range(150)) + "exit();\r"
    status, _, err, interp = drive(lines)
    assert status == 0 and err == "" and interp.state.get("a149") == 149.0
    assert len(_CHAR_SIZES_CACHE) < 400   # emptied on the way


def test_history_file_follows_the_environment(monkeypatch, tmp_path):
    from irilike.repl import shell
    monkeypatch.delenv("IRILIKE_HISTORY", raising=False)
    assert shell.history_path() == shell.HISTORY
    monkeypatch.setenv("IRILIKE_HISTORY", str(tmp_path / "h"))
    assert shell.history_path() == str(tmp_path / "h")
    monkeypatch.setenv("IRILIKE_HISTORY", "")
    assert shell.history_path() is None


def test_a_closed_output_pipe_ends_the_command_quietly(tmp_path):
    script = tmp_path / "many.irs"
    script.write_text('for (i = 1, 1, 200000, printf("%d\\n", list(i)));\n')
    p = subprocess.Popen([sys.executable, "-m", "irilike", "--no-view", str(script)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = p.stdout.readline()
    p.stdout.close()            # as `| head -1` does
    err = p.stderr.read()
    p.wait(timeout=60)
    assert first == "1\n"
    assert p.returncode == 141 and "internal error" not in err and err == ""
