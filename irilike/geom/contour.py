"""Contours: where a plane cuts a polygonal mesh (as polylines) or a curve (as
parameter values).  IRIT's CONTOUR; surfaces are cut through their tessellation."""
from __future__ import annotations

import numpy as np

from ..model.geom import POINTS, POLYGONS, POLYLINES, Curve, PolyObj, Surface
from ..model.values import ptype_dim, ptype_rational
from . import nurbs as nb
from .chains import chain_edges


class ContourError(ValueError):
    """Bad input to a contour (the message says which)."""


def _plane(plane: np.ndarray) -> np.ndarray:
    p = np.asarray(plane, dtype=np.float64).reshape(4)
    if not np.all(np.isfinite(p)) or float(np.linalg.norm(p[:3])) == 0.0:
        raise ContourError("the plane needs a finite, non-zero normal")
    return p


def _record_normals(verts: np.ndarray, offsets: np.ndarray, index: np.ndarray,
                    nxt: np.ndarray, rec: np.ndarray) -> np.ndarray:
    """Newell normals of every record (non-planar and concave polygons included)."""
    a, b = verts[index], verts[index[nxt]]
    cross = np.stack([(a[:, 1] - b[:, 1]) * (a[:, 2] + b[:, 2]),
                      (a[:, 2] - b[:, 2]) * (a[:, 0] + b[:, 0]),
                      (a[:, 0] - b[:, 0]) * (a[:, 1] + b[:, 1])], axis=1)
    out = np.zeros((len(offsets) - 1, 3))
    np.add.at(out, rec, cross)
    return out


def section_polygons(obj: PolyObj, plane: np.ndarray) -> PolyObj:
    """The polylines where the plane cuts the polygons of obj.

    Each polygon contributes the segments between its edge crossings (sorted along
    the cut, so concave polygons give several); segments run along plane normal x
    polygon normal, which consistently oriented neighbours share, and are chained
    through the crossings of shared edges (vertices welded by position).  A vertex
    exactly on the plane counts as above it.
    """
    if obj.kind != POLYGONS:
        raise ContourError(f"contours of {obj.kind} are not supported yet (polygons only)")
    p = _plane(plane)
    counts = np.diff(obj.offsets)
    keep = counts >= 3
    if not np.any(keep) or len(obj.index) == 0:
        return PolyObj(POLYLINES, np.zeros((0, 3)), [0], [])
    verts, wid = np.unique(obj.verts, axis=0, return_inverse=True)
    wid = wid.reshape(-1)
    index = wid[obj.index]
    k = len(index)
    rec = np.repeat(np.arange(len(counts)), counts)
    nxt = np.arange(1, k + 1)
    ends = obj.offsets[1:][counts > 0] - 1
    nxt[ends] = obj.offsets[:-1][counts > 0]
    d = verts @ p[:3] + p[3]
    up = d >= 0.0
    ia, ib = index, index[nxt]
    cross = (up[ia] != up[ib]) & keep[rec]
    if not np.any(cross):
        return PolyObj(POLYLINES, np.zeros((0, 3)), [0], [])
    ca, cb = ia[cross], ib[cross]
    lo, hi = np.minimum(ca, cb), np.maximum(ca, cb)
    # one point per cut mesh edge, computed from its lower vertex id (the same from both sides)
    t = d[lo] / (d[lo] - d[hi])
    pts = verts[lo] + t[:, None] * (verts[hi] - verts[lo])
    pts[t == 1.0] = verts[hi][t == 1.0]
    # weld by position: the cuts of the edges at a vertex lying on the plane are that vertex
    _, pid = np.unique(pts, axis=0, return_inverse=True)
    pid = pid.reshape(-1)
    crec = rec[cross]
    normals = _record_normals(verts, obj.offsets, index, nxt, rec)
    along = np.cross(p[:3], normals[crec])  # the way IRIT runs its contours
    proj = np.einsum("ij,ij->i", pts, along)
    order = np.lexsort((proj, crec))
    # each record has an even number of crossings (a closed loop changes side evenly often)
    a, b = pid[order[0::2]], pid[order[1::2]]
    coords = np.zeros((int(pid.max()) + 1, 3))
    coords[pid] = pts
    good = a != b
    out_pts, offs = chain_edges(a[good], b[good], coords)
    return PolyObj(POLYLINES, out_pts, offs, np.arange(len(out_pts)))


def section_surface(srf: Surface, plane: np.ndarray, resolution: int) -> PolyObj:
    """The polylines where the plane cuts the surface's tessellation at this resolution."""
    from .tessellate import surface_triangles
    return section_polygons(surface_triangles(srf, resolution), plane)


def section_scalar_field(field: Surface, plane: np.ndarray, resolution: int,
                         mapped: Surface) -> PolyObj:
    """Contours of a scalar (E1/P1) surface taken over its parameter domain.

    The field is tessellated as the height field (u, v, f(u, v)), cut by the plane,
    and the (u, v) of every contour point is mapped through ``mapped`` (which must
    share the field's parameter domain)."""
    from .tessellate import _grid_params
    if ptype_dim(field.ptype) != 1:
        raise ContourError("a mapped contour needs a scalar (E1 or P1) surface to contour")
    u, v = _grid_params(field, resolution)
    f = nb.surface_grid(field, u, v)[..., 0]            # (nv, nu)
    uu, vv = np.meshgrid(u, v)
    grid = np.stack([uu, vv, f], axis=-1)
    nv, nu = f.shape
    ids = np.arange(nv * nu).reshape(nv, nu)
    a, b, c, dd = ids[:-1, :-1], ids[:-1, 1:], ids[1:, 1:], ids[1:, :-1]
    tri = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                          np.stack([a, c, dd], -1).reshape(-1, 3)])
    mesh = PolyObj(POLYGONS, grid.reshape(-1, 3), np.arange(0, 3 * len(tri) + 1, 3),
                   tri.reshape(-1))
    cut = section_polygons(mesh, plane)
    if len(cut.verts) == 0:
        return cut
    u0, u1, v0, v1 = nb.surface_domain(mapped)
    uv = np.clip(cut.verts[:, :2], [u0, v0], [u1, v1])
    xyz = nb.pad3(nb.surface_eval(mapped, uv[:, 0], uv[:, 1]))
    return PolyObj(POLYLINES, xyz, cut.offsets, cut.index)


_ROOT_SAMPLES = 64   # sign-change search points per span before bisection
_BISECTIONS = 60


def curve_plane_params(crv: Curve, plane: np.ndarray) -> np.ndarray:
    """Parameters where the curve crosses the plane, largest first (as IRIT lists them).

    The plane's signed distance is a (rational) spline; each span is searched for
    sign changes and every bracket is bisected to machine precision.  Curves in the
    plane over an interval give no points there.
    """
    p = _plane(plane)
    k, kn, pts = nb.curve_arrays(crv)
    dim = ptype_dim(crv.ptype)
    rational = ptype_rational(crv.ptype)
    w = pts[:, 0] if rational else np.ones(len(pts))
    xyz = pts[:, 1:] if rational else pts
    coef = np.zeros(len(pts))
    for i in range(min(dim, 3)):
        coef += p[i] * xyz[:, i]
    coef += p[3] * w                                    # homogeneous: a.X + d W
    n = len(pts)
    t0, t1 = nb.domain(kn, k, n)
    brk = np.unique(kn[(kn >= t0) & (kn <= t1)])
    f = np.linspace(0.0, 1.0, _ROOT_SAMPLES + 1)[:-1]
    ts = np.append((brk[:-1, None] + np.diff(brk)[:, None] * f[None, :]).reshape(-1), t1)

    def g(t: np.ndarray) -> np.ndarray:
        return nb.eval_raw(kn, k, coef[:, None], t)[:, 0]

    vals = g(ts)
    scale = max(float(np.abs(coef).max()), 1e-300)
    zero = np.abs(vals) <= 1e-14 * scale
    exact = ts[zero]
    s = np.sign(vals)
    brack = np.flatnonzero((s[:-1] * s[1:] < 0))
    lo, hi = ts[brack], ts[brack + 1]
    glo = vals[brack]
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        gm = g(mid)
        left = np.sign(gm) == np.sign(glo)
        lo = np.where(left, mid, lo)
        glo = np.where(left, gm, glo)
        hi = np.where(left, hi, mid)
    roots = np.concatenate([0.5 * (lo + hi), exact])
    if len(roots) > 1:
        roots = np.sort(roots)
        roots = roots[np.append(True, np.diff(roots) > 1e-12 * max(1.0, t1 - t0))]
    return roots[::-1]


def param_points(params: np.ndarray) -> PolyObj:
    """A point list (t, 0, 0) per parameter, IRIT's way of returning curve contours."""
    pts = np.zeros((len(params), 3))
    pts[:, 0] = params
    if len(pts) == 0:
        return PolyObj(POINTS, pts, [0], [])
    return PolyObj(POINTS, pts, [0, len(pts)], np.arange(len(pts)))
