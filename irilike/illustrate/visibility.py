"""Stage 4 on a scene: hidden-line removal of the haloed lines, per object.

Each object's hidden pieces are treated as its ``hidden`` attribute says
("remove", "thin", "dashed", "gray"), else as the global flag (-H remove,
-h width thin); objects with neither pass through untouched (not even split).
The lines are classified against the opaque faces of the whole scene
(``hidden.scene_occluders``, then ``hidden.classify_visibility`` with mesh
edges matched to their own faces, silhouettes and edge-on isocurves marked as
contours, and the surfaces' isocurves with the side they show, their object
and, for closed surfaces, the far side hidden outright); hidden
pieces are dropped ("remove") or kept with ``FLAG_HIDDEN`` for the style
stage, and the pieces of polygonal solids are cut into single edges (see
``split_edges``), while the pieces of a surface's isocurve that meet end to end
in one state are joined again (``rejoin``: the cuts at contours only served the
classification).  Hidden vertex points are always dropped: a marker for a
vertex nobody sees has no thin or dashed form.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .hidden import apply_to_set, classify_visibility
from .occluders import mesh_edge_owner, scene_occluders
from .polylines import (
    FLAG_BACKFACE,
    FLAG_DTYPE,
    FLAG_EDGEON,
    FLAG_FILL,
    FLAG_HIDDEN,
    FLAG_NOPROCESS,
    FLAG_OFFSURFACE,
    FLAG_POINT,
    FLAG_SILHOUETTE,
    FLAG_TRIM_END,
    FLAG_TRIM_START,
    PolylineSet,
    arc_lengths_2d,
    concat,
)
from .styletable import HIDDEN_MODES, StyleTable
from .view import mirrors

#: per-object mode codes: 0 untouched, then HIDDEN_MODES in order (1 = remove)
MODE_CODES = {m: i + 1 for i, m in enumerate(HIDDEN_MODES)}


@dataclass
class HiddenStats:
    """Counts for -m: occluding triangles, records classified, pieces made / hidden / dropped."""

    triangles: int = 0
    records: int = 0
    pieces: int = 0
    hidden: int = 0
    removed: int = 0


def resolve_styles(styles: StyleTable, mode: str | None, width: float | None) -> StyleTable:
    """The style table with every object's effective hidden mode and thin width filled in
    (the object's own attributes first, then the global -H / -h settings)."""
    out = []
    for s in styles.styles:
        m = s.hidden if s.hidden is not None else mode
        w = s.hidden_width if s.hidden_width is not None else (width if m == "thin" else None)
        out.append(replace(s, hidden=m, hidden_width=w) if (m, w) != (s.hidden, s.hidden_width) else s)
    return StyleTable(out)


def mode_array(styles: StyleTable) -> np.ndarray:
    """Per object: the hidden mode code (0 = not processed)."""
    return np.array([MODE_CODES.get(s.hidden or "", 0) for s in styles.styles] or [0], dtype=np.int8)


def hidden_stage(ps: PolylineSet, value: Any, matrix: np.ndarray, styles: StyleTable,
                 resolution: int = 20, stats: HiddenStats | None = None) -> PolylineSet:
    """Split ``ps`` (view space) by visibility against the scene's opaque faces; drop or
    flag the hidden pieces per object (see the module text).  Record order is kept."""
    st = stats if stats is not None else HiddenStats()
    codes = mode_array(styles)
    work = (codes[ps.obj] > 0) & ((ps.flags & (FLAG_FILL | FLAG_NOPROCESS)) == 0) if ps.n_records \
        else np.zeros(0, dtype=bool)
    idx = np.flatnonzero(work)
    if len(idx) == 0:
        return ps
    occ = scene_occluders(value, matrix, resolution)
    tris = occ.tris
    st.triangles = len(tris)
    st.records = len(idx)
    if len(tris) == 0:
        return ps
    sub = ps.take(idx)
    # silhouettes and isocurves lying along a contour are seen edge-on
    contour = (sub.flags & (FLAG_SILHOUETTE | FLAG_EDGEON)) != 0
    owner = mesh_edge_owner(sub.points, sub.offsets, tris)
    # isocurves of surfaces cut at their contours know which side of the surface they show
    faced_obj = styles.array("faced", 0.0) > 0
    faced = faced_obj[sub.obj] & ~contour & ((sub.flags & FLAG_OFFSURFACE) == 0)
    back = (sub.flags & FLAG_BACKFACE) != 0
    facing = np.where(faced, np.where(back, -1, 1), 0)
    # the far side of a closed surface is behind its near side, whatever the occluders say;
    # the sides follow the winding in view xy, which a mirroring view turns over
    solid = (styles.array("closed_surface", 0.0) > 0)[sub.obj]
    far = ~back if mirrors(matrix) else back
    vis = classify_visibility(sub.points, sub.offsets, tris, edge_owner=owner, closed=occ.closed,
                              contour=contour, facing=facing if faced.any() else None,
                              behind=faced & far & solid,
                              line_obj=styles.array("leaf", -1.0).astype(np.int64)[sub.obj],
                              tri_obj=occ.leaf, tri_dev=occ.deviation,
                              edge_on=(sub.flags & (FLAG_EDGEON | FLAG_SILHOUETTE)) != 0,
                              line_uv=sub.uv, tri_uv=occ.uv, tri_free=occ.free, tri_period=occ.period,
                              line_normal=_line_normals(sub, value, matrix, styles) if sub.uv is not None else None)
    pieces = apply_to_set(sub, vis)
    flags = np.where(vis.hidden, pieces.flags | FLAG_DTYPE(FLAG_HIDDEN), pieces.flags)
    pieces = pieces.with_flags(flags.astype(FLAG_DTYPE))
    # polygonal solids are written edge by edge (as IRIT's poly3d-h does): which runs of
    # edges a boundary polyline holds depends on the face order, not on the drawing
    poly = styles.array("polygonal", 0.0) > 0
    pieces, from_rec = split_edges(pieces, poly[pieces.obj] & pieces.is_line())
    src = idx[vis.record][from_rec]
    hid = (pieces.flags & FLAG_HIDDEN) != 0
    drop = hid & ((codes[pieces.obj] == MODE_CODES["remove"]) | ((pieces.flags & FLAG_POINT) != 0))
    st.pieces = pieces.n_records
    st.hidden = int(np.count_nonzero(hid))
    st.removed = int(np.count_nonzero(drop))
    pieces = pieces.select(~drop)
    src = src[~drop]
    # the cuts at contours were for classifying only: pieces of a surface's isocurve that
    # meet end to end in the same state become one polyline again
    pieces, src = rejoin(pieces, src,
                         faced_obj[pieces.obj] & ((pieces.flags & FLAG_OFFSURFACE) == 0))
    rest = np.flatnonzero(~work)
    if len(rest) == 0:
        return pieces
    # back into place: pieces take the position of their record (stable, so in order);
    # the surface parameters have done their work
    both = concat([pieces, ps.take(rest).with_uv(None)])
    order = np.argsort(np.concatenate([src, rest]), kind="stable")
    return both.take(order)


def _line_normals(ps: PolylineSet, value: Any, matrix: np.ndarray, styles: StyleTable) -> np.ndarray:
    """(N, 3) unit view-space normals of the surfaces at the points of ``ps`` that carry
    parameters (NaN at the others), wound as the occluders are (``surface_orientation``):
    the tangents at (u, v), mapped to view space, crossed."""
    from ..geom import nurbs as nb
    from ..geom import tessellate as ts
    from ..model.geom import Surface, TrimSurface
    from ..model.values import walk
    from .view import to_view
    out = np.full((ps.n_points, 3), np.nan)
    uv = ps.uvs()
    leaf_of = styles.array("leaf", -1.0).astype(np.int64)
    pt_leaf = np.repeat(leaf_of[ps.obj], ps.counts())
    has = np.all(np.isfinite(uv), axis=1)
    wanted = set(np.unique(pt_leaf[has]).tolist())
    for k, (leaf, _) in enumerate(walk(value)):          # one step per leaf with lines
        if isinstance(leaf, TrimSurface):
            leaf = leaf.surface
        if k not in wanted or not isinstance(leaf, Surface):
            continue
        sel = np.flatnonzero(has & (pt_leaf == k))
        u0, u1, v0, v1 = nb.surface_domain(leaf)
        du, dv = 1e-6 * (u1 - u0), 1e-6 * (v1 - v0)
        u = np.clip(uv[sel, 0], u0, u1 - du)
        v = np.clip(uv[sel, 1], v0, v1 - dv)
        p0 = to_view(matrix, nb.pad3(nb.surface_eval(leaf, u, v)))
        pu = to_view(matrix, nb.pad3(nb.surface_eval(leaf, u + du, v)))
        pv = to_view(matrix, nb.pad3(nb.surface_eval(leaf, u, v + dv)))
        n = np.cross(pu - p0, pv - p0) * ts.surface_orientation(leaf)[1]
        out[sel] = n / (np.linalg.norm(n, axis=1, keepdims=True) + 1e-300)
    return out


def rejoin(ps: PolylineSet, src: np.ndarray, mask: np.ndarray) -> tuple[PolylineSet, np.ndarray]:
    """Join each record of ``mask`` to the next one when both are lines of one object,
    with the same hidden and silhouette marks, the first ending exactly where the
    second begins and going on smoothly (within 60 degrees), and no haloing cut
    between them.  Returns the new set and, per
    new record, ``src`` of its first piece.  The side marks (FLAG_BACKFACE,
    FLAG_EDGEON) of joined records are dropped: they only serve classification."""
    n = ps.n_records
    if n < 2:
        return ps, src
    off, fl = ps.offsets, ps.flags
    m = np.asarray(mask, dtype=bool) & ps.is_line() & (np.diff(off) >= 2)
    keep_bits = FLAG_DTYPE(FLAG_HIDDEN | FLAG_SILHOUETTE)
    ends = ps.end_offsets()
    j = (m[:-1] & m[1:] & (ps.obj[:-1] == ps.obj[1:])
         & ((fl[:-1] & keep_bits) == (fl[1:] & keep_bits))
         & ((fl[:-1] & FLAG_TRIM_END) == 0) & ((fl[1:] & FLAG_TRIM_START) == 0)
         & (ends[:-1, 1] == 0) & (ends[1:, 0] == 0))
    jj = np.flatnonzero(j)
    j[jj] = np.all(ps.points[off[jj + 1] - 1] == ps.points[off[jj + 1]], axis=1)
    # and the curve goes on smoothly there (a cut, not two curves meeting at a corner)
    jj = np.flatnonzero(j)
    a = ps.points[off[jj + 1] - 1] - ps.points[off[jj + 1] - 2]
    b = ps.points[off[jj + 1] + 1] - ps.points[off[jj + 1]]
    la, lb = np.linalg.norm(a, axis=1), np.linalg.norm(b, axis=1)
    j[jj] = np.einsum("ij,ij->i", a, b) > 0.5 * la * lb
    if not j.any():
        return ps, src
    group = np.concatenate([[0], np.cumsum(~j)])          # new record of each old one
    first = np.concatenate([[True], ~j])                  # old records starting a group
    last = np.concatenate([~j, [True]])
    # every point but the first of a record joined to the one before it
    drop_pt = np.zeros(ps.n_points, dtype=bool)
    drop_pt[off[:-1][~first]] = True
    pts = ps.points[~drop_pt]
    counts = np.bincount(group, weights=np.diff(off) - (~first), minlength=group[-1] + 1)
    new_off = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    side_bits = FLAG_DTYPE(FLAG_BACKFACE | FLAG_EDGEON)
    f_first, f_last = fl[first], fl[last]
    joined = np.bincount(group, minlength=group[-1] + 1) > 1
    flags = (f_first & ~FLAG_DTYPE(FLAG_TRIM_END)) | (f_last & FLAG_DTYPE(FLAG_TRIM_END))
    flags = np.where(joined, flags & ~side_bits, flags).astype(FLAG_DTYPE)
    out = PolylineSet(pts, new_off, ps.obj[first], flags, phase=ps.phase[first] if ps.phase is not None else None)
    if ps.ends is not None:
        out = out.with_ends(np.stack([ends[first, 0], ends[last, 1]], axis=1))
    return out, np.asarray(src)[first]


def split_edges(ps: PolylineSet, mask: np.ndarray) -> tuple[PolylineSet, np.ndarray]:
    """Every segment of the records in ``mask`` as a record of its own (others kept).

    Trim flags stay on the record's own first / last edge.  Returns the new set
    and, per new record, the index of the record it came from (non-decreasing).
    """
    counts = ps.counts()
    m = np.asarray(mask, dtype=bool) & (counts >= 3)
    if not m.any():
        return ps, np.arange(ps.n_records)
    nrec = np.where(m, counts - 1, 1)                 # records each old record becomes
    src = np.repeat(np.arange(ps.n_records), nrec)
    k = np.arange(len(src)) - np.repeat(np.cumsum(nrec) - nrec, nrec)
    split = m[src]
    npts = np.where(split, 2, counts[src])
    off = np.concatenate([[0], np.cumsum(npts)]).astype(np.int64)
    first = ps.offsets[:-1][src] + np.where(split, k, 0)
    pidx = np.repeat(first - off[:-1], npts) + np.arange(off[-1])
    # every edge keeps its record's trim flags, with the arc length to the record's
    # ends as offsets, so a -w ramp is still measured along the whole record
    arc = arc_lengths_2d(ps)
    e = ps.end_offsets()[src]
    total = arc[ps.offsets[1:] - 1][src]
    d0 = np.where(split, e[:, 0] + arc[first], e[:, 0])
    d1 = np.where(split, e[:, 1] + total - arc[np.minimum(first + 1, len(arc) - 1)], e[:, 1])
    out = PolylineSet(ps.points[pidx], off, ps.obj[src], ps.flags[src].copy())
    out = out.with_phase(ps.phases()[src] + np.where(split, arc[first], 0.0))
    return out.with_ends(np.stack([d0, d1], axis=1)), src
