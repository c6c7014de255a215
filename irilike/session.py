"""One language session for every front end: the command line, the shell, the
view server and the notebook kernel.

The front ends never reach into the interpreter: they run text, read what it
printed and whether it failed, ask for completions and help, and watch the
display list through this class.  It also owns the one way errors are
reported to a user (located messages; a traceback only for internal errors
under ``--debug``), so that a script, a shell input and a notebook cell all
say the same thing for the same mistake.
"""
from __future__ import annotations

import sys
import threading
import traceback
from dataclasses import dataclass
from typing import Any, Callable, TextIO, cast

from .lang.errors import ExitRequest, Interrupt, IritError, Source, Span


@dataclass(frozen=True, slots=True)
class Outcome:
    """What running a piece of text came to."""

    ok: bool                      # ran to the end without an error
    exit_status: int | None = None  # exit() was called with this status
    error: str | None = None      # the error as reported (None when ok)


def report_error(e: BaseException, debug: bool, stream: TextIO | None = None) -> str:
    """Print an error for a user and return the text printed; tracebacks only for
    internal errors under --debug."""
    stream = stream or sys.stderr
    lines: list[str] = []
    if isinstance(e, IritError):
        lines.append(e.format())
        if e.__cause__ is not None and not debug:
            lines.append("  (run with --debug for the internal traceback)")
    elif isinstance(e, Interrupt):
        lines.append(f"stopped: {e.why}")
    elif isinstance(e, KeyboardInterrupt):
        lines.append("stopped: interrupted")
    elif isinstance(e, RecursionError):
        lines.append("error: recursion too deep")
    else:
        lines.append(f"internal error: {type(e).__name__}: {e}")
        if not debug:
            lines.append("  (run with --debug for the internal traceback)")
    text = "\n".join(lines)
    print(text, file=stream)
    if debug:
        cause = e.__cause__ if isinstance(e, IritError) else e
        if cause is not None and not isinstance(cause, (Interrupt, KeyboardInterrupt)):
            traceback.print_exception(cause, file=stream)
    return text


class Session:
    """An interpreter with the whole library, and what front ends may do with it.

    ``run`` executes statements (errors are reported to ``err`` and never raise,
    except that the caller's own KeyboardInterrupt outside a statement is left
    alone), then does the session's deferred work (the preview) and tells the
    display listeners when the display list changed.  ``preview=False`` never draws
    the display list to the preview file (a notebook shows it under the cell instead).
    """

    def __init__(self, *, load_init: bool = True, out: TextIO | None = None,
                 err: TextIO | None = None, debug: bool = False, interp: Any = None,
                 preview: bool = True) -> None:
        if interp is None:
            from .lang.state import State
            from .library.setup import new_interpreter
            interp = new_interpreter(State(out=out, err=err), load_init=load_init)
        self.interp = interp
        self.state = interp.state
        self.debug = debug
        self._listeners: list[Callable[[int], None]] = []
        self._illustrate_listeners: list[Callable[[Any], None]] = []
        self._call_listeners: list[Callable[[str], None]] = []
        self._preview_listeners: list[Callable[[Any], None]] = []
        if not preview:
            # a front end that shows the display list itself (the notebook kernel): no file
            from .library.illustrate import set_preview
            set_preview(self.state, False)
        self._seen_display = self.display_version
        self.lock = threading.RLock()  # held while text runs: other threads wait for a quiet moment
        self._log_path: str | None = None
        self._log_written = -1

    @staticmethod
    def prepare_process(debug: bool = False) -> None:
        """Process-wide settings a front end makes once before running text: the
        language's deep recursion, and numpy's RuntimeWarnings off unless ``debug``
        (they name library lines, not the user's; non-finite results are errors)."""
        from .lang.interp import set_recursion_limit
        set_recursion_limit()
        if not debug:
            import warnings
            warnings.filterwarnings("ignore", category=RuntimeWarning)

    # running -----------------------------------------------------------------
    def run(self, text: str, name: str = "<stdin>", first_line: int = 1,
            errors: TextIO | None = None) -> Outcome:
        """Run statements; report an error to ``errors`` (default: the session's err
        stream; a notebook cell collects it for its error reply instead)."""
        with self.lock:
            try:
                try:
                    self.interp.run_text(text, name, first_line=first_line)
                finally:
                    flushed = self.flush(errors)
            except ExitRequest as e:
                return Outcome(False, exit_status=e.status)
            except BrokenPipeError:
                raise   # the output's reader went away: the command ends (cli.main)
            except (Interrupt, KeyboardInterrupt) as e:
                # outside any statement (parsing, the preview): located at the input all
                # the same, as every Ctrl-C is
                why = e.why if isinstance(e, Interrupt) else "interrupted"
                where = IritError(why, Span(Source(name, text, first_line), 1, 1), kind="stopped")
                return Outcome(False, error=report_error(where, self.debug,
                                                         self.state.err if errors is None else errors))
            except (IritError, RecursionError, Exception) as e:
                return Outcome(False, error=report_error(e, self.debug, self.state.err if errors is None else errors))
            finally:
                self._notify()
                self._write_log(errors)
            return Outcome(flushed is None, error=flushed)

    def flush(self, errors: TextIO | None = None) -> str | None:
        """Do the deferred work (the view preview); the error reported, if it failed."""
        try:
            self.state.flush()
        except (IritError, Exception) as e:
            return report_error(e, self.debug, self.state.err if errors is None else errors)
        return None

    def is_complete(self, text: str) -> bool:
        """True when Enter should run ``text`` in the shell: it ends a statement, or it can
        never become one (``a = (1 + * 2;``: its error is reported at once)."""
        from .lang.parser import ready_to_run
        return ready_to_run(text)

    # keeping a session ------------------------------------------------------------
    def enable_undo(self) -> None:
        """Keep undo steps and the log of statements that succeeded (savelog) from now on:
        the shell and the notebook do (a pass over the variables per statement)."""
        j = self.interp.enable_journal()
        if j.log is None:
            j.log = []

    def start_log(self, path: str) -> None:
        """Keep ``path`` up to date, after every run, with the statements that succeeded
        since the session began, as a script that replays them; OSError if it cannot be
        written now."""
        self.enable_undo()
        self._log_path = path
        self._log_written = -1
        self._write_log(None, strict=True)

    def _write_log(self, errors: TextIO | None, strict: bool = False) -> None:
        path = self._log_path
        j = self.state.journal
        if path is None or j is None or j.log is None or len(j.log) == self._log_written:
            return
        from .io.atomic import atomic_write
        from .library.workspace import log_text
        try:
            atomic_write(path, log_text(self.state, path))
        except OSError as e:
            if strict:
                raise
            print(f"warning: the session log {path} was not written: {e.strerror or e}",
                  file=self.state.err if errors is None else errors)
            return
        self._log_written = len(j.log)

    def show_progress(self, stream: TextIO | None) -> None:
        """Draw a progress line on ``stream`` (a terminal) for work that takes more than
        2 s (Booleans, tessellation, loading, illustration); None turns it off.  The
        session's output then erases the line before it is written."""
        from .lang import progress
        progress.set_stream(stream)
        st = self.state
        if stream is not None:
            if not isinstance(st.out, progress.Clearing):
                st.out = cast(TextIO, progress.Clearing(st.out))
            if not isinstance(st.err, progress.Clearing):
                st.err = cast(TextIO, progress.Clearing(st.err))

    # display -----------------------------------------------------------------
    @property
    def display_version(self) -> int:
        """A number that changes whenever the display list changes."""
        return int(self.state.display_version)

    def display_items(self) -> list[Any]:
        """A snapshot of the display list (model values are never changed in place)."""
        return list(self.state.display)

    def draw(self, fmt: str = "svg", items: list[Any] | None = None, iflags: str = "-t 0.02",
             pflags: str = "-d", view: Any = None, budget: int | None = None,
             info: dict | None = None) -> bytes:
        """The display list (or ``items``) as a drawing in memory, with the session's view
        matrix unless ``view`` (a 4x4 array) is given; IritError for bad flags or geometry.
        ``budget`` draws about that many of the scene's segments at most (every k-th line,
        whole); ``info`` then receives "segments" (the scene's) and "drawn"."""
        from .library.illustrate import draw_bytes
        from .model.values import IritList, copy_value
        objs = self.display_items() if items is None else items
        return draw_bytes(self.state, IritList([copy_value(v) for v in objs]), fmt, iflags, pflags, view,
                          budget=budget, info=info)

    def wireframe(self, items: list[Any] | None = None, iflags: str | None = None) -> tuple[Any, Any]:
        """The lines of the display list (or ``items``) in world space, sampled as the illustrt
        flags say (default: the display flags): (points (N, 3), offsets (M + 1,)) arrays, for
        a display device that turns them itself."""
        from .library.illustrate import wire_arrays
        from .model.values import IritList
        objs = self.display_items() if items is None else items
        return wire_arrays(self.state, IritList(objs), self.display_flags()[0] if iflags is None else iflags)

    # display devices ---------------------------------------------------------
    def display_flags(self) -> tuple[str, str]:
        """The illustrt and irit2ps flags the display list is drawn with (viewstate "Illustrt" /
        "Irit2ps"; the preview file uses them too)."""
        from .library.illustrate import view_flags
        return view_flags(self.state)

    def display_toggles(self) -> dict[str, str]:
        """The display flags as toggles: depthcue, halo, hiddenlines, silhouettes -> value."""
        from .library.illustrate import view_toggles
        return view_toggles(self.state)

    def set_display_option(self, name: str, value: Any) -> Any:
        """Do what viewstate(name, value) does for "Illustrt", "Irit2ps" or a toggle, from any
        thread (between statements), then redraw the preview and tell the display listeners;
        returns the old value, IritError (nothing changed) for a bad name or value."""
        from .library.illustrate import VIEW_TOGGLES, view_state
        key = name.lower()
        if key not in VIEW_TOGGLES and key not in ("illustrt", "irit2ps"):
            raise IritError(f"unknown display option '{name}'")
        with self.lock:
            old = view_state(self.state, key, value)
            self.flush()
            self._notify()
        return old

    def iritstate(self, name: str) -> Any:
        """The value iritstate(name) holds (None when never set)."""
        return self.state.states.get(name.lower())

    def on_display_call(self, listener: Callable[[str], None]) -> None:
        """Call ``listener(builtin)`` inside every display call (view, viewobj, interact,
        viewclear, viewremove) as it starts, on the thread running the text: a display device
        starts itself there; it must not wait (an Exception in it is a warning)."""
        self._call_listeners.append(listener)
        self.state.hooks["display_call"] = self._display_call

    def set_view_source(self, source: Callable[[], Any] | None) -> None:
        """``interact`` in the interactive shell sets view_mat to ``source()`` (a 4x4 array, the
        view a display device shows; None leaves view_mat); ``source`` must not wait."""
        if source is None:
            self.state.hooks.pop("view_source", None)
        else:
            self.state.hooks["view_source"] = source

    def on_preview(self, listener: Callable[[Any], None]) -> None:
        """Call ``listener(drawing)`` each time the SVG preview file was drawn (an
        irilike.library.illustrate.PreviewDrawing: the bytes, display version, flags and
        view), so that a display device shows the picture without drawing it again."""
        self._preview_listeners.append(listener)
        self.state.hooks["preview_drawn"] = self._preview_drawn

    def _display_call(self, name: str) -> None:
        self._tell(self._call_listeners, name, "display call")

    def _preview_drawn(self, drawing: Any) -> None:
        self._tell(self._preview_listeners, drawing, "preview")

    def _tell(self, listeners: list[Callable[[Any], None]], arg: Any, what: str) -> None:
        for fn in list(listeners):
            try:
                fn(arg)
            except Exception as e:  # a front end's failure must not fail the user's statement
                print(f"warning: {what} listener failed: {type(e).__name__}: {e}", file=self.state.err)

    def on_display(self, listener: Callable[[int], None]) -> None:
        """Call ``listener(version)`` after each run that changed the display list."""
        self._listeners.append(listener)

    def on_illustrate(self, listener: Callable[[Any], None]) -> None:
        """Call ``listener(illustration)`` each time ``illustrate`` has written its file,
        at once, inside the statement (so a Ctrl-C in it stops the statement).  The
        argument (irilike.library.illustrate.Illustration) has the ``path`` written and
        the ``objects``, flags and ``view`` to draw the same picture with ``draw``; an
        Exception in the listener is a warning, the file stays written."""
        self._illustrate_listeners.append(listener)
        self.state.hooks["illustrated"] = self._illustrated

    def _illustrated(self, ill: Any) -> None:
        for fn in list(self._illustrate_listeners):
            try:
                fn(ill)
            except Exception as e:  # a front end's failure must not fail the user's statement
                print(f"warning: illustration listener failed: {type(e).__name__}: {e}", file=self.state.err)

    def _notify(self) -> None:
        v = self.display_version
        if v == self._seen_display:
            return
        self._seen_display = v
        for fn in list(self._listeners):
            try:
                fn(v)
            except Exception as e:  # a front end's failure must not break the session
                print(f"warning: display listener failed: {type(e).__name__}: {e}", file=self.state.err)

    # variables ---------------------------------------------------------------
    def get(self, name: str) -> Any:
        """The value of a variable (None when undefined)."""
        return self.state.get(name)

    def set(self, name: str, value: Any) -> None:
        """Assign a variable as a statement would (from another thread: between statements)."""
        with self.lock:
            if self.state.cell(name).const:
                raise IritError(f"'{name}' is a constant")
            self.state.set(name, value)

    # help and completion -----------------------------------------------------
    def completions(self, text: str, cursor: int | None = None) -> tuple[int, list[str]]:
        """Where the word being typed starts, and the names that complete it."""
        from .completion import complete
        return complete(self.state, text, len(text) if cursor is None else cursor)

    def help_text(self, name: str) -> str:
        """What ``help(name)`` prints."""
        text, _found = self._help(name)
        return text

    def find_help(self, name: str) -> str | None:
        """``help(name)``'s text, or None when ``name`` is nothing help knows."""
        text, found = self._help(name)
        return text if found else None

    def _help(self, name: str) -> tuple[str, bool]:
        import io
        buf = io.StringIO()
        saved = self.state.out
        self.state.out = buf
        try:
            from .library.session import show_help
            show_help(self.state, name)
        except IritError as e:
            return e.message, False
        finally:
            self.state.out = saved
        return buf.getvalue(), True
