"""Offset of planar polygons and polylines within their own plane (IRIT's
offset of a polygonal object).

Every edge moves by the distance along its in-plane normal (outward for a
polygon turning counter-clockwise about its Newell normal, so a negative
distance shrinks it); each vertex goes to where its two moved edges meet
(a mitre).  All corners of all records are computed at once.
"""
from __future__ import annotations

import numpy as np

from ..model.geom import POINTS, POLYGONS, PolyObj
from . import polyops


def offset_polys(obj: PolyObj, d: float) -> PolyObj:
    """obj with every polygon (or polyline) offset by d in its plane."""
    if obj.kind == POINTS:
        raise polyops.GeometryError("a point list has no edges to offset")
    if not np.isfinite(d):
        raise polyops.GeometryError("the offset distance is not a finite number")
    rec, pos, nxt = polyops.corner_layout(obj)
    counts = obj.counts()
    starts = obj.offsets[:-1][rec]
    prv = starts + (pos - 1) % np.maximum(counts[rec], 1)
    p = obj.verts[obj.index]
    n = polyops.newell_vectors(obj) if obj.kind == POLYGONS else _polyline_normals(obj, p, rec)
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    if np.any(ln == 0):
        raise polyops.GeometryError("a polygon has no area, so it has no plane to offset in")
    n = (n / ln)[rec]
    e = p[nxt] - p                                   # edge leaving each corner
    m = np.cross(e, n)
    el = np.linalg.norm(m, axis=1, keepdims=True)
    if np.any(el == 0):
        raise polyops.GeometryError("a polygon has a repeated vertex (a zero-length edge)")
    m = m / el
    m_in = m[prv]                                    # normal of the edge arriving at the corner
    if obj.kind != POLYGONS:
        # polyline ends: only one edge there
        first, last = pos == 0, pos == counts[rec] - 1
        m_in = np.where(first[:, None], m, m_in)
        m = np.where(last[:, None], m_in, m)
    denom = 1.0 + np.einsum("ij,ij->i", m_in, m)
    if np.any(denom < 1e-9):
        raise polyops.GeometryError("a polygon turns back on itself (a 180 degree corner)")
    q = p + d * (m_in + m) / denom[:, None]
    out = PolyObj(obj.kind, q, obj.offsets.copy(), np.arange(len(q), dtype=np.int64))
    out.copy_attrs_from(obj)
    return out


def _polyline_normals(obj: PolyObj, p: np.ndarray, rec: np.ndarray) -> np.ndarray:
    """A plane normal per polyline: of the first corner with a turn (else +Z)."""
    nrec = obj.n_records
    out = np.tile(np.array([0.0, 0.0, 1.0]), (nrec, 1))
    # a polyline lies in the plane its turns span; use the summed turn normals
    rec_, pos, nxt = polyops.corner_layout(obj)
    e = p[nxt] - p
    turn = np.cross(e[:-1], e[1:])
    same = rec_[:-1] == rec_[1:]
    s = np.zeros((nrec, 3))
    np.add.at(s, rec_[:-1][same], turn[same])
    ok = np.linalg.norm(s, axis=1) > 0
    out[ok] = s[ok]
    return out
