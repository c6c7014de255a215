"""The opaque faces of a scene for the hidden-line stage, in view space.

Polygon objects occlude by their polygons (fans), surfaces by their facets:
tessellated finer where they bend and along the view's contours, each facet
with how far it strays from its surface, its leaf, and its parameter cell, so
the stage can tell a line's own sheet (facets next to it in the surface's
parameters) from another sheet of the same surface folded in front of it.
Curves, polylines and points occlude nothing.  Also the mesh helpers the
stage uses: ``fan_triangles`` and ``mesh_edge_owner``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..geom.polyops import position_ids

#: occluding surfaces are tessellated finer where they bend, to stray at most about this
#: share of the scene's size from the true surface
_FLATNESS = 1.3e-4
#: grid cells of occluding surfaces that hold a contour are tessellated this much finer
_CONTOUR_REFINE = 4


def fan_triangles(verts: np.ndarray, offsets: np.ndarray, index: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Triangles of CSR polygons by fans from each polygon's first corner.

    Returns (tris (T, 3, 3), polygon index per triangle).  Right for convex
    polygons (what primitives, tessellation and most Boolean results give).
    """
    corners, poly = fan_corners(offsets)
    idx = np.asarray(index, dtype=np.int64)
    return np.asarray(verts, dtype=np.float64)[idx[corners]], poly


def fan_corners(offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The corners (T, 3) of the fan triangles of CSR polygons, as positions in the
    corner arrays (index, normals), and the polygon of each triangle (T,)."""
    off = np.asarray(offsets, dtype=np.int64)
    counts = np.diff(off)
    ntri = np.maximum(counts - 2, 0)
    poly = np.repeat(np.arange(len(counts)), ntri)
    k = np.arange(len(poly)) - np.repeat(np.cumsum(ntri) - ntri, ntri)
    base = off[:-1][poly]
    return np.stack([base, base + k + 1, base + k + 2], axis=1), poly


def mesh_edge_owner(points: np.ndarray, offsets: np.ndarray, tris: np.ndarray) -> np.ndarray:
    """``edge_owner`` for ``classify_visibility`` found by matching coordinates: for
    every input segment, up to two triangles having both its end points as
    corners (bit-identical coordinates, as when lines and triangles come from
    the same transformed vertices).  (S, 2) int64, -1 for none."""
    pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    off = np.asarray(offsets, dtype=np.int64)
    tri = np.ascontiguousarray(tris, dtype=np.float64).reshape(-1, 3, 3)
    counts = np.diff(off)
    nseg = np.maximum(counts - 1, 0)
    rec = np.repeat(np.arange(len(counts)), nseg)
    local = np.arange(len(rec)) - np.repeat(np.cumsum(nseg) - nseg, nseg)
    st = off[:-1][rec] + local
    S, T = len(st), len(tri)
    out = np.full((S, 2), -1, dtype=np.int64)
    if S == 0 or T == 0:
        return out
    vid = position_ids(np.concatenate([pts, tri.reshape(-1, 3)]))
    sv = np.sort(np.stack([vid[st], vid[st + 1]], axis=1), axis=1)
    tv = vid[len(pts):].reshape(T, 3)
    te = np.sort(np.stack([tv[:, [0, 1]], tv[:, [1, 2]], tv[:, [2, 0]]], axis=1), axis=2)  # (T,3,2)
    te = te.reshape(-1, 2)
    tid = np.repeat(np.arange(T), 3)
    nv = int(vid.max()) + 1
    tkey = te[:, 0] * nv + te[:, 1]
    o = np.argsort(tkey, kind="stable")
    tkey, tid = tkey[o], tid[o]
    skey = sv[:, 0] * nv + sv[:, 1]
    lo = np.searchsorted(tkey, skey, side="left")
    hi = np.searchsorted(tkey, skey, side="right")
    has1 = hi > lo
    out[has1, 0] = tid[lo[has1]]
    has2 = hi > lo + 1
    out[has2, 1] = tid[lo[has2] + 1]
    return out


def _closed_mesh(verts: np.ndarray, offsets: np.ndarray, index: np.ndarray) -> bool:
    """Every edge (by vertex position) used by exactly two polygons."""
    counts = np.diff(offsets)
    if len(counts) == 0 or np.any(counts < 3):
        return False
    # ids by a lexsort and edges as int64 keys: np.unique over rows is several times slower
    wid = position_ids(np.asarray(verts, dtype=np.float64) + 0.0)
    nxt = np.arange(len(index)) + 1
    nxt[offsets[1:] - 1] = offsets[:-1]
    a, b = wid[index], wid[index[nxt]]
    key = np.sort(np.minimum(a, b) * (int(wid.max()) + 1) + np.maximum(a, b))
    brk = np.flatnonzero(np.diff(key)) + 1
    cnt = np.diff(np.concatenate([[0], brk, [len(key)]]))
    return bool(np.all(cnt == 2))


def _extent(leaf: object) -> np.ndarray | None:
    """(2, 3) bounding box of a leaf's control net or vertices, None for no geometry."""
    from ..model.geom import PolyObj, Surface, TrimSurface
    if isinstance(leaf, TrimSurface):
        leaf = leaf.surface
    if isinstance(leaf, Surface):
        from ..geom.nurbs import euclidean_ctlpts, pad3
        p = pad3(euclidean_ctlpts(leaf.ptype, leaf.ctlpts)).reshape(-1, 3)
    elif isinstance(leaf, PolyObj):
        p = np.asarray(leaf.verts, dtype=np.float64).reshape(-1, 3)
    else:
        return None
    p = p[np.all(np.isfinite(p), axis=1)]
    return np.stack([p.min(axis=0), p.max(axis=0)]) if len(p) else None


def leaf_params(leaf: object, resolution: int, matrix: np.ndarray | None = None,
                flatness: float | None = None
                ) -> tuple[np.ndarray, bool, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``leaf_triangles`` with each triangle's parameter cell (T, 4: u0, u1, v0, v1; NaN
    for polygons), pole marks (T, 2) and the periods of closed directions (T, 2)."""
    from ..model.geom import POLYGONS, PolyObj, Surface, TrimSurface
    if isinstance(leaf, (Surface, TrimSurface)):
        from ..geom.tessellate import surface_facets
        from ..geom.trim import trimmed_facets
        facing = None
        if matrix is not None:
            from .facing import view_facing
            facing = lambda p, n: view_facing(p, n, matrix)  # noqa: E731
        args = (max(int(resolution), 4), flatness if flatness and flatness > 0 else None,
                facing, _CONTOUR_REFINE)
        if isinstance(leaf, Surface):
            tris, mids, closed, fp = surface_facets(leaf, *args, params=True)
        else:
            tris, mids, closed, fp = trimmed_facets(leaf, *args)
        return (tris, closed, mids, fp.boxes, fp.free,
                np.broadcast_to(np.asarray(fp.period, dtype=np.float64), (len(tris), 2)))
    if isinstance(leaf, PolyObj) and leaf.kind == POLYGONS and leaf.n_records:
        tris, _ = fan_triangles(leaf.verts, leaf.offsets, leaf.index)
        closed, mids = _closed_mesh(leaf.verts, leaf.offsets, leaf.index), tris.mean(axis=1)
        if leaf.normals is not None:
            mids = _smooth_middles(leaf, tris, mids)
    else:
        tris, closed, mids = np.zeros((0, 3, 3)), False, np.zeros((0, 3))
    n = len(tris)
    return tris, closed, mids, np.full((n, 4), np.nan), np.zeros((n, 2), bool), np.zeros((n, 2))


def _smooth_middles(leaf: Any, tris: np.ndarray, mids: np.ndarray) -> np.ndarray:
    """Where the smooth surface a faceted solid's corner normals describe passes over
    each fan triangle's centre: off the facet along its normal by the largest sagitta
    of its edges (an edge of length l whose end normals part by angle a bulges about
    l a / 8).  The outline drawn from those normals (``smooth_silhouette``) runs over
    the facets near the polygonal outline, behind their neighbours by about that
    much: the hidden-line rules need to know the facets stand for a curved surface."""
    cn = np.asarray(leaf.normals, dtype=np.float64)[fan_corners(leaf.offsets)[0]]   # (T, 3, 3)
    cn = cn / np.maximum(np.linalg.norm(cn, axis=2, keepdims=True), 1e-300)
    nxt = np.roll(np.arange(3), -1)
    ang = np.arccos(np.clip(np.einsum("tij,tij->ti", cn, cn[:, nxt]), -1.0, 1.0))
    ln = np.linalg.norm(tris[:, nxt] - tris, axis=2)
    bulge = np.nan_to_num(np.max(ln * ang, axis=1) / 8.0)
    fn = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    fn /= np.maximum(np.linalg.norm(fn, axis=1, keepdims=True), 1e-300)
    return mids + bulge[:, None] * fn


def leaf_triangles(leaf: object, resolution: int, matrix: np.ndarray | None = None,
                   flatness: float | None = None) -> tuple[np.ndarray, bool, np.ndarray]:
    """Opaque triangles of one scene leaf in its own space: polygon objects by fans,
    surfaces tessellated at ``resolution`` (finer where they bend, to stray about
    ``flatness`` at most, and, given the view ``matrix``, along their contours);
    curves, polylines and points occlude nothing.  Returns (tris (T, 3, 3), whether
    they form a closed solid, the true surface point at each triangle's centre
    (T, 3): a polygon's own centroid)."""
    tris, closed, mids = leaf_params(leaf, resolution, matrix, flatness)[:3]
    return tris, closed, mids


@dataclass(frozen=True, slots=True)
class Occluders:
    """The opaque triangles of a scene in view space (see ``scene_occluders``)."""

    tris: np.ndarray       # (T, 3, 3)
    closed: np.ndarray     # (T,) bool: part of a closed solid
    leaf: np.ndarray       # (T,) position of the triangle's leaf in walk order
    deviation: np.ndarray  # (T,) distance of the true surface from the facet at its centre
    uv: np.ndarray | None = None      # (T, 4) parameter cell of a surface's facet (NaN: polygons)
    free: np.ndarray | None = None    # (T, 2) the cell meets a pole: any u (0) / v (1)
    period: np.ndarray | None = None  # (T, 2) period of a closed u / v, 0 when open


def facet_deviation(tris: np.ndarray, mids: np.ndarray) -> np.ndarray:
    """Distance of the points ``mids`` from the planes of ``tris`` (0 for degenerate ones)."""
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    ln = np.linalg.norm(n, axis=1)
    d = np.abs(np.einsum("ij,ij->i", mids - tris[:, 0], n)) / np.where(ln > 0, ln, 1.0)
    return np.where(ln > 0, d, 0.0)


def scene_occluders(value: object, matrix: np.ndarray, resolution: int = 20) -> Occluders:
    """The opaque triangles of a scene tree in view space, with per triangle whether it
    belongs to a closed solid (for ``classify_visibility(closed=...)``), the position
    of its leaf in ``walk`` order (for ``tri_obj``) and how far the true surface
    strays from it (``tri_dev``).  Objects with ``IllustrtNoProcess`` do not occlude.
    A mirroring view turns the closed marks off (their back faces would look like
    front faces)."""
    from ..model.values import walk
    from .view import mirrors, to_view
    m = np.asarray(matrix, dtype=np.float64)
    keep_closed = not mirrors(m)
    tris, closed, leaves, dev, uvs, frees, periods = [], [], [], [], [], [], []
    items = [(k, leaf) for k, (leaf, attrs) in enumerate(walk(value))
             if "illustrtnoprocess" not in attrs]
    # surfaces are tessellated to stray a share of the whole scene's size at most: the
    # errors that matter are those seen in the drawing
    boxes = [b for b in (_extent(leaf) for _, leaf in items) if b is not None]
    size = float(np.linalg.norm(np.ptp(np.concatenate(boxes), axis=0))) if boxes else 0.0
    for k, leaf in items:
        t, c, mids, uv, fr, per = leaf_params(leaf, resolution, m, _FLATNESS * size)
        if len(t):
            tv = to_view(m, t.reshape(-1, 3)).reshape(-1, 3, 3)
            tris.append(tv)
            closed.append(np.full(len(t), c and keep_closed))
            leaves.append(np.full(len(t), k, dtype=np.int64))
            dev.append(facet_deviation(tv, to_view(m, mids)))
            uvs.append(uv)
            frees.append(fr)
            periods.append(per)
    if not tris:
        return Occluders(np.zeros((0, 3, 3)), np.zeros(0, dtype=bool), np.zeros(0, dtype=np.int64),
                         np.zeros(0), np.zeros((0, 4)), np.zeros((0, 2), bool), np.zeros((0, 2)))
    return Occluders(np.concatenate(tris), np.concatenate(closed), np.concatenate(leaves),
                     np.concatenate(dev), np.concatenate(uvs), np.concatenate(frees),
                     np.concatenate(periods))
