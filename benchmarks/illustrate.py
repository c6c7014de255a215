"""Illustration pipeline benchmark: a torus surface with growing isocurve counts.

For n = 8, 16, ..., 256 isocurves per direction (128 samples each) it runs the
whole pipeline (illustrt -s -l 0.01 -t 0.02 -a, irit2ps -W 0.02 -d) to an EPS
file, each size in a fresh process, and prints per-stage times, segment and
crossing counts and peak memory, so the cost curve is visible.

    python benchmarks/illustrate.py [--max 256] [--out DIR]
    python benchmarks/illustrate.py --cases    # teapot and il_wiggl.itd, one process and pipe
    python benchmarks/illustrate.py --finder   # the crossing finder alone
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time


def torus_surface():
    from irilike.geom.freeform import circle, surfrev
    from irilike.model.transform import rot_axis, transform, translate
    prof = circle([0.0, 0.0, 0.0], 0.22)
    prof = transform(prof, rot_axis(0, 90.0) @ translate([0.55, 0.0, 0.0]))
    return surfrev(prof)


def one(n: int, out_dir: str) -> dict:
    from irilike.illustrate.options import parse_illustrt, parse_irit2ps
    from irilike.illustrate.pipeline import render
    srf = torus_surface()
    io, _ = parse_illustrt(f"-s -l 0.01 -t 0.02 -a -I {n} -f 0 128".split())
    po, _ = parse_irit2ps("-W 0.02 -d".split())
    path = os.path.join(out_dir, f"torus_{n}.ps")
    t0 = time.perf_counter()
    rep = render(srf, path, io, po)
    wall = time.perf_counter() - t0
    return {"n": n, "wall": wall, "stages": rep.times, "counts": rep.counts,
            "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "ps_mb": os.path.getsize(path) / 1e6}


def finder() -> int:
    """The grid crossing finder on uniform random segments (the issue's reference sizes)."""
    import numpy as np

    from irilike.illustrate.intersect import find_crossings
    rng = np.random.default_rng(0)
    for n, length in ((200_000, 0.005), (1_000_000, 0.00224)):
        a = rng.random((n, 2))
        ang = rng.random(n) * 2 * np.pi
        b = a + length * np.stack([np.cos(ang), np.sin(ang)], axis=1)
        best = None
        for _ in range(3):
            t0 = time.perf_counter()
            i, _, _, _ = find_crossings(a, b)
            dt = time.perf_counter() - t0
            best = dt if best is None else min(best, dt)
        print(f"finder: {n} segments of length {length}: {len(i)} crossings in {best:.2f} s (best of 3)")
    return 0


TEAPOT_VIEW = "rotx(-65) * rotz(-25) * scale(vector(0.25, 0.25, 0.25))"


def _median_wall(cmd: list[str] | str, runs: int, env: dict | None = None) -> float:
    """Median wall time of a command (a list, or a shell pipe as a string)."""
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, shell=isinstance(cmd, str), check=True, env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return sorted(times)[len(times) // 2]


def cases(out_dir: str, runs: int = 3) -> int:
    """The issue's two reference runs (IRIT itself: il_wiggl pipe 1.9 s, teapot 1.2 s):
    wall time of a fresh `irilike` process, one-process and through the two-process pipe."""
    exe = [sys.executable, "-m", "irilike"]
    data = os.environ.get("IRIT_DATA", os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                     "..", "..", "shared", "data"))
    wig = os.path.join(data, "il_wiggl.itd")
    ps = os.path.join(out_dir, "bench.ps")
    mid = os.path.join(out_dir, "bench.itd")
    # the teapot written as a data file once, so both runs read the same input
    tp_itd = os.path.join(out_dir, "teapot.itd")
    subprocess.run(exe + ["-e", f'include("teapot.irs"); view_mat = {TEAPOT_VIEW}; '
                          f'save("{tp_itd}", list(view_mat, teapot));'], check=True)
    for name, src, iflags, pflags in (
            ("il_wiggl", wig, "-s -I 100 -l 0.002 -t 0.02", "-W 0.01 -d -u"),
            ("teapot", tp_itd, "-s -I 60 -l 0.003 -t 0.02", "-W 0.01 -d -u")):
        one = _median_wall(exe + ["illustrate", src, "-o", ps, "--illustrt", iflags,
                                  "--irit2ps", pflags], runs)
        size = os.path.getsize(ps) / 1e6
        q = " ".join(exe)
        pipe = _median_wall(f"{q} illustrt {iflags} {src} | {q} irit2ps {pflags} - > {ps}", runs)
        subprocess.run(exe + ["illustrt"] + iflags.split() + ["-o", mid, src], check=True)
        print(f"{name:9s} one process {one:6.2f} s   pipe {pipe:6.2f} s   "
              f"EPS {size:5.1f} MB   data file {os.path.getsize(mid) / 1e6:5.1f} MB  (median of {runs})")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=256)
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--finder", action="store_true",
                    help="time only the crossing finder on random segments")
    ap.add_argument("--cases", action="store_true",
                    help="time the teapot and il_wiggl.itd runs (one process and pipe)")
    ap.add_argument("--out", default=None, help="directory for the EPS files (default: a temp dir)")
    a = ap.parse_args()
    out_dir = a.out or tempfile.mkdtemp(prefix="illus-bench-")
    os.makedirs(out_dir, exist_ok=True)
    if a.finder:
        return finder()
    if a.cases:
        return cases(out_dir)
    if a.one:
        print(json.dumps(one(a.one, out_dir)))
        return 0
    print(f"{'n':>5} {'segments':>9} {'crossings':>10} {'valid':>9} {'pieces':>9} "
          f"{'scene':>7} {'halo':>7} {'split':>7} {'sort':>7} {'style':>7} {'write':>7} "
          f"{'total s':>8} {'peak MB':>8} {'EPS MB':>7}")
    n = 8
    while n <= a.max:
        r = subprocess.run([sys.executable, __file__, "--one", str(n), "--out", out_dir],
                           capture_output=True, text=True, check=True)
        d = json.loads(r.stdout.strip().splitlines()[-1])
        st = dict(d["stages"])
        c = d["counts"]
        print(f"{n:5d} {c['segments']:9d} {c['crossings']:10d} {c['valid']:9d} {c['pieces']:9d} "
              + " ".join(f"{st.get(k, 0.0):7.2f}" for k in ("scene", "halo", "split", "sort",
                                                            "style", "write"))
              + f" {d['wall']:8.2f} {d['peak_mb']:8.0f} {d['ps_mb']:7.1f}")
        n *= 2
    print(f"EPS files in {out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
