"""Time hidden lines on free-form surfaces: the Utah teapot's 32 patches with growing
isocurve counts, through the whole illustrt stage (one line per size).

Per size it prints the occluding triangles (tessellated finer where the patches
bend and along the view's contours), the input segments, the pieces made and
the scene / halo / hidden stage times (best of --repeat runs).

    python benchmarks/hidden_surfaces.py [--max 40] [--repeat 3] [-S]
"""
from __future__ import annotations

import argparse
import io

from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.pipeline import Report, illustrt_stage
from irilike.lang.state import State
from irilike.library.setup import new_interpreter
from irilike.model.transform import rot_axis
from irilike.model.values import IritList, Matrix


def teapot() -> IritList:
    interp = new_interpreter(State(out=io.StringIO()))
    interp.run_text('include("teapot.irs");', "<bench>")
    view = Matrix(rot_axis(2, -35.0) @ rot_axis(0, -62.0))
    view.name = "VIEW_MAT"
    return IritList([view, interp.state.get("teapot")])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("-S", dest="sil", action="store_true", help="silhouettes too")
    a = ap.parse_args()
    scene = teapot()
    print(f"{'-I':>4} {'occluders':>10} {'segments':>9} {'pieces':>8} {'hidden':>7} "
          f"{'scene s':>8} {'halo s':>7} {'hidden s':>9}")
    for n in [k for k in (4, 10, 20, 40, 80) if k <= a.max]:
        best: dict[str, float] = {}
        for _ in range(a.repeat):
            rep = Report()
            illustrt_stage(scene, IllustrtOptions(isolines=(n, n, n), trim=0.02, hidden="thin",
                                                  silhouettes=a.sil), report=rep)
            for k, v in rep.times:
                best[k] = min(best.get(k, 1e9), v)
        c = rep.counts
        print(f"{n:4d} {c.get('occluders', 0):10d} {c.get('segments', 0):9d} {c.get('pieces', 0):8d} "
              f"{c.get('hidden', 0):7d} {best.get('scene', 0):8.3f} {best.get('halo', 0):7.3f} "
              f"{best.get('hidden', 0):9.3f}", flush=True)


if __name__ == "__main__":
    main()
