"""The irilike Jupyter kernel: ipykernel's wrapper-kernel base around one Session.

What a cell gives back:
- what it prints, and the values of its bare expressions (echoed as in the shell),
  as ``stream`` messages (stdout; warnings on stderr), in the order they happen;
- an error as an ``error`` message and an error reply, located like the shell's
  (``<cell 3>:2:5: error: ...``, the cell named by its execution count);
- each ``illustrate`` call's drawing at once, and the display list (``view``,
  ``viewobj``, ``interact``) after the cell when the cell changed it, as
  ``display_data`` with image/svg+xml, and image/png where Ghostscript exists.
  No preview file is written: the notebook shows the drawing instead.
Tab completes through Session.completions, Shift-Tab (and a cell ``?name``) shows
help(name); Jupyter's interrupt (SIGINT) stops a cell as Ctrl-C does in the shell.
Requests the kernel was not built for get an error reply of their type.
"""
from __future__ import annotations

import io
import logging
import os
from typing import Any, TextIO, cast

from ipykernel.kernelbase import Kernel

from .. import __version__
from ..session import Session
from . import KERNEL_NAME
from .output import CellStream, drawing_bundle, help_query, name_at, png_from_eps

BANNER = (f"irilike {__version__}: an IRIT-style modeling language. help(\"\") lists the built-ins; "
          "Tab completes, Shift-Tab shows help.")
# requests of the base class this kernel does not answer as asked (they get an error reply)
_REFUSED = ("debug_request",)

log = logging.getLogger(__name__)


class _Handlers(dict):
    """The kernel's message handlers: an unknown ``*_request`` gets the refusing handler,
    where ipykernel would only log it and leave the client waiting for a reply."""

    def __init__(self, handlers: dict, refuse: Any) -> None:
        super().__init__(handlers)
        self._refuse = refuse

    def get(self, key: Any, default: Any = None) -> Any:
        handler = super().get(key)
        if handler is None and isinstance(key, str) and key.endswith("_request"):
            return self._refuse
        return default if handler is None else handler


class IrilikeKernel(Kernel):
    """Jupyter's view of one irilike session (see the module docstring)."""

    implementation = KERNEL_NAME
    implementation_version = __version__
    language = "irilike"
    language_version = __version__
    language_info = {
        "name": "irilike",
        "version": __version__,
        "mimetype": "text/x-irilike",
        "file_extension": ".irs",
        "pygments_lexer": "irilike",   # irilike.repl.lexer, a Pygments plugin (pyproject.toml)
    }
    banner = BANNER

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        debug = bool(os.environ.get("IRILIKE_DEBUG"))
        Session.prepare_process(debug)
        self._parent: dict = {}
        # (not ipykernel's OutStream on sys.stdout: a wrapper kernel's OutStream does not know
        # which request it writes for, and sends on its own clock, out of order with drawings)
        self._out = CellStream(lambda text: self._stream("stdout", text))
        self._err = CellStream(lambda text: self._stream("stderr", text))
        self.irilike = Session(out=cast(TextIO, self._out), err=cast(TextIO, self._err), debug=debug,
                               preview=False)
        self.irilike.on_illustrate(self._show_illustration)
        # a notebook is a session as the shell's is: undo and savelog work, and save,
        # illustrate ... say what they wrote under the cell (besides the drawing)
        self.irilike.enable_undo()
        self.irilike.state.interactive = True
        self._shown = self.irilike.display_version
        for name in _REFUSED:
            self.control_handlers.pop(name, None)
            self.shell_handlers.pop(name, None)
        self.shell_handlers = _Handlers(self.shell_handlers, self._refuse)
        self.control_handlers = _Handlers(self.control_handlers, self._refuse)

    @property
    def kernel_info(self) -> dict:
        info = dict(super().kernel_info)
        # neither a debugger nor subshells (cells on other threads could not be interrupted)
        info["supported_features"] = []
        return info

    # messages out ------------------------------------------------------------
    def _stream(self, name: str, text: str) -> None:
        # may run on the stream's timer thread: the parent is the one saved for this cell
        if self.session is not None:
            self.session.send(self.iopub_socket, "stream", {"name": name, "text": text},
                              parent=self._parent, ident=self._topic(f"stream.{name}"))

    def _iopub(self, msg_type: str, content: dict) -> None:
        self._drain()  # what was printed before comes first
        if self.session is not None:
            self.session.send(self.iopub_socket, msg_type, content, parent=self._parent,
                              ident=self._topic(msg_type))

    def _drain(self) -> None:
        self._out.drain()
        self._err.drain()

    def _display(self, svg: bytes | None, png: bytes | None, text: str) -> None:
        data, metadata = drawing_bundle(svg, png, text)
        self._iopub("display_data", {"data": data, "metadata": metadata, "transient": {}})

    async def _refuse(self, stream: Any, ident: Any, parent: dict) -> None:
        msg_type = parent["header"]["msg_type"]
        self.log.warning("refused a %s", msg_type)
        content = {"status": "error", "ename": "UnsupportedRequest",
                   "evalue": f"the irilike kernel does not answer {msg_type}", "traceback": []}
        if self.session is not None:
            self.session.send(stream, msg_type[:-len("_request")] + "_reply", content, parent, ident)

    # execution ---------------------------------------------------------------
    async def do_execute(self, code: str, silent: bool, store_history: bool = True,
                         user_expressions: dict | None = None, allow_stdin: bool = False,
                         *, cell_meta: Any = None, cell_id: Any = None) -> dict:
        """Run a cell in the session; an error reply carries the located message."""
        self._parent = self.get_parent("shell")
        name = "<silent>" if silent else f"<cell {self.execution_count}>"
        error: str | None = None
        payload: list[dict] = []
        try:
            asked = help_query(code)
            if asked is not None:
                self._out.write(self.irilike.help_text(asked).rstrip("\n") + "\n")
            elif code.strip():
                error, payload = self._run(code, name)
        except KeyboardInterrupt:  # between the session's statements (drawing, sending)
            error = f"{name}: stopped: interrupted"
        except Exception as e:  # the kernel's own failure: told as the cell's error, the kernel goes on
            log.exception("a cell failed inside the kernel")
            error = f"internal error: {type(e).__name__}: {e}"
        finally:
            self._drain()
        reply: dict[str, Any] = {"execution_count": self.execution_count, "payload": payload,
                                 "user_expressions": _not_supported(user_expressions or {})}
        if error is None:
            reply["status"] = "ok"
            return reply
        content = {"ename": "IritError", "evalue": error.splitlines()[0], "traceback": error.splitlines()}
        if not silent:
            self._iopub("error", content)
        reply.update(status="error", **content)
        return reply

    def _run(self, code: str, name: str) -> tuple[str | None, list]:
        """Run the statements, then show the display list if they changed it."""
        errors = io.StringIO()
        outcome = self.irilike.run(code, name, errors=errors)
        error = (errors.getvalue().rstrip("\n") or outcome.error) if not outcome.ok else None
        payload: list[dict] = []
        if outcome.exit_status is not None:
            # as IPython's exit: jupyter console leaves, a notebook keeps the session
            self._err.write("exit(): the rest of the cell was skipped (a notebook keeps the session: "
                            "restart the kernel for a fresh one)\n")
            payload.append({"source": "ask_exit", "keepkernel": False})
            error = None
        version = self.irilike.display_version
        if version != self._shown:
            self._shown = version
            shown = self._show_display_list()
            error = error or shown
        return error, payload

    def _show_display_list(self) -> str | None:
        """Draw the display list under the cell (nothing when it is empty); the error
        when it cannot be drawn, as the shell reports a preview it cannot write."""
        items = self.irilike.display_items()
        if not items:
            return None
        try:
            svg = self.irilike.draw("svg")
            png = png_from_eps(self.irilike.draw("eps"))
        except Exception as e:  # the geometry cannot be drawn (too large, too many samples)
            return f"view: cannot draw the display list: {getattr(e, 'message', e)}"
        n = len(items)
        self._display(svg, png, f"<the display list: {n} object{'s' if n != 1 else ''}>")
        return None

    def _show_illustration(self, ill: Any) -> None:
        """illustrate() wrote ``ill.path``: show the same drawing now, in order with the
        cell's printed output (the SVG file itself, or the objects drawn again)."""
        if ill.is_svg:
            with open(ill.path, "rb") as fh:
                svg = fh.read()
            eps = self.irilike.draw("eps", [ill.objects], ill.iflags, ill.pflags, ill.view)
        else:
            svg = self.irilike.draw("svg", [ill.objects], ill.iflags, ill.pflags, ill.view)
            with open(ill.path, "rb") as fh:
                eps = fh.read()
        self._display(svg, png_from_eps(eps), f"<drawing of {ill.path}>")

    # completion, inspection --------------------------------------------------
    async def do_complete(self, code: str, cursor_pos: int | None) -> dict:
        """Names, attribute names or file names, as the shell's Tab completes them."""
        cursor = len(code) if cursor_pos is None else cursor_pos
        try:
            start, words = self.irilike.completions(code, cursor)
        except Exception as e:  # answered all the same: the front end waits for a reply
            return _failed(e)
        return {"status": "ok", "matches": words, "cursor_start": start, "cursor_end": cursor,
                "metadata": {}}

    async def do_inspect(self, code: str, cursor_pos: int, detail_level: int = 0,
                         omit_sections: Any = ()) -> dict:
        """help(name) for the name at the cursor (or the call the cursor is in)."""
        try:
            name = name_at(code, len(code) if cursor_pos is None else cursor_pos)
            text = self.irilike.find_help(name) if name else None
        except Exception as e:  # answered all the same: the front end waits for a reply
            return _failed(e)
        if text is None:
            return {"status": "ok", "found": False, "data": {}, "metadata": {}}
        return {"status": "ok", "found": True, "data": {"text/plain": text}, "metadata": {}}

    async def do_is_complete(self, code: str) -> dict:
        """Whether Enter should run the input (jupyter console): a complete statement
        runs; so does input ending in a blank line, as in the shell, so that an
        unbalanced bracket cannot trap the user (its error is then reported)."""
        if self.irilike.is_complete(code) or help_query(code) is not None:
            return {"status": "complete"}
        if code.endswith("\n") or not code.strip():
            return {"status": "invalid"} if code.strip() else {"status": "complete"}
        return {"status": "incomplete", "indent": ""}

    async def do_shutdown(self, restart: bool) -> dict:
        self._drain()
        return {"status": "ok", "restart": restart}


def _failed(e: Exception) -> dict:
    log.exception("a request failed inside the kernel")
    return {"status": "error", "ename": type(e).__name__, "evalue": str(e), "traceback": []}


def _not_supported(exprs: dict) -> dict:
    """user_expressions are not evaluated yet: each gets an error of its own."""
    return {k: {"status": "error", "ename": "NotSupported",
                "evalue": "user_expressions are not supported yet", "traceback": []} for k in exprs}


def launch() -> None:
    """Run the kernel process (``python -m irilike.kernel -f CONNECTION_FILE``)."""
    from ipykernel.kernelapp import IPKernelApp
    IPKernelApp.launch_instance(kernel_class=IrilikeKernel)
