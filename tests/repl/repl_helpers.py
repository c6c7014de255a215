"""Driving the real shell: prompt_toolkit's pipe input, and an output that keeps the screen."""
from __future__ import annotations

import io
import threading
import time
from typing import Any

from prompt_toolkit.data_structures import Size
from prompt_toolkit.input import create_pipe_input
from prompt_toolkit.output.vt100 import Vt100_Output

from irilike.lang.state import State
from irilike.library.setup import new_interpreter
from irilike.repl.shell import run_repl
from irilike.session import Session


class Screen(io.StringIO):
    """What the shell drew (escape sequences and all); a terminal of 24 x 80."""

    def isatty(self) -> bool:  # prompt_toolkit asks, then draws as on a terminal
        return True

    def fileno(self) -> int:
        raise io.UnsupportedOperation("no file behind the screen")


def drive(keys: str | list[str | tuple[str, str]], session: Session | None = None,
          init: bool = True, pause: float = 0.5) -> tuple[int, str, str, Session, str]:
    """Type ``keys`` into a shell ('\\n' is Enter); (exit status, stdout, stderr, session,
    what was drawn on the screen).  A list of chunks is typed with ``pause`` seconds
    between them, as a person would (Tab completes in the background: keys sent at once
    would overtake it); a chunk (marker, text) waits first until the screen shows the
    marker (up to 30 s: a loaded machine may be slow to draw)."""
    if session is None:
        out, err = io.StringIO(), io.StringIO()
        session = Session(interp=new_interpreter(State(out=out, err=err), load_init=init))
    screen = Screen()
    output = Vt100_Output(screen, lambda: Size(rows=24, columns=80), term="xterm", enable_cpr=False)
    chunks = [keys] if isinstance(keys, str) else keys
    with create_pipe_input() as inp:
        def typist() -> None:
            for i, chunk in enumerate(chunks):
                if isinstance(chunk, tuple):
                    marker, chunk = chunk
                    deadline = time.monotonic() + 30.0
                    while marker not in screen.getvalue() and time.monotonic() < deadline:
                        time.sleep(0.05)
                elif i:
                    time.sleep(pause)
                inp.send_text(chunk.replace("\n", "\r"))
        t = threading.Thread(target=typist, daemon=True)
        t.start()
        status = run_repl(session, input=inp, output=output, history=False)
        t.join()
    st: Any = session.state
    return status, st.out.getvalue(), st.err.getvalue(), session, screen.getvalue()
