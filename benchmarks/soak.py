"""Soak test: a long scripted REPL session of random modeling commands.

The commands go through prompt_toolkit's pipe input into the real REPL loop
(irilike.repl.shell.run_repl), one statement at a time, while this script
prints the process's resident memory at a fixed interval.  Flat RSS after the
warm-up means no leak per statement.  Not run in CI:

    python benchmarks/soak.py --minutes 30 --every 10
"""
from __future__ import annotations

import argparse
import os
import random
import resource
import sys
import tempfile
import threading
import time

RESIDENT = os.sysconf("SC_PAGE_SIZE")

# Statement templates: modeling, Booleans, freeforms, errors the REPL must survive,
# files written and read back (in a temp dir), lists and strings.
COMMANDS = [
    "b = box(point({a}, {b}, 0), 1, 1, 1);",
    "s = sphere(point({a}, 0, {b}), 0.{c} + 0.3);",
    "c = cylin(point(0, 0, 0), vector(0, 0, 1), 0.{c} + 0.1, 3);",
    "t = torus(point(0, 0, 0), vector(0, 0, 1), 1, 0.2);",
    "u = box(point(0, 0, 0), 1, 1, 1) + sphere(point(1, 1, 1), 0.6);",
    "d = box(point(0, 0, 0), 2, 2, 2) - cylin(point(1, 1, -1), vector(0, 0, 4), 0.5, 3);",
    "i = sphere(point(0, 0, 0), 1) * box(point(0, 0, 0), 2, 2, 2);",
    "m = rotx({a}0) * roty({b}) * trans(vector({a}, {b}, {c}));",
    "p = point({a}, {b}, {c}) * m;",
    "crv = cbspline(3, list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, {a}, 0), ctlpt(E3, 2, 0, {b}),"
    " ctlpt(E3, 3, 1, 0)), list(kv_open));",
    "srf = sfromcrvs(list(crv, crv * trans(vector(0, 0, 1)), crv * trans(vector(0, 1, 2))), 3,"
    " kv_open);",
    "pl = gpolyline(srf, 0);",
    "pg = gpolygon(srf, 1);",
    "e = ceval(crv, 0.{c});",
    "r = list(b, s, p, m);",
    "snoc(point({a}, {b}, {c}), r);",
    "n = sizeof(r);",
    'str = sprintf("item %d of %s", list({a}, "soak"));',
    'attrib(b, "color", {a});',
    "v = area(b) + volume(b);",
    "w = undefined_thing + 1;",                 # error: undefined variable
    'w = sqrt("no");',                          # error: wrong argument type
    "w = 1 / 0;",                               # error: division by zero
    "w = (1 + ;",                               # syntax error
    'save("soak_obj", list(b, crv));',
    'back = load("soak_obj");',
    'f = function(x): return = x * {a} + 1; y = f({b});',
    "for (k = 1, 1, 20, q = point(k, 0, 0) * rotz(k));",
    "free(q);",
]


class _ErrorCount:
    """A text sink that counts the error reports written to it."""

    def __init__(self) -> None:
        self.n = 0

    def write(self, text: str) -> int:
        self.n += text.count("error:")
        return len(text)

    def flush(self) -> None:
        pass


def rss_mb() -> float:
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * RESIDENT / 2 ** 20


def statement(rnd: random.Random) -> str:
    tpl = rnd.choice(COMMANDS)
    return tpl.format(a=rnd.randint(0, 9), b=rnd.randint(0, 9), c=rnd.randint(1, 9))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=30.0)
    ap.add_argument("--every", type=float, default=10.0, help="seconds between RSS samples")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--trace", action="store_true",
                    help="at the end, print where memory grew after the first sample (tracemalloc)")
    args = ap.parse_args(argv)
    if args.trace:
        import tracemalloc
        tracemalloc.start(4)
    first = None

    from prompt_toolkit.input import create_pipe_input
    from prompt_toolkit.output import DummyOutput

    from irilike.lang.interp import set_recursion_limit
    from irilike.lang.state import State
    from irilike.library.setup import new_interpreter
    from irilike.repl.shell import run_repl
    from irilike.session import Session

    set_recursion_limit()
    os.chdir(tempfile.mkdtemp(prefix="irilike-soak-"))
    sink = open(os.devnull, "w")
    errors = _ErrorCount()
    interp = new_interpreter(State(out=sink, err=errors))
    st = interp.state
    st.set("soak_done", 0.0)
    rnd = random.Random(args.seed)
    deadline = time.monotonic() + args.minutes * 60
    counts = {"sent": 0}
    status: list[int] = []

    with create_pipe_input() as inp:
        def feed() -> None:
            # One statement at a time: wait for the REPL to count it before sending more,
            # so the pipe never holds a backlog that would look like memory growth.
            while time.monotonic() < deadline:
                want = counts["sent"] + 1
                # The counter is its own input, so an error in the statement cannot skip it.
                inp.send_text(statement(rnd) + "\r\r")  # an empty line submits unbalanced input
                inp.send_text(f"soak_done = {want};\r")
                counts["sent"] = want
                while st.get("soak_done", 0.0) < want:
                    time.sleep(0.0005)
            inp.send_text("exit();\r")

        def repl() -> None:
            status.append(run_repl(Session(interp=interp), input=inp, output=DummyOutput(), history=False))

        th = threading.Thread(target=repl, daemon=True)
        th.start()
        fd = threading.Thread(target=feed, daemon=True)
        fd.start()
        t_start = time.monotonic()
        print(f"{'seconds':>8} {'statements':>11} {'RSS MB':>8} {'max RSS MB':>10} {'errors':>7}", flush=True)
        while th.is_alive():
            th.join(args.every)
            peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
            print(f"{time.monotonic() - t_start:8.0f} {counts['sent']:11d} {rss_mb():8.1f} "
                  f"{peak:10.1f} {errors.n:7d}", flush=True)
            if args.trace and first is None:
                first = tracemalloc.take_snapshot()
    if args.trace and first is not None:
        diff = tracemalloc.take_snapshot().compare_to(first, "traceback")
        print("largest growth since the first sample:")
        for d in diff[:6]:
            print(f"  {d.size_diff / 1024:+9.1f} KiB {d.count_diff:+7d} blocks")
            for line in d.traceback.format()[-8:]:
                print("     ", line)
    print(f"REPL exit status {status[0] if status else '?'}; {counts['sent']} statements")
    return 0


if __name__ == "__main__":
    sys.exit(main())
