"""Soak of the live view: the real REPL runs benchmarks/soak.py's random modeling statements
(one in three followed by a display call, so the pages redraw all the time) while two
pages in headless Chromium watch it, one of them dragging without pause; every few
minutes the watching page is closed and a new one opened.  Prints, at each interval,
the statements run and their rate, the process's resident memory (the shell and the
server together), the server's counts (pictures drawn, pages opened in all and connected
now), and what the pages saw: messages lost or out of order (their numbering).  Not run in CI:

    python benchmarks/view_soak.py --minutes 30 --every 300 --reopen 120

To find what holds memory: --probe (at each report, memprobe.py's resident size by kind
of mapping, glibc's heap, Python's allocator and the caches' fill), --objects (object
types grown), and --no-drag, --reopen 0, --no-view to leave activities out.
"""
from __future__ import annotations

import argparse
import io
import os
import random
import sys
import tempfile
import threading
import time
from typing import Any

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from soak import _ErrorCount, rss_mb, statement  # noqa: E402  (the soak's own generator)

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
SHOW = ["view(list(b, s), 1);", "viewobj(c);", "view(list(u, crv), 1);", "viewobj(srf);", "view(d, 1);",
        "viewobj(pl);", "viewclear();", "interact(list(t, i));"]
PAGE_STATE = ("() => { const V = window.irilikeView; return {lost: V.lost, reordered: V.reordered, "
              "pictures: V.pictures, messages: V.messages, frames: V.frames, version: V.svgVersion, "
              "connected: V.connected}; }")


def _feed(inp: Any, st: Any, rnd: Any, deadline: float, counts: dict) -> None:
    """Type random statements (a third followed by a display call) into the shell until the
    deadline, each waited for (its soak_done marker) before the next; then exit()."""
    while time.monotonic() < deadline:
        want = counts["sent"] + 1
        text = statement(rnd) + "\r\r"
        if rnd.random() < 1 / 3:
            text += rnd.choice(SHOW) + "\r"
        inp.send_text(text)
        inp.send_text(f"soak_done = {want};\r")
        counts["sent"] = want
        while st.get("soak_done", 0.0) < want:
            time.sleep(0.0005)
    inp.send_text("exit();\r")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=30.0)
    ap.add_argument("--every", type=float, default=300.0, help="seconds between reports")
    ap.add_argument("--reopen", type=float, default=120.0,
                    help="seconds between closing and reopening a page (0: not)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-drag", action="store_true", help="the first page does not drag (both pages only watch)")
    ap.add_argument("--no-view", action="store_true",
                    help="no server and no pages: the same statements and display calls (the preview file only)")
    ap.add_argument("--probe", action="store_true",
                    help="at each report, where the memory is: mappings, the C heap, Python's allocator, caches")
    ap.add_argument("--objects", action="store_true",
                    help="at each report, the Python object types that grew most since the first")
    ap.add_argument("--trace", action="store_true",
                    help="at the end, print where Python's memory grew after the first interval (tracemalloc)")
    args = ap.parse_args(argv)
    if args.trace:
        import tracemalloc
        tracemalloc.start(6)
    first: list = []

    from playwright.sync_api import sync_playwright
    from prompt_toolkit.input import create_pipe_input
    from prompt_toolkit.output import DummyOutput

    from irilike.lang.state import State
    from irilike.library.setup import new_interpreter
    from irilike.repl.shell import run_repl
    from irilike.session import Session
    from irilike.view.live import LiveView

    Session.prepare_process()
    os.chdir(tempfile.mkdtemp(prefix="irilike-view-soak-"))
    sink = open(os.devnull, "w")
    errors = _ErrorCount()
    interp = new_interpreter(State(out=sink, err=errors))
    st = interp.state
    st.set("soak_done", 0.0)
    session = Session(interp=interp)
    live = LiveView(session, err=io.StringIO())
    if not args.no_view:
        live.attach()
    # the objects the display calls show exist from the start (a statement may fail later)
    session.run("b = box(point(0, 0, 0), 1, 1, 1); s = sphere(point(2, 0, 0), 0.5); c = b; u = b; d = b; "
                "t = b; i = s; crv = cbezier(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 1, 0), ctlpt(E3, 2, 0, 1)));"
                "srf = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0)), list(ctlpt(E3, 0, 1, 0), "
                "ctlpt(E3, 1, 1, 1)))); pl = crv; view(b, 1);")
    url = live.url
    rnd = random.Random(args.seed)
    deadline = time.monotonic() + args.minutes * 60
    counts = {"sent": 0}
    status: list[int] = []

    marks: list = []

    def probe() -> None:
        import memprobe
        if args.probe:
            print(memprobe.line(), flush=True)
        if args.objects:
            now = memprobe.objects()
            if marks:
                print(memprobe.growth(marks[0], now), flush=True)
            else:
                marks.append(now)

    if args.no_view:
        return _without_view(args, session, st, rnd, deadline, errors, probe)

    with create_pipe_input() as inp, sync_playwright() as p:
        def feed() -> None:
            _feed(inp, st, rnd, deadline, counts)

        def repl() -> None:
            st.interactive = True
            status.append(run_repl(session, input=inp, output=DummyOutput(), history=False))

        ctx = p.chromium.launch_persistent_context(tempfile.mkdtemp(prefix="chromium-"), args=ARGS,
                                                   executable_path="/usr/bin/chromium", headless=True,
                                                   viewport={"width": 900, "height": 700})
        dragger, watcher = ctx.new_page(), ctx.new_page()
        for page in (dragger, watcher):
            page.goto(str(url))
        dragger.wait_for_function("() => window.irilikeView && window.irilikeView.wires > 0", timeout=120_000)
        # the dragging page drags by itself, pointer events at every animation frame, a
        # gesture of 2 s then a pause of 0.2 s for the server's drawing of the new view
        if not args.no_drag:
            dragger.evaluate("""() => {
          const st = document.getElementById('stage'), r = st.getBoundingClientRect();
          const cx = r.left + r.width / 2, cy = r.top + r.height / 2;
          const ev = (type, x, y) => st.dispatchEvent(new PointerEvent(type, {clientX: x, clientY: y,
            button: 0, pointerId: 9, bubbles: true}));
          let k = 0;
          const gesture = () => {
            ev('pointerdown', cx, cy);
            const t0 = performance.now();
            const step = () => {
              k++;
              ev('pointermove', cx + 120 * Math.sin(k / 17), cy + 90 * Math.cos(k / 29));
              if (performance.now() - t0 < 2000) requestAnimationFrame(step);
              else { ev('pointerup', cx, cy); setTimeout(gesture, 200); }
            };
            requestAnimationFrame(step);
          };
          gesture();
            }""")
        th = threading.Thread(target=repl, daemon=True)
        th.start()
        threading.Thread(target=feed, daemon=True).start()
        t_start = last_t = time.monotonic()
        last_n, reopened, next_reopen = 0, 0, t_start + args.reopen
        closed = {"lost": 0, "reordered": 0, "pictures": 0}
        print(f"{'minutes':>7} {'statements':>10} {'per s':>6} {'RSS MB':>7} {'errors':>6} {'pictures':>8} "
              f"{'pages':>5} {'open':>4} {'drag frames':>11} {'lost':>4} {'reord':>5} {'reopened':>8}", flush=True)

        def report() -> None:
            nonlocal last_t, last_n
            now = time.monotonic()
            d, w = dragger.evaluate(PAGE_STATE), watcher.evaluate(PAGE_STATE)
            srv = live.server.stats if live.server is not None else {}
            open_now = live.server.open_pages if live.server is not None else 0
            rate = (counts["sent"] - last_n) / (now - last_t) if now - last_t > 1 else 0.0
            last_t, last_n = now, counts["sent"]
            print(f"{(now - t_start) / 60:7.1f} {counts['sent']:10d} {rate:6.1f} {rss_mb():7.1f} {errors.n:6d} "
                  f"{srv.get('pictures', 0):8d} {srv.get('pages', 0):5d} {open_now:4d} {d['frames']:11d} "
                  f"{d['lost'] + w['lost'] + closed['lost']:4d} "
                  f"{d['reordered'] + w['reordered'] + closed['reordered']:5d} {reopened:8d}", flush=True)
            if args.probe or args.objects:
                probe()
            if args.objects:
                conn = getattr(getattr(ctx, "_impl_obj", None), "_connection", None)
                if conn is not None:
                    print(f"  playwright's objects held here: {len(conn._objects)}", flush=True)
            if args.probe:
                if live.server is not None:
                    pics = list(live.server._pictures.values())
                    print(f"  pictures kept: {len(pics)}, {sum(len(v[0]) for v in pics) / 2 ** 20:.1f} MB", flush=True)

        next_report = t_start + args.every
        report()
        while th.is_alive():
            # (playwright's calls run on this thread: it waits in small steps)
            dragger.wait_for_timeout(1000)
            now = time.monotonic()
            if args.reopen > 0 and now >= next_reopen and now < deadline:
                w = watcher.evaluate(PAGE_STATE)
                for key in closed:
                    closed[key] += w[key]
                watcher.close()
                watcher = ctx.new_page()
                watcher.goto(str(url))
                reopened += 1
                next_reopen = now + args.reopen
            if now >= next_report:
                report()
                next_report += args.every
                if args.trace and not first:
                    first.append(tracemalloc.take_snapshot())
        report()
        ctx.close()
    live.stop()
    if first:
        snap = tracemalloc.take_snapshot()
        print(f"Python's memory traced: {tracemalloc.get_traced_memory()[0] / 2 ** 20:.1f} MB; "
              "largest growth since the first interval, by file:")
        for d in snap.compare_to(first[0], "filename")[:8]:
            print(f"  {d.size_diff / 1024:+9.1f} KiB {d.count_diff:+7d} blocks  {d.traceback.format()[0].strip()}")
        print("and by place:")
        for d in snap.compare_to(first[0], "traceback")[:5]:
            print(f"  {d.size_diff / 1024:+9.1f} KiB {d.count_diff:+7d} blocks")
            for line in d.traceback.format()[-6:]:
                print("     ", line)
    print(f"REPL exit status {status[0] if status else '?'}; {counts['sent']} statements; "
          f"{reopened} pages reopened")
    return 0


def _without_view(args: argparse.Namespace, session, st, rnd, deadline, errors, probe) -> int:
    """The same statements and display calls with no server and no page: what the shell's
    own drawing of the preview file costs."""
    from prompt_toolkit.input import create_pipe_input
    from prompt_toolkit.output import DummyOutput

    from irilike.repl.shell import run_repl
    counts = {"sent": 0}
    status: list[int] = []
    with create_pipe_input() as inp:
        def feed() -> None:
            _feed(inp, st, rnd, deadline, counts)

        def repl() -> None:
            st.interactive = True
            status.append(run_repl(session, input=inp, output=DummyOutput(), history=False))

        th = threading.Thread(target=repl, daemon=True)
        th.start()
        threading.Thread(target=feed, daemon=True).start()
        t0 = last_t = time.monotonic()
        last_n = 0
        print(f"{'minutes':>7} {'statements':>10} {'per s':>6} {'RSS MB':>7} {'errors':>6}", flush=True)
        while True:
            now = time.monotonic()
            rate = (counts["sent"] - last_n) / (now - last_t) if now - last_t > 1 else 0.0
            last_t, last_n = now, counts["sent"]
            print(f"{(now - t0) / 60:7.1f} {counts['sent']:10d} {rate:6.1f} {rss_mb():7.1f} {errors.n:6d}", flush=True)
            if args.probe or args.objects:
                probe()
            if not th.is_alive():
                break
            th.join(args.every)
    print(f"REPL exit status {status[0] if status else '?'}; {counts['sent']} statements")
    return 0


if __name__ == "__main__":
    sys.exit(main())
