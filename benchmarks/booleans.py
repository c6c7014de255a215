"""Benchmark: a "molecule" of 20 spheres (atoms) and 30 cylinders (bonds)
united in one batch Boolean at resolution 32.

Prints where the time goes: our conversion (triangulating, welding, edge
checks, reading the result back into a PolyObj) against manifold3d's own time
(building its manifolds and computing the union).

    python benchmarks/booleans.py [--resolution 32] [--repeat 3]
"""
from __future__ import annotations

import argparse
import time

import numpy as np


def molecule(resolution: int, seed: int = 7) -> list:
    from irilike.geom import primitives as prim

    rng = np.random.default_rng(seed)
    atoms = []
    while len(atoms) < 20:  # atoms on a loose random walk, never too close
        p = (atoms[-1] if atoms else np.zeros(3)) + rng.normal(size=3) * 1.1
        if all(np.linalg.norm(p - q) > 0.9 for q in atoms):
            atoms.append(p)
    atoms = np.array(atoms)
    d = np.linalg.norm(atoms[:, None] - atoms[None], axis=2)
    iu = np.triu_indices(len(atoms), 1)
    bonds = np.argsort(d[iu])[:30]  # the 30 shortest atom pairs
    solids = [prim.sphere(p, 0.45, resolution) for p in atoms]
    for k in bonds:
        i, j = iu[0][k], iu[1][k]
        solids.append(prim.cylin(atoms[i], atoms[j] - atoms[i], 0.15, 3, resolution))
    return solids


def main() -> None:
    import manifold3d as m3d

    from irilike.geom import booleans as boo
    from irilike.geom import polyops

    ap = argparse.ArgumentParser()
    ap.add_argument("--resolution", type=int, default=32)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    solids = molecule(args.resolution)
    ntri = sum(len(polyops.triangle_corners(s)[0]) for s in solids)
    print(f"molecule: {len(solids)} solids, {ntri} input triangles, resolution {args.resolution}")
    best = None
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        prep = boo._mesh_arrays_many(solids, [f"operand {i + 1}" for i in range(len(solids))])
        t1 = time.perf_counter()
        mans = [m3d.Manifold(m3d.Mesh64(vert_properties=np.ascontiguousarray(v),
                                        tri_verts=np.ascontiguousarray(f, dtype=np.uint64)))
                for v, f, _ in prep]
        t2 = time.perf_counter()
        m3d.Manifold.batch_boolean(mans, m3d.OpType.Add).to_mesh64()
        t3 = time.perf_counter()
        timing = boo.Timing()
        result = boo.union_all(solids, timing=timing)
        t4 = time.perf_counter()
        row = dict(ours_prepare=t1 - t0, manifold_build=t2 - t1, manifold_union=t3 - t2,
                   ours_readback=timing.convert_out, total=t4 - t3)
        if best is None or row["total"] < best["total"]:
            best = row
    ours = best["ours_prepare"] + best["ours_readback"]
    theirs = best["manifold_build"] + best["manifold_union"]
    print(f"result: {result.n_records} triangles, volume {polyops.volume(result):.6f}, "
          f"closed: {polyops.edge_stats(polyops.weld(result)) == (0, 0)}")
    print(f"union_all total        {best['total']:.3f} s")
    print(f"  manifold3d build     {best['manifold_build']:.3f} s")
    print(f"  manifold3d union     {best['manifold_union']:.3f} s")
    print(f"  ours: prepare        {best['ours_prepare']:.3f} s  (triangulate, weld, edge checks)")
    print(f"  ours: read back      {best['ours_readback']:.3f} s  (PolyObj, planes, sources, internal edges)")
    print(f"our conversion overhead: {ours:.3f} s = {100 * ours / theirs:.0f}% of manifold3d's own {theirs:.3f} s")


if __name__ == "__main__":
    main()
