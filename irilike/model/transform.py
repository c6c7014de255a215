"""4x4 row-vector matrices (p' = p * M, IRIT's convention) and their application."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from .geom import Curve, Instance, PolyObj, Surface, TrimSurface, Trivar
from .values import CtlPt, IritList, Matrix, Plane, Point, Vector, make_ptype, ptype_dim, ptype_rational


def translate(v: Any) -> np.ndarray:
    m = np.eye(4)
    m[3, :3] = v
    return m


def scale(v: Any) -> np.ndarray:
    return np.diag([v[0], v[1], v[2], 1.0])


def rot_axis(axis: int, degrees: float) -> np.ndarray:
    """Rotation about x (0), y (1) or z (2), counter-clockwise seen from +axis."""
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m = np.eye(4)
    m[i, i] = c
    m[j, j] = c
    m[i, j] = s   # row-vector form: the transpose of the column-vector matrix
    m[j, i] = -s
    return m


def rot_vec(v: Any, degrees: float) -> np.ndarray:
    """Rotation by ``degrees`` about the axis ``v`` through the origin."""
    a = np.asarray(v, dtype=np.float64)
    n = np.linalg.norm(a)
    if n == 0:
        raise ValueError("rotation axis is a zero vector")
    x, y, z = a / n
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    t = 1 - c
    col = np.array([[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
                    [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
                    [t * x * z - s * y, t * y * z + s * x, t * z * z + c]])
    m = np.eye(4)
    m[:3, :3] = col.T
    return m


def apply_points(m: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Transform (N, 3) points, dividing by w when the matrix is projective."""
    h = pts @ m[:3, :] + m[3, :]
    w = h[:, 3:4]
    if np.all(w == 1.0):
        return h[:, :3]
    return h[:, :3] / w


def apply_vectors(m: np.ndarray, vecs: np.ndarray) -> np.ndarray:
    return vecs @ m[:3, :3]


def apply_normals(m: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Normals go by the inverse transpose; result renormalized."""
    try:
        inv = np.linalg.inv(m[:3, :3])
    except np.linalg.LinAlgError:
        return normals
    n = normals @ inv.T
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, ln, out=np.zeros_like(n), where=ln > 0)


def apply_planes(m: np.ndarray, planes: np.ndarray) -> np.ndarray:
    """Planes (a, b, c, d) as row 4-vectors transform by inverse(M) applied on the right side."""
    inv = np.linalg.inv(m)
    return planes @ inv.T


def apply_ctlpts(m: np.ndarray, ptype: str, pts: np.ndarray) -> tuple[str, np.ndarray]:
    """Transform control points of any type; lower dimensions become 3D."""
    dim = ptype_dim(ptype)
    rat = ptype_rational(ptype)
    n = pts.shape[0]
    if rat:
        w = pts[:, :1]
        xyz = np.zeros((n, 3))
        xyz[:, :min(dim, 3)] = pts[:, 1:1 + min(dim, 3)]
        h = np.concatenate([xyz, w], axis=1) @ m  # homogeneous, exact for rational forms
        out = np.concatenate([h[:, 3:4], h[:, :3]], axis=1)
        if dim > 3:
            out = np.concatenate([out, pts[:, 4:]], axis=1)
        return make_ptype(max(dim, 3), True), out
    xyz = np.zeros((n, 3))
    xyz[:, :min(dim, 3)] = pts[:, :min(dim, 3)]
    if np.allclose(m[:, 3], [0, 0, 0, 1]):
        out = xyz @ m[:3, :3] + m[3, :3]
        if dim > 3:
            out = np.concatenate([out, pts[:, 3:]], axis=1)
        return make_ptype(max(dim, 3), False), out
    # A projective matrix turns a polynomial form rational.
    h = np.concatenate([xyz, np.ones((n, 1))], axis=1) @ m
    return "P3", np.concatenate([h[:, 3:4], h[:, :3]], axis=1)


def transform(obj: Any, mat: Matrix | np.ndarray) -> Any:
    """``obj * mat`` for every transformable value; lists recursively."""
    m = mat.m if isinstance(mat, Matrix) else mat
    if isinstance(obj, Point):
        out = obj.copy()
        out.xyz = apply_points(m, obj.xyz[None])[0]
        return out
    if isinstance(obj, Vector):
        vec = obj.copy()
        vec.xyz = apply_vectors(m, obj.xyz[None])[0]
        return vec
    if isinstance(obj, Plane):
        pln = obj.copy()
        pln.xyz = apply_planes(m, obj.xyz[None])[0]
        return pln
    if isinstance(obj, CtlPt):
        cpt = obj.copy()
        cpt.ptype, c = apply_ctlpts(m, obj.ptype, obj.coords[None])
        cpt.coords = c[0]
        return cpt
    if isinstance(obj, Matrix):
        mx = obj.copy()
        mx.m = obj.m @ m
        return mx
    if isinstance(obj, PolyObj):
        poly = obj.copy()
        poly.verts = apply_points(m, obj.verts)
        if abs(np.linalg.det(m[:3, :3])) < 1e-300:
            # A flattening matrix (IRIT allows it): normals and planes are undefined
            # through it, so they are dropped and recomputed from the flat polygons.
            poly.normals = None
            poly.planes = None
        else:
            if obj.normals is not None:
                poly.normals = apply_normals(m, obj.normals)
            if obj.planes is not None:
                poly.planes = apply_planes(m, obj.planes)
        if np.linalg.det(m[:3, :3]) < 0 and obj.kind == "polygons":
            poly.index, poly.normals, poly.internal = _reverse_records(poly)
        return poly
    if isinstance(obj, Curve):
        crv = obj.copy()
        crv.ptype, crv.ctlpts = apply_ctlpts(m, obj.ptype, obj.ctlpts)
        return crv
    if isinstance(obj, Surface):
        srf = obj.copy()
        nv, nu, _ = obj.ctlpts.shape
        srf.ptype, flat = apply_ctlpts(m, obj.ptype, obj.ctlpts.reshape(nv * nu, -1))
        srf.ctlpts = flat.reshape(nv, nu, -1)
        return srf
    if isinstance(obj, TrimSurface):  # the loops live in parameter space: unmoved
        ts = obj.copy()
        ts.surface = transform(obj.surface, m)
        return ts
    if isinstance(obj, Trivar):
        tv = obj.copy()
        nw, nv, nu, _ = obj.ctlpts.shape
        _, flat = apply_ctlpts(m, obj.ptype, obj.ctlpts.reshape(nw * nv * nu, -1))
        # unlike a curve's or a surface's, IRIT keeps a trivariate's point type (an E1
        # scalar field moved by tx(1) stays E1, its value shifted): the leading columns
        tv.ctlpts = np.ascontiguousarray(flat[:, :obj.ctlpts.shape[-1]]).reshape(nw, nv, nu, -1)
        return tv
    if isinstance(obj, Instance):  # IRIT keeps an instance's matrix as it is (checked)
        return obj.copy()
    if isinstance(obj, IritList):
        lst = IritList(transform(v, m) for v in obj.items)
        lst.attrs = dict(obj.attrs)
        lst.name = obj.name
        return lst
    raise TypeError(type(obj).__name__)


def _reverse_records(p: PolyObj) -> tuple[np.ndarray, Any, Any]:
    """Reverse every polygon's vertex order (a mirror flips orientation)."""
    counts = np.diff(p.offsets)
    starts = np.repeat(p.offsets[:-1], counts)
    pos = np.arange(len(p.index)) - starts
    rev = starts + (np.repeat(counts, counts) - 1 - pos)
    idx = p.index[rev]
    normals = None if p.normals is None else p.normals[rev]
    internal = None
    if p.internal is not None:
        internal = _shift_internal(p.internal, rev, starts, counts)
    return idx, normals, internal


def _shift_internal(internal: np.ndarray, rev: np.ndarray, starts: np.ndarray,
                    counts: np.ndarray) -> np.ndarray:
    # After reversal, new corner j holds old corner rev[j]; the edge from new j to
    # new j+1 is the old edge from rev[j+1] to rev[j], which old corner rev[j+1] owns.
    reps = np.repeat(counts, counts)
    pos = np.arange(len(rev)) - starts
    nxt = starts + (pos + 1) % reps
    return internal[rev[nxt]]
