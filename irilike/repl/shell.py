"""The interactive shell (prompt_toolkit): history, multi-line input,
completion, highlighting, bracket matching; errors never end the session."""
from __future__ import annotations

import os
import sys
from typing import Any, Iterable

from ..completion import complete
from ..lang import progress
from ..lang.builtins import REGISTRY
from ..lang.parser import is_complete, needs_more
from ..session import Session

HISTORY = os.path.join(os.path.expanduser("~"), ".irilike_history")
BANNER = "irilike {version}: an IRIT-style modeling shell. help(\"\") lists the built-ins; exit(); or Ctrl-D leaves."


def history_path() -> str | None:
    """Where the shell keeps its history: $IRILIKE_HISTORY if set (empty: nowhere), else HISTORY."""
    env = os.environ.get("IRILIKE_HISTORY")
    if env is None:
        return HISTORY
    return os.path.expanduser(env) if env.strip() else None


def _completer(state: Any) -> Any:
    """prompt_toolkit's view of irilike.completion: names, attributes or files by context."""
    from prompt_toolkit.completion import Completer, Completion

    class C(Completer):
        def get_completions(self, document, complete_event) -> Iterable[Any]:
            text = document.text
            cur = document.cursor_position
            start, words = complete(state, text, cur)
            for w in words:
                yield Completion(w, start_position=start - cur)
    return C()


#: entries of history kept in memory (and recalled with the arrow keys)
HISTORY_MAX = 5000


def _bounded(base: type) -> type:
    """A prompt_toolkit history class that keeps only the newest HISTORY_MAX entries.

    prompt_toolkit keeps every entry of a session in memory and reloads them all
    into the input buffer at each prompt, so an unbounded history makes a long
    session grow and slow down step by step (measured in benchmarks/soak.py).
    """
    class Bounded(base):  # type: ignore[misc, valid-type]
        def load_history_strings(self):
            for i, text in enumerate(super().load_history_strings()):  # newest first
                if i >= HISTORY_MAX:
                    break
                yield text

        def store_string(self, string: str) -> None:
            super().store_string(string)
            storage = getattr(self, "_storage", None)  # InMemoryHistory's list
            if storage is not None and len(storage) > HISTORY_MAX:
                del storage[:len(storage) - HISTORY_MAX]

        def append_string(self, string: str) -> None:
            super().append_string(string)
            del self._loaded_strings[HISTORY_MAX:]

    Bounded.__name__ = "Bounded" + base.__name__
    return Bounded


def make_session(session: Session, input=None, output=None, history: bool = True):
    """A PromptSession wired for the language."""
    from prompt_toolkit import PromptSession
    from prompt_toolkit.history import FileHistory, InMemoryHistory
    from prompt_toolkit.key_binding import KeyBindings
    from prompt_toolkit.layout.processors import HighlightMatchingBracketProcessor
    from prompt_toolkit.lexers import PygmentsLexer

    from .lexer import make_lexer

    kb = KeyBindings()

    @kb.add("enter")
    def _(event) -> None:
        buf = event.current_buffer
        text = buf.document.text
        # A statement that can never become valid runs now to have its error reported
        # (session.is_complete); an empty continuation line submits anyway, so an
        # unbalanced '(' can't trap the user.
        if not text.strip() or session.is_complete(text) or text.endswith("\n"):
            buf.validate_and_handle()
        else:
            buf.insert_text("\n")

    hist = _bounded(InMemoryHistory)()
    path = history_path() if history else None
    if path is not None:
        try:
            hist = _bounded(FileHistory)(path)
        except OSError:
            pass
    lexer = PygmentsLexer(make_lexer([b.name for b in REGISTRY.values()]))
    return PromptSession(
        message="irilike> ", multiline=True, key_bindings=kb, history=hist, lexer=lexer,
        completer=_completer(session.state), complete_while_typing=False,
        prompt_continuation=lambda width, line_no, soft: "   ...> ".rjust(width),
        input_processors=[HighlightMatchingBracketProcessor()],
        input=input, output=output)


def run_repl(session: Session, input=None, output=None, history: bool = True) -> int:
    """Read-eval-print until exit() or end of input; returns the exit status."""
    from .. import __version__
    st = session.state
    st.interactive = True
    if input is None and output is None and sys.stdin is not None and not sys.stdin.isatty():
        return run_lines(session, sys.stdin)
    prompt = make_session(session, input=input, output=output, history=history)
    session.enable_undo()
    terminal = input is not None or (sys.stdout.isatty() and sys.stdin.isatty())
    if terminal:
        st.hooks["pager"] = lambda text: _page(prompt, text)
    if input is None and sys.stderr.isatty():
        session.show_progress(sys.stderr)
    if input is None:
        print(BANNER.format(version=__version__), file=st.out)
    while True:
        try:
            text = prompt.prompt()
        except KeyboardInterrupt:
            continue  # Ctrl-C drops the current input
        except EOFError:
            return 0
        _trim_width_cache()
        if not text.strip():
            continue
        status = run_input(session, text)
        if status is not None:
            return status


#: entries of prompt_toolkit's text-width cache kept (see _trim_width_cache)
WIDTH_CACHE_MAX = 20000


def _trim_width_cache() -> None:
    """Empty prompt_toolkit's cache of text widths when it is large.

    It remembers the width of every short string it ever displayed, so a long session
    of distinct inputs grows by about 100 bytes per line (measured with
    benchmarks/soak.py --trace); emptying it now and then costs a few recomputed widths.
    """
    try:
        from prompt_toolkit.utils import _CHAR_SIZES_CACHE as cache
    except ImportError:  # a prompt_toolkit without it: nothing to trim
        return
    if len(cache) > WIDTH_CACHE_MAX:
        cache.clear()


def _page(prompt: Any, text: str) -> bool:
    """Show ``text`` in the pager when it does not fit the screen; False: write it plainly."""
    from .pager import fits, page
    try:
        rows = prompt.output.get_size().rows
    except Exception:  # no size to be had: write it plainly
        return False
    if fits(text, rows):
        return False
    out = getattr(prompt.app, "output", None) if hasattr(prompt, "app") else None
    with progress.hold():  # the screen is the pager's while the user reads
        page(text, input=prompt.input, output=out if out is not None else prompt.output)
    return True


def run_lines(session: Session, stream) -> int:
    """The shell on input that is not a terminal (a pipe, a file): no prompts and no line
    editing; each statement runs as soon as it is complete, errors are reported with
    their line in the input and the session carries on.  Blank lines do not cut a
    statement (scripts have them inside function bodies); unfinished input at the end
    runs too, so that its syntax error is reported rather than lost."""
    session.state.interactive = True
    session.enable_undo()
    buf: list[str] = []
    first = 0
    for line_no, raw in enumerate(stream, 1):
        if not buf:
            if not raw.strip():
                continue
            first = line_no
        buf.append(raw)
        text = "".join(buf)
        # (an unfinished statement is parsed again only at a ';', so that a long
        # function body read line by line is not parsed once per line)
        if is_complete(text) or (raw.rstrip().endswith(";") and not needs_more(text)):
            buf = []
            status = run_input(session, text, first)
            if status is not None:
                return status
    if buf:
        status = run_input(session, "".join(buf), first)
        if status is not None:
            return status
    return 0


def run_input(session: Session, text: str, first_line: int = 1) -> int | None:
    """Run one input of the shell; every error is reported and the session goes on.

    Returns exit()'s status when the input asked to leave, else None.
    """
    try:
        outcome = session.run(text, "<stdin>", first_line=first_line)
    except KeyboardInterrupt:  # Ctrl-C between statements, outside the interpreter
        print(f"<stdin>:{first_line}: stopped: interrupted", file=session.state.err)
        return None
    return outcome.exit_status
