"""Shared builders for the hidden-line and silhouette tests (not a test module)."""
from __future__ import annotations

import numpy as np

# IRIT's default view matrix (row vectors: p' = p @ M)
IRIT_VIEW = np.array([(-0.707107, -0.408248, 0.577350, 0.0),
                      (0.707107, -0.408248, 0.577350, 0.0),
                      (0.0, 0.816496, 0.577350, 0.0),
                      (0.0, 0.0, 0.0, 1.0)])


def cube_mesh() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The unit cube: vertices (8, 3), outward counter-clockwise quads (6, 4), edges (12, 2)."""
    v = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=np.float64)
    quads = np.array([[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4],
                      [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]])
    e = np.sort(np.stack([quads, np.roll(quads, -1, axis=1)], axis=-1).reshape(-1, 2), axis=1)
    edges = np.unique(e, axis=0)
    return v, quads, edges


def quads_to_tris(quads: np.ndarray) -> np.ndarray:
    return np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])


def brute_hidden(p: np.ndarray, tris: np.ndarray, tol: float) -> np.ndarray:
    """Reference: a point is hidden when a triangle covers it in xy and lies nearer
    (larger z) by more than tol there: a ray cast toward +z, all pairs, chunked."""
    out = np.zeros(len(p), dtype=bool)
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    ok = np.abs(det) > 1e-14
    a, b, c, det = a[ok], b[ok], c[ok], det[ok]
    for s in range(0, len(p), 256):
        q = p[s:s + 256, None, :]
        w1 = ((q[..., 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (q[..., 1] - a[:, 1]) * (c[:, 0] - a[:, 0])) / det
        w2 = ((b[:, 0] - a[:, 0]) * (q[..., 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (q[..., 0] - a[:, 0])) / det
        w0 = 1 - w1 - w2
        inside = (w0 >= 0) & (w1 >= 0) & (w2 >= 0)
        z = w0 * a[:, 2] + w1 * b[:, 2] + w2 * c[:, 2]
        out[s:s + 256] = np.any(inside & (z > q[..., 2] + tol), axis=1)
    return out


def piece_lengths(points: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    c = np.concatenate([[0.0], np.cumsum(seg)])
    return c[offsets[1:] - 1] - c[offsets[:-1]]


def convex_hull_2d(xy: np.ndarray) -> np.ndarray:
    """Corners of the convex hull of 2D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(map(tuple, np.asarray(xy, float)))

    def half(seq: list) -> list:
        out: list = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])
