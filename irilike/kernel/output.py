"""What a cell prints and draws, as the content of Jupyter messages.

No ipykernel here: the streams take a function that sends their text, and the
drawings become MIME bundles (SVG, and PNG where Ghostscript exists).
"""
from __future__ import annotations

import io
import re
import shutil
import subprocess
import threading
from typing import Callable

#: longest wait between a write and the message carrying it (a timer sends it)
FLUSH_DELAY = 0.05
#: SVG larger than this is left out of a bundle that has a PNG: a notebook server drops
#: messages that exceed its data rate (1 MB/s by default), and a browser crawls on them
SVG_MAX = 8 * 1024 * 1024


class CellStream(io.TextIOBase):
    """A text stream whose writes go out as Jupyter ``stream`` messages.

    Writes are batched: a loop printing 100 000 lines sends a few hundred messages,
    not 100 000, yet nothing waits longer than FLUSH_DELAY, so output shows while a
    long cell runs.  ``flush`` (which the interpreter calls after each echo) leaves
    the batching to the timer; ``drain`` sends at once.
    """

    def __init__(self, send: Callable[[str], None], delay: float = FLUSH_DELAY) -> None:
        super().__init__()
        self._send = send
        self._delay = delay
        self._buf: list[str] = []
        self._lock = threading.Lock()
        self._timer: threading.Timer | None = None

    def writable(self) -> bool:
        return True

    def write(self, s: str) -> int:
        if not isinstance(s, str):
            raise TypeError(f"write() argument must be str, not {type(s).__name__}")
        if s:
            with self._lock:
                self._buf.append(s)
                if self._timer is None:
                    self._timer = threading.Timer(self._delay, self.drain)
                    self._timer.daemon = True
                    self._timer.start()
        return len(s)

    def flush(self) -> None:
        pass  # the timer sends within FLUSH_DELAY (see the class docstring)

    def drain(self) -> None:
        """Send what is buffered now (before a reply, a drawing or an error)."""
        with self._lock:  # held while sending, so that chunks leave in order
            timer, self._timer = self._timer, None
            if timer is not None:
                timer.cancel()
            text = "".join(self._buf)
            self._buf.clear()
            if text:
                self._send(text)


def png_from_eps(eps: bytes, resolution: int = 96) -> bytes | None:
    """The EPS drawing as PNG through Ghostscript (None without it or when it fails).

    96 dpi gives the PNG the size a browser gives the SVG.
    """
    gs = shutil.which("gs")
    if gs is None:
        return None
    try:
        done = subprocess.run([gs, "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-dEPSCrop",
                               "-sDEVICE=png16m", f"-r{resolution}", "-dTextAlphaBits=4",
                               "-dGraphicsAlphaBits=4", "-sOutputFile=-", "-"],
                              input=eps, capture_output=True, timeout=60, check=True)
    except (subprocess.SubprocessError, OSError):
        return None
    out = done.stdout
    return out if out.startswith(b"\x89PNG") else None


def drawing_bundle(svg: bytes | None, png: bytes | None, text: str) -> tuple[dict, dict]:
    """(data, metadata) of a display_data message for one drawing."""
    import base64
    data: dict[str, str] = {"text/plain": text}
    if svg is not None and (png is None or len(svg) <= SVG_MAX):
        data["image/svg+xml"] = svg.decode("utf-8")
    if png is not None:
        data["image/png"] = base64.b64encode(png).decode("ascii")
    return data, {}


_HELP_QUERY = re.compile(r"^\s*(?:\?{1,2}\s*([A-Za-z_]\w*)|([A-Za-z_]\w*)\s*\?{1,2})\s*;?\s*$")


def help_query(code: str) -> str | None:
    """The name asked about by a cell that is ``?name`` or ``name?`` (IPython's habit,
    never valid irilike), else None."""
    m = _HELP_QUERY.match(code)
    return None if m is None else (m.group(1) or m.group(2))


def _is_word(c: str) -> bool:
    return c.isalnum() or c == "_"


def _word_around(code: str, i: int) -> str | None:
    """The name containing position ``i`` (None for a number or no word)."""
    start, end = i, i
    while start > 0 and _is_word(code[start - 1]):
        start -= 1
    while end < len(code) and _is_word(code[end]):
        end += 1
    word = code[start:end]
    return word if word and not word[0].isdigit() else None


def _enclosing_call(code: str, cursor: int) -> str | None:
    """The function whose call's brackets hold ``cursor`` (within the statement)."""
    depth = 0
    for i in range(cursor - 1, -1, -1):
        c = code[i]
        if c == ";":
            return None
        if c == ")":
            depth += 1
        elif c == "(":
            if depth:
                depth -= 1
                continue
            j = i
            while j > 0 and code[j - 1] in " \t":
                j -= 1
            return _word_around(code, j) if j > 0 and _is_word(code[j - 1]) else None
    return None


def name_at(code: str, cursor: int) -> str | None:
    """The name to inspect at ``cursor``: the word just typed (touching the cursor on its
    left), else the function whose call the cursor is in (``sphere(|`` asks about
    sphere), else the word starting at the cursor."""
    cursor = max(0, min(cursor, len(code)))
    if cursor > 0 and _is_word(code[cursor - 1]):
        word = _word_around(code, cursor)
        if word is not None:
            return word
    return _enclosing_call(code, cursor) or _word_around(code, cursor)
