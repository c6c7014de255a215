"""Silhouette curves of polygonal objects and freeform surfaces, in object space.

A polygonal silhouette is the set of mesh edges between a front-facing and a
back-facing polygon; a freeform silhouette (contour) is the curve where the
surface normal is perpendicular to the view, traced on a (u, v) grid of the
sign of n . view and refined on the surface along the grid edges.  Both come
back as polylines ``(points (P, 3), offsets (C + 1,))`` in object space, with
the edges joined into chains, so they can go through the same view, halo,
visibility and style stages as any other line.

The view is given either as a direction toward the viewer (orthographic; see
``view_direction``) or as an eye point (perspective, see ``eye_point``: a face
is front-facing when it faces the eye).  ``leaf_silhouette`` dispatches on a
scene leaf.
"""
from __future__ import annotations

import numpy as np

from ..geom import nurbs as nb
from ..geom import tessellate as ts
from ..geom.chains import chain_edges
from ..geom.polyops import position_ids
from ..model.geom import POLYGONS, PolyObj, Surface
from .occluders import fan_corners

#: bisection (regula falsi) steps refining a contour point along a grid edge
REFINE_STEPS = 8


def view_direction(matrix: np.ndarray) -> np.ndarray:
    """The object-space unit direction toward the viewer of a row-vector view matrix:
    the direction that the matrix maps onto +z (larger z is nearer the viewer)."""
    m3 = np.asarray(matrix, dtype=np.float64)[:3, :3]
    d = np.linalg.inv(m3)[2]
    return d / np.linalg.norm(d)


def eye_point(matrix: np.ndarray) -> np.ndarray | None:
    """The object-space eye of a perspective row-vector matrix (view @ prsp): the point
    sent to x = y = 0 with w = 0; None for an orthographic matrix (eye at infinity:
    use ``view_direction``)."""
    m = np.asarray(matrix, dtype=np.float64)
    if np.allclose(m[:, 3], [0.0, 0.0, 0.0, 1.0]):
        return None
    # the homogeneous eye e satisfies e @ m[:, j] = 0 for the x, y and w columns
    _, _, vt = np.linalg.svd(m[:, [0, 1, 3]].T)
    e = vt[-1]
    if abs(e[3]) < 1e-12 * np.abs(e).max():
        return None
    return e[:3] / e[3]


def _facing(normals: np.ndarray, where: np.ndarray | None, view_dir: np.ndarray | None,
            eye: np.ndarray | None) -> np.ndarray:
    """n . (toward the viewer) at each point: > 0 faces the viewer (``where``: the points, for an eye)."""
    if (view_dir is None) == (eye is None):
        raise ValueError("give exactly one of view_dir and eye")
    if eye is not None:
        assert where is not None  # the callers give the points with an eye
        to_eye = np.asarray(eye, dtype=np.float64).reshape(3) - where
        return np.einsum("ij,ij->i", normals, to_eye)
    d = np.asarray(view_dir, dtype=np.float64).reshape(3)
    return normals @ d


# --------------------------------------------------------------------------- polygons
def _weld(verts: np.ndarray) -> np.ndarray:
    """One id per distinct vertex position (primitives may repeat seam vertices)."""
    return position_ids(verts)


def polygon_normals(poly: PolyObj) -> np.ndarray:
    """Newell normals (unnormalised, outward for counter-clockwise polygons) per record."""
    counts = poly.counts()
    idx = poly.index
    k = len(idx)
    nxt = np.arange(k) + 1
    ends = poly.offsets[1:] - 1
    nxt[ends[counts > 0]] = poly.offsets[:-1][counts > 0]
    p, q = poly.verts[idx], poly.verts[idx[nxt]]
    terms = np.cross(p, q)
    n = np.zeros((len(counts), 3))
    nz = counts > 0
    n[nz] = np.add.reduceat(terms, poly.offsets[:-1][nz], axis=0)
    return n


def polygon_silhouette(poly: PolyObj, view_dir: np.ndarray | None = None,
                       eye: np.ndarray | None = None, *, boundary: bool = False
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Silhouette edges of a polygonal object: edges shared by a front-facing and a
    back-facing polygon, chained into polylines (object space).

    Edges are matched by vertex position, so meshes with repeated seam vertices
    work.  With ``boundary`` the edges used by one polygon only (the border of an
    open surface) are returned too.  Directed so that the front polygon is on the
    left seen from outside, which makes the loops of a closed mesh chain up.
    """
    if poly.kind != POLYGONS:
        raise ValueError("silhouettes need a polygonal object")
    counts = poly.counts()
    if len(counts) == 0:
        return np.zeros((0, 3)), np.zeros(1, dtype=np.int64)
    wid = _weld(poly.verts)
    normals = polygon_normals(poly)
    rec = np.repeat(np.arange(len(counts)), counts)
    centroid = np.zeros((len(counts), 3))
    nz = counts > 0
    centroid[nz] = np.add.reduceat(poly.verts[poly.index], poly.offsets[:-1][nz], axis=0) / counts[nz, None]
    front = _facing(normals, centroid, view_dir, eye) > 0
    k = len(poly.index)
    nxt = np.arange(k) + 1
    ends = poly.offsets[1:] - 1
    nxt[ends[nz]] = poly.offsets[:-1][nz]
    ca, cb = wid[poly.index], wid[poly.index[nxt]]
    lo, hi = np.minimum(ca, cb), np.maximum(ca, cb)
    keep = lo != hi
    corner = np.flatnonzero(keep)
    nvw = int(wid.max()) + 1
    key = lo[corner] * nvw + hi[corner]
    o = np.argsort(key, kind="stable")
    corner, key = corner[o], key[o]
    first = np.ones(len(key), dtype=bool)
    first[1:] = key[1:] != key[:-1]
    gstart = np.flatnonzero(first)
    gsize = np.diff(np.append(gstart, len(key)))
    pair = gstart[gsize == 2]
    c1, c2 = corner[pair], corner[pair + 1]
    f1, f2 = front[rec[c1]], front[rec[c2]]
    sil = f1 != f2
    # direct each silhouette edge as its front polygon walks it
    cf = np.where(f1[sil], c1[sil], c2[sil])
    ea, eb = ca[cf], cb[cf]
    if boundary:
        single = corner[gstart[gsize == 1]]
        ea, eb = np.concatenate([ea, ca[single]]), np.concatenate([eb, cb[single]])
    coords = np.zeros((nvw, 3))
    coords[wid] = poly.verts
    return chain_edges(ea, eb, coords)


def smooth_silhouette(poly: PolyObj, view_dir: np.ndarray | None = None,
                      eye: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Where the smooth surface a faceted solid stands for turns away: the zero of
    n . view interpolated from the corners' normals over every facet (fan triangles),
    a point on each edge whose ends face differently, joined across each triangle
    and chained (object space).  The curve lies on the facets, cutting across them,
    instead of zig-zagging along their edges as ``polygon_silhouette`` does.  Needs
    per-corner normals; without them it is ``polygon_silhouette``."""
    if poly.kind != POLYGONS:
        raise ValueError("silhouettes need a polygonal object")
    if poly.normals is None:
        return polygon_silhouette(poly, view_dir, eye)
    corners = fan_corners(poly.offsets)[0]                                  # (T, 3) corner indices
    if len(corners) == 0:
        return np.zeros((0, 3)), np.zeros(1, dtype=np.int64)
    wid = _weld(poly.verts)
    vid = wid[poly.index[corners]]                                        # (T, 3) position ids
    pts = poly.verts[poly.index[corners]]                                 # (T, 3, 3)
    g = _facing(poly.normals[corners].reshape(-1, 3), pts.reshape(-1, 3), view_dir, eye).reshape(-1, 3)
    pos = g > 0
    # the triangles' edges i -> i + 1 that change sign, each named by its two position
    # ids in increasing order, so both triangles beside it find the same point
    ea, eb = np.array([0, 1, 2]), np.array([1, 2, 0])
    cross = pos[:, ea] != pos[:, eb]                                      # (T, 3)
    two = cross.sum(axis=1) == 2
    t_idx = np.flatnonzero(two)
    if len(t_idx) == 0:
        return np.zeros((0, 3)), np.zeros(1, dtype=np.int64)
    c = cross[t_idx]
    first = np.argmax(c, axis=1)
    second = 2 - np.argmax(c[:, ::-1], axis=1)

    def edge_point(ti: np.ndarray, e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        i, j = ea[e], eb[e]
        va, vb = vid[ti, i], vid[ti, j]
        swap = va > vb
        i, j = np.where(swap, j, i), np.where(swap, i, j)
        ga, gb = g[ti, i], g[ti, j]
        t = ga / (ga - gb)
        p = pts[ti, i] + t[:, None] * (pts[ti, j] - pts[ti, i])
        key = np.minimum(va, vb) * (int(wid.max()) + 1) + np.maximum(va, vb)
        return p, key

    p1, k1 = edge_point(t_idx, first)
    p2, k2 = edge_point(t_idx, second)
    # direct every piece with the facing side on its left, seen from the outside
    tri = pts[t_idx]
    fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    cpos = tri[np.arange(len(t_idx)), np.argmax(np.where(pos[t_idx], g[t_idx], -np.inf), axis=1)]
    flip = np.einsum("ij,ij->i", np.cross(p2 - p1, cpos - p1), fn) < 0
    keys = np.concatenate([k1, k2])
    ukey, inv = np.unique(keys, return_inverse=True)
    coords = np.zeros((len(ukey), 3))
    coords[inv] = np.concatenate([p1, p2])
    a, b = inv[:len(t_idx)], inv[len(t_idx):]
    a, b = np.where(flip, b, a), np.where(flip, a, b)
    return chain_edges(a, b, coords)


# --------------------------------------------------------------------------- surfaces
def _params(knots: np.ndarray, order: int, n: int, samples: int) -> np.ndarray:
    t0, t1 = nb.domain(knots, order, n)
    inner = knots[(knots > t0) & (knots < t1)]
    return np.unique(np.concatenate([np.linspace(t0, t1, samples), inner]))


def _srf_facing(srf: Surface, u: np.ndarray, v: np.ndarray, view_dir: np.ndarray | None,
                eye: np.ndarray | None) -> np.ndarray:
    n = ts.surface_normals(srf, u, v)
    where = nb.pad3(nb.surface_eval(srf, u, v)) if eye is not None else None
    return _facing(n, where, view_dir, eye)


# for each of the 16 sign cases (bit i: corner i positive; corners 0..3 counter-clockwise
# from (u0, v0)), the crossed cell edges to join (edge i runs from corner i to i + 1);
# the two saddle cases are decided by the centre value
_CASES = {c: [i for i in range(4) if ((c >> i) & 1) != ((c >> ((i + 1) % 4)) & 1)] for c in range(16)}


def surface_silhouette(srf: Surface, view_dir: np.ndarray | None = None,
                       eye: np.ndarray | None = None, *, samples: int = 64,
                       with_uv: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Contour of a surface for a view: where normal . view = 0 (object space).

    The sign of n . view is sampled on a grid of about ``samples`` parameters per
    direction (plus every knot); each grid edge with a sign change gets a point,
    refined on the surface by regula falsi, and the points of each cell are
    joined as in marching squares (saddles decided by the cell centre).  Chains
    cross closed seams.  Returns (points, offsets); with ``with_uv`` the points carry
    their (u, v) as two more columns.
    """
    if not isinstance(srf, Surface):
        raise ValueError("surface_silhouette needs a Surface")
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    u = _params(tu, ku, p.shape[1], max(int(samples), 4))
    v = _params(tv, kv, p.shape[0], max(int(samples), 4))
    nu, nv = len(u), len(v)
    uu, vv = np.meshgrid(u, v)                                  # (nv, nu)
    # normals (and points, for an eye) by grid evaluation: far cheaper than paired
    where = nb.pad3(nb.surface_grid(srf, u, v)).reshape(-1, 3) if eye is not None else None
    g = _facing(ts.surface_grid_normals(srf, u, v).reshape(-1, 3), where, view_dir,
                eye).reshape(nv, nu)
    # a contour lying along a grid line (a symmetric view) gives values of rounding size
    # and random sign there: take them as zero, so the line counts as one side
    g = np.where(np.abs(g) <= 1e-12 * max(float(np.abs(g).max(initial=0.0)), 1e-300), 0.0, g)
    pos = g >= 0
    # grid edges: h edges (j, i)-(j, i+1) ids 0.., v edges (j, i)-(j+1, i) after them
    nh = nv * (nu - 1)
    h_id = np.arange(nh).reshape(nv, nu - 1)
    v_id = nh + np.arange((nv - 1) * nu).reshape(nv - 1, nu)
    # edge end parameters and values, flattened in id order
    e_u0 = np.concatenate([uu[:, :-1].reshape(-1), uu[:-1, :].reshape(-1)])
    e_u1 = np.concatenate([uu[:, 1:].reshape(-1), uu[1:, :].reshape(-1)])
    e_v0 = np.concatenate([vv[:, :-1].reshape(-1), vv[:-1, :].reshape(-1)])
    e_v1 = np.concatenate([vv[:, 1:].reshape(-1), vv[1:, :].reshape(-1)])
    e_g0 = np.concatenate([g[:, :-1].reshape(-1), g[:-1, :].reshape(-1)])
    e_g1 = np.concatenate([g[:, 1:].reshape(-1), g[1:, :].reshape(-1)])
    crossed = (e_g0 >= 0) != (e_g1 >= 0)
    ce = np.flatnonzero(crossed)
    uv = _refine(srf, e_u0[ce], e_v0[ce], e_u1[ce], e_v1[ce], e_g0[ce], e_g1[ce], view_dir, eye)
    pt_of_edge = np.full(len(e_u0), -1, dtype=np.int64)
    pt_of_edge[ce] = np.arange(len(ce))
    # cells: corners 0 (j, i), 1 (j, i+1), 2 (j+1, i+1), 3 (j+1, i); edges 0 bottom,
    # 1 right, 2 top, 3 left
    c_edges = np.stack([h_id[:-1, :], v_id[:, 1:], h_id[1:, :], v_id[:, :-1]], axis=-1).reshape(-1, 4)
    bits = (pos[:-1, :-1].astype(np.int64) | (pos[:-1, 1:].astype(np.int64) << 1)
            | (pos[1:, 1:].astype(np.int64) << 2) | (pos[1:, :-1].astype(np.int64) << 3)).reshape(-1)
    seg_a, seg_b, seg_cell, seg_corner = [], [], [], []
    cells_all = np.arange(len(bits))
    for case, crossed_edges in _CASES.items():      # 16 cases, each handled as a whole array
        cells = cells_all[bits == case]
        if len(cells) == 0 or not crossed_edges:
            continue
        if len(crossed_edges) == 2:
            e1, e2 = crossed_edges
            seg_a.append(c_edges[cells, e1])
            seg_b.append(c_edges[cells, e2])
            seg_cell.append(cells)
            seg_corner.append(np.full(len(cells), e1))
            continue
        # saddle: join around the corners whose sign differs from the centre's
        j, i = np.divmod(cells, nu - 1)
        cu = 0.5 * (u[i] + u[i + 1])
        cv = 0.5 * (v[j] + v[j + 1])
        centre_pos = _srf_facing(srf, cu, cv, view_dir, eye) >= 0
        corner0_pos = bool(case & 1)
        # corners cut off: those with a sign unlike the centre's
        cut_02 = centre_pos != corner0_pos              # corners 0 and 2 are cut off
        for sel, pairs in ((cut_02, ((3, 0), (1, 2))), (~cut_02, ((0, 1), (2, 3)))):
            cs = cells[sel]
            for e1, e2 in pairs:
                seg_a.append(c_edges[cs, e1])
                seg_b.append(c_edges[cs, e2])
                seg_cell.append(cs)
                seg_corner.append(np.full(len(cs), e1))
    if not seg_a:
        return np.zeros((0, 5 if with_uv else 3)), np.zeros(1, dtype=np.int64)
    sa = pt_of_edge[np.concatenate(seg_a)]
    sb = pt_of_edge[np.concatenate(seg_b)]
    scell = np.concatenate(seg_cell)
    scorner = np.concatenate(seg_corner)
    # orient: the facing side on the left in (u, v), so neighbouring cells chain up
    j, i = np.divmod(scell, nu - 1)
    cj = j + np.array([0, 0, 1, 1])[scorner]
    ci = i + np.array([0, 1, 1, 0])[scorner]
    pa, pb = uv[sa], uv[sb]
    cxy = np.stack([u[ci], v[cj]], axis=1)
    d, w = pb - pa, cxy - pa
    left = d[:, 0] * w[:, 1] - d[:, 1] * w[:, 0] > 0
    flip = left != pos[cj, ci]
    sa, sb = np.where(flip, sb, sa), np.where(flip, sa, sb)
    xyz = nb.pad3(nb.surface_eval(srf, uv[:, 0], uv[:, 1]))
    sa, sb = _weld_seams(xyz, sa, sb)
    return chain_edges(sa, sb, np.concatenate([xyz, uv], axis=1) if with_uv else xyz)


def _weld_seams(xyz: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points found twice (on both sides of a closed seam, or at a pole) become one id."""
    if len(xyz) == 0:
        return a, b
    scale = max(float(np.abs(xyz).max()), 1e-300)
    q = np.round(xyz / (scale * 1e-9)).astype(np.int64)
    _, first, inv = np.unique(q, axis=0, return_index=True, return_inverse=True)
    rep = first[inv.reshape(-1)]
    a, b = rep[a], rep[b]
    keep = a != b
    return a[keep], b[keep]


def _refine(srf: Surface, u0: np.ndarray, v0: np.ndarray, u1: np.ndarray, v1: np.ndarray,
            g0: np.ndarray, g1: np.ndarray, view_dir: np.ndarray | None,
            eye: np.ndarray | None) -> np.ndarray:
    """Zero of n . view on each grid edge (Illinois regula falsi, all edges at once;
    edges whose value is down to rounding drop out)."""
    lo, hi = np.zeros(len(u0)), np.ones(len(u0))
    glo, ghi = g0.astype(np.float64).copy(), g1.astype(np.float64).copy()
    side = np.zeros(len(u0), dtype=np.int8)
    t = np.full(len(u0), 0.5)
    # the facing values are cosines: an edge is done when its value is at rounding level
    done = 1e-12 * max(float(np.abs(glo).max(initial=0.0)), float(np.abs(ghi).max(initial=0.0)))
    act = np.arange(len(u0))
    for _ in range(REFINE_STEPS):
        if len(act) == 0:
            break
        la, ha, gl, gh = lo[act], hi[act], glo[act], ghi[act]
        den = gl - gh
        ta = np.where(np.abs(den) > 0, la + (ha - la) * gl / np.where(den != 0, den, 1.0),
                      0.5 * (la + ha))
        ta = np.clip(ta, la, ha)
        t[act] = ta
        gt = _srf_facing(srf, u0[act] + ta * (u1[act] - u0[act]),
                         v0[act] + ta * (v1[act] - v0[act]), view_dir, eye)
        same_lo = (gt >= 0) == (gl >= 0)
        # Illinois: halve the stale end's value when the same end moves twice
        sd = side[act]
        lo[act], glo[act] = np.where(same_lo, ta, la), np.where(same_lo, gt, gl)
        hi[act] = np.where(same_lo, ha, ta)
        gh = np.where(same_lo, gh, gt)
        ghi[act] = np.where(same_lo & (sd == 1), 0.5 * gh, gh)
        glo[act] = np.where(~same_lo & (sd == -1), 0.5 * glo[act], glo[act])
        side[act] = np.where(same_lo, 1, -1)
        act = act[np.abs(gt) > done]
    return np.stack([u0 + t * (u1 - u0), v0 + t * (v1 - v0)], axis=1)


def leaf_silhouette(leaf: object, view_dir: np.ndarray | None = None,
                    eye: np.ndarray | None = None, samples: int = 64
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Silhouette polylines of one scene leaf (object space): polygon objects and
    surfaces have one; anything else gives none."""
    if isinstance(leaf, Surface):
        return surface_silhouette(leaf, view_dir, eye, samples=samples)
    if isinstance(leaf, PolyObj) and leaf.kind == POLYGONS:
        return polygon_silhouette(leaf, view_dir, eye)
    return np.zeros((0, 3)), np.zeros(1, dtype=np.int64)
