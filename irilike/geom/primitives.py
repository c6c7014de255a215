"""Polygonal primitives: boxes, cones, cylinders, spheres, tori, single polygons.

Every closed primitive is a watertight 2-manifold: neighbouring faces share
vertex indices (no duplicated seams, one vertex per pole or apex), polygons
run counter-clockwise seen from outside, and the polygon planes are filled in.
Round primitives use ``n`` facets per full circle (the ``resolution``).

Caps follow IRIT: 0 none, 1 bottom (at the base point), 2 top, 3 both.
Geometry errors (zero axis, negative radius, ...) raise ``GeometryError`` with
a user-readable message; the language layer turns them into IritError.
"""
from __future__ import annotations

import math

import numpy as np

from ..model.geom import POLYGONS, POLYLINES, PolyObj
from .polyops import GeometryError, fill_planes

ArrayLike = np.ndarray | list | tuple


def _vec(v: ArrayLike) -> np.ndarray:
    return np.asarray(v, dtype=np.float64).reshape(3)


def axis_frame(direction: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """A right-handed orthonormal frame (u, v, w) with w along ``direction``, and its length."""
    d = _vec(direction)
    length = float(np.linalg.norm(d))
    if not length > 0.0 or not math.isfinite(length):
        raise GeometryError("the axis direction is a zero vector")
    w = d / length
    # Pick the world axis least aligned with w so the cross product is well conditioned.
    helper = np.eye(3)[int(np.argmin(np.abs(w)))]
    u = np.cross(helper, w)
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    return u, v, w, length


def _check_caps(caps: float) -> int:
    c = int(caps)
    if c != caps or c not in (0, 1, 2, 3):
        raise GeometryError(f"caps must be 0 (none), 1 (bottom), 2 (top) or 3 (both), got {caps:g}")
    return c


def _check_res(n: int) -> int:
    n = int(n)
    if n < 3:
        raise GeometryError("resolution must be at least 3")
    return n


def _csr_polys(verts: np.ndarray, groups: list[np.ndarray],
               smooth: list[np.ndarray | None] | None = None) -> PolyObj:
    """A polygon object from blocks of equal-size polygons (each block (m, k) indices).

    ``smooth`` gives, per block, the surface normal at every vertex (rows of
    NaN where it is undefined, as at a cone's apex) or None for a flat block.
    Corners then carry normals as IRIT keeps them: the smooth surface normal,
    or the polygon's own normal on flat faces and where the smooth one is undefined.
    """
    if not np.all(np.isfinite(verts)):
        raise GeometryError("the primitive is too large: its coordinates are not finite numbers")
    keep = [i for i, g in enumerate(groups) if g.size]
    counts = np.concatenate([np.full(len(groups[i]), groups[i].shape[1], dtype=np.int64) for i in keep])
    offsets = np.concatenate([[0], np.cumsum(counts)])
    index = np.concatenate([groups[i].reshape(-1) for i in keep])
    obj = fill_planes(PolyObj(POLYGONS, verts, offsets, index))
    if smooth is not None:
        assert obj.planes is not None  # fill_planes of polygons
        rec_normal = np.repeat(obj.planes[:, :3], counts, axis=0)
        parts = []
        for i in keep:
            g, sm = groups[i], smooth[i]
            parts.append(np.full((g.size, 3), np.nan) if sm is None else sm[g.reshape(-1)])
        normals = np.concatenate(parts)
        missing = np.isnan(normals).any(axis=1)
        normals[missing] = rec_normal[missing]
        obj.normals = normals
    return obj


# Unit-cube corners (bit 0 -> v1, bit 1 -> v2, bit 2 -> v3) and its six faces,
# counter-clockwise seen from outside for a right-handed (v1, v2, v3).
# IRIT's order of a box's faces, and the vertex each starts at: -v1, +v2, +v1, -v2, +v3,
# -v3 (scripts pick faces by number: coord(box, i), splitlst); corners are bit-coded
# (+v1: 1, +v2: 2, +v3: 4), wound counter-clockwise from outside
_CUBE_FACES = np.array([
    [2, 0, 4, 6],  # -v1 side
    [3, 2, 6, 7],  # +v2
    [1, 3, 7, 5],  # +v1
    [0, 1, 5, 4],  # -v2
    [4, 5, 7, 6],  # +v3
    [2, 3, 1, 0],  # -v3
], dtype=np.int64)
_CUBE_BITS = np.array([[(i >> 0) & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=np.float64)


def gbox(corner: ArrayLike, v1: ArrayLike, v2: ArrayLike, v3: ArrayLike) -> PolyObj:
    """A parallelepiped: ``corner`` plus any combination of the three edge vectors."""
    e = np.stack([_vec(v1), _vec(v2), _vec(v3)])
    big = np.max(np.abs(e), axis=1)
    if not np.all(np.isfinite(big)):
        raise GeometryError("the box is too large: its coordinates are not finite numbers")
    if np.any(big == 0.0):
        raise GeometryError("an edge vector is zero: the box would be flat")
    # Coplanarity on unit edge vectors (scaled first so 1e300 or 1e-300 sides neither
    # overflow nor underflow): huge or tiny boxes are judged by their shape alone.
    u = e / big[:, None]
    u = u / np.linalg.norm(u, axis=1)[:, None]
    det = float(np.linalg.det(u))
    if not abs(det) > 1e-14:
        raise GeometryError("the three edge vectors are coplanar: the box would be flat")
    verts = _vec(corner) + _CUBE_BITS @ e
    faces = _CUBE_FACES if det > 0 else _CUBE_FACES[:, ::-1]
    return _csr_polys(verts, [faces])


def box(corner: ArrayLike, dx: float, dy: float, dz: float) -> PolyObj:
    """An axis-parallel box with one corner at ``corner`` and signed sizes dx, dy, dz."""
    return gbox(corner, (dx, 0.0, 0.0), (0.0, dy, 0.0), (0.0, 0.0, dz))


def _ring(center: np.ndarray, u: np.ndarray, v: np.ndarray, r: float, n: int) -> np.ndarray:
    t = np.arange(n) * (2.0 * math.pi / n)
    return center + r * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)


def con2(center: ArrayLike, direction: ArrayLike, r1: float, r2: float, caps: float, n: int) -> PolyObj:
    """A truncated cone: radius r1 at ``center``, r2 at ``center + direction``.

    A zero radius collapses that end to a single apex vertex (no cap there).
    """
    c = _check_caps(caps)
    n = _check_res(n)
    if r1 < 0 or r2 < 0:
        raise GeometryError("cone radii must not be negative")
    if r1 == 0 and r2 == 0:
        raise GeometryError("at least one radius must be positive")
    u, v, w, h = axis_frame(direction)
    base = _vec(center)
    top = base + w * h
    k = np.arange(n)
    k1 = (k + 1) % n
    groups: list[np.ndarray] = []
    # The side's surface normal at angle t: h * radial(t) + (r1 - r2) * w, normalized.
    side_n = _ring(np.zeros(3), u, v, h, n) + (r1 - r2) * w
    side_n /= np.linalg.norm(side_n, axis=1, keepdims=True)
    nan = np.full((1, 3), np.nan)  # no normal at an apex
    if r1 > 0 and r2 > 0:
        verts = np.concatenate([_ring(base, u, v, r1, n), _ring(top, u, v, r2, n)])
        groups.append(np.stack([k, k1, n + k1, n + k], axis=1))
        vn = np.concatenate([side_n, side_n])
        if c & 1:
            groups.append(k[::-1][None, :])
        if c & 2:
            groups.append((n + k)[None, :])
    elif r2 == 0:
        verts = np.concatenate([_ring(base, u, v, r1, n), top[None]])
        groups.append(np.stack([k, k1, np.full(n, n)], axis=1))
        vn = np.concatenate([side_n, nan])
        if c & 1:
            groups.append(k[::-1][None, :])
    else:
        verts = np.concatenate([base[None], _ring(top, u, v, r2, n)])
        groups.append(np.stack([np.zeros(n, dtype=np.int64), 1 + k1, 1 + k], axis=1))
        vn = np.concatenate([nan, side_n])
        if c & 2:
            groups.append((1 + k)[None, :])
    return _csr_polys(verts, groups, [vn] + [None] * (len(groups) - 1))


def cone(center: ArrayLike, direction: ArrayLike, r: float, caps: float, n: int) -> PolyObj:
    """A cone with base radius ``r`` at ``center`` and apex at ``center + direction``.

    Only the bottom cap exists: caps 1 or 3 close it, 0 or 2 leave it open.
    """
    c = _check_caps(caps)
    if r <= 0:
        raise GeometryError("the cone radius must be positive")
    return con2(center, direction, r, 0.0, c & 1, n)


def cylin(center: ArrayLike, direction: ArrayLike, r: float, caps: float, n: int) -> PolyObj:
    """A cylinder of radius ``r`` from ``center`` to ``center + direction``."""
    if r <= 0:
        raise GeometryError("the cylinder radius must be positive")
    return con2(center, direction, r, r, caps, n)


def sphere(center: ArrayLike, r: float, n: int) -> PolyObj:
    """A latitude/longitude sphere: ``n`` meridians and n/2 bands, one vertex per pole."""
    n = _check_res(n)
    if not r > 0:
        raise GeometryError("the sphere radius must be positive")
    m = max(2, n // 2)                         # latitude bands
    lat = -math.pi / 2 + np.arange(1, m) * (math.pi / m)
    lon = np.arange(n) * (2.0 * math.pi / n)
    cl, sl = np.cos(lat)[:, None], np.sin(lat)[:, None]
    rings = np.stack([cl * np.cos(lon), cl * np.sin(lon), np.broadcast_to(sl, (m - 1, n))], axis=-1)
    c = _vec(center)
    verts = np.concatenate([(c + r * rings).reshape(-1, 3),
                            (c + [0.0, 0.0, -r])[None], (c + [0.0, 0.0, r])[None]])
    south, north = (m - 1) * n, (m - 1) * n + 1
    k = np.arange(n)
    k1 = (k + 1) % n
    j = np.arange(m - 2)[:, None]
    quads = np.stack([j * n + k, j * n + k1, (j + 1) * n + k1, (j + 1) * n + k], axis=-1).reshape(-1, 4)
    bottom = np.stack([np.full(n, south), k1, k], axis=1)
    top_row = (m - 2) * n
    top = np.stack([top_row + k, top_row + k1, np.full(n, north)], axis=1)
    vn = (verts - c) / r
    return _csr_polys(verts, [bottom, quads, top], [vn, vn, vn])


def torus(center: ArrayLike, normal: ArrayLike, rmajor: float, rminor: float, n: int) -> PolyObj:
    """A torus around the axis ``normal``: ``n`` steps around both circles."""
    n = _check_res(n)
    if not rminor > 0:
        raise GeometryError("the minor radius must be positive")
    if not rmajor > rminor:
        raise GeometryError("the major radius must be larger than the minor radius")
    u, v, w, _ = axis_frame(normal)
    t = np.arange(n) * (2.0 * math.pi / n)
    ct, st = np.cos(t), np.sin(t)
    radial = ct[:, None] * u + st[:, None] * v                   # (n, 3) by major angle
    rad = rmajor + rminor * ct                                     # by minor angle
    pts = (rad[None, :, None] * radial[:, None, :]
           + (rminor * st)[None, :, None] * w[None, None, :])      # (major, minor, 3)
    verts = _vec(center) + pts.reshape(-1, 3)
    i = np.arange(n)[:, None]
    j = np.arange(n)[None, :]
    i1, j1 = (i + 1) % n, (j + 1) % n
    quads = np.stack([i * n + j, i1 * n + j, i1 * n + j1, i * n + j1], axis=-1).reshape(-1, 4)
    vn = (ct[None, :, None] * radial[:, None, :] + st[None, :, None] * w[None, None, :]).reshape(-1, 3)
    return _csr_polys(verts, [quads], [vn])


def poly(points: ArrayLike, is_polyline: bool) -> PolyObj:
    """One polygon or one polyline through ``points``.

    A polygon's points come in IRIT's order, whose right-hand normal points into
    the solid: they are stored reversed, counter-clockwise seen from outside.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    need = 2 if is_polyline else 3
    if len(pts) < need:
        kind = "polyline" if is_polyline else "polygon"
        raise GeometryError(f"a {kind} needs at least {need} points, got {len(pts)}")
    if not np.all(np.isfinite(pts)):
        raise GeometryError("a point coordinate is not finite")
    if is_polyline:
        return PolyObj(POLYLINES, pts, [0, len(pts)], np.arange(len(pts)))
    return fill_planes(PolyObj(POLYGONS, pts[::-1], [0, len(pts)], np.arange(len(pts))))


def ruled_polys(a: PolyObj, b: PolyObj) -> PolyObj:
    """The quadrilaterals joining one polygon or polyline to another of as many vertices,
    vertex i to vertex i (IRIT's ruledsrf of two polygonal objects): one per edge of
    ``a``, the closing edge too when ``a`` is a polygon.

    Each quadrilateral is a_i, a_i+1, b_i+1, b_i in IRIT's vertex order (the order
    poly() was given, its right-hand normal pointing into the solid).
    """
    ends = []
    for o, arg in ((a, "first"), (b, "second")):
        if o.kind not in (POLYGONS, POLYLINES) or o.n_records != 1:
            raise GeometryError(f"ruledsrf: the {arg} object must be one polygon or polyline, "
                                f"got {o.n_records} {o.kind}")
        rec = o.record(0)
        # a polygon is stored the reverse of IRIT's order (see poly)
        ends.append(rec[::-1] if o.kind == POLYGONS else rec)
    pa, pb = ends
    if len(pa) != len(pb):
        raise GeometryError(f"ruledsrf: the two objects have {len(pa)} and {len(pb)} vertices; "
                            "a ruled polygonal surface needs as many on both")
    closed = a.kind == POLYGONS
    i = np.arange(len(pa) if closed else len(pa) - 1)[::-1]  # IRIT lists the last edge first
    j = (i + 1) % len(pa)
    # our order is IRIT's reversed: b_i, b_i+1, a_i+1, a_i
    quads = np.stack([pb[i], pb[j], pa[j], pa[i]], axis=1).reshape(-1, 3)
    n = len(i)
    return fill_planes(PolyObj(POLYGONS, quads, np.arange(0, 4 * n + 1, 4), np.arange(4 * n)))


def circpoly(normal: ArrayLike, center: ArrayLike, r: float, n: int) -> PolyObj:
    """A regular ``n``-gon of radius ``r`` around ``center``, its IRIT order counter-clockwise
    about ``normal`` (as IRIT makes it): stored reversed, like ``poly``'s points, so its
    inside (for Booleans) is on the side ``normal`` points to."""
    n = _check_res(n)
    if not r > 0:
        raise GeometryError("the radius must be positive")
    u, v, _, _ = axis_frame(normal)
    verts = _ring(_vec(center), u, v, r, n)[::-1]
    return fill_planes(PolyObj(POLYGONS, verts, [0, n], np.arange(n)))


def extrude_polygon(points: ArrayLike, direction: ArrayLike, caps: float, closed: bool = True) -> PolyObj:
    """Sweep one polygon (``closed``) or polyline along ``direction``.

    The sides come out facing away from the swept volume whatever the
    polygon's winding; caps (polygons only) close the bottom (1), top (2) or
    both (3), which makes a closed solid.
    """
    c = _check_caps(caps)
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    d = _vec(direction)
    if len(pts) < (3 if closed else 2):
        raise GeometryError("the profile has too few vertices to extrude")
    if not np.linalg.norm(d) > 0:
        raise GeometryError("the extrusion direction is a zero vector")
    n = len(pts)
    if closed:
        nv = np.cross(pts - pts[0], np.roll(pts, -1, axis=0) - pts[0]).sum(axis=0)
        side = float(np.dot(nv, d))
        if abs(side) <= 1e-12 * np.linalg.norm(nv) * np.linalg.norm(d):
            raise GeometryError("the extrusion direction lies in the polygon's plane")
        if side < 0:
            # Wind the base so that its normal points along the extrusion.
            pts = pts[::-1].copy()
    verts = np.concatenate([pts, pts + d])
    k = np.arange(n if closed else n - 1)
    k1 = (k + 1) % n
    groups = [np.stack([k, k1, n + k1, n + k], axis=1)]
    if closed and c & 1:
        groups.append(np.arange(n)[::-1][None, :])
    if closed and c & 2:
        groups.append((n + np.arange(n))[None, :])
    return _csr_polys(verts, groups)


def revolve_profile(points: ArrayLike, closed: bool, n: int) -> PolyObj:
    """Rotate a polygon (``closed``) or polyline about the Z axis in ``n`` steps.

    Profile vertices on the Z axis become single vertices (no zero-length
    edges), so a profile that starts and ends on the axis gives a closed
    solid.  A closed result is oriented to face outward.
    """
    from .polyops import volume

    n = _check_res(n)
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(pts) < (3 if closed else 2):
        raise GeometryError("the profile has too few vertices to revolve")
    m = len(pts)
    r = np.hypot(pts[:, 0], pts[:, 1])
    scale = max(float(np.abs(pts).max()), 1e-300)
    on_axis = r <= 1e-12 * scale
    t = np.arange(n) * (2.0 * math.pi / n)
    ct, st = np.cos(t)[:, None], np.sin(t)[:, None]
    x, y, z = pts[:, 0][None], pts[:, 1][None], pts[:, 2][None]
    ring = np.stack([ct * x - st * y, st * x + ct * y, np.broadcast_to(z, (n, m))], axis=-1)
    # Vertex numbering: step-major; on-axis profile vertices all map to their step-0 copy.
    vid = np.arange(n * m).reshape(n, m)
    vid[:, on_axis] = vid[0, on_axis]
    verts = ring.reshape(-1, 3).copy()
    verts[vid[0, on_axis]] = np.stack([np.zeros(on_axis.sum()), np.zeros(on_axis.sum()), pts[on_axis, 2]], axis=1)
    e = np.arange(m if closed else m - 1)
    e1 = (e + 1) % m
    s = np.arange(n)[:, None]
    s1 = (s + 1) % n
    quads = np.stack([vid[s, e], vid[s1, e], vid[s1, e1], vid[s, e1]], axis=-1).reshape(-1, 4)
    # Collapse corners that repeat the next one (apex on the axis); drop what is left degenerate.
    keep = quads != np.roll(quads, -1, axis=1)
    nkeep = keep.sum(axis=1)
    good = nkeep >= 3
    quads, keep, nkeep = quads[good], keep[good], nkeep[good]
    offsets = np.concatenate([[0], np.cumsum(nkeep)])
    obj = PolyObj(POLYGONS, verts, offsets, quads[keep])
    used, inv = np.unique(obj.index, return_inverse=True)
    obj = PolyObj(POLYGONS, verts[used], offsets, inv.reshape(-1))
    if volume(obj) < 0:
        from .polyops import reverse_records

        obj = reverse_records(obj)
    return fill_planes(obj)
