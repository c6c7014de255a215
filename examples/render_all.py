"""Run every examples/fig*.irs and render the PostScript they write to PNG.

Usage: python examples/render_all.py [--out DIR] [--width PX] [fig01 ...]

Each script writes its .ps files into the directory named by the environment
variable IRILIKE_OUT (default: the examples directory).  Every .ps file found
there afterwards is rendered by Ghostscript to a PNG about --width pixels wide
(for the gallery in examples/README.md).
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def bounding_box(ps: Path) -> tuple[float, float, float, float] | None:
    m = re.search(rb"%%BoundingBox:\s*(-?\d+)\s+(-?\d+)\s+(-?\d+)\s+(-?\d+)", ps.read_bytes()[:4000])
    return tuple(float(v) for v in m.groups()) if m else None


def render_png(ps: Path, png: Path, width: int = 600) -> None:
    """Rasterize an EPS file with Ghostscript, cropped to its bounding box."""
    gs = shutil.which("gs")
    if gs is None:
        raise SystemExit("Ghostscript (gs) is needed to render PNGs")
    bb = bounding_box(ps)
    res = 72.0
    if bb is not None and bb[2] > bb[0]:
        res = max(10.0, 72.0 * width / (bb[2] - bb[0]))
    cmd = [gs, "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-dEPSCrop", "-sDEVICE=png16m",
           "-dTextAlphaBits=4", "-dGraphicsAlphaBits=4", f"-r{res:.2f}",
           f"-sOutputFile={png}", str(ps)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=120)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(HERE), help="directory for the .ps and .png files")
    ap.add_argument("--width", type=int, default=600)
    ap.add_argument("only", nargs="*", help="figure prefixes to run (e.g. fig01)")
    args = ap.parse_args(argv)
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    scripts = sorted(HERE.glob("fig*.irs")) + sorted(HERE.glob("beyond*.irs"))
    if args.only:
        scripts = [s for s in scripts if any(s.name.startswith(p) for p in args.only)]
    env = dict(os.environ, IRILIKE_OUT=str(out))
    failed = 0
    for s in scripts:
        t = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "irilike", str(s)], cwd=out, env=env,
                           capture_output=True, text=True)
        dt = time.perf_counter() - t
        status = "ok" if r.returncode == 0 else "FAILED"
        print(f"{s.name:<28} {status} {dt:6.2f} s")
        if r.returncode:
            failed += 1
            sys.stderr.write(r.stderr)
    for ps in sorted(out.glob("fig*.ps")) + sorted(out.glob("beyond*.ps")):
        render_png(ps, ps.with_suffix(".png"), args.width)
        print(f"rendered {ps.with_suffix('.png').name}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
