"""The convex hull of points in the plane (quickhull: numpy over the points, a loop
over the hull's edges only)."""
from __future__ import annotations

import numpy as np


def _cross(o: np.ndarray, a: np.ndarray, p: np.ndarray) -> np.ndarray:
    """z of (a - o) x (p - o) for each row of p: > 0 when p is left of o -> a."""
    return (a[0] - o[0]) * (p[:, 1] - o[1]) - (a[1] - o[1]) * (p[:, 0] - o[0])


def convex_hull_2d(pts: np.ndarray) -> np.ndarray:
    """Indices of the hull's vertices of (N, 2) points, counter-clockwise, starting at
    the lowest-leftmost point; collinear points on an edge are left out. One or two
    indices when all points coincide or are on one line."""
    p = np.asarray(pts, dtype=np.float64)
    if len(p) == 0:
        return np.zeros(0, dtype=np.int64)
    order = np.lexsort((p[:, 1], p[:, 0]))
    lo, hi = int(order[0]), int(order[-1])
    if np.array_equal(p[lo], p[hi]):
        return np.array([lo])
    scale = float(np.max(np.abs(p))) or 1.0
    eps = 1e-14 * scale * scale
    idx = np.arange(len(p))

    def chain(a: int, b: int, cand: np.ndarray) -> list[int]:
        """The hull's vertices strictly right of a -> b, in order from a to b."""
        out: list[int] = []
        # depth first: (a, b, candidates) splits at the farthest point f into (a, f),
        # then f itself (an entry without candidates), then (f, b)
        stack: list[tuple[int, int, np.ndarray | None]] = [(a, b, cand)]
        while stack:
            i, j, c = stack.pop()
            if c is None:
                out.append(j)
                continue
            d = -_cross(p[i], p[j], p[c])
            c = c[d > eps]
            if len(c) == 0:
                continue
            f = int(c[np.argmax(d[d > eps])])
            stack.extend([(f, j, c), (i, f, None), (i, f, c)])
        return out

    # lower chain (right of lo -> hi going left to right is below), upper chain back
    lower = chain(lo, hi, idx)
    upper = chain(hi, lo, idx)
    return np.array([lo, *lower, hi, *upper], dtype=np.int64)
