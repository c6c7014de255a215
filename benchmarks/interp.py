"""Interpreter speed: a 100 000-iteration for loop and a recursive fib(20).

Prints the median of several runs of each (seconds). IRIT's own C interpreter
runs both together in about 0.035 s on the reference machine.
"""
from __future__ import annotations

import statistics
import time

from irilike.library.setup import new_interpreter

LOOP = "s = 0; for (i = 1, 1, 100000, s = s + i * 2);"
FIB = ("fib = function(n): if (n < 2, return = n, return = fib(n - 1) + fib(n - 2));"
       "f = fib(20);")


def bench(src: str, runs: int = 5) -> float:
    interp = new_interpreter(load_init=False)
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        interp.run_text(src, "<bench>", echo=False)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


if __name__ == "__main__":
    a, b = bench(LOOP), bench(FIB)
    print(f"for loop, 100000 iterations: {a:.3f} s")
    print(f"fib(20) recursive:            {b:.3f} s")
    print(f"both:                         {a + b:.3f} s  (IRIT: about 0.035 s; target 0.35 s)")
