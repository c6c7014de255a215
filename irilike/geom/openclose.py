"""Closing an open polygon set, so that a Boolean can use it as a solid.

IRIT accepts Boolean operands that are open (an uncapped cylinder, a single
polygon, a swept tube, a surface patch) as long as the curves where the two
operands cross are closed: each face of one operand is inside or outside the
other by the side of the other's faces it meets.  manifold3d needs closed
solids, so an open operand is closed here with extra faces ("caps"), the
Boolean is done on the closed solids, and the caps' faces are left out of the
result.  That gives IRIT's answer whenever the caps do not cross the other
operand's surface; the Boolean checks that and tries the next closure.

Two ways to close, tried in this order by :func:`closures`:

* every boundary loop gets its own cap: one polygon when the loop is planar,
  a fan of triangles around its centroid when it is not (the two ends of a
  tube, the holes a cut left); then the same with fans only (a fan is a disk
  whatever its loop, where a planar polygon's triangulation may not be);
* a sheet whose faces all face one way (every line along its mean normal
  crosses it once) becomes a prism: its boundary swept far behind it and a
  reversed copy of the sheet there (a lone polygon is the half-space behind
  it, as in IRIT);
* the boundary loops swept to one far plane, each capped there by its
  shadow: behind the sheet's mean normal, then along each axis (an arch
  whose feet stand outside the other operand).
"""
from __future__ import annotations

import numpy as np

from ..model.geom import POLYGONS, PolyObj
from . import polyops
from .chains import _double_min, _rank


def boundary_edges(w: PolyObj) -> tuple[np.ndarray, np.ndarray]:
    """The directed edges (a, b) of a welded polygon set used by one polygon only."""
    _, _, nxt = polyops.corner_layout(w)
    a, b = w.index, w.index[nxt]
    ok = a != b
    a, b = a[ok], b[ok]
    nv = len(w.verts)
    key, twin = a * nv + b, b * nv + a
    srt = np.sort(key)
    pos = np.minimum(np.searchsorted(srt, twin), len(srt) - 1)
    lone = srt[pos] != twin
    return a[lone], b[lone]


def boundary_loops(a: np.ndarray, b: np.ndarray) -> list[np.ndarray] | None:
    """The directed boundary edges a[i] -> b[i] as closed loops of vertex ids, or None
    when some vertex has more edges in than out (the boundary is not a set of loops).

    Where several loops meet at a vertex, its incoming and outgoing edges are
    paired in order; any pairing gives loops that together close the set.
    """
    e = len(a)
    if e == 0:
        return []
    nv = int(max(a.max(), b.max())) + 1
    if not np.array_equal(np.bincount(a, minlength=nv), np.bincount(b, minlength=nv)):
        return None
    ins = np.argsort(b, kind="stable")    # edges grouped by the vertex they end at
    outs = np.argsort(a, kind="stable")   # edges grouped by the vertex they start at
    nxt = np.empty(e, dtype=np.int64)
    nxt[ins] = outs                       # equal counts per vertex: the groups line up
    _, mn = _double_min(nxt)
    prv = np.empty(e, dtype=np.int64)
    prv[nxt] = np.arange(e)
    prv[mn == np.arange(e)] = -1          # open every loop at its smallest edge
    head, dist = _rank(prv)
    order = np.lexsort((dist, head))
    hs = head[order]
    starts = np.flatnonzero(np.r_[True, hs[1:] != hs[:-1]])
    loops = np.split(a[order], starts[1:])
    return [part for loop in loops for part in _simple_loops(loop)]


def _simple_loops(loop: np.ndarray) -> list[np.ndarray]:
    """A loop that passes a vertex twice (two holes touching at a corner) as simple loops."""
    if len(np.unique(loop)) == len(loop):
        return [loop]
    out: list[np.ndarray] = []
    stack: list[int] = []
    seen: dict[int, int] = {}
    for v in loop.tolist():  # the rare pinched loop: a few dozen vertices
        if v in seen:
            k = seen[v]
            out.append(np.array(stack[k:], dtype=np.int64))
            for u in stack[k + 1:]:
                del seen[u]
            del stack[k + 1:]
        else:
            seen[v] = len(stack)
            stack.append(v)
    if stack:
        out.append(np.array(stack, dtype=np.int64))
    return [x for x in out if len(x) >= 3]


def _loop_caps(w: PolyObj, loops: list[np.ndarray], fans: bool = False, rel_tol: float = 1e-6
               ) -> PolyObj | None:
    """w with every loop capped (a polygon if planar, else -- or always, with ``fans`` -- a
    fan of triangles around its centroid: a disk whatever the loop's shape)."""
    size = float(np.linalg.norm(np.ptp(w.verts, axis=0))) or 1.0
    verts = [w.verts]
    recs: list[np.ndarray] = []
    nv = len(w.verts)
    for vid in loops:  # one pass per hole (a handful)
        if len(vid) < 3:
            return None
        p = w.verts[vid]
        c = p.mean(axis=0)
        sv = np.linalg.svd(p - c, compute_uv=False)
        if not fans and sv[-1] <= rel_tol * size * np.sqrt(len(vid)):
            recs.append(vid[::-1])  # walked against the surface's edges: consistent orientation
        else:
            k = len(vid)
            fan = np.stack([np.roll(vid, -1), vid, np.full(k, nv)], axis=1)
            recs.extend(fan)
            verts.append(c[None, :])
            nv += 1
    counts = np.array([len(r) for r in recs])
    caps = PolyObj(POLYGONS, np.concatenate(verts), np.concatenate([[0], np.cumsum(counts)]),
                   np.concatenate(recs))
    base = PolyObj(POLYGONS, caps.verts, w.offsets, w.index, planes=w.planes, source=w.source,
                   normals=w.normals, internal=w.internal)
    return polyops.merge([base, caps], keep_source=True, track=False)


def _prism(w: PolyObj, a: np.ndarray, b: np.ndarray, depth: float) -> PolyObj | None:
    """w (a sheet facing one way) closed by sweeping its boundary a -> b behind it."""
    nrm = polyops.newell_vectors(w)
    ln = np.linalg.norm(nrm, axis=1)
    total = nrm.sum(axis=0)
    lt = float(np.linalg.norm(total))
    if lt <= 1e-12 * float(ln.sum()):
        return None
    axis = total / lt
    real = ln > 1e-12 * float(ln.max())
    if not np.all(nrm[real] @ axis > 1e-9 * ln[real]):
        return None  # some face turns away: a line along the axis would cross it twice
    nv = len(w.verts)
    verts = np.concatenate([w.verts, w.verts - depth * axis])
    back = PolyObj(POLYGONS, verts, w.offsets, w.index + nv)
    back = polyops.reverse_records(back)
    walls = PolyObj(POLYGONS, verts, np.arange(0, 4 * len(a) + 1, 4),
                    np.stack([b, a, a + nv, b + nv], axis=1).reshape(-1))
    base = PolyObj(POLYGONS, verts, w.offsets, w.index, planes=w.planes, source=w.source,
                   normals=w.normals, internal=w.internal)
    return polyops.merge([base, back, walls], keep_source=True, track=False)


def _swept_caps(w: PolyObj, loops: list[np.ndarray], d: np.ndarray, depth: float) -> PolyObj:
    """w closed by sweeping each boundary loop along d to one far plane across d, where
    the loop's shadow caps it (a sheet whose edges all lie on one side of the rest)."""
    far = float((w.verts @ d).max()) + depth
    nv = len(w.verts)
    verts = [w.verts]
    recs: list[np.ndarray] = []
    for vid in loops:  # one pass per loop (a handful)
        p = w.verts[vid]
        k = len(vid)
        shadow = p + (far - p @ d)[:, None] * d[None, :]
        new = nv + np.arange(k)
        verts.append(shadow)
        nv += k
        nxt = np.roll(np.arange(k), -1)
        # the wall of edge v[j] -> v[j+1] runs against it, as the surface's neighbour would
        recs.extend(np.stack([vid[nxt], vid, new, new[nxt]], axis=1))
        recs.append(new[::-1])
    counts = np.array([len(r) for r in recs])
    caps = PolyObj(POLYGONS, np.concatenate(verts), np.concatenate([[0], np.cumsum(counts)]),
                   np.concatenate(recs))
    base = PolyObj(POLYGONS, caps.verts, w.offsets, w.index, planes=w.planes, source=w.source,
                   normals=w.normals, internal=w.internal)
    return polyops.merge([base, caps], keep_source=True, track=False)


_AXES = np.concatenate([np.eye(3), -np.eye(3)])


def closures(obj: PolyObj, depth: float) -> tuple[PolyObj, list[PolyObj]]:
    """(obj welded, its closed forms to try in turn); each closed form is the welded
    obj's polygons first, in order, then the caps.  ``depth`` is how far a prism
    reaches (past every operand).  Empty when obj cannot be closed either way."""
    w = polyops.weld(obj)
    out: list[PolyObj] = []
    if w.n_records == 0:
        return w, out
    a, b = boundary_edges(w)
    if len(a):
        # vertices that differ by rounding only (a cut computes them once per side)
        size = float(np.linalg.norm(np.ptp(w.verts, axis=0))) or 1.0
        w = polyops.weld(obj, 1e-9 * size)
        a, b = boundary_edges(w)
    loops = boundary_loops(a, b)
    size = float(np.linalg.norm(np.ptp(w.verts, axis=0))) or 1.0
    for fans in (False, True):
        if not loops:
            break
        capped = _loop_caps(w, loops, fans)
        if capped is not None and abs(polyops.volume(capped)) > 1e-9 * size ** 3:
            out.append(capped)
    if len(a):
        prism = _prism(w, a, b, depth)
        if prism is not None:
            out.append(prism)
    if loops:
        # the loops swept away from the sheet: along its mean normal's back, then the axes
        total = polyops.newell_vectors(w).sum(axis=0)
        lt = float(np.linalg.norm(total))
        dirs = ([-total / lt] if lt > 0 else []) + list(_AXES)
        out.extend(_swept_caps(w, loops, d, depth) for d in dirs)
    return w, out
