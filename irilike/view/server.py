"""The live view's server: aiohttp in a background thread, on 127.0.0.1 only.

Routes (every request must carry the session's token as ``?token=``, come to our own
host name and, when it says where it comes from, from our own origin):

- ``/``, ``/view.js``, ``/view.css``: the page, from the package's own files, read once
  at start; no path of a request ever reaches the file system.
- ``/ws``: the WebSocket.  The server pushes; the page sends small JSON messages
  (its view, a toggle, "set view_mat"), at most MAX_MESSAGE bytes.
- ``/export.svg``, ``/export.eps``, ``/export.pdf``: the display list drawn at the view
  ``m`` (16 numbers) with the display flags, as a download.

Drawing happens on one worker thread of our own (a daemon: a shell leaving never waits
for it), from snapshots of the display (drawing.Snapshot); the event loop only moves
bytes.  Every server message is binary (drawing.envelope) and numbered per connection,
so a page can tell that nothing was lost or reordered.
"""
from __future__ import annotations

import asyncio
import hmac
import json
import logging
import queue
import secrets
import threading
import time
from collections import OrderedDict, deque
from importlib import resources
from typing import Any, Callable
from urllib.parse import quote

import numpy as np
from aiohttp import WSMsgType, web

from .drawing import (
    DRAW_BUDGET,
    BadMessage,
    Snapshot,
    Wire,
    budget_note,
    envelope,
    matrix_from,
    matrix_list,
    pack_wire,
    view_key,
)

log = logging.getLogger("irilike.view")

#: the largest message a page may send (its messages are a few hundred bytes)
MAX_MESSAGE = 64 * 1024
#: pictures kept for reuse (two tabs at one view, a page coming back to a view), and their bytes
CACHE_PICTURES = 8
CACHE_BYTES = 64 * 2 ** 20
#: toggles and flags a page may set (Session.set_display_option names), with their values
PAGE_OPTIONS = {"depthcue": ("off", "width", "gray"), "halo": ("off", "on"),
                "hiddenlines": ("off", "remove", "thin", "dashed", "gray"), "silhouettes": ("off", "on")}
#: messages of which only the newest waiting to be sent is kept
SUPERSEDED = ("svg", "wire")
EXPORTS = {"svg": "image/svg+xml", "eps": "application/postscript", "pdf": "application/pdf"}
STATIC = {"/": ("index.html", "text/html"), "/view.js": ("view.js", "text/javascript"),
          "/view.css": ("view.css", "text/css")}


class _Worker:
    """One daemon thread running drawing jobs in order; results come back to the loop."""

    def __init__(self) -> None:
        self._jobs: queue.Queue[Any] = queue.Queue()
        self._thread = threading.Thread(target=self._run, name="irilike-view-draw", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while True:
            job = self._jobs.get()
            if job is None:
                return
            loop, fut, fn = job
            try:
                result, error = fn(), None
            except BaseException as e:  # handed to the awaiting coroutine, which reports it
                result, error = None, e
            try:
                loop.call_soon_threadsafe(_settle, fut, result, error)
            except RuntimeError:  # the loop has closed: nobody waits any more
                pass
            del result, error, fn, job
            if self._jobs.empty():
                _give_back_memory()

    def submit(self, fn: Callable[[], Any]) -> "asyncio.Future[Any]":
        loop = asyncio.get_running_loop()
        fut = loop.create_future()
        self._jobs.put((loop, fut, fn))
        return fut

    def stop(self) -> None:
        self._jobs.put(None)


_TRIM: list[Any] = []


def _give_back_memory() -> None:
    """Return the C heap's free memory to the system (glibc's malloc_trim): the drawing
    thread's heap otherwise keeps the high-water mark of every picture it made, so a
    long session's resident size creeps up.  Elsewhere nothing."""
    if not _TRIM:
        fn = None
        try:
            import ctypes
            fn = ctypes.CDLL("libc.so.6").malloc_trim
            fn.argtypes, fn.restype = [ctypes.c_size_t], ctypes.c_int
        except (OSError, AttributeError):
            fn = None
        _TRIM.append(fn)
    if _TRIM[0] is not None:
        _TRIM[0](0)


def _settle(fut: "asyncio.Future[Any]", result: Any, error: BaseException | None) -> None:
    if fut.done():
        return
    if error is not None:
        fut.set_exception(error)
    else:
        fut.set_result(result)


class _Page:
    """One connected page: its view and what it has been sent."""

    def __init__(self, ws: web.WebSocketResponse, number: int) -> None:
        self.ws = ws
        self.number = number
        self.view: np.ndarray | None = None   # None: the session's view
        self.vseq = 0                          # the page's count of its view changes
        self.seen_sview: bytes | None = None   # the session view it last followed
        self.wire_version = -1
        self.state_version = -1
        self.sent: tuple | None = None         # what the last picture sent was of
        self.wake = asyncio.Event()
        # messages not yet sent, in order (None: the end); see ViewServer._send
        self.outbox: deque[tuple[dict[str, Any], bytes] | None] = deque()
        self.ready = asyncio.Event()
        self.seq = 0


class ViewServer:
    """The server of one session's live view (see the module text)."""

    def __init__(self, session: Any, port: int = 0) -> None:
        self.session = session
        self.token = secrets.token_urlsafe(24)
        self.port = port
        self.stats = {"requests": 0, "refused": 0, "pages": 0, "messages": 0, "bad_messages": 0,
                      "pictures": 0, "wires": 0}
        self._snap = Snapshot.take(session)
        self._pictures: OrderedDict[tuple, tuple[bytes, dict[str, int], float]] = OrderedDict()
        self._drawing: dict[tuple, asyncio.Future[Any]] = {}
        self._wire: Wire | None = None
        self._wire_job: tuple[int, asyncio.Future[Any]] | None = None
        self._pages: set[_Page] = set()
        self._shown: np.ndarray | None = None
        self._shown_lock = threading.Lock()
        self._files: dict[str, bytes] = {}
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self._failure: BaseException | None = None
        self._worker: _Worker | None = None
        self._actions: _Worker | None = None     # what pages ask of the session, one at a time
        self._stopping: asyncio.Event | None = None

    # from the shell's side ----------------------------------------------------------
    @property
    def url(self) -> str:
        """The page's address, with the token."""
        return f"http://127.0.0.1:{self.port}/?token={self.token}"

    def start(self, timeout: float = 15.0) -> str:
        """Bind and serve in a background thread; the URL.  OSError or RuntimeError on failure."""
        for name in ("index.html", "view.js", "view.css"):
            self._files[name] = resources.files(__package__).joinpath("static", name).read_bytes()
        self._thread = threading.Thread(target=self._serve, name="irilike-view", daemon=True)
        self._thread.start()
        if not self._ready.wait(timeout):
            raise RuntimeError("the view server did not start in time")
        if self._failure is not None:
            raise self._failure
        return self.url

    def stop(self, timeout: float = 5.0) -> None:
        """Close every page and stop serving (idempotent)."""
        loop, thread = self._loop, self._thread
        if loop is not None and thread is not None and thread.is_alive():
            try:
                loop.call_soon_threadsafe(self._begin_stop)
            except RuntimeError:
                pass
            thread.join(timeout)
        self._thread = None

    def publish(self, version: int | None = None) -> None:
        """The display changed (a Session.on_display listener, on the shell's thread): take a
        snapshot and hand it to the pages.  Never waits."""
        snap = Snapshot.take(self.session)
        self._post(self._new_snapshot, snap)

    def take_preview(self, drawing: Any) -> None:
        """The preview file was just drawn (Session.on_preview): the page at the session's
        view shows the same picture, so keep it rather than draw it again, and show it now
        (the display list is final: the statement is done)."""
        self._post(self._keep_preview, drawing)
        self._post(self._new_snapshot, Snapshot.take(self.session))

    @property
    def open_pages(self) -> int:
        """How many pages are connected now (a closed page is forgotten)."""
        return len(self._pages)

    def current_view(self) -> np.ndarray | None:
        """The view a page shows now (the last one drawn or turned to), for interact; None
        when no page is connected."""
        if not self._pages:
            return None
        with self._shown_lock:
            return None if self._shown is None else self._shown.copy()

    def _post(self, fn: Callable[..., None], *args: Any) -> None:
        loop = self._loop
        if loop is None or loop.is_closed():
            return
        try:
            loop.call_soon_threadsafe(fn, *args)
        except RuntimeError:  # closing: nothing to show any more
            pass

    # the loop ------------------------------------------------------------------------
    def _serve(self) -> None:
        loop = asyncio.new_event_loop()
        self._loop = loop
        try:
            loop.run_until_complete(self._main())
        except BaseException as e:  # reported by start() when it happens before the server is up
            if not self._ready.is_set():
                self._failure = e
                self._ready.set()
            else:
                log.error("view: the server stopped: %s", e)
        finally:
            try:
                loop.run_until_complete(loop.shutdown_asyncgens())
            finally:
                loop.close()

    async def _main(self) -> None:
        self._stopping = asyncio.Event()
        self._worker = _Worker()
        self._actions = _Worker()
        app = web.Application(middlewares=[self._guard], client_max_size=MAX_MESSAGE)
        app.router.add_get("/", self._static)
        app.router.add_get("/view.js", self._static)
        app.router.add_get("/view.css", self._static)
        app.router.add_get("/ws", self._websocket)
        app.router.add_get("/export.{fmt}", self._export)
        runner = web.AppRunner(app, access_log=None, handle_signals=False, shutdown_timeout=1.0)
        await runner.setup()
        try:
            site = web.TCPSite(runner, "127.0.0.1", self.port)
            await site.start()
            server = site._server
            sockets = getattr(server, "sockets", None) or []
            self.port = int(sockets[0].getsockname()[1])
            self._ready.set()
            await self._stopping.wait()
        finally:
            for page in list(self._pages):
                self._post_end(page)
            closing = [asyncio.wait_for(page.ws.close(code=1001, message=b"the irilike session ended"), 1.0)
                       for page in list(self._pages)]
            await asyncio.gather(*closing, return_exceptions=True)   # (a page gone quiet is not waited for)
            await runner.cleanup()
            self._worker.stop()
            self._actions.stop()

    def _begin_stop(self) -> None:
        if self._stopping is not None:
            self._stopping.set()

    # checks of every request -----------------------------------------------------------
    @web.middleware
    async def _guard(self, request: web.Request, handler: Callable[..., Any]) -> web.StreamResponse:
        self.stats["requests"] += 1
        why = self._refusal(request)
        if why is not None:
            self.stats["refused"] += 1
            log.warning("view: refused %s %s: %s", request.method, request.path, why)
            return web.Response(status=403, text=f"refused: {why}\n")
        response = await handler(request)
        if not response.prepared:   # (a WebSocket has sent its headers already)
            response.headers["Cache-Control"] = "no-store"
            response.headers["X-Content-Type-Options"] = "nosniff"
            response.headers["Referrer-Policy"] = "no-referrer"
        return response

    def _origins(self) -> tuple[str, ...]:
        return (f"http://127.0.0.1:{self.port}", f"http://localhost:{self.port}")

    def _refusal(self, request: web.Request) -> str | None:
        """Why a request is refused (None: it may go on)."""
        if request.method != "GET":
            return "only GET is served"
        if request.headers.get("Host", "") not in (f"127.0.0.1:{self.port}", f"localhost:{self.port}"):
            return "wrong host name"   # a page of another site reaching us by DNS rebinding
        origin = request.headers.get("Origin")
        if origin is not None and origin not in self._origins():
            return f"origin {origin[:80]!r} is not this server's"
        if request.path == "/ws" and origin is None:
            return "a WebSocket must say its origin"
        token = request.query.get("token", "")
        if not hmac.compare_digest(token.encode("utf-8", "replace"), self.token.encode()):
            return "no valid token"
        return None

    # pages and exports -----------------------------------------------------------------
    async def _static(self, request: web.Request) -> web.Response:
        name, ctype = STATIC[request.path]
        body = self._files[name]
        headers = {}
        if name == "index.html":
            body = body.replace(b"{{TOKEN}}", quote(self.token, safe="").encode())
            ws = " ".join(f"ws://{o[len('http://'):]}" for o in self._origins())
            headers["Content-Security-Policy"] = (
                "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; "
                f"connect-src 'self' {ws}; base-uri 'none'; form-action 'none'; frame-ancestors 'none'")
        return web.Response(body=body, content_type=ctype, charset="utf-8", headers=headers)

    async def _export(self, request: web.Request) -> web.Response:
        fmt = request.match_info.get("fmt", "")
        if fmt not in EXPORTS:
            raise web.HTTPNotFound()
        try:
            m = self._query_matrix(request.query.get("m"))
        except BadMessage as e:
            self.stats["bad_messages"] += 1
            log.warning("view: refused an export: %s", e)
            return web.Response(status=400, text=f"bad request: {e}\n")
        snap = self._snap
        view = snap.view if m is None else m

        def draw() -> bytes:
            return bytes(self.session.draw(fmt, items=list(snap.items), iflags=snap.iflags,
                                           pflags=snap.pflags, view=view))
        assert self._worker is not None
        try:
            data = await self._worker.submit(draw)
        except Exception as e:
            return web.Response(status=422, text=f"cannot draw the display list: {_message(e)}\n")
        return web.Response(body=data, content_type=EXPORTS[fmt], headers={
            "Content-Disposition": f'attachment; filename="irilike-view.{fmt}"'})

    @staticmethod
    def _query_matrix(text: str | None) -> np.ndarray | None:
        if text is None or text == "":
            return None
        if len(text) > 2000:
            raise BadMessage("the view is too long")
        try:
            nums = [float(x) for x in text.split(",")]
        except ValueError:
            raise BadMessage("the view is 16 numbers separated by commas") from None
        return matrix_from(nums)

    # the WebSocket ---------------------------------------------------------------------
    async def _websocket(self, request: web.Request) -> web.WebSocketResponse:
        ws = web.WebSocketResponse(max_msg_size=MAX_MESSAGE, heartbeat=30.0, compress=False)
        await ws.prepare(request)
        self.stats["pages"] += 1
        page = _Page(ws, self.stats["pages"])
        self._pages.add(page)
        writer = asyncio.ensure_future(self._writer(page))
        syncer = asyncio.ensure_future(self._sync(page))
        page.wake.set()
        broken = False
        try:
            async for msg in ws:
                if msg.type == WSMsgType.TEXT:
                    self._on_message(page, msg.data)
                elif msg.type == WSMsgType.BINARY:
                    self._refuse(page, "binary messages are not part of the protocol")
                elif msg.type == WSMsgType.ERROR:
                    broken = True
        finally:
            error = ws.exception()
            # a message too big or a malformed frame ends the socket (aiohttp's own checks); a page
            # that merely went away is no refusal
            if broken or getattr(error, "code", None) is not None:
                self.stats["bad_messages"] += 1
                log.warning("view: page %d: refused a message and closed its socket: %s "
                            "(at most %d bytes)", page.number, error, MAX_MESSAGE)
            elif error is not None:
                log.info("view: page %d went away: %s", page.number, error)
            self._pages.discard(page)
            syncer.cancel()
            self._post_end(page)
            await asyncio.gather(writer, syncer, return_exceptions=True)
        return ws

    async def _writer(self, page: _Page) -> None:
        """Send a page's messages in order, numbered (one writer per page)."""
        while True:
            await page.ready.wait()
            if not page.outbox:
                page.ready.clear()
                continue
            item = page.outbox.popleft()
            if item is None or page.ws.closed:
                return
            header, payload = item
            page.seq += 1
            header["seq"] = page.seq
            try:
                await page.ws.send_bytes(envelope(header, payload))
            except (ConnectionError, RuntimeError):
                return

    def _send(self, page: _Page, header: dict[str, Any], payload: bytes = b"") -> None:
        """Queue a message for a page.  A picture or wireframe still waiting replaces one of
        the same kind waiting before it (only the newest matters), so a page that reads
        slowly holds at most one of each: the numbers are given as messages leave, so the
        page sees no gap."""
        kind = header.get("t")
        if kind in SUPERSEDED and page.outbox:
            kept = [m for m in page.outbox if m is None or m[0].get("t") != kind]
            if len(kept) != len(page.outbox):
                page.outbox.clear()
                page.outbox.extend(kept)
        page.outbox.append((header, payload))
        page.ready.set()

    @staticmethod
    def _post_end(page: _Page) -> None:
        page.outbox.append(None)
        page.ready.set()

    def _refuse(self, page: _Page, why: str) -> None:
        self.stats["bad_messages"] += 1
        log.warning("view: page %d: refused a message: %s", page.number, why)
        self._send(page, {"t": "error", "msg": f"refused: {why}"})

    def _on_message(self, page: _Page, text: str) -> None:
        self.stats["messages"] += 1
        try:
            msg = json.loads(text)
        except ValueError:
            self._refuse(page, "not JSON")
            return
        try:
            if not isinstance(msg, dict) or not isinstance(msg.get("t"), str):
                raise BadMessage("a message is an object with a type \"t\"")
            kind = msg["t"]
            if kind == "view":
                vseq = msg.get("vseq")
                if type(vseq) is not int or not 0 <= vseq < 2 ** 53:
                    raise BadMessage("a view message needs its count \"vseq\"")
                page.view = None if msg.get("m") is None else matrix_from(msg.get("m"))
                page.vseq = vseq
                if page.view is not None:
                    self._note_shown(page.view)
                page.wake.set()
            elif kind == "option":
                name, value = msg.get("name"), msg.get("value")
                if name not in PAGE_OPTIONS or value not in PAGE_OPTIONS[name]:
                    raise BadMessage("an option is one of the page's toggles and one of its values")
                self._in_thread(page, lambda: self.session.set_display_option(name, value), "option")
            elif kind == "setviewmat":
                m = matrix_from(msg.get("m"))
                self._in_thread(page, lambda: self._set_view_mat(m), "viewset")
            else:
                raise BadMessage(f"unknown message type {kind[:40]!r}")
        except BadMessage as e:
            self._refuse(page, str(e))

    def _set_view_mat(self, m: np.ndarray) -> list[float]:
        from ..model.values import Matrix
        mat = Matrix(m)
        mat.name = "VIEW_MAT"
        self.session.set("view_mat", mat)
        self._note_shown(m)
        return matrix_list(m)

    def _in_thread(self, page: _Page, fn: Callable[[], Any], reply: str) -> None:
        """Run ``fn`` (which takes the session's lock: it waits for a running statement) on the
        actions' thread, one after another, then answer the page; the loop goes on meanwhile."""
        assert self._actions is not None
        fut = self._actions.submit(fn)

        def answer(f: "asyncio.Future[Any]") -> None:
            error = f.exception()
            header: dict[str, Any] = ({"t": "error", "msg": _message(error)} if error is not None
                                      else {"t": reply, "value": f.result() if reply == "viewset" else None})
            self._send(page, header)
        fut.add_done_callback(answer)

    def _note_shown(self, m: np.ndarray) -> None:
        with self._shown_lock:
            self._shown = np.array(m, dtype=np.float64)

    # keeping the pages up to date ------------------------------------------------------
    def _new_snapshot(self, snap: Snapshot) -> None:
        if snap.version < self._snap.version:
            return
        self._snap = snap
        for page in self._pages:
            page.wake.set()

    def _keep_preview(self, drawing: Any) -> None:
        snap = self._snap
        key = (drawing.version, drawing.iflags, drawing.pflags, view_key(drawing.view))
        # (the preview has the list's own view_mat if it has one: only the plain case is the same)
        if drawing.version >= snap.version:
            self._remember(key, bytes(drawing.svg), {"segments": 0, "drawn": 0}, 0.0)

    def _remember(self, key: tuple, svg: bytes, info: dict[str, int], ms: float) -> None:
        self._pictures[key] = (svg, info, ms)
        self._pictures.move_to_end(key)
        while len(self._pictures) > 1 and (len(self._pictures) > CACHE_PICTURES or
                                           sum(len(v[0]) for v in self._pictures.values()) > CACHE_BYTES):
            self._pictures.popitem(last=False)

    async def _picture(self, snap: Snapshot, view: np.ndarray) -> tuple[bytes, dict[str, int], float]:
        """The SVG of ``snap`` at ``view``: from the cache, or drawn once on the worker."""
        key = (snap.version, snap.iflags, snap.pflags, view_key(view))
        hit = self._pictures.get(key)
        if hit is not None:
            self._pictures.move_to_end(key)
            return hit
        pending = self._drawing.get(key)
        if pending is None:
            def draw() -> tuple[bytes, dict[str, int], float]:
                t = time.perf_counter()
                info: dict[str, int] = {}
                svg = self.session.draw("svg", items=list(snap.items), iflags=snap.iflags, pflags=snap.pflags,
                                        view=view, budget=DRAW_BUDGET, info=info)
                return bytes(svg), info, (time.perf_counter() - t) * 1000.0
            assert self._worker is not None
            pending = self._worker.submit(draw)
            self._drawing[key] = pending
        try:
            result = await asyncio.shield(pending)
        finally:
            if pending.done():
                self._drawing.pop(key, None)
        self.stats["pictures"] += 1
        self._remember(key, *result)
        return result

    async def _wireframe(self, snap: Snapshot) -> Wire:
        if self._wire is not None and self._wire.version == snap.version:
            return self._wire
        job = self._wire_job
        if job is None or job[0] != snap.version:
            def build() -> Wire:
                pts, off = self.session.wireframe(list(snap.items), snap.iflags)
                return pack_wire(snap.version, pts, off)
            assert self._worker is not None
            job = (snap.version, self._worker.submit(build))
            self._wire_job = job
        wire: Wire = await asyncio.shield(job[1])
        self.stats["wires"] += 1
        if self._wire is None or wire.version >= self._wire.version:
            self._wire = wire
        return wire

    async def _sync(self, page: _Page) -> None:
        """Bring one page up to date whenever something changes: the state, the picture at its
        view, then the wireframe for dragging (once per display version)."""
        while True:
            await page.wake.wait()
            page.wake.clear()
            snap = self._snap
            sview = view_key(snap.view)
            if page.seen_sview is not None and page.seen_sview != sview:
                page.view = None          # the session's view changed: the page follows it
            page.seen_sview = sview
            if page.state_version != snap.version:
                page.state_version = snap.version
                self._send(page, {"t": "state", **snap.state_header()})
            view = snap.view if page.view is None else page.view
            vseq = page.vseq
            shown = (snap.version, snap.iflags, snap.pflags, view_key(view), vseq)
            if shown != page.sent:
                try:
                    svg, info, ms = await self._picture(snap, view)
                except Exception as e:  # bad geometry or flags: said on the page, as the shell says it
                    page.sent = shown
                    self._send(page, {"t": "error", "msg": _message(e), "ver": snap.version})
                    continue
                self._note_shown(view)
                page.sent = shown
                self._send(page, {"t": "svg", "ver": snap.version, "vseq": vseq, "m": matrix_list(view),
                                  "ms": round(ms, 1), "note": budget_note(info)}, svg)
            if page.wire_version != snap.version:
                try:
                    wire = await self._wireframe(snap)
                except Exception as e:
                    log.warning("view: no wireframe for the page: %s", _message(e))
                    page.wire_version = snap.version
                    continue
                page.wire_version = wire.version
                self._send(page, wire.header(), wire.payload)


def _message(e: BaseException) -> str:
    """An error as one line for the page (the language's own message when it is one)."""
    text = getattr(e, "message", None)
    if isinstance(text, str):
        return text
    return f"{type(e).__name__}: {e}" if str(e) else type(e).__name__

