"""The live view in a real browser: Debian's chromium, headless, driven by playwright
(the system browser, a fresh profile; playwright downloads nothing).  One browser for the
module; the shell is the real `irilike -i` on a pipe, or a session in this process where a
test reads the session's state itself."""
from __future__ import annotations

import http.server
import io
import os
import queue
import re
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from irilike.session import Session
from irilike.view.live import LiveView
from support import need_tool
from view_helpers import BOX, png_pixels

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
URL = re.compile(r"view: live view at (http://127\.0\.0\.1:(\d+)/\?token=([\w-]+))")
WAIT = 30_000   # ms: the machine is shared and may be loaded


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    chromium = need_tool("chromium", "chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright (the test extra) is not installed")
    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")), executable_path=chromium, args=ARGS,
            headless=True, viewport={"width": 800, "height": 600}, accept_downloads=True)
        try:
            yield ctx
        finally:
            ctx.close()


@pytest.fixture
def live(tmp_path, monkeypatch):
    """A session in this process with its live view running."""
    monkeypatch.chdir(tmp_path)
    s = Session(load_init=False, err=io.StringIO(), out=io.StringIO())
    lv = LiveView(s)
    lv.attach()
    s.run(BOX + "view(b, 1);")
    yield s, lv
    lv.stop()


def js(page, expr: str, timeout: int = WAIT) -> None:
    """Wait until ``expr`` (about window.irilikeView, as V) holds in the page.  Polled from here:
    the page's CSP forbids the eval that some playwright versions' wait_for_function uses."""
    fn = f"() => {{ const V = window.irilikeView; return !!V && !!({expr}); }}"
    end = time.monotonic() + timeout / 1000
    while not page.evaluate(fn):
        if time.monotonic() > end:
            raise TimeoutError(f"the page never had {expr}")
        time.sleep(0.02)


def V(page) -> dict:
    return page.evaluate("() => { const V = window.irilikeView; return {version: V.version, "
                         "svgVersion: V.svgVersion, svg: V.svgText, view: V.view, sview: V.sview, vseq: V.vseq, "
                         "frames: V.frames, lost: V.lost, reordered: V.reordered, seq: V.seq, "
                         "pictures: V.pictures, wires: V.wires, toggles: V.toggles, flags: V.flags}; }")


def open_page(browser, url: str, version: int):
    page = browser.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.errors = errors
    page.goto(url)
    js(page, f"V.svgVersion >= {version} && V.wires > 0")
    return page


class Shell:
    """The real `irilike -i` on a pipe, its output read by threads."""

    def __init__(self, cwd) -> None:
        self.proc = subprocess.Popen([sys.executable, "-m", "irilike", "--no-init", "-i"], cwd=cwd, text=True,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.out: queue.Queue[str] = queue.Queue()
        self.err: queue.Queue[str] = queue.Queue()
        for stream, q in ((self.proc.stdout, self.out), (self.proc.stderr, self.err)):
            threading.Thread(target=lambda s=stream, q=q: [q.put(ln) for ln in s], daemon=True).start()

    def send(self, text: str) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write(text + "\n")
        self.proc.stdin.flush()

    def line(self, q: queue.Queue, pattern: str, timeout: float = 30) -> str:
        end = time.monotonic() + timeout
        while True:
            ln = q.get(timeout=max(0.01, end - time.monotonic()))
            if re.search(pattern, ln):
                return ln

    def close(self) -> int:
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        try:
            return self.proc.wait(timeout=30)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()


def test_a_shell_session_seen_in_the_page_follows_turns_and_hands_back_its_view(browser, tmp_path):
    shell = Shell(tmp_path)
    try:
        shell.send(BOX + "\nview(b, 1);")
        m = URL.search(shell.line(shell.err, "live view at"))
        assert m
        page = open_page(browser, m.group(1), 1)
        # ten statements, each changing the display list: the page follows every one
        seen = {V(page)["svg"]}
        for i in range(1, 11):
            shell.send(f"viewobj(b * trans(vector({i % 4} * 0.3, {i // 4} * 0.3, 0)) * scale(vector(0.5, 0.5, 0.5)));")
            js(page, f"V.svgVersion >= {1 + i}")
            seen.add(V(page)["svg"])
        assert len(seen) == 11 and V(page)["version"] == 11
        # a drag turns the wireframe in the page, then the illustration comes for the new view
        before = V(page)
        stage = page.locator("#stage").bounding_box()
        x, y = stage["x"] + stage["width"] / 2, stage["y"] + stage["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        for k in range(1, 16):
            page.mouse.move(x + 8 * k, y + 3 * k)
            if k == 8:
                assert page.evaluate("() => getComputedStyle(document.getElementById('wire')).display") == "block"
        page.mouse.up()
        js(page, f"V.vseq > {before['vseq']} && V.pictures > {before['pictures']} && !V.dragging")
        after = V(page)
        assert after["frames"] > before["frames"] and not np.allclose(after["view"], before["view"])
        assert after["svg"] != before["svg"]
        # the button hands the view back: view_mat in the shell is what the page shows
        page.click("#setview")
        js(page, "V.viewset >= 1")
        shell.send("view_mat;")
        text = shell.line(shell.out, r"^matrix\[")
        got = np.array([float(v) for v in text[text.index("[") + 1:text.index("]")].replace(";", " ").split()])
        assert np.allclose(got, after["view"], atol=2e-5)       # (printed to 6 digits)
        assert (after["lost"], after["reordered"]) == (0, 0) and not page.errors
        page.close()
    finally:
        assert shell.close() == 0


def test_interact_in_the_shell_takes_the_dragged_view(browser, live):
    s, lv = live
    page = open_page(browser, lv.url, s.display_version)
    page.focus("#stage")
    page.keyboard.press("ArrowRight")                 # keys turn too (5 degrees)
    js(page, "V.vseq >= 1 && V.pictures >= 2")
    shown = np.array(V(page)["view"]).reshape(4, 4)
    s.state.interactive = True                        # as in the REPL
    s.run("interact(b);")
    assert np.allclose(s.get("view_mat").m, shown)
    page.close()


def test_a_reloaded_page_and_a_second_tab_get_the_current_picture(browser, live):
    s, lv = live
    a = open_page(browser, lv.url, s.display_version)
    b = open_page(browser, lv.url, s.display_version)
    s.run("viewobj(b * trans(vector(1, 0, 0)));")
    for page in (a, b):
        js(page, f"V.svgVersion >= {s.display_version}")
    assert V(a)["svg"] == V(b)["svg"]
    a.reload()
    js(a, f"V.svgVersion >= {s.display_version} && V.wires > 0")
    assert V(a)["svg"] == V(b)["svg"] and V(a)["seq"] >= 3
    a.close()
    b.close()


def test_a_page_whose_socket_drops_reconnects_with_its_own_view(browser, live):
    s, lv = live
    page = open_page(browser, lv.url, s.display_version)
    page.focus("#stage")
    page.keyboard.press("PageUp")                     # turned away from the session's view
    js(page, "V.vseq >= 1 && V.pictures >= 2")
    turned = V(page)["view"]
    pages = lv.server.stats["pages"]
    page.evaluate("() => window.irilikeView.drop()")
    js(page, "!V.connected")
    js(page, "V.connected")
    assert lv.server.stats["pages"] == pages + 1
    s.run("viewobj(b * trans(vector(0, 1, 0)));")
    js(page, f"V.svgVersion >= {s.display_version}")
    assert np.allclose(V(page)["view"], turned) and V(page)["lost"] == 0
    page.close()


def test_the_toggles_and_standard_views(browser, live):
    s, lv = live
    page = open_page(browser, lv.url, s.display_version)
    first = V(page)
    page.select_option("#o-hiddenlines", "remove")
    js(page, "V.toggles.hiddenlines === 'remove' && V.flags[0].includes('-H')")
    js(page, f"V.svgVersion > {first['svgVersion']}")
    assert s.display_flags()[0] == "-t 0.02 -H" and V(page)["svg"] != first["svg"]
    page.uncheck("#o-halo")
    js(page, "V.toggles.halo === 'off'")
    page.select_option("#o-depthcue", "gray")
    js(page, "V.toggles.depthcue === 'gray'")
    page.check("#o-silhouettes")
    js(page, "V.toggles.silhouettes === 'on'")
    assert s.display_flags() == ("-H -t 0 -S", "-D")
    # IRIT's standard views: the top view looks down z (view_mat's rotation is the identity)
    page.click("#v-top")
    js(page, "Math.abs(V.view[0] - V.view[5]) < 1e-9 && Math.abs(V.view[1]) < 1e-9 && Math.abs(V.view[2]) < 1e-9")
    rot = np.array(V(page)["view"]).reshape(4, 4)[:3, :3]
    assert np.allclose(rot / rot[0, 0], np.eye(3))
    page.click("#v-front")                            # front: world z is up on the page
    js(page, "Math.abs(V.view[9]) > 0.1")
    rot = np.array(V(page)["view"]).reshape(4, 4)[:3, :3]
    assert np.allclose(rot[2] / np.linalg.norm(rot[2]), [0, 1, 0], atol=1e-6)
    size = abs(np.linalg.det(np.array(V(page)["view"]).reshape(4, 4)[:3, :3]))
    stage = page.locator("#stage").bounding_box()
    page.mouse.move(stage["x"] + 100, stage["y"] + 100)
    page.mouse.wheel(0, -200)                          # the wheel zooms in
    js(page, "(m => Math.abs(m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8])"
             f" + m[2] * (m[4] * m[9] - m[5] * m[8])))(V.view) > {size * 1.2} && !V.dragging")
    zoomed = np.array(V(page)["view"])
    js(page, f"V.pictures > {V(page)['pictures'] - 1} && V.svgVersion >= {s.display_version}")
    assert abs(np.linalg.det(zoomed.reshape(4, 4)[:3, :3])) > size * 1.2
    page.click("#v-reset")
    js(page, "V.view.every((v, i) => Math.abs(v - V.sview[i]) < 1e-9)")
    page.close()


def test_export_downloads_the_drawing_of_the_view_shown(browser, live, tmp_path):
    s, lv = live
    page = open_page(browser, lv.url, s.display_version)
    for fmt, magic in (("eps", b"%!PS-Adobe-3.0 EPSF-3.0"), ("pdf", b"%PDF-"), ("svg", b"<?xml")):
        with page.expect_download(timeout=WAIT) as dl:
            page.click(f"#x-{fmt}")
        path = tmp_path / f"got.{fmt}"
        dl.value.save_as(path)
        assert dl.value.suggested_filename == f"irilike-view.{fmt}" and path.read_bytes().startswith(magic)
    view = np.array(V(page)["view"]).reshape(4, 4)
    assert (tmp_path / "got.eps").read_bytes() == s.draw("eps", view=view)
    page.close()


def test_a_screenshot_has_ink_where_the_model_is(browser, live):
    s, lv = live
    page = open_page(browser, lv.url, s.display_version)
    js(page, f"V.shownVersion >= {s.display_version} && V.painter === 'canvas'")
    stage = page.locator("#stage").bounding_box()
    shot = png_pixels(page.screenshot(clip=stage))
    dark = shot.min(axis=2) < 128
    # where the page's view puts the box: its corners through the view, the [-1, 1] square centred
    view = np.array(V(page)["view"]).reshape(4, 4)
    corners = np.array([[x, y, z, 1.0] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]) @ view
    h, w = dark.shape
    half = min(w, h) / 2
    px, py = w / 2 + corners[:, 0] * half, h / 2 - corners[:, 1] * half
    x0, x1, y0, y1 = int(px.min()), int(px.max()), int(py.min()), int(py.max())
    inside = dark[max(y0 - 3, 0):y1 + 4, max(x0 - 3, 0):x1 + 4]
    assert inside.sum() > 200                                  # lines drawn where the box is
    assert dark.sum() - inside.sum() < 0.02 * dark.sum()       # and hardly anywhere else
    page.close()


class _OtherSite(http.server.BaseHTTPRequestHandler):
    """A page of another origin that tries to reach the view (its address in the path)."""

    def do_GET(self) -> None:
        target = self.path.lstrip("/?")
        body = (f"<script>const t = '{target}';"
                "const ws = new WebSocket(t.replace('http', 'ws').replace('/?', '/ws?'));"
                "ws.onopen = () => document.title = 'opened'; ws.onerror = () => document.title = 'refused';"
                "</script>").encode()
        self.send_response(200)
        self.send_header("Content-Type", "text/html")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args: object) -> None:
        pass


def test_requests_without_the_token_or_from_another_origin_are_refused(browser, live):
    s, lv = live
    page = browser.new_page()
    r = page.goto(lv.url.split("?")[0])
    assert r is not None and r.status == 403 and "refused" in page.content()
    r = page.goto(lv.url.replace(lv.server.token, "guess"))
    assert r is not None and r.status == 403
    other = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _OtherSite)
    threading.Thread(target=other.serve_forever, daemon=True).start()
    try:
        refused = lv.server.stats["refused"]
        page.goto(f"http://127.0.0.1:{other.server_address[1]}/?{lv.url}")
        end = time.monotonic() + WAIT / 1000
        while page.title() == "" and time.monotonic() < end:
            time.sleep(0.02)
        assert page.title() == "refused" and lv.server.stats["refused"] > refused
    finally:
        other.shutdown()
        other.server_close()
    page.close()
    assert os.path.exists("preview.svg") and s.run("viewobj(b);").ok
