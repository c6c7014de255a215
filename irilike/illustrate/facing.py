"""Which side of its surface a line on a surface shows to the viewer.

Hidden-line removal needs it near contours: a line just past a rim lies a hair
behind the near sheet, by less than any depth tolerance that keeps a line on
its own steep facets visible, but the facets of that near sheet face the other
way from the line's own. So isocurves are cut where their surface turns away
from the viewer (``split_at_contour``) and each piece is marked front, back or
edge-on (a curve lying along the contour) in the same sense as the occluding
triangles' winding in view xy (``view_facing``), whatever the view (mirroring,
perspective).
"""
from __future__ import annotations

import numpy as np

from .view import to_view


def view_facing(points: np.ndarray, normals: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """Per object-space point with unit normal n: the signed area, in view xy, of a tiny
    tangent frame (t1, t2) with t1 x t2 = n, over the product of its mapped lengths
    (so n . (toward the viewer) for an orthographic view, whatever its scale).
    Positive where a triangle wound around n is seen counter-clockwise (as front
    faces are)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    if len(p) == 0:
        return np.zeros(0)
    # t1: n crossed with the axis it is least aligned with, so never near zero
    axis = np.eye(3)[np.argmin(np.abs(n), axis=1)]
    t1 = np.cross(n, axis)
    t1 /= np.maximum(np.linalg.norm(t1, axis=1), 1e-300)[:, None]
    t2 = np.cross(n, t1)
    h = 1e-6 * max(float(np.abs(p).max()), 1.0)
    a = to_view(matrix, p)
    b = to_view(matrix, p + h * t1) - a
    c = to_view(matrix, p + h * t2) - a
    size = np.linalg.norm(b, axis=1) * np.linalg.norm(c, axis=1)
    return (b[:, 0] * c[:, 1] - b[:, 1] * c[:, 0]) / np.maximum(size, 1e-300)


#: |facing| below this counts as seen exactly edge-on (a curve lying along the contour)
EDGE_ON = 1e-5


def split_at_contour(points: np.ndarray, offsets: np.ndarray, facing: np.ndarray,
                     edge: float = EDGE_ON) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cut CSR polylines where ``facing`` (per point) changes side: inside a segment at
    the chord point where its linear interpolation is zero, and at a vertex where a
    run seen edge-on (|facing| <= edge at both ends) begins or ends.  A cut point
    ends one piece and starts the next.  Any number of columns pass through (xyz,
    parameters, ...).  Returns (points, offsets, side (K,) int8: +1 facing the
    viewer, -1 facing away, 0 edge-on)."""
    f = np.asarray(facing, dtype=np.float64).reshape(-1)
    p = np.asarray(points, dtype=np.float64)
    p = p.reshape(len(f), -1) if p.ndim != 2 else p     # any columns: xyz, uv, ...
    off = np.asarray(offsets, dtype=np.int64)
    n = len(f)
    if n == 0:
        return p, np.zeros(1, np.int64), np.zeros(0, np.int8)
    c = np.where(f > edge, 1, np.where(f < -edge, -1, 0)).astype(np.int8)
    first = off[:-1][np.diff(off) > 0]           # empty records give no piece
    # segment i joins point i to i + 1 when both are in one record
    inner = np.ones(n - 1, dtype=bool)
    ends = off[1:-1] - 1
    inner[ends[(ends >= 0) & (ends < n - 1)]] = False
    crs = inner & (c[:-1].astype(np.int16) * c[1:] < 0)
    # the side of the segment leaving / reaching each point (the near half when crossed)
    plain = np.sign(c[:-1].astype(np.int16) + c[1:]).astype(np.int8)
    leave = np.where(crs, c[:-1], plain)
    reach = np.where(crs, c[1:], plain)
    brk = np.zeros(n, dtype=bool)
    brk[1:-1] = inner[:-1] & inner[1:] & (reach[:-1] != leave[1:])
    cross = np.flatnonzero(crs)
    extra = brk.astype(np.int64)
    extra[cross] += 2
    pos = np.arange(n) + np.cumsum(extra) - extra
    out = np.empty((n + int(extra.sum()), p.shape[1]))
    out[pos] = p
    out[pos[brk] + 1] = p[brk]
    t = f[cross] / (f[cross] - f[cross + 1])
    q = p[cross] + t[:, None] * (p[cross + 1] - p[cross])
    qpos = pos[cross] + brk[cross]
    out[qpos + 1] = q
    out[qpos + 2] = q
    # a record's first side: its first segment's, or the point's own for a lone point
    single = np.diff(off)[np.diff(off) > 0] == 1
    first_side = np.where(single, c[first], leave[np.minimum(first, n - 2)] if n > 1 else c[first])
    vb = np.flatnonzero(brk)
    starts = np.concatenate([pos[first], pos[vb] + 1, qpos + 2])
    side = np.concatenate([first_side, leave[vb], c[cross + 1]]).astype(np.int8)
    o = np.argsort(starts, kind="stable")
    return out, np.append(starts[o], len(out)).astype(np.int64), side[o]
