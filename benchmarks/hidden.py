"""Time hidden-line classification for growing scenes (one line per size).

Scene: spheres scattered in view space, overlapping in the projection (their
projected areas add up to about 1.1 times the scene's square, or 3 times with
--deep), each triangulated from irilike's sphere
primitive at resolution 32; the lines are every triangle edge once (with its
owning triangles), one in three cut in two, so about two input pieces per
triangle.  Run: python benchmarks/hidden.py [max_triangles] [--cull] [--deep]
(--cull drops the back faces of these closed spheres first).
"""
from __future__ import annotations

import sys
import time

import numpy as np

from irilike.geom.primitives import sphere
from irilike.illustrate.hidden import classify_visibility
from irilike.illustrate.occluders import fan_triangles, mesh_edge_owner


def scene(n_tris: int, seed: int = 1, size: float = 1.2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(points, offsets, tris) with about n_tris triangles and 2 n_tris pieces."""
    base = sphere([0.0, 0.0, 0.0], 1.0, 32)
    tri0, _ = fan_triangles(base.verts, base.offsets, base.index)
    k = max(1, round(n_tris / len(tri0)))
    rng = np.random.default_rng(seed)
    centers = rng.uniform(-1.0, 1.0, (k, 3))
    radius = rng.uniform(0.5, 1.5, k) * size / np.sqrt(k)
    tris = (tri0[None] * radius[:, None, None, None] + centers[:, None, None, :]).reshape(-1, 3, 3)
    # unique triangle edges of one sphere, then placed like the triangles
    _, vid = np.unique(tri0.reshape(-1, 3), axis=0, return_inverse=True)
    vid = vid.reshape(-1, 3)
    e = np.sort(np.concatenate([vid[:, [0, 1]], vid[:, [1, 2]], vid[:, [2, 0]]]), axis=1)
    _, first = np.unique(e, axis=0, return_index=True)
    corner = np.concatenate([np.stack([np.arange(len(vid)) * 3 + i, np.arange(len(vid)) * 3 + (i + 1) % 3], 1)
                             for i in range(3)])[first]
    flat0 = tri0.reshape(-1, 3)
    a, b = flat0[corner[:, 0]], flat0[corner[:, 1]]
    cut = np.arange(len(a)) % 3 == 0
    recs_cut = np.stack([a[cut], 0.5 * (a[cut] + b[cut]), b[cut]], axis=1)      # (c, 3, 3)
    recs_whole = np.stack([a[~cut], b[~cut]], axis=1)                            # (w, 2, 3)
    one = np.concatenate([recs_cut.reshape(-1, 3), recs_whole.reshape(-1, 3)])
    pts = (one[None] * radius[:, None, None] + centers[:, None, :]).reshape(-1, 3)
    counts = np.tile(np.concatenate([np.full(int(cut.sum()), 3), np.full(int((~cut).sum()), 2)]), k)
    off = np.concatenate([[0], np.cumsum(counts)])
    return pts, off, tris


def main() -> None:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    cull = "--cull" in sys.argv
    top = int(args[0]) if args else 100_000
    for n in [s for s in (1_000, 4_000, 16_000, 50_000, 100_000, 200_000) if s <= top]:
        pts, off, tris = scene(n, size=2.0 if "--deep" in sys.argv else 1.2)
        owner = mesh_edge_owner(pts, off, tris)
        t0 = time.perf_counter()
        vis = classify_visibility(pts, off, tris, edge_owner=owner,
                                  closed=np.ones(len(tris), bool) if cull else None)
        dt = time.perf_counter() - t0
        n_in = int(np.sum(np.diff(off) - 1))
        print(f"{len(tris):8d} triangles {n_in:8d} input pieces -> {vis.n_pieces:8d} pieces "
              f"({int(vis.hidden.sum())} hidden)  {dt:7.3f} s", flush=True)


if __name__ == "__main__":
    main()
