"""Freeforms to polylines and triangles (the contract other modules use).

sample_curve / curve_polyline_adaptive give curve polylines, surface_isocurves
the isoparametric curves the illustrator draws, surface_triangles a welded
triangle mesh (watertight for closed surfaces), freeform_polylines what
gpolyline returns.  Every function evaluates through basis matrices: one numpy
computation per curve or surface, no loop per point.
"""
from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from ..model.geom import Curve, PolyObj, Surface
from ..model.values import ptype_rational
from . import nurbs as nb

_REL_TOL = 1e-9


def _span_params(knots: np.ndarray, order: int, n: int, per_span: int) -> np.ndarray:
    """Parameters hitting every distinct knot of the domain, ``per_span`` steps per span."""
    t0, t1 = nb.domain(knots, order, n)
    brk = np.unique(knots[(knots >= t0) & (knots <= t1)])
    if order <= 2:
        per_span = 1                      # linear pieces are exact between knots
    steps = np.linspace(0.0, 1.0, per_span + 1)[:-1]
    t = (brk[:-1, None] + (brk[1:] - brk[:-1])[:, None] * steps[None, :]).reshape(-1)
    return np.concatenate([t, [t1]])


def sample_curve(crv: Curve, n: int) -> np.ndarray:
    """n points uniform in the parameter, coordinates padded (or cut) to 3D: (n, 3)."""
    t0, t1 = nb.curve_domain(crv)
    return nb.pad3(nb.curve_eval(crv, np.linspace(t0, t1, max(int(n), 2))))


def curve_polyline_adaptive(crv: Curve, tol: float, max_points: int = 100000) -> np.ndarray:
    """A polyline within chordal distance ``tol`` of the curve: (m, 3).

    Start from the knots (so corners are kept) with a few samples per span, then
    repeatedly halve every interval whose midpoint strays more than tol from its
    chord -- each round is one vectorized evaluation.
    """
    k, kn, p = nb.curve_arrays(crv)
    t = _span_params(kn, k, p.shape[0], 4)
    for _ in range(30):
        mid = 0.5 * (t[:-1] + t[1:])
        pts = nb.pad3(nb.curve_eval(crv, t))
        pm = nb.pad3(nb.curve_eval(crv, mid))
        a, b = pts[:-1], pts[1:]
        ab = b - a
        L2 = np.einsum("ij,ij->i", ab, ab)
        s = np.clip(np.einsum("ij,ij->i", pm - a, ab) / np.where(L2 > 0, L2, 1.0), 0, 1)
        dev = np.linalg.norm(pm - (a + s[:, None] * ab), axis=1)
        bad = dev > tol
        if not np.any(bad) or t.shape[0] + bad.sum() > max_points:
            break
        t = np.sort(np.concatenate([t, mid[bad]]))
    return nb.pad3(nb.curve_eval(crv, t))


def _closed_dirs(srf: Surface, pts: np.ndarray) -> tuple[bool, bool]:
    """Is the sampled grid (nv, nu, 3) closed along u / along v?"""
    scale = max(1.0, float(np.abs(pts).max()))
    tol = _REL_TOL * scale * 1e3
    cu = srf.periodic_u or bool(np.all(np.linalg.norm(pts[:, 0] - pts[:, -1], axis=-1) < tol))
    cv = srf.periodic_v or bool(np.all(np.linalg.norm(pts[0] - pts[-1], axis=-1) < tol))
    return cu, cv


def _boundary_closed(srf: Surface) -> tuple[bool, bool]:
    u0, u1, v0, v1 = nb.surface_domain(srf)
    s = np.linspace(0, 1, 7)
    g = nb.pad3(nb.surface_grid(srf, [u0, u1], v0 + s * (v1 - v0)))
    h = nb.pad3(nb.surface_grid(srf, u0 + s * (u1 - u0), [v0, v1]))
    scale = max(1.0, float(np.abs(g).max()), float(np.abs(h).max()))
    tol = 1e-6 * scale
    cu = srf.periodic_u or bool(np.all(np.linalg.norm(g[:, 0] - g[:, 1], axis=-1) < tol))
    cv = srf.periodic_v or bool(np.all(np.linalg.norm(h[0] - h[1], axis=-1) < tol))
    return cu, cv


def c1_breaks(knots: np.ndarray, order: int, n_full: int) -> np.ndarray:
    """Interior knots of multiplicity at least order - 1 (where the derivative may jump),
    in increasing order, each once."""
    t0, t1 = nb.domain(knots, order, n_full)
    inner = knots[(knots > t0) & (knots < t1)]
    if len(inner) == 0:
        return inner
    vals, counts = np.unique(inner, return_counts=True)
    return vals[counts >= max(order - 1, 1)]


def isoline_params(t0: float, t1: float, breaks: np.ndarray, n: int) -> np.ndarray:
    """Where IRIT's illustrt puts n isocurves over [t0, t1]: at both ends, and at the
    discontinuities ``breaks`` first (every one, a subset or more between them).

    With m breaks: m = n - 2 takes them all; m > n - 2 takes breaks[floor(i s)] for
    i < n - 2, s = (m - 1) / (n - 2) - 1e-10 (so some repeat); m < n - 2 splits the m + 1
    intervals, each getting q + 1 curves (q = (n - 2 - m) // (m + 1)) and the first
    (n - 2 - m) - q (m + 1) one more, at its start and at even fractions of it.
    """
    if n <= 0:
        return np.zeros(0)
    if n == 1:
        return np.array([t0])
    c = np.asarray(breaks, dtype=np.float64)
    m, inner = len(c), n - 2
    if m == inner:
        mid = c
    elif m > inner:
        s = (m - 1) / inner - 1e-10 if inner > 0 else 0.0
        mid = c[np.floor(np.arange(inner) * s).astype(np.int64)]
    else:
        ends = np.concatenate([[t0], c, [t1]])
        q, r = divmod(inner - m, m + 1)
        k = np.full(m + 1, q + 1)
        k[:r] += 1
        start = np.repeat(ends[:-1], k)
        length = np.repeat(np.diff(ends), k)
        j = np.arange(int(k.sum())) - np.repeat(np.cumsum(k) - k, k)
        inside = start + length * (j / np.repeat(k, k))
        return np.concatenate([inside, [t1]])
    return np.concatenate([[t0], mid, [t1]])


def _direction_values(knots: np.ndarray, order: int, n_full: int, n: int, closed: bool) -> np.ndarray:
    """The distinct isoline parameters of one direction (a closed one's seam once)."""
    t0, t1 = nb.domain(knots, order, n_full)
    t = np.unique(isoline_params(t0, t1, c1_breaks(knots, order, n_full), n))
    if closed and len(t) > 1 and t[0] == t0 and t[-1] == t1:
        t = t[:-1]   # the seam: the curve at t1 is the one at t0
    return t


def _isocurve_values(srf: Surface, n_u: int, n_v: int, n_samples: int
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The constant u values, constant v values and the sample values along each."""
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    u0, u1, v0, v1 = nb.surface_domain(srf)
    cu, cv = _boundary_closed(srf)
    ns = max(int(n_samples), 2)
    uu = _direction_values(tu, ku, p.shape[1], n_u, cu)
    vv = _direction_values(tv, kv, p.shape[0], n_v, cv)
    return uu, vv, np.linspace(u0, u1, ns), np.linspace(v0, v1, ns)


def surface_isocurves(srf: Surface, n_u: int, n_v: int, n_samples: int
                      ) -> tuple[np.ndarray, np.ndarray]:
    """n_u curves of constant u and n_v of constant v, each of n_samples points.

    Returns (points (P, 3), offsets (M+1,) int64).  Isocurves go where IRIT puts
    them (``isoline_params``: both ends, then the C1 discontinuities), coincident
    ones once, a closed direction's seam once.  ``isocurve_params`` gives the
    (u, v) of every point.
    """
    uu, vv, su, sv = _isocurve_values(srf, n_u, n_v, n_samples)
    ns = len(su)
    chunks = []
    if len(uu):
        g = nb.pad3(nb.surface_grid(srf, uu, sv))   # (ns, n_u, 3)
        chunks.append(np.swapaxes(g, 0, 1).reshape(-1, 3))
    if len(vv):
        g = nb.pad3(nb.surface_grid(srf, su, vv))   # (n_v, ns, 3)
        chunks.append(g.reshape(-1, 3))
    pts = np.concatenate(chunks) if chunks else np.zeros((0, 3))
    m = pts.shape[0] // ns
    return pts, np.arange(0, (m + 1) * ns, ns, dtype=np.int64)


def isocurve_params(srf: Surface, n_u: int, n_v: int, n_samples: int) -> np.ndarray:
    """(P, 2) parameters (u, v) of the points ``surface_isocurves`` gives, in its order."""
    uu, vv, su, sv = _isocurve_values(srf, n_u, n_v, n_samples)
    a = np.stack([np.repeat(uu, len(sv)), np.tile(sv, len(uu))], axis=1)
    b = np.stack([np.tile(su, len(vv)), np.repeat(vv, len(su))], axis=1)
    return np.concatenate([a, b]).reshape(-1, 2)


def _grid_params(srf: Surface, resolution: int, flatness: float | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Sample parameters per direction: every knot, resolution/2 steps per span, but
    about 2 * resolution steps in all when there are many spans.  With ``flatness``,
    more steps where the control net bends, so that the facets stray about that far
    from the surface at most (up to 4 times the plain count)."""
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)
    bend = _bending(nb.pad3(nb.euclidean_ctlpts(srf.ptype, p))) if flatness else (0.0, 0.0)

    def params(kn: np.ndarray, k: int, n: int, d2: float) -> np.ndarray:
        t0, t1 = nb.domain(kn, k, n)
        spans = max(1, np.unique(kn[(kn >= t0) & (kn <= t1)]).shape[0] - 1)
        per = max(1, min(max(2, resolution // 2), -(-2 * resolution // spans)))
        if flatness and d2 > 0 and k > 2:
            # a span's chord error with m steps is about (k-1)(k-2) |second difference| / (8 m^2)
            need = int(np.ceil(np.sqrt((k - 1) * (k - 2) * d2 / (8.0 * flatness))))
            per = max(per, min(need, 4 * per))
        return _span_params(kn, k, n, per)

    return params(tu, ku, p.shape[1], bend[0]), params(tv, kv, p.shape[0], bend[1])


def _bending(e: np.ndarray) -> tuple[float, float]:
    """The largest second difference of a control net (nv, nu, 3) along u and along v."""
    du = np.linalg.norm(e[:, 2:] - 2 * e[:, 1:-1] + e[:, :-2], axis=-1)
    dv = np.linalg.norm(e[2:] - 2 * e[1:-1] + e[:-2], axis=-1)
    return float(du.max(initial=0.0)), float(dv.max(initial=0.0))


class _Mesh(NamedTuple):
    verts: np.ndarray
    faces: np.ndarray
    params: np.ndarray      # (u, v) per vertex
    flip: bool              # the faces were turned outward
    centre: tuple           # the faces' centres as two parameter grids and the faces kept:
                            # (u1, v1, u2, v2, kept)
    u: np.ndarray           # the grid's parameters and points (len(v), len(u), 3)
    v: np.ndarray
    grid: np.ndarray
    boxes: np.ndarray       # (F, 4) the parameter cell of every face: u0, u1, v0, v1
    free: np.ndarray        # (F, 2) the cell touches a pole: its u (column 0), v (1) is any
    diagonal: np.ndarray    # (F, 2) vertex ids of the diagonal splitting the face's cell (-1: none)


def _surface_mesh(srf: Surface, resolution: int, flatness: float | None = None) -> _Mesh:
    """The welded triangles of a surface on its sample grid (see ``surface_triangles``)."""
    u, v = _grid_params(srf, resolution, flatness)
    P = nb.pad3(nb.surface_grid(srf, u, v))               # (nv, nu, 3)
    nv, nu = P.shape[:2]
    cu, cv = _boundary_closed(srf)
    ids = np.arange(nv * nu).reshape(nv, nu)
    if cu:
        ids[:, -1] = ids[:, 0]
    if cv:
        ids[-1, :] = ids[0, :]
    scale = max(1.0, float(np.abs(P).max()))
    tol = 1e-9 * scale
    # poles: a whole grid row (or column) collapsed to one point becomes one vertex
    row_pole = np.all(np.linalg.norm(P - P[:, :1], axis=-1) < tol, axis=1)
    ids[row_pole] = ids[row_pole][:, :1]
    col_pole = np.all(np.linalg.norm(P - P[:1, :], axis=-1) < tol, axis=0)
    ids[:, col_pole] = ids[:1, col_pole]
    a, b = ids[:-1, :-1], ids[:-1, 1:]
    c, d = ids[1:, 1:], ids[1:, :-1]
    tri = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                          np.stack([a, c, d], -1).reshape(-1, 3)])
    ok = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    tri = tri[ok]
    # each face's parameter cell (both faces of a cell share it), and whether it meets a pole
    ci, cj = np.meshgrid(np.arange(nu - 1), np.arange(nv - 1))
    cell = np.stack([u[ci], u[ci + 1], v[cj], v[cj + 1]], axis=-1).reshape(-1, 4)
    pole = np.stack([(row_pole[cj] | row_pole[cj + 1]), (col_pole[ci] | col_pole[ci + 1])],
                    axis=-1).reshape(-1, 2)
    boxes = np.concatenate([cell, cell])[ok]
    free = np.concatenate([pole, pole])[ok]
    # the diagonal a-c only splits a cell whose two triangles both survived (at a pole the
    # one left is a sector, its a-c edge a real one)
    both = (ok[:len(ok) // 2] & ok[len(ok) // 2:])
    dg = np.stack([a.reshape(-1), c.reshape(-1)], axis=1)
    dg = np.where(both[:, None], dg, -1)
    diag_ids = np.concatenate([dg, dg])[ok]
    # face centres from the grid itself (welded seam vertices carry the other seam's u):
    # the (a, b, c) faces' centres form one grid, the (a, c, d) faces' another
    centre = ((u[:-1] + 2 * u[1:]) / 3, (2 * v[:-1] + v[1:]) / 3,
              (2 * u[:-1] + u[1:]) / 3, (v[:-1] + 2 * v[1:]) / 3, ok)
    flat = P.reshape(-1, 3)
    used, inv = np.unique(tri.reshape(-1), return_inverse=True)
    faces = inv.reshape(-1, 3)
    verts = flat[used]
    remap = np.full(nv * nu, -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    diagonal = np.where(diag_ids >= 0, remap[np.maximum(diag_ids, 0)], -1)
    uu, vv = np.meshgrid(u, v)
    params = np.stack([uu.reshape(-1)[used], vv.reshape(-1)[used]], axis=1)
    flip = bool(_is_closed_mesh(faces) and _signed_volume(verts, faces) < 0)
    if flip:
        faces = faces[:, ::-1]
    return _Mesh(verts, faces, params, flip, centre, u, v, P, boxes, free, diagonal)


def surface_triangles(srf: Surface, resolution: int, normals: bool = False) -> PolyObj:
    """Triangles of a surface, welded along closed seams and at poles.

    Orientation follows dS/du x dS/dv; a closed (watertight) result is turned
    outward (positive volume) so it is usable as a Boolean operand
    (``surface_orientation`` tells which).
    """
    mesh = _surface_mesh(srf, resolution)
    verts, faces, params, flip = mesh.verts, mesh.faces, mesh.params, mesh.flip
    out_normals = None
    if normals:
        vn = _param_normals(srf, params)
        if flip:
            vn = -vn
        out_normals = vn[faces.reshape(-1)]
    # the diagonal of each sample cell only splits a quad of the surface: internal
    # (not drawn without illustrt -i), as Boolean splits are
    nxt = faces[:, [1, 2, 0]]
    d = mesh.diagonal
    internal = (((faces == d[:, :1]) & (nxt == d[:, 1:])) | ((faces == d[:, 1:]) & (nxt == d[:, :1]))) \
        & (d[:, :1] >= 0)
    return PolyObj.from_triangles(verts, faces, normals=out_normals, internal=internal.reshape(-1))


def surface_orientation(srf: Surface) -> tuple[bool, int]:
    """(whether the surface tessellates to a closed solid, -1 when ``surface_triangles``
    turns its faces against dS/du x dS/dv because they point inward, else +1)."""
    mesh = _surface_mesh(srf, 8)
    faces, flip = mesh.faces, mesh.flip
    return flip or _is_closed_mesh(faces), -1 if flip else 1


class FacetParams(NamedTuple):
    """Where each facet of ``surface_facets`` lies in the surface's parameters."""

    boxes: np.ndarray       # (T, 4) u0, u1, v0, v1 of its parameter cell
    free: np.ndarray        # (T, 2) bool: the cell meets a pole, so its u (0) / v (1) is any
    period: tuple[float, float]   # the length of a closed direction's domain, 0 when open


def surface_facets(srf: Surface, resolution: int, flatness: float | None = None,
                   facing: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
                   refine: int = 4, params: bool = False) -> tuple:
    """The triangles of ``surface_triangles`` (finer where the surface bends, with a
    ``flatness`` distance) as corners (T, 3, 3), the surface point at each one's
    centre in the parameter grid (T, 3: how far the facet strays from the surface),
    and whether they close a solid.

    With ``facing`` (points, outward normals) -> signed values, the grid cells where
    it changes sign (those holding a contour of that view) are tessellated again
    ``refine`` times finer and added, so that the facets' outline follows the true
    one closely (the coarse cells stay: no cracks open).  Along the open boundary a
    thin triangle per edge reaches out to the true boundary curve at the edge's
    middle, so that two surfaces meeting there leave no crack between their facets
    however differently they are tessellated.  With ``params`` a fourth result, the
    facets' ``FacetParams``."""
    mesh = _surface_mesh(srf, resolution, flatness)
    verts, faces, flip = mesh.verts, mesh.faces, mesh.flip
    u1, v1, u2, v2, kept = mesh.centre
    mids = np.concatenate([nb.pad3(nb.surface_grid(srf, u1, v1)).reshape(-1, 3),
                           nb.pad3(nb.surface_grid(srf, u2, v2)).reshape(-1, 3)])[kept]
    tris = verts[faces]
    closed = flip or _is_closed_mesh(faces)
    boxes, free = [mesh.boxes], [mesh.free]
    caps, cap_boxes = _boundary_caps(srf, mesh)
    if len(caps):
        tris = np.concatenate([tris, caps])
        mids = np.concatenate([mids, caps.mean(axis=1)])
        boxes.append(cap_boxes)
        free.append(np.zeros((len(caps), 2), dtype=bool))
    if facing is not None and refine > 1:
        extra, extra_mids, extra_boxes, extra_free = _contour_cells(srf, mesh, facing, int(refine))
        if len(extra):
            tris = np.concatenate([tris, extra])
            mids = np.concatenate([mids, extra_mids])
            boxes.append(extra_boxes)
            free.append(extra_free)
    if not params:
        return tris, mids, closed
    u0, u1, v0, v1 = nb.surface_domain(srf)
    cu, cv = _boundary_closed(srf)
    fp = FacetParams(np.concatenate(boxes), np.concatenate(free),
                     (u1 - u0 if cu else 0.0, v1 - v0 if cv else 0.0))
    return tris, mids, closed, fp


def _boundary_caps(srf: Surface, mesh: _Mesh) -> tuple[np.ndarray, np.ndarray]:
    """(C, 3, 3) triangles from each open boundary edge of the sample grid to the
    surface point at the edge's middle parameter, wound like the facet beside them;
    only where the boundary bulges out of its chord (where it bends inward the facet
    already reaches past it); and (C, 4) the parameter cell each one borders."""
    u, v, P = mesh.u, mesh.v, mesh.grid
    cu, cv = _boundary_closed(srf)
    caps, sides, cells = [], [], []
    um, vm = 0.5 * (u[:-1] + u[1:]), 0.5 * (v[:-1] + v[1:])

    def ev(uu: np.ndarray, vv: np.ndarray) -> np.ndarray:
        return nb.pad3(nb.surface_eval(srf, uu, vv)).reshape(-1, 3)

    def add(p: np.ndarray, q: np.ndarray, mid: np.ndarray, inner: np.ndarray) -> None:
        # the cap runs q -> p -> mid; the facet beside it p -> q -> inner
        caps.append(np.stack([q, p, mid], axis=1))
        sides.append(np.stack([p, q, inner], axis=1))

    def box(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
        return np.stack(np.broadcast_arrays(a0, a1, b0, b1), axis=1).astype(np.float64)

    if not cv:
        add(P[0, :-1], P[0, 1:], ev(um, np.full(len(um), v[0])), P[1, 1:])
        cells.append(box(u[:-1], u[1:], v[0], v[1]))
        add(P[-1, 1:], P[-1, :-1], ev(um, np.full(len(um), v[-1])), P[-2, :-1])
        cells.append(box(u[:-1], u[1:], v[-2], v[-1]))
    if not cu:
        add(P[1:, 0], P[:-1, 0], ev(np.full(len(vm), u[0]), vm), P[:-1, 1])
        cells.append(box(u[0], u[1], v[:-1], v[1:]))
        add(P[:-1, -1], P[1:, -1], ev(np.full(len(vm), u[-1]), vm), P[1:, -2])
        cells.append(box(u[-2], u[-1], v[:-1], v[1:]))
    if not caps:
        return np.zeros((0, 3, 3)), np.zeros((0, 4))
    c, f, b = np.concatenate(caps), np.concatenate(sides), np.concatenate(cells)
    nc = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    nf = np.cross(f[:, 1] - f[:, 0], f[:, 2] - f[:, 0])
    keep = np.einsum("ij,ij->i", nc, nf) > 0
    c, b = c[keep], b[keep]
    return (c[:, ::-1] if mesh.flip else c), b


def _contour_cells(srf: Surface, mesh: _Mesh,
                   facing: Callable[[np.ndarray, np.ndarray], np.ndarray], k: int
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Triangles, centre points, parameter cells and pole marks (see ``FacetParams``) of
    the grid cells a contour crosses, k x k finer."""
    u, v, flip = mesh.u, mesh.v, mesh.flip
    nv, nu = len(v), len(u)
    P = mesh.grid.reshape(-1, 3)
    N = surface_grid_normals(srf, u, v).reshape(-1, 3) * (-1.0 if flip else 1.0)
    f = np.asarray(facing(P, N), dtype=np.float64).reshape(nv, nu)
    c = np.stack([f[:-1, :-1], f[:-1, 1:], f[1:, 1:], f[1:, :-1]], axis=-1)
    jj, ii = np.nonzero((c.min(axis=-1) < 0) & (c.max(axis=-1) > 0))
    if len(jj) == 0:
        return np.zeros((0, 3, 3)), np.zeros((0, 3)), np.zeros((0, 4)), np.zeros((0, 2), dtype=bool)
    s = np.linspace(0.0, 1.0, k + 1)
    cu = u[ii, None] + (u[ii + 1] - u[ii])[:, None] * s        # (C, k + 1)
    cv = v[jj, None] + (v[jj + 1] - v[jj])[:, None] * s
    pu = np.broadcast_to(cu[:, None, :], (len(ii), k + 1, k + 1))
    pv = np.broadcast_to(cv[:, :, None], (len(ii), k + 1, k + 1))
    Q = nb.pad3(nb.surface_eval(srf, pu.reshape(-1), pv.reshape(-1)))
    Q = Q.reshape(len(ii), k + 1, k + 1, 3)
    a, b = Q[:, :-1, :-1], Q[:, :-1, 1:]
    cc, d = Q[:, 1:, 1:], Q[:, 1:, :-1]
    tri = np.concatenate([np.stack([a, b, cc], axis=-2).reshape(-1, 3, 3),
                          np.stack([a, cc, d], axis=-2).reshape(-1, 3, 3)])
    if flip:
        tri = tri[:, ::-1]
    # sub-cell centres, in the same order as the triangles
    mu0, mu1 = pu[:, :-1, :-1], pu[:, :-1, 1:]
    mv0, mv1 = pv[:, :-1, :-1], pv[:, 1:, :-1]
    cen = np.concatenate([np.stack([(mu0 + 2 * mu1) / 3, (2 * mv0 + mv1) / 3], -1).reshape(-1, 2),
                          np.stack([(2 * mu0 + mu1) / 3, (mv0 + 2 * mv1) / 3], -1).reshape(-1, 2)])
    mids = nb.pad3(nb.surface_eval(srf, cen[:, 0], cen[:, 1])).reshape(-1, 3)
    sub_box = np.stack([mu0, mu1, mv0, mv1], axis=-1).reshape(-1, 4)
    # a sub-cell meets a pole where its coarse cell does (the pole row or column itself)
    P0 = mesh.grid
    tol = 1e-9 * max(1.0, float(np.abs(P0).max()))
    rp = np.all(np.linalg.norm(P0 - P0[:, :1], axis=-1) < tol, axis=1)
    cp = np.all(np.linalg.norm(P0 - P0[:1, :], axis=-1) < tol, axis=0)
    f1 = np.repeat(np.stack([rp[jj] | rp[jj + 1], cp[ii] | cp[ii + 1]], axis=1), k * k, axis=0)
    return tri, mids, np.concatenate([sub_box, sub_box]), np.concatenate([f1, f1])


def _is_closed_mesh(faces: np.ndarray) -> bool:
    """Every undirected edge used exactly twice."""
    if faces.shape[0] == 0:
        return False
    f = np.asarray(faces, dtype=np.int64)
    a = f.reshape(-1)
    b = f[:, [1, 2, 0]].reshape(-1)
    # one int64 key per undirected edge and a plain sort: np.unique over rows
    # (axis=0) goes through a structured-dtype path several times slower
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    if lo.min() < 0:
        return False
    key = np.sort(lo * (int(hi.max()) + 1) + hi)
    brk = np.flatnonzero(key[1:] != key[:-1]) + 1
    cnt = np.diff(np.concatenate([[0], brk, [len(key)]]))
    return bool(np.all(cnt == 2))


def _signed_volume(verts: np.ndarray, faces: np.ndarray) -> float:
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def _unit_normals(su: np.ndarray, sv: np.ndarray,
                  fallback: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """Unit su x sv, with ``fallback(mask)`` giving the normals where the cross product
    vanishes (a partial is zero there: a pole)."""
    n = np.cross(su, sv)
    ln = np.linalg.norm(n, axis=1)
    scale = max(float(np.linalg.norm(su, axis=1).max(initial=0.0)),
                float(np.linalg.norm(sv, axis=1).max(initial=0.0)), 1e-300)
    bad = ln < 1e-10 * scale * scale
    if np.any(bad):
        n[bad] = fallback(bad)
        ln = np.linalg.norm(n, axis=1)
    return n / np.where(ln > 0, ln, 1.0)[:, None]


def _param_normals(srf: Surface, params: np.ndarray) -> np.ndarray:
    """Unit normals dS/du x dS/dv at (u, v) pairs.

    Where a partial vanishes (a pole: a whole boundary row collapsed to a
    point) the normal is the limit from inside: evaluate a hair away from the
    degenerate edge, across it only.
    """
    u0, u1, v0, v1 = nb.surface_domain(srf)
    u, v = params[:, 0].copy(), params[:, 1].copy()
    _, su, sv = nb.surface_partials(srf, u, v)
    su, sv = nb.pad3(su), nb.pad3(sv)
    scale = max(float(np.linalg.norm(su, axis=1).max(initial=0.0)),
                float(np.linalg.norm(sv, axis=1).max(initial=0.0)), 1e-300)

    def off_the_pole(bad: np.ndarray) -> np.ndarray:
        dead_u = np.linalg.norm(su[bad], axis=1) < 1e-8 * scale
        eps_u, eps_v = 1e-8 * (u1 - u0), 1e-8 * (v1 - v0)
        ub, vb = u[bad], v[bad]
        # move off the collapsed edge: along v when dS/du vanished, else along u
        vb = np.where(dead_u, vb + np.where(vb > 0.5 * (v0 + v1), -eps_v, eps_v), vb)
        ub = np.where(~dead_u, ub + np.where(ub > 0.5 * (u0 + u1), -eps_u, eps_u), ub)
        return _raw_normals(srf, ub, vb)

    return _unit_normals(su, sv, off_the_pole)


def _raw_normals(srf: Surface, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    _, su, sv = nb.surface_partials(srf, u, v)
    return np.cross(nb.pad3(su), nb.pad3(sv))


def surface_grid_normals(srf: Surface, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Unit normals dS/du x dS/dv on the grid u x v: (len(v), len(u), 3), by two grid
    evaluations of the partials (points where a partial vanishes, as
    ``surface_normals`` does them)."""
    u = np.asarray(u, dtype=np.float64).reshape(-1)
    v = np.asarray(v, dtype=np.float64).reshape(-1)
    rat = ptype_rational(srf.ptype)
    a = nb.surface_grid_raw(srf, u, v)
    au = nb.surface_grid_raw(srf, u, v, 1, 0)
    av = nb.surface_grid_raw(srf, u, v, 0, 1)
    if rat:
        w = a[..., :1]
        pt = a[..., 1:] / w
        su, sv = (au[..., 1:] - au[..., :1] * pt) / w, (av[..., 1:] - av[..., :1] * pt) / w
    else:
        su, sv = au, av
    su, sv = nb.pad3(su.reshape(-1, su.shape[-1])), nb.pad3(sv.reshape(-1, sv.shape[-1]))
    uu, vv = np.meshgrid(u, v)
    grid = np.stack([uu.reshape(-1), vv.reshape(-1)], axis=1)
    n = _unit_normals(su, sv, lambda bad: _param_normals(srf, grid[bad]))
    return n.reshape(len(v), len(u), 3)


def isocurve_normals(srf: Surface, n_u: int, n_v: int, n_samples: int) -> np.ndarray:
    """(P, 3) unit normals at the points ``surface_isocurves`` gives, in its order."""
    uu, vv, su, sv = _isocurve_values(srf, n_u, n_v, n_samples)
    chunks = []
    if len(uu):
        chunks.append(np.swapaxes(surface_grid_normals(srf, uu, sv), 0, 1).reshape(-1, 3))
    if len(vv):
        chunks.append(surface_grid_normals(srf, su, vv).reshape(-1, 3))
    return np.concatenate(chunks) if chunks else np.zeros((0, 3))


def isocurve_side_normals(srf: Surface, n_u: int, n_v: int, n_samples: int
                          ) -> tuple[np.ndarray, np.ndarray]:
    """``isocurve_normals`` a hair before and after each isocurve's constant parameter:
    on a crease (a C0 knot line) the two sides' normals, elsewhere twice the same."""
    uu, vv, su, sv = _isocurve_values(srf, n_u, n_v, n_samples)
    u0, u1, v0, v1 = nb.surface_domain(srf)
    du, dv = 1e-7 * (u1 - u0), 1e-7 * (v1 - v0)
    out = []
    for s in (-1.0, 1.0):
        chunks = []
        if len(uu):
            cu = np.clip(uu + s * du, u0, u1)
            chunks.append(np.swapaxes(surface_grid_normals(srf, cu, sv), 0, 1).reshape(-1, 3))
        if len(vv):
            cv = np.clip(vv + s * dv, v0, v1)
            chunks.append(surface_grid_normals(srf, su, cv).reshape(-1, 3))
        out.append(np.concatenate(chunks) if chunks else np.zeros((0, 3)))
    return out[0], out[1]


def surface_normals(srf: Surface, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Unit surface normals at paired parameters (N, 3)."""
    return _param_normals(srf, np.stack([np.asarray(u, float).reshape(-1),
                                         np.asarray(v, float).reshape(-1)], axis=1))


def freeform_polylines(obj: Curve | Surface, resolution: int) -> PolyObj:
    """Polylines for gpolyline: a curve as one polyline, a surface as isocurves."""
    res = max(int(resolution), 2)
    if isinstance(obj, Curve):
        k, kn, p = nb.curve_arrays(obj)
        t = _span_params(kn, k, p.shape[0], max(2, res // 2))
        pts = nb.pad3(nb.curve_eval(obj, t))
        return PolyObj("polylines", pts, [0, len(pts)], np.arange(len(pts)))
    n_iso = max(2, res // 2)
    (ku, kv), tu, tv, p = nb.surface_arrays(obj)
    ns = max(res, 2 * max(p.shape[0], p.shape[1]))
    pts, off = surface_isocurves(obj, n_iso, n_iso, ns)
    return PolyObj("polylines", pts, off, np.arange(len(pts)))
