"""Helpers of the live view's tests: a session with its live view, plain HTTP requests
with chosen headers, a WebSocket client, and the server's binary messages decoded."""
from __future__ import annotations

import asyncio
import io
import json
import struct
import time
import urllib.error
import urllib.request
from typing import Any

from irilike.session import Session
from irilike.view.live import LiveView

BOX = "b = box(point(-0.5, -0.5, -0.5), 1, 1, 1);"


def live_session(tmp_path: Any, monkeypatch: Any, start: bool = True) -> tuple[Session, LiveView, io.StringIO]:
    """A session (no init script) whose live view is attached, in ``tmp_path``."""
    monkeypatch.chdir(tmp_path)
    err = io.StringIO()
    s = Session(load_init=False, err=err, out=io.StringIO())
    live = LiveView(s)
    live.attach()
    if start:
        live.start()
    return s, live, err


def get(url: str, headers: dict[str, str] | None = None) -> tuple[int, bytes, dict[str, str]]:
    """GET ``url`` with ``headers``: (status, body, response headers), errors included."""
    req = urllib.request.Request(url, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, r.read(), dict(r.headers)
    except urllib.error.HTTPError as e:
        return e.code, e.read(), dict(e.headers)


def decode(data: bytes) -> tuple[dict[str, Any], bytes]:
    """A server message: (header, payload)."""
    (n,) = struct.unpack("<I", data[:4])
    return json.loads(data[4:4 + n]), data[4 + n:]


class WSClient:
    """A WebSocket client of the view (aiohttp's), on a loop of its own in this thread."""

    def __init__(self, port: int, token: str, origin: str | None = "default") -> None:
        import aiohttp
        self.loop = asyncio.new_event_loop()
        self.messages: list[tuple[dict[str, Any], bytes]] = []
        headers = {} if origin is None else {"Origin": f"http://127.0.0.1:{port}" if origin == "default" else origin}

        async def open_() -> Any:
            self.http = aiohttp.ClientSession()
            try:
                return await self.http.ws_connect(f"http://127.0.0.1:{port}/ws?token={token}", headers=headers,
                                                  max_msg_size=0)
            except BaseException:
                # a refused socket (the tests expect some): no session left for the collector
                # to find unclosed ("Unclosed client session" printed at the suite's exit)
                await self.http.close()
                raise
        try:
            self.ws = self.loop.run_until_complete(open_())
        except BaseException:
            self.loop.close()
            raise

    def send(self, text: str) -> None:
        self.loop.run_until_complete(self.ws.send_str(text))

    def until(self, pred: Any, timeout: float = 30.0) -> tuple[dict[str, Any], bytes]:
        """Read messages until one satisfies ``pred(header)``; that one."""
        import aiohttp
        end = time.monotonic() + timeout

        async def read() -> tuple[dict[str, Any], bytes]:
            while True:
                left = end - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"no such message; got {[h for h, _ in self.messages]}")
                msg = await self.ws.receive(timeout=left)
                if msg.type != aiohttp.WSMsgType.BINARY:
                    raise ConnectionError(f"the socket gave {msg.type}: {msg.data!r}")
                item = decode(msg.data)
                self.messages.append(item)
                if pred(item[0]):
                    return item
        return self.loop.run_until_complete(read())

    def closed_with(self, timeout: float = 10.0) -> Any:
        """Wait for the server to close the socket; the close code."""
        import aiohttp

        async def read() -> Any:
            while True:
                msg = await self.ws.receive(timeout=timeout)
                if msg.type in (aiohttp.WSMsgType.CLOSE, aiohttp.WSMsgType.CLOSED, aiohttp.WSMsgType.CLOSING):
                    return self.ws.close_code
                if msg.type == aiohttp.WSMsgType.BINARY:
                    self.messages.append(decode(msg.data))
        return self.loop.run_until_complete(read())

    def close(self) -> None:
        async def close_() -> None:
            await self.ws.close()
            await self.http.close()
        self.loop.run_until_complete(close_())
        self.loop.close()


def png_pixels(data: bytes) -> "Any":
    """An 8-bit RGB or RGBA PNG (as Chromium's screenshots are) as an (h, w, 3) uint8 array."""
    import zlib

    import numpy as np
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, chunk = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _c, _f, interlace = struct.unpack(">IIBBBBB", chunk)
            assert depth == 8 and ctype in (2, 6) and interlace == 0
            ch = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(h, 1 + w * ch)
    out = np.zeros((h, w * ch), dtype=np.int32)
    prev = np.zeros(w * ch, dtype=np.int32)
    for y in range(h):
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        cur = np.zeros_like(line)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) & 255
        else:   # Sub, Average, Paeth depend on the pixel to the left: done pixel by pixel
            for x in range(w * ch):
                a = cur[x - ch] if x >= ch else 0
                b = prev[x]
                c = prev[x - ch] if x >= ch else 0
                if f == 1:
                    pr = a
                elif f == 3:
                    pr = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (line[x] + pr) & 255
        out[y] = cur
        prev = cur
    return out.reshape(h, w, ch)[:, :, :3].astype(np.uint8)
