"""Surface evaluation speed: one million points, and a 64 x 64 grid against geomdl.

Run:  python benchmarks/nurbs_eval.py
"""
from __future__ import annotations

import os
import re
import time

import numpy as np

from irilike.geom import nurbs as nb
from irilike.model.geom import Surface


def teapot_patches() -> list[Surface]:
    """The 32 teapot patches, read from stdlib/teapot.irs (the one copy of the data)."""
    path = os.path.join(os.path.dirname(__file__), "..", "stdlib", "teapot.irs")
    txt = open(path).read()
    num = r"(-?[\d.]+(?:e-?\d+)?)"
    vals = re.findall(rf"ctlpt\(E3, {num}, {num}, {num}\)", txt)
    arr = np.array(vals, dtype=float).reshape(32, 4, 4, 3)
    return [Surface((4, 4), "E3", a) for a in arr]


def best_of(fn, repeat: int = 5) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    patches = teapot_patches()
    g = np.linspace(0.0, 1.0, 180)
    n_pts = len(patches) * g.size * g.size
    t_loop = best_of(lambda: [nb.surface_grid(s, g, g) for s in patches])
    print(f"{n_pts} points (32 teapot patches x 180 x 180), one grid per patch: {t_loop * 1e3:.1f} ms")

    # the same with one basis matrix shared by all patches (they have equal orders)
    def batched() -> np.ndarray:
        B = nb.basis_matrix(nb.bezier_knots(4), 4, 4, g)
        ctl = np.stack([s.ctlpts for s in patches])              # (32, 4, 4, 3)
        return np.einsum("vj,pjiw,ui->pvuw", B, ctl, B, optimize=True)
    t_batch = best_of(batched)
    ref = np.stack([nb.surface_grid(s, g, g) for s in patches])
    assert np.abs(batched() - ref).max() < 1e-12
    print(f"{n_pts} points, all patches in one einsum: {t_batch * 1e3:.1f} ms")

    rng = np.random.default_rng(0)
    nu = nv = 8
    P = rng.uniform(-1, 1, (nv, nu, 3))
    w = rng.uniform(0.5, 2.0, (nv, nu))
    raw = np.concatenate([w[..., None], P * w[..., None]], axis=2)
    kn = nb.knots_open(nu, 4) / (nu - 3)
    srf = Surface((4, 4), "P3", raw, kn, kn)
    g64 = np.linspace(0.0, 1.0, 64)
    t_ours = best_of(lambda: nb.surface_grid(srf, g64, g64), 20)
    mine = nb.surface_grid(srf, g64, g64)
    try:
        from geomdl import NURBS
    except ImportError:
        print(f"64 x 64 grid of a rational bicubic 8 x 8 surface: {t_ours * 1e3:.3f} ms (geomdl missing)")
        return
    ref = NURBS.Surface()
    ref.degree_u = ref.degree_v = 3
    ref.ctrlpts_size_u, ref.ctrlpts_size_v = nu, nv
    ref.ctrlpts = P.transpose(1, 0, 2).reshape(-1, 3).tolist()
    ref.weights = w.T.reshape(-1).tolist()
    ref.knotvector_u = kn.tolist()
    ref.knotvector_v = kn.tolist()
    params = [(u, v) for v in g64 for u in g64]
    t_geomdl = best_of(lambda: ref.evaluate_list(params), 2)
    theirs = np.array(ref.evaluate_list(params)).reshape(64, 64, 3)
    print(f"64 x 64 grid of a rational bicubic 8 x 8 surface: {t_ours * 1e3:.3f} ms, "
          f"geomdl {t_geomdl * 1e3:.1f} ms ({t_geomdl / t_ours:.0f}x), "
          f"max difference {np.abs(mine - theirs).max():.1e}")


if __name__ == "__main__":
    main()
