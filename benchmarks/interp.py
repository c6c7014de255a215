"""Interpreter speed: a 100 000-iteration for loop and a recursive fib(20).

Prints the median of several runs of each, wall and CPU seconds (on a shared machine
the CPU time moves less). IRIT's own C interpreter runs both together in about
0.04 s of CPU here (vs_irit.py's interp row).  IRILIKE_CODEGEN=0 times the closures
alone (loops and function bodies not compiled to Python: lang/codegen.py).
"""
from __future__ import annotations

import statistics
import time

from irilike.library.setup import new_interpreter

LOOP = "s = 0; for (i = 1, 1, 100000, s = s + i * 2);"
FIB = ("fib = function(n): if (n < 2, return = n, return = fib(n - 1) + fib(n - 2));"
       "f = fib(20);")


def bench(src: str, runs: int = 7) -> tuple[float, float]:
    """(wall, CPU) medians of ``runs`` runs of ``src``, each parsed and compiled anew."""
    interp = new_interpreter(load_init=False)
    walls, cpus = [], []
    for _ in range(runs):
        t, c = time.perf_counter(), time.process_time()
        interp.run_text(src, "<bench>", echo=False)
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    return statistics.median(walls), statistics.median(cpus)


if __name__ == "__main__":
    (aw, ac), (bw, bc) = bench(LOOP), bench(FIB)
    print("wall / CPU seconds, medians of 7")
    print(f"for loop, 100000 iterations: {aw:.3f} / {ac:.3f}")
    print(f"fib(20) recursive:            {bw:.3f} / {bc:.3f}")
    print(f"both:                         {aw + bw:.3f} / {ac + bc:.3f}  (IRIT: about 0.04 s of CPU)")
