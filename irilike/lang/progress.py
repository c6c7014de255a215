"""Progress lines: a sign of life for long work, on a terminal only.

Code that may run long opens a task and says how far it got::

    with progress.task("tessellate", total=len(surfaces)) as t:
        for s in surfaces:
            ...
            t.advance()

(or ``probe=`` a function giving the fraction done, for work that runs in a
library and reports it there, like manifold3d's Booleans).  Tasks nest: the
interpreter opens one per input, so a loop of short Booleans shows as a whole.

Nothing is drawn unless a front end named a stream (``set_stream``; the shell
and the command line do when standard error is a terminal): ``task`` then costs
one global read.  A daemon thread draws the line, stage, a bar where the work
can be counted, and the time since the outermost task began, every quarter of a
second once that task has run for 2 s, and the line is erased when it ends::

    boolean [########............]  41%    6.2 s
"""
from __future__ import annotations

import threading
import time
from typing import Any, Callable, TextIO

SHOW_AFTER = 2.0   # seconds of work before a line appears
INTERVAL = 0.25    # seconds between redraws
BAR = 20           # characters of the bar

_stream: TextIO | None = None
_stack: list["Task"] = []
_cond = threading.Condition()
_thread: threading.Thread | None = None
_shown = False      # a line is on the screen (erased when the outermost task ends)
_held = 0           # while above zero (the user reads a pager, pause() waits) nothing is drawn


class Task:
    """One piece of work: a label and, where it can be counted, how much is done."""

    __slots__ = ("label", "total", "done", "probe", "t0")

    def __init__(self, label: str, total: int | None = None,
                 probe: Callable[[], float] | None = None) -> None:
        self.label = label
        self.total = total
        self.done = 0
        self.probe = probe
        self.t0 = 0.0

    def advance(self, n: int = 1) -> None:
        """``n`` more units of the total are done."""
        self.done += n

    def stage(self, label: str, total: int | None = None) -> None:
        """The task moves on to another stage (counted from zero again)."""
        self.label = label
        self.total = total
        self.done = 0

    def rename(self, label: str) -> None:
        """Say what the task is doing now (the count goes on)."""
        self.label = label

    def watch(self, probe: Callable[[], float] | None) -> None:
        """Take the fraction done from ``probe`` from now on (None: from the count again)."""
        self.probe = probe

    def fraction(self) -> float | None:
        """How much is done (0..1), None when the work cannot be counted."""
        if self.probe is not None:
            try:
                return max(0.0, min(1.0, float(self.probe())))
            except Exception:  # a probe failing must not fail the work it watches
                return None
        if self.total:
            return max(0.0, min(1.0, self.done / self.total))
        return None

    def __enter__(self) -> "Task":
        self.t0 = time.perf_counter()
        with _cond:
            _stack.append(self)
            _cond.notify()
        return self

    def __exit__(self, *exc: object) -> None:
        global _shown
        with _cond:
            if self in _stack:
                _stack.remove(self)
            if not _stack and _shown:
                _write("\r\x1b[K")
                _shown = False


class _Quiet:
    """The task handed out when no progress is drawn: every call does nothing."""

    __slots__ = ()

    def advance(self, n: int = 1) -> None:
        pass

    def stage(self, label: str, total: int | None = None) -> None:
        pass

    def rename(self, label: str) -> None:
        pass

    def watch(self, probe: Callable[[], float] | None) -> None:
        pass

    def fraction(self) -> float | None:
        return None

    def __enter__(self) -> "_Quiet":
        return self

    def __exit__(self, *exc: object) -> None:
        pass


QUIET = _Quiet()


def task(label: str, total: int | None = None, probe: Callable[[], float] | None = None) -> Any:
    """A task to use in a ``with`` block (a do-nothing one when progress is off)."""
    if _stream is None:
        return QUIET
    return Task(label, total, probe)


def enabled() -> bool:
    """Whether progress lines are being drawn."""
    return _stream is not None


def set_stream(stream: TextIO | None) -> None:
    """Draw progress lines on ``stream`` (a terminal), or nowhere (None)."""
    global _stream, _thread
    with _cond:
        _stream = stream
        if stream is not None and _thread is None:
            _thread = threading.Thread(target=_draw_loop, name="irilike-progress", daemon=True)
            _thread.start()


class hold:
    """A ``with`` block during which no line is drawn (the line is erased first): the
    screen is the user's, e.g. a pager or a prompt, while the work's clock runs on."""

    def __enter__(self) -> "hold":
        global _held
        with _cond:
            _held += 1
        clear()
        return self

    def __exit__(self, *exc: object) -> None:
        global _held
        with _cond:
            _held -= 1


def clear() -> None:
    """Erase the progress line if one is on the screen (before other output)."""
    global _shown
    if _shown:
        with _cond:
            if _shown:
                _write("\r\x1b[K")
                _shown = False


class Clearing:
    """A text stream that erases the progress line before each write, so a statement's
    output (printf in a long loop, a warning) never lands behind the bar."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream

    def write(self, text: str) -> int:
        if _shown:
            clear()
        return self.stream.write(text)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.stream, name)


def line(now: float | None = None) -> str:
    """The progress line for the tasks open now ('' when there are none)."""
    with _cond:
        return _line(time.perf_counter() if now is None else now)


def _line(now: float) -> str:
    if not _stack:
        return ""
    top = _stack[-1]
    labels = [t.label for t in _stack if t.label]
    # the outermost task is the whole input: name it only when nothing inside says more
    label = " > ".join(labels[1:] if len(labels) > 1 else labels)
    f = top.fraction()
    if f is None:
        middle = ""
    else:
        k = int(round(f * BAR))
        middle = f" [{'#' * k}{'.' * (BAR - k)}] {f * 100:3.0f}%"
        if top.total and top.probe is None:
            middle += f" ({top.done}/{top.total})"
    text = f"{label}{middle}  {now - _stack[0].t0:6.1f} s"
    import shutil  # (here: shutil imports the compressors, a few ms of every start-up)
    width = shutil.get_terminal_size((80, 24)).columns
    return text[:max(10, width - 1)]


def _write(text: str) -> None:
    s = _stream
    if s is None:
        return
    try:
        s.write(text)
        s.flush()
    except (OSError, ValueError):  # a closed terminal: nothing to show it on
        pass


def _draw_loop() -> None:
    global _shown
    while True:
        with _cond:
            while not _stack:
                _cond.wait()
        time.sleep(INTERVAL)
        with _cond:
            if not _stack or _stream is None or _held:
                continue
            now = time.perf_counter()
            if now - _stack[0].t0 < SHOW_AFTER:
                continue
            _write("\r" + _line(now) + "\x1b[K")
            _shown = True
