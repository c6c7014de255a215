"""Freeforms to polylines and triangles (the contract other modules use).

sample_curve / curve_polyline_adaptive give curve polylines, surface_isocurves
the isoparametric curves the illustrator draws, surface_triangles a welded
triangle mesh (watertight for closed surfaces), freeform_polylines what
gpolyline returns.  Every function evaluates through basis matrices: one numpy
computation per curve or surface, no loop per point.
"""
from __future__ import annotations

import numpy as np

from ..model.geom import Curve, PolyObj, Surface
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


def surface_isocurves(srf: Surface, n_u: int, n_v: int, n_samples: int
                      ) -> tuple[np.ndarray, np.ndarray]:
    """n_u curves of constant u and n_v of constant v, each of n_samples points.

    Returns (points (P, 3), offsets (M+1,) int64).  Isocurves are spread evenly
    over the domain including both ends, but a closed direction does not
    repeat its seam curve.
    """
    u0, u1, v0, v1 = nb.surface_domain(srf)
    cu, cv = _boundary_closed(srf)
    ns = max(int(n_samples), 2)
    chunks = []
    if n_u > 0:
        uu = np.linspace(u0, u1, n_u + 1)[:-1] if cu else np.linspace(u0, u1, n_u)
        g = nb.pad3(nb.surface_grid(srf, uu, np.linspace(v0, v1, ns)))   # (ns, n_u, 3)
        chunks.append(np.swapaxes(g, 0, 1).reshape(-1, 3))
    if n_v > 0:
        vv = np.linspace(v0, v1, n_v + 1)[:-1] if cv else np.linspace(v0, v1, n_v)
        g = nb.pad3(nb.surface_grid(srf, np.linspace(u0, u1, ns), vv))   # (n_v, ns, 3)
        chunks.append(g.reshape(-1, 3))
    pts = np.concatenate(chunks) if chunks else np.zeros((0, 3))
    m = pts.shape[0] // ns
    return pts, np.arange(0, (m + 1) * ns, ns, dtype=np.int64)


def _grid_params(srf: Surface, resolution: int) -> tuple[np.ndarray, np.ndarray]:
    """Sample parameters per direction: every knot, resolution/2 steps per span, but
    about 2 * resolution steps in all when there are many spans."""
    (ku, kv), tu, tv, p = nb.surface_arrays(srf)

    def params(kn: np.ndarray, k: int, n: int) -> np.ndarray:
        t0, t1 = nb.domain(kn, k, n)
        spans = max(1, np.unique(kn[(kn >= t0) & (kn <= t1)]).shape[0] - 1)
        per = max(1, min(max(2, resolution // 2), -(-2 * resolution // spans)))
        return _span_params(kn, k, n, per)

    return params(tu, ku, p.shape[1]), params(tv, kv, p.shape[0])


def surface_triangles(srf: Surface, resolution: int, normals: bool = False) -> PolyObj:
    """Triangles of a surface, welded along closed seams and at poles.

    Orientation follows dS/du x dS/dv; a closed (watertight) result is turned
    outward (positive volume) so it is usable as a Boolean operand.
    """
    u, v = _grid_params(srf, resolution)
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
    flat = P.reshape(-1, 3)
    used, inv = np.unique(tri.reshape(-1), return_inverse=True)
    faces = inv.reshape(-1, 3)
    verts = flat[used]
    uu, vv = np.meshgrid(u, v)
    params = np.stack([uu.reshape(-1)[used], vv.reshape(-1)[used]], axis=1)
    if _is_closed_mesh(faces) and _signed_volume(verts, faces) < 0:
        faces = faces[:, ::-1]
        flip = True
    else:
        flip = False
    out_normals = None
    if normals:
        vn = _param_normals(srf, params)
        if flip:
            vn = -vn
        out_normals = vn[faces.reshape(-1)]
    return PolyObj.from_triangles(verts, faces, normals=out_normals)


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
    n = np.cross(su, sv)
    ln = np.linalg.norm(n, axis=1)
    scale = max(float(np.linalg.norm(su, axis=1).max(initial=0.0)),
                float(np.linalg.norm(sv, axis=1).max(initial=0.0)), 1e-300)
    bad = ln < 1e-10 * scale * scale
    if np.any(bad):
        dead_u = np.linalg.norm(su[bad], axis=1) < 1e-8 * scale
        eps_u, eps_v = 1e-8 * (u1 - u0), 1e-8 * (v1 - v0)
        ub, vb = u[bad], v[bad]
        # move off the collapsed edge: along v when dS/du vanished, else along u
        vb = np.where(dead_u, vb + np.where(vb > 0.5 * (v0 + v1), -eps_v, eps_v), vb)
        ub = np.where(~dead_u, ub + np.where(ub > 0.5 * (u0 + u1), -eps_u, eps_u), ub)
        n[bad] = _raw_normals(srf, ub, vb)
        ln = np.linalg.norm(n, axis=1)
    return n / np.where(ln > 0, ln, 1.0)[:, None]


def _raw_normals(srf: Surface, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    _, su, sv = nb.surface_partials(srf, u, v)
    return np.cross(nb.pad3(su), nb.pad3(sv))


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
