"""The live view's server without a browser: what it serves, what it refuses, what it
pushes over the WebSocket, and that refusals leave the session going."""
from __future__ import annotations

import json
import logging
import socket
import time

import aiohttp
import numpy as np
import pytest

from irilike.view.server import MAX_MESSAGE, _Page
from view_helpers import BOX, WSClient, get, live_session


@pytest.fixture
def live(tmp_path, monkeypatch):
    s, lv, err = live_session(tmp_path, monkeypatch)
    s.run(BOX + "view(b, 1);")
    yield s, lv, err
    lv.stop()


def test_the_page_and_its_files_need_the_token(live):
    s, lv, _ = live
    srv = lv.server
    base = f"http://127.0.0.1:{srv.port}"
    status, body, headers = get(lv.url)
    assert status == 200 and b"view.js?token=" in body and b"{{TOKEN}}" not in body
    assert "script-src 'self'" in headers["Content-Security-Policy"]
    assert headers["Cache-Control"] == "no-store"
    for path in ("/view.js", "/view.css"):
        assert get(f"{base}{path}?token={srv.token}")[0] == 200
        assert get(f"{base}{path}")[0] == 403
    assert get(f"{base}/")[0] == 403
    assert get(f"{base}/?token=x{srv.token}")[0] == 403
    assert get(f"{base}/export.svg")[0] == 403


def test_only_its_own_files_are_served_never_a_path_of_the_request(live):
    _, lv, _ = live
    srv = lv.server
    base = f"http://127.0.0.1:{srv.port}"
    for path in ("/index.html", "/static/view.js", "/../pyproject.toml", "/view.js/../server.py",
                 "/%2e%2e/%2e%2e/pyproject.toml", "/drawing.py", "/export.png", "/export.itd"):
        status, body, _ = get(f"{base}{path}?token={srv.token}")
        assert status == 404, path
        assert b"import" not in body and b"[project]" not in body


def test_other_origins_and_host_names_are_refused(live, caplog):
    _, lv, _ = live
    srv = lv.server
    url = lv.url
    with caplog.at_level(logging.WARNING, logger="irilike.view"):
        assert get(url, {"Origin": "http://evil.example"})[0] == 403
        assert get(url, {"Origin": f"http://127.0.0.1:{srv.port + 1}"})[0] == 403
        assert get(url, {"Host": f"evil.example:{srv.port}"})[0] == 403   # DNS rebinding
    assert get(url, {"Origin": f"http://127.0.0.1:{srv.port}"})[0] == 200
    assert get(url.replace("127.0.0.1", "localhost"))[0] == 200
    assert sum("refused" in r.getMessage() for r in caplog.records) == 3
    with pytest.raises(aiohttp.WSServerHandshakeError):
        WSClient(srv.port, srv.token, origin="http://evil.example")
    with pytest.raises(aiohttp.WSServerHandshakeError):
        WSClient(srv.port, srv.token, origin=None)         # a WebSocket must say where it comes from
    with pytest.raises(aiohttp.WSServerHandshakeError):
        WSClient(srv.port, "nope")


def test_bound_to_the_loopback_address_only(live):
    _, lv, _ = live
    port = lv.server.port
    # the kernel's table of listening sockets: our port listens on 127.0.0.1 alone
    rows = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            with open(table) as fh:
                rows += [line.split() for line in fh.readlines()[1:]]
        except OSError:
            continue
    listening = [r[1] for r in rows if r[3] == "0A" and int(r[1].rsplit(":", 1)[1], 16) == port]
    if not rows:
        pytest.skip("no /proc/net/tcp here")
    assert listening == ["0100007F:%04X" % port]
    socket.create_connection(("127.0.0.1", port), timeout=2).close()


def test_a_page_gets_state_picture_and_wireframe_in_order(live):
    s, lv, _ = live
    c = WSClient(lv.server.port, lv.server.token)
    try:
        state, _ = c.until(lambda h: h["t"] == "state")
        assert state["ver"] == s.display_version and state["toggles"]["halo"] == "on"
        assert state["flags"] == ["-t 0.02", "-d"]
        svg_h, svg = c.until(lambda h: h["t"] == "svg")
        assert svg.startswith(b"<?xml") and svg.count(b"stroke=") > 5 and svg_h["vseq"] == 0
        wire_h, payload = c.until(lambda h: h["t"] == "wire")
        n, m = wire_h["points"], wire_h["records"]
        pts = np.frombuffer(payload[:12 * n], dtype=np.float32).reshape(n, 3)
        off = np.frombuffer(payload[12 * n:], dtype=np.uint32)
        assert len(off) == m + 1 and off[-1] == n and wire_h["segments"] == wire_h["sent"] == 12
        assert np.allclose(pts.min(axis=0), -0.5) and np.allclose(pts.max(axis=0), 0.5)   # world space
        assert [h["seq"] for h, _ in c.messages] == list(range(1, len(c.messages) + 1))
        # a statement changing the display list is pushed: a new state and picture
        s.run("viewobj(sphere(point(2, 0, 0), 0.5));")
        h2, svg2 = c.until(lambda h: h["t"] == "svg" and h["ver"] == s.display_version)
        assert svg2 != svg and len(svg2) > len(svg)
        # the page turns: the picture at its view, said with the count it sent
        m_view = np.eye(4) * 0.5
        m_view[3, 3] = 1
        c.send(json.dumps({"t": "view", "m": m_view.reshape(-1).tolist(), "vseq": 7}))
        h3, _ = c.until(lambda h: h["t"] == "svg" and h["vseq"] == 7)
        assert np.allclose(h3["m"], m_view.reshape(-1))
        assert np.allclose(lv.current_view(), m_view)
    finally:
        c.close()


def test_pages_that_close_are_forgotten(live):
    _, lv, _ = live
    srv = lv.server
    assert srv.open_pages == 0
    for _ in range(5):                      # pages coming and going leave nothing behind
        pages = [WSClient(srv.port, srv.token) for _ in range(3)]
        for c in pages:
            c.until(lambda h: h["t"] == "wire")
        assert srv.open_pages == 3
        for c in pages:
            c.close()
        end = time.monotonic() + 10
        while srv.open_pages and time.monotonic() < end:
            time.sleep(0.02)
        assert srv.open_pages == 0
    assert srv.stats["pages"] == 15 and lv.current_view() is None


def test_a_page_reading_slowly_holds_only_the_newest_picture_and_wireframe(live):
    _, lv, _ = live
    page = _Page(None, 1)            # (its socket is not used: nothing is sent here)
    srv = lv.server
    for n in range(1, 4):
        srv._send(page, {"t": "state", "n": n})
        srv._send(page, {"t": "svg", "n": n}, b"picture %d" % n)
        srv._send(page, {"t": "wire", "n": n}, b"lines %d" % n)
        srv._send(page, {"t": "error", "n": n})
    kinds = [(h["t"], h["n"]) for h, _ in page.outbox]
    assert kinds == [("state", 1), ("error", 1), ("state", 2), ("error", 2), ("state", 3), ("svg", 3),
                     ("wire", 3), ("error", 3)]
    assert [p for _, p in page.outbox if p] == [b"picture 3", b"lines 3"] and page.ready.is_set()


def test_bad_and_oversized_messages_are_refused_logged_and_the_session_goes_on(live, caplog):
    s, lv, _ = live
    c = WSClient(lv.server.port, lv.server.token)
    try:
        c.until(lambda h: h["t"] == "wire")
        with caplog.at_level(logging.WARNING, logger="irilike.view"):
            for bad in ("not json", "[1, 2]", '{"t": "launch"}', '{"t": "view", "m": [1, 2], "vseq": 1}',
                        '{"t": "view", "m": ' + json.dumps([float("1e300")] * 16) + ', "vseq": 1}',
                        '{"t": "setviewmat", "m": ' + json.dumps([0] * 16) + '}',
                        '{"t": "option", "name": "illustrt", "value": "-o /etc/passwd"}'):
                c.send(bad)
                h, _ = c.until(lambda h: h["t"] == "error")
                assert h["msg"].startswith("refused")
            assert len([r for r in caplog.records if "refused a message" in r.getMessage()]) == 7
            c.send("x" * (MAX_MESSAGE + 10))
            assert c.closed_with() == 1009            # too big: the socket is closed
            for _ in range(100):                      # (said by the server's thread, just after)
                if any("refused a message and closed" in r.getMessage() for r in caplog.records):
                    break
                time.sleep(0.05)
        assert any("refused a message and closed" in r.getMessage() for r in caplog.records)
    finally:
        c.close()
    out = s.run("viewobj(sphere(point(0, 0, 2), 0.3));")
    assert out.ok and len(s.display_items()) == 2
    c2 = WSClient(lv.server.port, lv.server.token)   # a new page is served as ever
    try:
        h, _ = c2.until(lambda h: h["t"] == "svg")
        assert h["ver"] == s.display_version
    finally:
        c2.close()


def test_toggles_and_set_view_mat_from_a_page_reach_the_session(live):
    s, lv, _ = live
    c = WSClient(lv.server.port, lv.server.token)
    try:
        c.until(lambda h: h["t"] == "wire")
        c.send(json.dumps({"t": "option", "name": "hiddenlines", "value": "remove"}))
        state, _ = c.until(lambda h: h["t"] == "state" and h["toggles"]["hiddenlines"] == "remove")
        assert s.display_flags()[0] == "-t 0.02 -H"
        assert (state["flags"][0], state["ver"]) == ("-t 0.02 -H", s.display_version)
        c.until(lambda h: h["t"] == "svg" and h["ver"] == state["ver"])
        m = np.array([[0.5, 0, 0, 0], [0, 0, -0.5, 0], [0, 0.5, 0, 0], [0.1, 0, 0, 1]])
        c.send(json.dumps({"t": "setviewmat", "m": m.reshape(-1).tolist()}))
        c.until(lambda h: h["t"] == "viewset")
        assert np.allclose(s.get("view_mat").m, m) and s.get("view_mat").name == "VIEW_MAT"
    finally:
        c.close()


def test_exports_draw_the_view_asked_with_the_display_flags(live, tmp_path):
    s, lv, _ = live
    srv = lv.server
    base = f"http://127.0.0.1:{srv.port}/export"
    m = ",".join(str(v) for v in (np.eye(4) * 0.8 + np.diag([0, 0, 0, 0.2])).reshape(-1))
    status, eps, headers = get(f"{base}.eps?token={srv.token}&m={m}")
    assert status == 200 and eps.startswith(b"%!PS-Adobe-3.0 EPSF-3.0")
    assert headers["Content-Disposition"] == 'attachment; filename="irilike-view.eps"'
    # the file illustrate writes with these flags at that view (but for its title)
    assert s.run('view_mat = scale(vector(0.8, 0.8, 0.8)); illustrate("same.ps", "-t 0.02", "-d");').ok
    def body(data: bytes) -> list[bytes]:
        return [ln for ln in data.splitlines() if not ln.startswith(b"%%Title")]
    assert body(eps) == body((tmp_path / "same.ps").read_bytes())
    assert get(f"{base}.pdf?token={srv.token}&m={m}")[1].startswith(b"%PDF-")
    assert get(f"{base}.svg?token={srv.token}")[1].startswith(b"<?xml")
    assert get(f"{base}.eps?token={srv.token}&m=1,2,3")[0] == 400
    assert get(f"{base}.eps?token={srv.token}&m=" + ",".join(["nan"] * 16))[0] == 400


def test_stop_closes_the_pages_and_the_port(tmp_path, monkeypatch):
    s, lv, _ = live_session(tmp_path, monkeypatch)
    port, token = lv.server.port, lv.server.token
    c = WSClient(port, token)
    try:
        c.until(lambda h: h["t"] == "svg")
        lv.stop()
        assert c.closed_with() == 1001    # "going away": the page says the session ended
    finally:
        c.close()
    with pytest.raises(OSError):
        socket.create_connection(("127.0.0.1", port), timeout=2).close()
    assert s.run(BOX + "view(b, 1);").ok      # the session goes on with its preview file


def test_a_display_list_over_the_budget_is_drawn_from_it_and_the_page_is_told(live, monkeypatch):
    from irilike.view import drawing, server
    s, lv, _ = live
    monkeypatch.setattr(server, "DRAW_BUDGET", 2000)
    monkeypatch.setattr(drawing, "DRAW_BUDGET", 2000)
    c = WSClient(lv.server.port, lv.server.token)
    try:
        c.until(lambda h: h["t"] == "wire")
        m = [0.3, 0, 0, 0, 0, 0.3, 0, 0, 0, 0, 0.3, 0, 0, 0, 0, 1]    # not the preview's view: drawn here
        s.run("resolution = 80; viewobj(sphere(point(0, 0, 0), 1));")
        c.send(json.dumps({"t": "view", "m": m, "vseq": 3}))
        h, svg = c.until(lambda h: h["t"] == "svg" and h["vseq"] == 3 and h["ver"] == s.display_version)
        assert "segments; the illustration shows" in h["note"] and "export draws them all" in h["note"]
        assert svg.count(b"stroke=") < s.draw(view=np.array(m).reshape(4, 4)).count(b"stroke=")
        new = lambda h: h["t"] == "wire" and h["ver"] == s.display_version   # noqa: E731
        wire = next((h for h, _ in c.messages if new(h)), None) or c.until(new)[0]
        assert wire["segments"] > 2000 and wire["sent"] == wire["segments"]   # the drag has them all
    finally:
        c.close()
