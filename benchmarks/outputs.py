"""Output formats benchmark: PDF against EPS on the heavy wiggle, and the pen-plotter
SVG's joining and ordering on 100 000 pieces.

    python benchmarks/outputs.py [--repeat 5] [--data ../shared/data/il_wiggl.itd]

Prints figures (best of --repeat runs, in one process), no pass or fail:
  - the wiggle (illustrt -s -I 100 -l 0.002 -t 0.02, irit2ps -W 0.01 -d) written
    as EPS and as PDF by `irilike illustrate` in fresh processes (wall time), and
    the writers alone in memory;
  - join_segments and order_paths on 100 000 random short segments (nothing
    joins: the ordering's worst case) and on 100 000 pieces of the wiggle
    (which join back into polylines), with the pen-up travel before and after.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "il_wiggl.itd"
IFLAGS = "-s -I 100 -l 0.002 -t 0.02"
PFLAGS = "-W 0.01 -d"


def best(fn, repeat: int) -> float:
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def wiggle_files(data: Path, repeat: int) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        walls: dict[str, list[float]] = {"eps": [], "pdf": []}
        for _ in range(repeat):
            for ext in ("eps", "pdf"):     # interleaved: a busy machine slows both alike
                out = os.path.join(tmp, "w." + ext)
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-m", "irilike", "illustrate", str(data), "-o", out,
                                "--illustrt", IFLAGS, "--irit2ps", PFLAGS], check=True)
                walls[ext].append(time.perf_counter() - t0)
        for ext in ("eps", "pdf"):
            size = os.path.getsize(os.path.join(tmp, "w." + ext))
            print(f"wiggle -> {ext}: irilike illustrate {min(walls[ext]):.3f} s best of {repeat} "
                  f"(median {np.median(walls[ext]):.3f} s), {size / 1e6:.2f} MB")


def wiggle_writers(data: Path, repeat: int):
    from irilike.illustrate.options import parse_illustrt, parse_irit2ps
    from irilike.illustrate.pdf import pdf_bytes
    from irilike.illustrate.pipeline import illustrt_stage
    from irilike.illustrate.postscript import postscript_text
    from irilike.illustrate.style import style_drawing
    from irilike.io.itd import load_itd
    from irilike.model.values import IritList
    io, _ = parse_illustrt(IFLAGS.split())
    po, _ = parse_irit2ps(PFLAGS.split())
    d = illustrt_stage(IritList(load_itd(str(data))), io)
    st = style_drawing(d.ps, d.styles, po)
    te, tp = [], []
    for _ in range(repeat):
        te.append(best(lambda: postscript_text(st).encode("ascii"), 1))
        tp.append(best(lambda: pdf_bytes(st), 1))
    print(f"wiggle writers in memory ({len(st.seg_start)} cued segments): EPS {min(te) * 1e3:.0f} ms, "
          f"PDF {min(tp) * 1e3:.0f} ms (best of {repeat})")
    return st


def plotter_case(name: str, a: np.ndarray, b: np.ndarray, repeat: int) -> None:
    from irilike.illustrate.plotter import QUANTUM_MM, join_segments, order_paths, travel
    qa = np.rint(a / QUANTUM_MM).astype(np.int64)
    qb = np.rint(b / QUANTUM_MM).astype(np.int64)
    res = {}

    def run() -> None:
        c0 = time.process_time()
        t0 = time.perf_counter()
        pts, off, _ = join_segments(qa, qb)
        t1 = time.perf_counter()
        s, e = pts[off[:-1]], pts[off[1:] - 1]
        o, r = order_paths(s, e)
        t2 = time.perf_counter()
        res.update(join=t1 - t0, order=t2 - t1, cpu=time.process_time() - c0, paths=len(off) - 1,
                   s=s, e=e, o=o, r=r)
    times = []
    for _ in range(repeat):
        run()
        times.append((res["join"], res["order"], res["cpu"]))
    j = min(t[0] for t in times)
    o_ = min(t[1] for t in times)
    tot = min(t[0] + t[1] for t in times)
    cpu = min(t[2] for t in times)
    s, e, o, r = res["s"], res["e"], res["o"], res["r"]
    before = float(np.sum(np.hypot(*(a[1:] - b[:-1]).T)))
    sp = np.where(r[:, None], e[o], s[o])
    ep = np.where(r[:, None], s[o], e[o])
    after = travel(sp, ep) * QUANTUM_MM
    print(f"plotter {name}: {len(a)} pieces -> {res['paths']} paths; join {j * 1e3:.0f} ms, "
          f"order {o_ * 1e3:.0f} ms, together {tot * 1e3:.0f} ms wall, {cpu * 1e3:.0f} ms CPU "
          f"(best of {repeat}); "
          f"pen-up travel {before / 1000:.1f} m as given -> {after / 1000:.2f} m")


def load() -> str:
    """The machine's load average (the figures scale with it on a shared machine)."""
    try:
        return "load average %.2f %.2f %.2f" % os.getloadavg()
    except OSError:
        return "load average unknown"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--data", type=Path, default=DATA)
    args = ap.parse_args()
    print(f"{os.cpu_count()} CPUs, {load()}")
    rng = np.random.default_rng(1)
    n = 100_000
    a = rng.uniform(0, 200, (n, 2))
    ang = rng.uniform(0, 2 * np.pi, n)
    b = a + 0.5 * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    plotter_case("random segments in 200 x 200 mm", a, b, args.repeat)
    if args.data.exists():
        st = wiggle_writers(args.data, args.repeat)
        from irilike.illustrate.plotter import pen_segments
        seg = pen_segments(st)
        k = 88.9
        pa, pb = seg.p0[:n] * k, seg.p1[:n] * k
        plotter_case("wiggle pieces (-l 0.002)", pa - pa.min(axis=0), pb - pa.min(axis=0), args.repeat)
        wiggle_files(args.data, args.repeat)
    else:
        print(f"{args.data} not found: the wiggle cases are skipped")
    print(f"done, {load()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
