"""Benchmark: write and read a one-million-vertex polygonal IRIT data file.

Prints the time of save and load and the vertices per second, for a file with
IRIT-like 6-digit coordinates and, with --full, full-precision coordinates.
Run:  python benchmarks/itd_load.py [--vertices N] [--normals] [--full]
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

from irilike.io.itd import load_itd, save_itd
from irilike.model.geom import PolyObj


def make_poly(n_vertices: int, normals: bool, full: bool, seed: int = 0) -> PolyObj:
    """Triangles with random corners; rounded to 6 decimals unless ``full``."""
    rng = np.random.default_rng(seed)
    nt = n_vertices // 3
    v = rng.standard_normal((nt * 3, 3))
    if not full:
        v = np.round(v, 6)
    kw = {}
    if normals:
        nrm = rng.standard_normal((nt * 3, 3))
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        kw["normals"] = nrm if full else np.round(nrm, 6)
    return PolyObj("polygons", v, np.arange(0, 3 * nt + 1, 3), np.arange(3 * nt), **kw)


def _best(f, repeat: int) -> tuple[float, float, object]:
    """Best wall and CPU time of ``repeat`` calls (the machine may be shared)."""
    best_w = best_c = float("inf")
    out = None
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = f()
        best_w = min(best_w, time.perf_counter() - w0)
        best_c = min(best_c, time.process_time() - c0)
    return best_w, best_c, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vertices", type=int, default=1_000_000)
    ap.add_argument("--normals", action="store_true", help="write a normal per vertex")
    ap.add_argument("--full", action="store_true", help="full-precision coordinates")
    ap.add_argument("--repeat", type=int, default=3, help="report the best of this many runs")
    a = ap.parse_args()
    p = make_poly(a.vertices, a.normals, a.full)
    n = len(p.verts)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "big.itd")
        sw, sc, _ = _best(lambda: save_itd(path, p), a.repeat)
        size = os.path.getsize(path)
        lw, lc, objs = _best(lambda: load_itd(path), a.repeat)
    q = objs[0]
    assert np.array_equal(q.verts.view(np.int64), p.verts.view(np.int64)), \
        "round trip changed the vertices"
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores)")
    print(f"{n} vertices, {p.n_records} polygons, normals={a.normals}, "
          f"full precision={a.full}, file {size / 1e6:.1f} MB, best of {a.repeat}")
    print(f"save: {sw:.2f} s wall, {sc:.2f} s cpu  ({n / sw / 1e6:.2f} M vertices/s)")
    print(f"load: {lw:.2f} s wall, {lc:.2f} s cpu  ({n / lw / 1e6:.2f} M vertices/s)")


if __name__ == "__main__":
    main()
