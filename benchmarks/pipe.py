"""Benchmark: the illustration pipe through a data file against the one-process command.

Times (median of --repeat runs) of
  irilike illustrt -s -I 100 -l 0.002 -t 0.02 FILE | irilike irit2ps -W 0.01 -d -u - > out.ps
  irilike illustrate FILE -o out.ps --illustrt "..." --irit2ps "..."
  irilike irit2ps -z (start-up only: numpy and the subcommand's imports)
and, in this process, the read and the write of the intermediate data file.
Run:  python benchmarks/pipe.py [--data FILE] [--repeat 3] [--cmd "python -m irilike"]
"""
from __future__ import annotations

import argparse
import os
import shlex
import statistics
import subprocess
import tempfile
import time

ILLUSTRT = "-s -I 100 -l 0.002 -t 0.02"
IRIT2PS = "-W 0.01 -d -u"


def _median(cmd: str, repeat: int) -> float:
    """Median wall time of a shell command (its exit status must be 0)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, shell=True, check=True, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    # IRIT's sample data lives in the shared/ folder beside the checkout
    default = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared",
                           "data", "il_wiggl.itd")
    ap.add_argument("--data", default=os.path.normpath(default))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cmd", default="irilike", help="how to start irilike")
    a = ap.parse_args()
    from irilike.io.itd import dumps_itd, read_bytes_itd

    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} (2 cores)")
    data = shlex.quote(a.data)
    with tempfile.TemporaryDirectory() as d:
        mid, out = os.path.join(d, "mid.itd"), os.path.join(d, "out.ps")
        c = a.cmd
        subprocess.run(f"{c} illustrt {ILLUSTRT} {data} > {mid}", shell=True, check=True)
        raw = open(mid, "rb").read()
        best_r = best_w = float("inf")
        objs: list = []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            objs = read_bytes_itd(raw, mid)
            best_r = min(best_r, time.perf_counter() - t0)
            t0 = time.perf_counter()
            "".join(dumps_itd(o) for o in objs)
            best_w = min(best_w, time.perf_counter() - t0)
        nverts = sum(len(getattr(o, "verts", ())) for o in objs)
        print(f"intermediate file {len(raw) / 1e6:.1f} MB, {nverts} vertices: "
              f"read {best_r:.3f} s, write {best_w:.3f} s (best of {a.repeat})")
        start = _median(f"{c} irit2ps -z > /dev/null", a.repeat)
        pipe = _median(f"{c} illustrt {ILLUSTRT} {data} | {c} irit2ps {IRIT2PS} - > {out}",
                       a.repeat)
        one = _median(f"{c} illustrate {data} -o {out} --illustrt {shlex.quote(ILLUSTRT)} "
                      f"--irit2ps {shlex.quote(IRIT2PS)}", a.repeat)
    print(f"start-up (irit2ps -z): {start:.3f} s")
    print(f"pipe illustrt | irit2ps: {pipe:.3f} s   (IRIT's C pipe here: 1.9 s)")
    print(f"illustrate (one process): {one:.3f} s   (target: under 0.95 s)")


if __name__ == "__main__":
    main()
