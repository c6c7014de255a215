"""The live view's speed, in headless Chromium (Debian's chromium through playwright):

1. statement to updated picture: the Utah teapot (stdlib/teapot.irs, fig01's view) at the
   default display flags, each statement a new teapot (turned a little, so no cache
   helps), from the start of Session.run to the page having drawn the new SVG on its
   canvas (the page notes Date.now() then); also the shell's own part (the run, which
   draws the preview file), the socket's and the page's;
2. dragging a wireframe of about 100 000 segments: the teapot at -I 20 with 80 samples
   per isocurve, dragged for a few seconds by playwright's mouse and then by pointer events
   made in the page at every animation frame; frames per second from the page's
   performance.now() stamps of drawn frames, and the drawing time of one frame.

    python benchmarks/view_speed.py --repeat 10 --seconds 4
"""
from __future__ import annotations

import argparse
import io
import math
import os
import statistics
import sys
import tempfile
import time

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
TEAPOT_VIEW = ("view_mat = trans(vector(-0.2, 0, -1.2)) * rotz(-35) * rotx(-62) "
               "* scale(vector(0.27, 0.27, 0.27)) * trans(vector(0, -0.25, 0));")


def wait(page, expr: str, timeout: float = 120_000) -> None:
    page.wait_for_function(f"() => {{ const V = window.irilikeView; return !!V && ({expr}); }}", timeout=timeout)


def latency(page, s, repeat: int) -> None:
    alone, cpu = [], []
    for k in range(repeat):     # the pipeline alone, for comparison: a new teapot, drawn into memory
        s.run(f"tp = teapot * rotz({k + 0.5});")
        t, c = time.perf_counter(), time.thread_time()
        s.draw(items=[s.get("tp")])
        alone.append(time.perf_counter() - t)
        cpu.append(time.thread_time() - c)      # what it takes on a core of its own
    total, shell, arrive = [], [], []
    for k in range(repeat):
        t0 = time.time()
        s.run(f"view(teapot * rotz({k + 1}), 1);")
        t1 = time.time()
        wait(page, f"V.shownVersion >= {s.display_version}")
        at = page.evaluate("() => [window.irilikeView.svgAt, window.irilikeView.shownAt]")
        total.append(at[1] / 1000.0 - t0)
        arrive.append(at[0] / 1000.0 - t1)
        shell.append(t1 - t0)
        time.sleep(0.3)
    med = statistics.median
    print("statement to updated picture, teapot at the default flags (-t 0.02 / -d):")
    print(f"  total   median {med(total) * 1000:6.0f} ms, best {min(total) * 1000:6.0f} ms, "
          f"worst {max(total) * 1000:6.0f} ms  ({repeat} statements)")
    print(f"  shell   median {med(shell) * 1000:6.0f} ms (the run, drawing the preview file too; "
          f"Session.draw alone: median {med(alone) * 1000:.0f} ms, {med(cpu) * 1000:.0f} ms of CPU)")
    print(f"  socket  median {med(arrive) * 1000:6.0f} ms (from the run's end to the SVG in the page)")
    print(f"  browser median {med([a - b - c for a, b, c in zip(total, shell, arrive)]) * 1000:6.0f} ms "
          "(the SVG decoded and shown)")


def drag(page, s, seconds: float) -> None:
    s.run('viewstate("Illustrt", "-I 20 -f 0 80 -t 0.02"); view(teapot, 1);')
    wait(page, f"V.shownVersion >= {s.display_version} && V.wireVersion >= {s.display_version}")
    segments = page.evaluate("() => window.irilikeView.wireSegments")
    box = page.locator("#stage").bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(cx, cy)
    page.mouse.down()
    start = page.evaluate("() => window.irilikeView.frames")
    t_end = time.monotonic() + seconds
    k = 0
    while time.monotonic() < t_end:
        k += 1
        page.mouse.move(cx + 150 * math.sin(k / 15), cy + 100 * math.cos(k / 23))
    stats = page.evaluate("() => { const V = window.irilikeView; return {frames: V.frames, at: V.frameAt, "
                          "ms: V.frameMs}; }")
    page.mouse.up()
    n = stats["frames"] - start
    at = stats["at"][-n:]
    ms = stats["ms"][-n:]
    fps = (len(at) - 1) / ((at[-1] - at[0]) / 1000.0) if len(at) > 1 else 0.0
    print(f"dragging a {segments:,}-segment wireframe for {seconds:g} s:")
    print(f"  playwright's mouse ({k} moves, {k / seconds:.0f} per second reach the page): {fps:5.1f} frames "
          f"per second drawn; one frame median {statistics.median(ms):5.1f} ms, 90th percentile "
          f"{sorted(ms)[int(0.9 * (len(ms) - 1))]:5.1f} ms")
    # pointer events made in the page at every animation frame: the page's own rate, free of
    # the time each of playwright's mouse moves takes to reach it on a loaded machine
    res = page.evaluate("""async (seconds) => {
      const V = window.irilikeView, st = document.getElementById('stage'), r = st.getBoundingClientRect();
      const cx = r.left + r.width / 2, cy = r.top + r.height / 2;
      const ev = (type, x, y) => st.dispatchEvent(new PointerEvent(type, {clientX: x, clientY: y, button: 0,
        pointerId: 7, bubbles: true}));
      ev('pointerdown', cx, cy);
      const f0 = V.frames, t0 = performance.now();
      let k = 0;
      while (performance.now() - t0 < seconds * 1000) {
        k++;
        ev('pointermove', cx + 150 * Math.sin(k / 15), cy + 100 * Math.cos(k / 23));
        await new Promise(done => requestAnimationFrame(done));
      }
      const t1 = performance.now(), n = V.frames - f0;
      ev('pointerup', cx, cy);
      return {frames: n, seconds: (t1 - t0) / 1000, ms: V.frameMs.slice(-n)};
    }""", seconds)
    ms = res["ms"]
    print(f"  pointer events at every animation frame: {res['frames'] / res['seconds']:5.1f} frames per second "
          f"drawn; one frame median {statistics.median(ms):5.1f} ms, 90th percentile "
          f"{sorted(ms)[int(0.9 * (len(ms) - 1))]:5.1f} ms")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10, help="teapot statements timed")
    ap.add_argument("--seconds", type=float, default=4.0, help="how long the drag lasts")
    args = ap.parse_args(argv)
    from playwright.sync_api import sync_playwright

    from irilike.session import Session
    from irilike.view.live import LiveView

    os.chdir(tempfile.mkdtemp(prefix="irilike-view-speed-"))
    Session.prepare_process()
    s = Session(err=io.StringIO(), out=io.StringIO())
    lv = LiveView(s)
    lv.attach()
    s.run('include("teapot.irs");' + TEAPOT_VIEW + "view(teapot, 1);")
    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} on {os.cpu_count()} cores")
    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(tempfile.mkdtemp(prefix="chromium-"), args=ARGS,
                                                   executable_path="/usr/bin/chromium", headless=True,
                                                   viewport={"width": 1000, "height": 800})
        page = ctx.new_page()
        page.goto(str(lv.url))
        wait(page, f"V.shownVersion >= {s.display_version}")
        latency(page, s, args.repeat)
        drag(page, s, args.seconds)
        ctx.close()
    lv.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
