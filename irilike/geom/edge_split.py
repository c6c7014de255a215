"""Splitting triangles until no edge is longer than a bound (IRIT's MAXEDGELEN)."""
from __future__ import annotations

import numpy as np

from ..model.geom import POLYGONS, PolyObj

#: triangles a split may make at most (memory stays bounded for a tiny bound)
MAX_TRIANGLES = 4_000_000


class TooManyTriangles(ValueError):
    """The split would make more than MAX_TRIANGLES triangles."""


def split_long_edges(p: PolyObj, max_len: float) -> PolyObj:
    """Triangles of ``p`` halved across their longest edge, at its midpoint, until every
    edge is at most ``max_len`` long.  Each triangle is split on its own (a neighbour
    that needs no split keeps its edge whole); neighbours that split the same edge share
    the new vertex.  New edges are internal, corner normals are interpolated, children
    keep their parent's plane.  ``p`` must hold triangles only."""
    assert p.kind == POLYGONS and p.is_triangles()
    verts = p.verts
    tri = p.index.reshape(-1, 3)
    m = len(tri)
    normals = None if p.normals is None else p.normals.reshape(m, 3, 3)
    internal = (np.zeros((m, 3), bool) if p.internal is None else p.internal.reshape(m, 3))
    parent = np.arange(m)
    limit = max_len * max_len
    # about (longest edge / max_len)^2 triangles come of each: refuse a hopeless bound at
    # once instead of after filling memory (the loop's own check is the exact one)
    t = verts[tri]
    e0 = np.roll(t, -1, axis=1) - t
    longest2 = np.einsum("mkj,mkj->mk", e0, e0).max(axis=1, initial=0.0)
    if float(np.sum(longest2)) / limit > 16 * MAX_TRIANGLES:
        raise TooManyTriangles(f"more than {MAX_TRIANGLES} triangles")
    while len(tri):
        a = verts[tri]
        e = np.roll(a, -1, axis=1) - a               # edge k: corner k to corner k + 1
        l2 = np.einsum("mkj,mkj->mk", e, e)
        k = np.argmax(l2, axis=1)
        long = l2[np.arange(len(tri)), k] > limit
        if not long.any():
            break
        n_long = int(long.sum())
        if len(tri) + n_long > MAX_TRIANGLES:
            raise TooManyTriangles(f"more than {MAX_TRIANGLES} triangles")
        rot = (k[long, None] + np.arange(3)) % 3      # the longest edge first: a -> b
        s = np.take_along_axis(tri[long], rot, axis=1)
        f = np.take_along_axis(internal[long], rot, axis=1)
        nv = len(verts)
        lo, hi = np.minimum(s[:, 0], s[:, 1]), np.maximum(s[:, 0], s[:, 1])
        keys, inv = np.unique(lo * nv + hi, return_inverse=True)
        mids = 0.5 * (verts[keys // nv] + verts[keys % nv])
        mi = nv + inv.reshape(-1)
        verts = np.concatenate([verts, mids])
        va, vb, vc = s[:, 0], s[:, 1], s[:, 2]
        tri = np.concatenate([tri[~long], np.stack([va, mi, vc], 1), np.stack([mi, vb, vc], 1)])
        yes = np.ones(n_long, bool)
        internal = np.concatenate([internal[~long], np.stack([f[:, 0], yes, f[:, 2]], 1),
                                   np.stack([f[:, 0], f[:, 1], yes], 1)])
        if normals is not None:
            ns = np.take_along_axis(normals[long], rot[:, :, None], axis=1)
            nm = ns[:, 0] + ns[:, 1]
            ln = np.linalg.norm(nm, axis=1, keepdims=True)
            nm = np.divide(nm, ln, out=ns[:, 0].copy(), where=ln > 0)
            normals = np.concatenate([normals[~long], np.stack([ns[:, 0], nm, ns[:, 2]], 1),
                                      np.stack([nm, ns[:, 1], ns[:, 2]], 1)])
        pl = parent[long]
        parent = np.concatenate([parent[~long], pl, pl])
    n = len(tri)
    out = PolyObj(POLYGONS, verts, np.arange(0, 3 * n + 1, 3), tri.reshape(-1),
                  planes=None if p.planes is None else p.planes[parent],
                  normals=None if normals is None else normals.reshape(-1, 3),
                  internal=internal.reshape(-1) if internal.any() else None)
    out.copy_attrs_from(p)
    return out
