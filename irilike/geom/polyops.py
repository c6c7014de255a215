"""Operations on polygonal objects: planes, area, volume, bounding box,
triangulation, convex splitting, merging, welding and edge statistics.

All of them work on the CSR arrays of :class:`PolyObj` at once; the only Python
loop left is over the (rare) non-convex polygons, which go one by one to
manifold3d's ear-clipping triangulator.
"""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ..model.geom import POINTS, POLYGONS, POLYLINES, PolyObj
from ..model.values import Point


class GeometryError(ValueError):
    """A geometric request that cannot be met (zero axis, flat box, open solid, ...).

    The message is written for users; the language layer shows it as is.
    """


# --------------------------------------------------------------------------
# corner bookkeeping
def corner_layout(obj: PolyObj) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(record id, position in record, index of the next corner) for every corner."""
    counts = np.diff(obj.offsets)
    rec = np.repeat(np.arange(len(counts)), counts)
    starts = obj.offsets[:-1][rec]
    pos = np.arange(len(obj.index)) - starts
    nxt = starts + (pos + 1) % np.maximum(counts[rec], 1)
    return rec, pos, nxt


def internal_face_groups(obj: PolyObj) -> np.ndarray:
    """Per polygon: the smallest polygon number of its face, polygons joined through internal edges.

    A Boolean result is triangles whose shared diagonals are flagged internal;
    this recovers the faces they came from (connected components over internal
    edges of shared vertices, found by min-label propagation with pointer
    jumping, a few whole-array passes).
    """
    n = obj.n_records
    if obj.internal is None or n == 0 or not obj.internal.any():
        return np.arange(n, dtype=np.int64)
    rec, _, nxt = corner_layout(obj)
    a, b = obj.index, obj.index[nxt]
    nv = len(obj.verts)
    key = a * nv + b
    sel = np.nonzero(obj.internal)[0]
    order = np.argsort(key, kind="stable")
    twin = b[sel] * nv + a[sel]
    pos = np.minimum(np.searchsorted(key[order], twin), len(key) - 1)
    hit = key[order][pos] == twin
    # (internal edges may join triangles of different sources: coincident coplanar
    # faces of two operands make one face)
    r1, r2 = rec[sel][hit], rec[order][pos][hit]
    # Only triangles that face the same way are one face: a sliver left where two
    # nearly coincident cutters met (1e-12 apart) has a meaningless normal and
    # would otherwise join faces that turn by 45 degrees or more.
    nrm = newell_vectors(obj)
    ln = np.linalg.norm(nrm, axis=1)
    unit = nrm / np.where(ln > 0, ln, 1.0)[:, None]
    flat = np.einsum("ij,ij->i", unit[r1], unit[r2]) > 1 - 1e-10
    return component_labels(n, r1[flat], r2[flat])


def component_labels(n: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per node of a graph with edges (a[i], b[i]): the smallest node of its component.

    Min-label propagation with pointer jumping: a few whole-array passes, no
    Python loop per node or edge.
    """
    label = np.arange(n, dtype=np.int64)
    a = np.asarray(a, np.int64)
    b = np.asarray(b, np.int64)
    if len(a) == 0:
        return label
    while True:
        m = np.minimum(label[a], label[b])
        new = label.copy()
        np.minimum.at(new, label[a], m)    # hook each root onto the smaller label
        np.minimum.at(new, label[b], m)
        new = new[new]                      # jump: follow labels towards their roots
        while True:
            nn = new[new]
            if np.array_equal(nn, new):
                break
            new = nn
        if np.array_equal(new, label):
            return label
        label = new


def _sum_by_record(values: np.ndarray, rec: np.ndarray, m: int) -> np.ndarray:
    """Per-record sums of per-corner rows (bincount per column: fast, handles empty records)."""
    if values.ndim == 1:
        return np.bincount(rec, weights=values, minlength=m)
    return np.stack([np.bincount(rec, weights=values[:, k], minlength=m)
                     for k in range(values.shape[1])], axis=1)


def newell_vectors(obj: PolyObj) -> np.ndarray:
    """Per polygon: the Newell vector, twice the area times the unit normal."""
    m = obj.n_records
    if m == 0:
        return np.zeros((0, 3))
    if len(obj.index) == 3 * m and obj.is_triangles():
        t = obj.verts[obj.index.reshape(-1, 3)]
        return np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    rec, _, nxt = corner_layout(obj)
    p = obj.verts[obj.index]
    # Relative to each polygon's first vertex: keeps precision far from the origin.
    first = obj.verts[obj.index[obj.offsets[:-1][rec]]]
    a, b = p - first, p[nxt] - first
    return _sum_by_record(np.cross(a, b), rec, m)


def polygon_centroids(obj: PolyObj) -> np.ndarray:
    """Per record: the mean of its vertices."""
    m = obj.n_records
    rec, _, _ = corner_layout(obj)
    counts = np.maximum(np.diff(obj.offsets), 1)
    return _sum_by_record(obj.verts[obj.index], rec, m) / counts[:, None]


def compute_planes(obj: PolyObj) -> np.ndarray:
    """Per polygon (a, b, c, d) with a unit normal; degenerate polygons get (0, 0, 0, 0)."""
    # Scale by a power of two (exact) so huge or tiny coordinates neither overflow
    # nor underflow in the cross products; only the normals' directions are used.
    big = float(np.max(np.abs(obj.verts))) if obj.verts.size else 1.0
    if big > 0 and math.isfinite(big) and not 1e-100 < big < 1e100:
        exp = math.frexp(big)[1]
        scaled = obj.copy()
        scaled.verts = np.ldexp(obj.verts, -exp)  # (2.0 ** 1063 itself would overflow)
        nv = newell_vectors(scaled)
        centroids = np.ldexp(polygon_centroids(scaled), exp)
    else:
        nv = newell_vectors(obj)
        centroids = polygon_centroids(obj)
    mx = np.max(np.abs(nv), axis=1, keepdims=True)
    nv = np.divide(nv, mx, out=np.zeros_like(nv), where=mx > 0)
    ln = np.linalg.norm(nv, axis=1, keepdims=True)
    n = np.divide(nv, ln, out=np.zeros_like(nv), where=ln > 0)
    d = -np.einsum("ij,ij->i", n, centroids)
    return np.concatenate([n, d[:, None]], axis=1)


def fill_planes(obj: PolyObj) -> PolyObj:
    """``obj`` itself with its polygon planes computed (polygons only)."""
    if obj.kind == POLYGONS:
        obj.planes = compute_planes(obj)
    return obj


# --------------------------------------------------------------------------
# measures
def polygon_areas(obj: PolyObj) -> np.ndarray:
    return 0.5 * np.linalg.norm(newell_vectors(obj), axis=1)


def area(obj: PolyObj) -> float:
    """Total area of the polygons (0 for polylines and point lists)."""
    if obj.kind != POLYGONS:
        return 0.0
    return float(polygon_areas(obj).sum())


def volume(obj: PolyObj) -> float:
    """Signed enclosed volume (divergence theorem): positive for outward-facing solids."""
    if obj.kind != POLYGONS or obj.n_records == 0:
        return 0.0
    # For a planar polygon, the flux of x through it is (area vector . any point on it) / 3.
    return float(np.einsum("ij,ij->", newell_vectors(obj), polygon_centroids(obj)) / 6.0)


def bbox(obj: PolyObj) -> tuple[np.ndarray, np.ndarray]:
    """(min corner, max corner) of the vertices actually referenced."""
    used = obj.verts[np.unique(obj.index)] if len(obj.index) else obj.verts[:0]
    if len(used) == 0:
        raise GeometryError("the object is empty: it has no bounding box")
    return used.min(axis=0), used.max(axis=0)


# --------------------------------------------------------------------------
# convexity and triangulation
def reflex_corners(obj: PolyObj, rel_tol: float = 1e-12, newell: np.ndarray | None = None) -> np.ndarray:
    """Per corner: the polygon turns the wrong way (against its normal) there."""
    rec, pos, nxt = corner_layout(obj)
    counts = np.diff(obj.offsets)
    starts = obj.offsets[:-1][rec]
    prv = starts + (pos - 1) % np.maximum(counts[rec], 1)
    p = obj.verts[obj.index]
    e_in, e_out = p - p[prv], p[nxt] - p
    nv = (newell_vectors(obj) if newell is None else newell)[rec]
    turn = np.einsum("ij,ij->i", np.cross(e_in, e_out), nv)
    scale = np.linalg.norm(e_in, axis=1) * np.linalg.norm(e_out, axis=1) * np.linalg.norm(nv, axis=1)
    return turn < -rel_tol * scale


def convex_mask(obj: PolyObj, newell: np.ndarray | None = None) -> np.ndarray:
    """Per polygon: True when no corner is reflex (triangles always are)."""
    counts = np.diff(obj.offsets)
    out = np.ones(obj.n_records, dtype=bool)
    big = counts > 3
    if not big.any():
        return out
    sub = obj if big.all() else select_records(obj, big)
    nv = newell if newell is None or big.all() else newell[big]
    rec, _, _ = corner_layout(sub)
    bad = np.bincount(rec, weights=reflex_corners(sub, newell=nv).astype(np.float64), minlength=sub.n_records)
    out[big] = bad == 0
    return out


def _project_2d(pts: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Drop the dominant normal axis, keeping the winding counter-clockwise."""
    k = int(np.argmax(np.abs(normal)))
    i, j = [(1, 2), (2, 0), (0, 1)][k]
    if normal[k] < 0:
        i, j = j, i
    return np.ascontiguousarray(pts[:, [i, j]])


def _ear_clip(obj: PolyObj, recs: np.ndarray) -> list[np.ndarray]:
    """Triangles (as corner numbers) of each non-convex polygon, by manifold3d."""
    import manifold3d  # lazy: heavy import

    out = []
    nv = newell_vectors(obj)
    for r in recs:  # only non-convex polygons come here
        s, e = obj.offsets[r], obj.offsets[r + 1]
        pts2 = _project_2d(obj.verts[obj.index[s:e]], nv[r])
        tris = np.asarray(manifold3d.triangulate([pts2]), dtype=np.int64).reshape(-1, 3)
        out.append(tris + s)
    return out


def triangle_corners(obj: PolyObj) -> tuple[np.ndarray, np.ndarray]:
    """Triangulate every polygon: (T, 3) corner numbers and (T,) source polygon.

    Convex polygons are fanned from their first corner (vectorized); the others
    are ear-clipped.  Degenerate records (fewer than 3 corners) give nothing.
    """
    counts = np.diff(obj.offsets)
    convex = convex_mask(obj)
    fan_recs = np.nonzero(convex & (counts >= 3))[0]
    ntri = counts[fan_recs] - 2
    rec = np.repeat(fan_recs, ntri)
    local = np.arange(len(rec)) - np.repeat(np.cumsum(ntri) - ntri, ntri)
    s = obj.offsets[:-1][rec]
    tris = [np.stack([s, s + local + 1, s + local + 2], axis=1)]
    srcs = [rec]
    hard = np.nonzero(~convex & (counts >= 3))[0]
    if len(hard):
        ears = _ear_clip(obj, hard)
        tris.extend(ears)
        srcs.extend(np.full(len(t), r) for t, r in zip(ears, hard))
    corners = np.concatenate(tris).astype(np.int64)
    source = np.concatenate(srcs).astype(np.int64)
    if len(hard) == 0:
        return corners, source  # fans come out in polygon order already
    order = np.argsort(source, kind="stable")
    return corners[order], source[order]


def _internal_flags(corners: np.ndarray, src_rec: np.ndarray, obj: PolyObj) -> np.ndarray:
    """Per triangle corner: the edge to the next corner is a diagonal, not a polygon edge."""
    counts = np.diff(obj.offsets)
    a, b = corners, np.roll(corners, -1, axis=1)
    n = counts[src_rec][:, None]
    step = (b - a) % n
    # A polygon edge joins consecutive corners (step 1); anything else is a new diagonal.
    internal = step != 1
    if obj.internal is not None:
        internal = internal | (obj.internal[a] & ~internal)
    return internal


def _sub_corner_arrays(obj: PolyObj, corner_ids: np.ndarray) -> dict[str, Any]:
    kw: dict[str, Any] = {}
    if obj.normals is not None:
        kw["normals"] = obj.normals[corner_ids]
    return kw


def triangulate(obj: PolyObj) -> PolyObj:
    """Every polygon split into triangles; diagonals are flagged internal."""
    _need_polygons(obj, "triangulate")
    corners, src = triangle_corners(obj)
    out = PolyObj(POLYGONS, obj.verts, np.arange(0, 3 * len(corners) + 1, 3),
                  obj.index[corners].reshape(-1),
                  internal=_internal_flags(corners, src, obj).reshape(-1),
                  source=None if obj.source is None else obj.source[src],
                  **_sub_corner_arrays(obj, corners.reshape(-1)))
    out.copy_attrs_from(obj)
    out.planes = obj.planes[src] if obj.planes is not None else compute_planes(out)
    return out


def convex(obj: PolyObj) -> PolyObj:
    """Convex polygons kept as they are; each non-convex one split into convex pieces.

    A non-convex polygon is ear-clipped, then neighbouring triangles are joined
    again across every diagonal whose removal keeps the piece convex
    (Hertel-Mehlhorn): at most four times the optimal number of pieces, and
    no new vertices.  The pieces keep the polygon's plane; their new edges
    are flagged internal.
    """
    _need_polygons(obj, "convex")
    ok = convex_mask(obj)
    if ok.all():
        out = obj.copy()
        return out if out.planes is not None else fill_planes(out)
    hard = np.nonzero(~ok)[0]
    nv = newell_vectors(obj)
    recs, rec_src, rec_internal, rec_corners = [], [], [], []
    for r, tris in zip(hard, _ear_clip(obj, hard)):  # only non-convex polygons come here
        s0, e0 = obj.offsets[r], obj.offsets[r + 1]
        pts2 = _project_2d(obj.verts[obj.index[s0:e0]], nv[r])
        for piece in _join_convex(pts2, tris - s0):
            recs.append(obj.index[s0 + np.asarray(piece)])
            rec_corners.append(s0 + np.asarray(piece))
            rec_src.append(r)
            n = e0 - s0
            nxt = np.roll(piece, -1)
            # An edge between corners that are not neighbours in the polygon is a new one.
            rec_internal.append(((np.asarray(nxt) - np.asarray(piece)) % n) != 1)
    counts = np.array([len(x) for x in recs], dtype=np.int64)
    src = np.array(rec_src, dtype=np.int64)
    pieces = PolyObj(POLYGONS, obj.verts, np.concatenate([[0], np.cumsum(counts)]), np.concatenate(recs),
                     internal=np.concatenate(rec_internal),
                     planes=(obj.planes if obj.planes is not None else compute_planes(obj))[src],
                     source=None if obj.source is None else obj.source[src])
    pieces.copy_attrs_from(obj)
    keep = select_records(obj, ok)
    # Both parts index obj.verts: join the records and keep one shared vertex array.
    n_keep = len(keep.index)
    out = PolyObj(POLYGONS, obj.verts, np.concatenate([keep.offsets, pieces.offsets[1:] + n_keep]),
                  np.concatenate([keep.index, pieces.index]),
                  planes=np.concatenate([keep.planes if keep.planes is not None else compute_planes(keep),
                                         pieces.planes]),
                  internal=np.concatenate([keep.internal if keep.internal is not None
                                           else np.zeros(n_keep, bool), pieces.internal]),
                  normals=None if obj.normals is None else np.concatenate(
                      [keep.normals, obj.normals[np.concatenate(rec_corners)]]),
                  source=None if obj.source is None else np.concatenate([keep.source, pieces.source]))
    out.copy_attrs_from(obj)
    return out


def _convex_2d(pts: np.ndarray, eps: float = 1e-12) -> bool:
    e = np.roll(pts, -1, axis=0) - pts
    turn = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    scale = float(np.abs(e).max()) ** 2
    return bool(np.all(turn >= -eps * scale))


def _join_convex(pts2: np.ndarray, tris: np.ndarray) -> list[list[int]]:
    """Hertel-Mehlhorn: join counter-clockwise triangles across diagonals while convex."""
    pieces: dict[int, list[int]] = {i: [int(c) for c in t] for i, t in enumerate(tris)}
    owner: dict[tuple[int, int], int] = {}
    for k, p in pieces.items():
        for a, b in zip(p, p[1:] + p[:1]):
            owner[(a, b)] = k
    for (a, b) in list(owner):
        i, j = owner.get((a, b)), owner.get((b, a))
        if i is None or j is None or i == j:
            continue
        p, q = pieces[i], pieces[j]
        ip, iq = p.index(b), q.index(a)
        p_rot = p[ip:] + p[:ip]            # b ... a
        q_rot = q[iq:] + q[:iq]            # a ... b
        merged = p_rot + q_rot[1:-1]
        if not _convex_2d(pts2[merged]):
            continue
        pieces[i] = merged
        del pieces[j]
        del owner[(a, b)], owner[(b, a)]
        for x, y in zip(merged, merged[1:] + merged[:1]):
            owner[(x, y)] = i
    return list(pieces.values())


def _need_polygons(obj: PolyObj, what: str) -> None:
    if obj.kind != POLYGONS:
        raise GeometryError(f"{what} needs polygons, got a {obj.kind} object")


def select_records(obj: PolyObj, mask: np.ndarray) -> PolyObj:
    """The records where ``mask`` is true (vertex array shared)."""
    recs = np.nonzero(mask)[0]
    counts = np.diff(obj.offsets)[recs]
    starts = obj.offsets[:-1][recs]
    corner = np.repeat(starts - np.concatenate([[0], np.cumsum(counts)[:-1]]), counts) + np.arange(counts.sum())
    out = PolyObj(obj.kind, obj.verts, np.concatenate([[0], np.cumsum(counts)]), obj.index[corner],
                  planes=None if obj.planes is None else obj.planes[recs],
                  normals=None if obj.normals is None else obj.normals[corner],
                  internal=None if obj.internal is None else obj.internal[corner],
                  source=None if obj.source is None else obj.source[recs])
    out.copy_attrs_from(obj)
    return out


# --------------------------------------------------------------------------
# merging and welding
def merge(objs: Sequence[PolyObj], keep_source: bool = False, track: bool = True) -> PolyObj:
    """All records of ``objs`` in one object, no intersection test (IRIT's ``^``).

    The result takes the first object's name and attributes.  With ``track``,
    ``source`` numbers the inputs (0, 1, ...) -- or, when an input already has
    a ``source``, continues its numbering -- so faces remember their origin.
    """
    objs = [o for o in objs]
    if not objs:
        raise GeometryError("nothing to merge")
    kinds = {o.kind for o in objs if o.n_records}
    if len(kinds) > 1:
        raise GeometryError("cannot merge " + " and ".join(sorted(kinds)) + " into one object")
    kind = kinds.pop() if kinds else objs[0].kind
    voff = np.cumsum([0] + [len(o.verts) for o in objs])
    coff = np.cumsum([0] + [len(o.index) for o in objs])
    verts = np.concatenate([o.verts for o in objs])
    index = np.concatenate([o.index + voff[i] for i, o in enumerate(objs)])
    offsets = np.concatenate([[0]] + [o.offsets[1:] + coff[i] for i, o in enumerate(objs)])
    kw: dict[str, Any] = {}
    if kind == POLYGONS:
        kw["planes"] = np.concatenate([o.planes if o.planes is not None else compute_planes(o) for o in objs])
    if any(o.normals is not None for o in objs):
        kw["normals"] = np.concatenate([o.normals if o.normals is not None else _flat_normals(o)
                                        for o in objs])
    if any(o.internal is not None for o in objs):
        kw["internal"] = np.concatenate([o.internal if o.internal is not None
                                         else np.zeros(len(o.index), bool) for o in objs])
    if track or (keep_source and any(o.source is not None for o in objs)):
        parts, base = [], 0
        for o in objs:
            s = o.source if o.source is not None else np.zeros(o.n_records, np.int32)
            if keep_source and not track:
                parts.append(s)
                continue
            parts.append(s + base)
            base += int(s.max()) + 1 if len(s) else 1
        kw["source"] = np.concatenate(parts)
    out = PolyObj(kind, verts, offsets, index, **kw)
    out.copy_attrs_from(objs[0])
    return out


def _flat_normals(obj: PolyObj) -> np.ndarray:
    """Per corner: its polygon's own unit normal (for objects that carry none)."""
    if obj.kind != POLYGONS:
        return np.zeros((len(obj.index), 3))
    planes = obj.planes if obj.planes is not None else compute_planes(obj)
    return np.repeat(planes[:, :3], np.diff(obj.offsets), axis=0)


def weld(obj: PolyObj, tol: float = 0.0) -> PolyObj:
    """Vertices closer than ``tol`` (exactly equal when 0) merged into one.

    Records that lose corners (a repeated vertex next to itself) are cleaned;
    polygons left with fewer than three corners are dropped.
    """
    return weld_groups(obj, None, tol)[0]


def weld_groups(obj: PolyObj, groups: np.ndarray | None, tol: float = 0.0) -> tuple[PolyObj, np.ndarray]:
    """:func:`weld`, merging only vertices of the same group (per-vertex ids).

    Returns the welded object and the group of each new vertex; with exact
    welding the new vertices come sorted by group, so each group is one run.
    """
    v = obj.verts + 0.0  # turns -0.0 into 0.0 so equal coordinates compare equal
    g = np.zeros(len(v), np.int64) if groups is None else np.asarray(groups, np.int64)
    if tol > 0 and len(v):
        a, b = close_pairs(v, tol)
        keep = g[a] == g[b]
        label = component_labels(len(v), a[keep], b[keep])
        rep, inverse = np.unique(label, return_inverse=True)   # rep: the smallest vertex of each
        new_verts, new_groups = v[rep], g[rep]
    else:
        new_verts, new_groups, inverse = _unique_rows(v, g)
    index = np.asarray(inverse).reshape(-1)[obj.index]
    return _drop_repeats(obj, new_verts, index), new_groups


_MIX = np.array([0x9E3779B97F4A7C15, 0xC2B2AE3D27D4EB4F, 0x165667B19E3779F9], dtype=np.uint64)


def _row_hash(rows: np.ndarray) -> np.ndarray:
    """One uint64 per row of three int64 columns (wrapping multiply-xor)."""
    r = rows.astype(np.uint64, copy=False) * _MIX
    return r[:, 0] ^ r[:, 1] ^ r[:, 2]


def _runs(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sort order of ``keys`` and, per sorted position, whether it starts a run of equal keys."""
    order = np.argsort(keys, kind="stable")
    start = np.ones(len(keys), bool)
    start[1:] = keys[order][1:] != keys[order][:-1]
    return order, start


def close_pairs(v: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (a, b) of rows of ``v`` at most ``tol`` apart, each close pair at least once.

    Equal rows are paired with one copy first (a hash of their bits); the
    distinct points go into cells of side 4 tol: a point keys its own cell,
    plus the neighbouring cell across every face it lies within ``tol`` of, so
    any close pair shares the cell that holds one of them, and only points
    sharing a cell key are compared.  Cells are keyed by a hash: a collision
    only adds candidates that the distance test then drops.
    """
    v = np.ascontiguousarray(v, dtype=np.float64) + 0.0     # -0.0 and 0.0 hash alike
    order, start = _runs(_row_hash(v.view(np.int64)))
    rows = v[order]
    start[1:] |= np.any(rows[1:] != rows[:-1], axis=1)   # a hash collision starts a run too
    first = order[np.flatnonzero(start)]             # one original row per distinct point
    run_first = first[np.cumsum(start) - 1]
    dup = run_first != order
    dup_a, dup_b = order[dup], run_first[dup]
    u = v[first]
    size = 4.0 * tol
    rel = (u - u.min(axis=0)) / size
    cell = np.floor(rel).astype(np.int64)
    frac = rel - cell
    near = np.stack([frac * size <= tol, (1.0 - frac) * size <= tol])   # near the low / high face
    keys, owner, home = [_row_hash(cell)], [np.arange(len(u))], [np.ones(len(u), bool)]
    for d in np.array(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1], indexing="ij")).reshape(3, -1).T:
        if not d.any():
            continue
        ok = np.ones(len(u), bool)
        for k in np.flatnonzero(d):
            ok &= near[int(d[k] > 0), :, k]
        idx = np.flatnonzero(ok)
        if len(idx):
            keys.append(_row_hash(cell[idx] + d))
            owner.append(idx)
            home.append(np.zeros(len(idx), bool))
    kord, kstart = _runs(np.concatenate(keys))
    ko, kh = np.concatenate(owner)[kord], np.concatenate(home)[kord]
    gstart = np.flatnonzero(kstart)
    gid = np.cumsum(kstart) - 1
    gsize = np.diff(np.concatenate([gstart, [len(ko)]]))
    # Every home row against every row of its cell.
    hrow = np.flatnonzero(kh & (gsize[gid] > 1))
    cnt = gsize[gid[hrow]]
    offs = np.concatenate([[0], np.cumsum(cnt)[:-1]])
    pb = np.repeat(gstart[gid[hrow]] - offs, cnt) + np.arange(int(cnt.sum()))
    a, b = ko[np.repeat(hrow, cnt)], ko[pb]
    diff = u[a] - u[b]
    close = (a != b) & (np.einsum("ij,ij->i", diff, diff) <= tol * tol)
    return np.concatenate([dup_a, first[a[close]]]), np.concatenate([dup_b, first[b[close]]])


def position_ids(v: np.ndarray) -> np.ndarray:
    """One id per distinct row of ``v`` (-0.0 and 0.0 alike), numbered in sorted order."""
    v = np.asarray(v, dtype=np.float64) + 0.0
    return _unique_rows(v, np.zeros(len(v), np.int64))[2]


def _unique_rows(v: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distinct (group, x, y, z) rows sorted by group: (verts, groups, inverse).

    A lexsort over the four columns is several times faster than
    ``np.unique(axis=0)``, which sorts opaque byte strings.
    """
    if len(v) == 0:
        return v.copy(), g.copy(), np.zeros(0, np.int64)
    order = np.lexsort((v[:, 2], v[:, 1], v[:, 0], g))
    sv, sg = v[order], g[order]
    new = np.ones(len(v), dtype=bool)
    new[1:] = (sg[1:] != sg[:-1]) | np.any(sv[1:] != sv[:-1], axis=1)
    inverse = np.empty(len(v), dtype=np.int64)
    inverse[order] = np.cumsum(new) - 1
    return sv[new], sg[new], inverse


def _drop_repeats(obj: PolyObj, verts: np.ndarray, index: np.ndarray) -> PolyObj:
    rec, _, nxt = corner_layout(obj)
    keep = index != index[nxt] if obj.kind != POINTS else np.ones(len(index), bool)
    if obj.kind == POLYLINES:
        # In a polyline the last corner does not join the first.
        last = np.zeros(len(index), bool)
        last[obj.offsets[1:][np.diff(obj.offsets) > 0] - 1] = True
        keep |= last
    counts = np.bincount(rec[keep], minlength=obj.n_records)
    min_count = 3 if obj.kind == POLYGONS else (2 if obj.kind == POLYLINES else 1)
    good_rec = counts >= min_count
    keep &= good_rec[rec]
    counts = counts[good_rec]
    out = PolyObj(obj.kind, verts, np.concatenate([[0], np.cumsum(counts)]), index[keep],
                  normals=None if obj.normals is None else obj.normals[keep],
                  internal=None if obj.internal is None else obj.internal[keep],
                  source=None if obj.source is None else obj.source[good_rec],
                  planes=None if obj.planes is None else obj.planes[good_rec])
    out.copy_attrs_from(obj)
    return out


def edge_stats(obj: PolyObj) -> tuple[int, int]:
    """(boundary edges, non-manifold edges) of a polygon set.

    An edge used by exactly one polygon is a boundary edge; one used by more
    than two polygons, or twice in the same direction, is non-manifold.
    """
    b, n = edge_stats_by_group(obj, None, 1)
    return int(b[0]), int(n[0])


def edge_stats_by_group(obj: PolyObj, vgroups: np.ndarray | None, ngroups: int
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Per vertex group: counts of boundary and of non-manifold edges."""
    zero = np.zeros(ngroups, np.int64)
    if obj.kind != POLYGONS or len(obj.index) == 0:
        return zero, zero.copy()
    _, _, nxt = corner_layout(obj)
    a, b = obj.index, obj.index[nxt]
    ok = a != b
    a, b = a[ok], b[ok]
    nv = int(max(a.max(), b.max())) + 1
    und = np.minimum(a, b) * nv + np.maximum(a, b)
    keys, first, inv, total = np.unique(und, return_index=True, return_inverse=True, return_counts=True)
    forward = np.bincount(inv.reshape(-1), weights=(a < b).astype(np.float64), minlength=len(total))
    boundary = total == 1
    # Two uses of an edge must run in opposite directions; more than two is never manifold.
    nonmanifold = (total > 2) | ((total == 2) & (forward != 1))
    grp = np.zeros(len(keys), np.int64) if vgroups is None else np.asarray(vgroups)[a[first]]
    return (np.bincount(grp, weights=boundary, minlength=ngroups).astype(np.int64),
            np.bincount(grp, weights=nonmanifold, minlength=ngroups).astype(np.int64))


# --------------------------------------------------------------------------
# IRIT's sizeof / coord on polygonal objects
def poly_sizeof(obj: PolyObj) -> int:
    """IRIT: the number of polygons, or of vertices when there is one polygon."""
    if obj.n_records == 1:
        return int(obj.offsets[1] - obj.offsets[0])
    return obj.n_records


def poly_coord(obj: PolyObj, i: int) -> PolyObj | Point:
    """IRIT's coord: the i-th (0-based) polygon, or the i-th vertex of a single polygon."""
    n = poly_sizeof(obj)
    if not 0 <= i < n:
        what = "vertex" if obj.n_records == 1 else obj.kind[:-1]
        raise IndexError(f"{what} index {i} out of range 0..{n - 1}")
    if obj.n_records == 1:
        return Point(obj.verts[obj.index[obj.offsets[0] + i]])
    mask = np.zeros(obj.n_records, bool)
    mask[i] = True
    sub = select_records(obj, mask)
    used, inv = np.unique(sub.index, return_inverse=True)
    sub.verts = obj.verts[used]
    sub.index = inv.reshape(-1).astype(np.int64)
    return sub


def reverse_records(obj: PolyObj, mask: np.ndarray | None = None) -> PolyObj:
    """A copy with every record's corner order reversed (orientation flipped), or only
    the records ``mask`` selects.

    Per-corner data moves with its corner; the internal flag of an edge moves to
    the corner that starts that edge in the new order.
    """
    rec, pos, nxt = corner_layout(obj)
    counts = np.diff(obj.offsets)
    starts = obj.offsets[:-1][rec]
    rev = starts + (counts[rec] - 1 - pos)
    if mask is not None:
        keep = ~np.asarray(mask, dtype=bool)[rec]
        rev = np.where(keep, np.arange(len(rev)), rev)
    out = obj.copy()
    out.index = obj.index[rev]
    if obj.normals is not None:
        out.normals = obj.normals[rev]
    if obj.internal is not None:
        # New corner j starts the edge rev[j] -> rev[j+1], the old edge owned by corner rev[nxt[j]];
        # in a record kept as it is, corner j keeps its own edge.
        own = obj.internal[rev[nxt]]
        out.internal = own if mask is None else np.where(keep, obj.internal, own)
    if obj.corner_attrs:
        # reversal maps position p to count-1-p and back, so rev is its own inverse
        out.corner_attrs = {int(rev[c]): a for c, a in obj.corner_attrs.items() if 0 <= c < len(rev)}
    return out


def from_irit_orientation(obj: PolyObj) -> PolyObj:
    """Polygons as IRIT's files hold them, in our orientation.

    IRIT orders a polygon's vertices so that their right-hand normal points into
    the solid, and so do its PLANE and vertex normals; we order them
    counter-clockwise seen from outside.  Where a polygon's PLANE and its vertex
    order disagree, IRIT goes by the PLANE (its volumes and Booleans do), so such
    a polygon keeps its order.  Planes and normals are negated.
    """
    if obj.kind != POLYGONS or obj.n_records == 0:
        return obj
    mask = None
    if obj.planes is not None and len(obj.planes) == obj.n_records:
        agree = np.einsum("ij,ij->i", newell_vectors(obj), obj.planes[:, :3]) >= 0
        mask = None if agree.all() else agree
    out = reverse_records(obj, mask)
    if np.array_equal(obj.index, np.arange(len(obj.index))):
        # one vertex per corner (as a file gives them): keep the vertices in corner order
        out.verts, out.index = obj.verts[out.index], obj.index
    if out.planes is not None:
        out.planes = 0.0 - out.planes  # (0 - x, not -x: no negative zeros in files)
    if out.normals is not None:
        out.normals = 0.0 - out.normals
    return out


def to_irit_orientation(obj: PolyObj) -> PolyObj:
    """Our polygons in IRIT's orientation (the inverse of from_irit_orientation)."""
    if obj.kind != POLYGONS or obj.n_records == 0:
        return obj
    out = reverse_records(obj)
    if out.planes is not None:
        out.planes = 0.0 - out.planes  # (0 - x, not -x: no negative zeros in files)
    if out.normals is not None:
        out.normals = 0.0 - out.normals
    return out


def smooth_edges(obj: PolyObj, crease_degrees: float, vertex_ids: np.ndarray | None = None) -> np.ndarray:
    """Per corner: the edge to the next corner joins two polygons smoothly, so a line
    drawing leaves it out: the polygons turn by less than ``crease_degrees`` across it,
    or both carry the same normals at its two ends (a smooth primitive's facets).
    Boundary edges and edges of more than two polygons are never smooth.

    Edges are matched by ``vertex_ids`` (per vertex, equal for coincident ones; by
    default the vertex indices).
    """
    n = len(obj.index)
    if obj.kind != POLYGONS or n == 0:
        return np.zeros(n, dtype=bool)
    rec, _, nxt = corner_layout(obj)
    vid = np.arange(len(obj.verts)) if vertex_ids is None else np.asarray(vertex_ids, np.int64)
    a, b = vid[obj.index], vid[obj.index[nxt]]
    nv = int(vid.max()) + 1 if len(vid) else 1
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    und = lo * nv + hi
    order = np.argsort(und, kind="stable")
    su = und[order]
    start = np.ones(n, dtype=bool)
    start[1:] = su[1:] != su[:-1]
    gid = np.cumsum(start) - 1
    size = np.bincount(gid)
    pair = np.flatnonzero(start & (size[gid] == 2))      # groups of exactly two uses
    c1, c2 = order[pair], order[pair + 1]
    ok = (a[c1] != b[c1]) & (a[c1] == b[c2]) & (b[c1] == a[c2])   # used both ways
    c1, c2 = c1[ok], c2[ok]
    planes = obj.planes if obj.planes is not None else compute_planes(obj)
    n1, n2 = planes[rec[c1], :3], planes[rec[c2], :3]
    cosang = np.einsum("ij,ij->i", n1, n2) / np.maximum(
        np.linalg.norm(n1, axis=1) * np.linalg.norm(n2, axis=1), 1e-300)
    smooth = cosang > math.cos(math.radians(max(float(crease_degrees), 0.0)))
    if obj.normals is not None:
        # the corners at the edge's ends in both polygons: c1 runs a -> b, c2 runs b -> a
        nm = obj.normals / np.maximum(np.linalg.norm(obj.normals, axis=1, keepdims=True), 1e-300)
        same = ((np.einsum("ij,ij->i", nm[c1], nm[nxt[c2]]) > 0.9998)
                & (np.einsum("ij,ij->i", nm[nxt[c1]], nm[c2]) > 0.9998))
        smooth |= same
    out = np.zeros(n, dtype=bool)
    out[c1[smooth]] = True
    out[c2[smooth]] = True
    return out
