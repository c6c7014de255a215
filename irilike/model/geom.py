"""Geometric objects: polygonal objects, curves and surfaces, held as arrays.

PolyObj
    ``kind`` is "polygons", "polylines" or "points".  ``verts`` (N, 3) float64
    holds shared vertices; the records (polygons, polylines or point lists)
    are CSR index lists: record i is ``verts[index[offsets[i]:offsets[i+1]]]``.
    Polygons are implicitly closed (the last vertex joins the first) and
    oriented counter-clockwise seen from outside.  Optional per-record and
    per-corner arrays (a *corner* is one entry of ``index``):

    - ``planes`` (M, 4): the plane of each polygon (a, b, c, d);
    - ``normals`` (K, 3): a normal per corner (IRIT keeps normals per vertex
      of each polygon, so they live on corners);
    - ``internal`` (K,) bool: the edge from this corner to the next one is an
      internal edge (made by a Boolean or by tessellation);
    - ``source`` (M,) int32: which Boolean operand each polygon came from;
    - ``rec_attrs`` / ``corner_attrs``: sparse dicts {i: {lower: (name, v)}}
      of other attributes, kept so that data files round-trip.

Curve
    ``order`` k, ``ptype`` ("E3", "P2", ...), ``ctlpts`` (n, w) with w =
    ptype_width(ptype) (for P types column 0 is the weight and the others are
    weighted coordinates), ``knots`` (n + k,) or None for a Bezier curve,
    ``periodic``: then ``knots`` has n + 2k - 1 entries and the first k - 1
    control points wrap around.

Surface
    ``orders`` (ku, kv), ``ptype``, ``ctlpts`` (nv, nu, w): row j is
    ctlpts[j], u varying fastest as in IRIT's files; ``knots_u``/``knots_v``
    (None for Bezier), ``periodic_u``/``periodic_v``.

TrimSurface, Trivar
    A surface with trimming loops in its parameter space; a trivariate volume.

Instance
    A reference by name to another variable's object, with a matrix.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .values import IObj, ptype_width

POLYGONS, POLYLINES, POINTS = "polygons", "polylines", "points"


def _bbox_text(pts: np.ndarray) -> str:
    if pts.size == 0:
        return "empty"
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return "bbox [" + ", ".join(f"{a:.4g}..{b:.4g}" for a, b in zip(lo, hi)) + "]"


class PolyObj(IObj):
    """A set of polygons, polylines or point lists sharing a vertex array."""

    TYPE_NAME = "poly"
    __slots__ = ("kind", "verts", "offsets", "index", "planes", "normals", "internal",
                 "source", "rec_attrs", "corner_attrs")

    def __init__(self, kind: str, verts: Any, offsets: Any, index: Any, *,
                 planes: Any = None, normals: Any = None, internal: Any = None,
                 source: Any = None, rec_attrs: Mapping | None = None,
                 corner_attrs: dict | None = None) -> None:
        super().__init__()
        if kind not in (POLYGONS, POLYLINES, POINTS):
            raise ValueError(f"bad PolyObj kind {kind!r}")
        self.kind = kind
        self.verts = np.ascontiguousarray(verts, dtype=np.float64).reshape(-1, 3)
        self.offsets = np.ascontiguousarray(offsets, dtype=np.int64).reshape(-1)
        self.index = np.ascontiguousarray(index, dtype=np.int64).reshape(-1)
        self.planes = None if planes is None else np.asarray(planes, dtype=np.float64).reshape(-1, 4)
        self.normals = None if normals is None else np.asarray(normals, dtype=np.float64).reshape(-1, 3)
        self.internal = None if internal is None else np.asarray(internal, dtype=bool).reshape(-1)
        self.source = None if source is None else np.asarray(source, dtype=np.int32).reshape(-1)
        self.rec_attrs = rec_attrs
        self.corner_attrs = corner_attrs

    @classmethod
    def from_arrays(cls, kind: str, verts: np.ndarray, offsets: np.ndarray, index: np.ndarray, *,
                    planes: np.ndarray | None = None, normals: np.ndarray | None = None,
                    internal: np.ndarray | None = None, rec_attrs: Mapping | None = None,
                    corner_attrs: dict | None = None) -> "PolyObj":
        """Like the constructor, for arrays already of the right types and shapes (a
        reader making many objects from slices of its arrays: no conversions)."""
        obj = cls.__new__(cls)
        obj.attrs, obj.name = {}, None
        obj.kind, obj.verts, obj.offsets, obj.index = kind, verts, offsets, index
        obj.planes, obj.normals, obj.internal, obj.source = planes, normals, internal, None
        obj.rec_attrs, obj.corner_attrs = rec_attrs, corner_attrs
        return obj

    @classmethod
    def from_records(cls, kind: str, records: list[Any], **kw: Any) -> "PolyObj":
        """Build from a list of (n_i, 3) vertex arrays, one per record (no sharing)."""
        recs = [np.asarray(r, dtype=np.float64).reshape(-1, 3) for r in records]
        counts = np.array([len(r) for r in recs], dtype=np.int64)
        offsets = np.concatenate([[0], np.cumsum(counts)])
        verts = np.concatenate(recs) if recs else np.zeros((0, 3))
        return cls(kind, verts, offsets, np.arange(len(verts)), **kw)

    @classmethod
    def from_triangles(cls, verts: Any, faces: Any, **kw: Any) -> "PolyObj":
        """Build a polygonal object from a (V, 3) vertex and (F, 3) face array."""
        faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        offsets = np.arange(0, 3 * len(faces) + 1, 3, dtype=np.int64)
        return cls(POLYGONS, verts, offsets, faces.reshape(-1), **kw)

    @property
    def n_records(self) -> int:
        return len(self.offsets) - 1

    def record(self, i: int) -> np.ndarray:
        return self.verts[self.index[self.offsets[i]:self.offsets[i + 1]]]

    def records(self) -> list[np.ndarray]:
        return [self.record(i) for i in range(self.n_records)]

    def counts(self) -> np.ndarray:
        return np.diff(self.offsets)

    def is_triangles(self) -> bool:
        return self.kind == POLYGONS and bool(np.all(self.counts() == 3))

    def summary(self) -> str:
        what = {POLYGONS: "polygon", POLYLINES: "polyline", POINTS: "point list"}[self.kind]
        m = self.n_records
        return (f"poly object: {m} {what}{'s' if m != 1 else ''}, "
                f"{len(self.verts)} vertices, {_bbox_text(self.verts)}")


class Curve(IObj):
    """A Bezier or B-spline curve, possibly rational."""

    TYPE_NAME = "curve"
    __slots__ = ("order", "ptype", "ctlpts", "knots", "periodic")

    def __init__(self, order: int, ptype: str, ctlpts: Any, knots: Any = None,
                 periodic: bool = False) -> None:
        super().__init__()
        self.order = int(order)
        self.ptype = ptype
        self.ctlpts = np.ascontiguousarray(ctlpts, dtype=np.float64).reshape(-1, ptype_width(ptype))
        self.knots = None if knots is None else np.ascontiguousarray(knots, dtype=np.float64).reshape(-1)
        self.periodic = bool(periodic)

    @property
    def is_bezier(self) -> bool:
        return self.knots is None

    @property
    def n(self) -> int:
        return len(self.ctlpts)

    def summary(self) -> str:
        kind = "Bezier" if self.is_bezier else ("periodic B-spline" if self.periodic else "B-spline")
        return f"{kind} curve: order {self.order}, {self.n} control points of type {self.ptype}"

    def __eq__(self, other: object) -> bool:
        return (type(other) is Curve and other.order == self.order and other.ptype == self.ptype
                and other.periodic == self.periodic and other.ctlpts.shape == self.ctlpts.shape
                and bool(np.allclose(other.ctlpts, self.ctlpts, atol=1e-10, rtol=0))
                and ((other.knots is None and self.knots is None)
                     or (other.knots is not None and self.knots is not None
                         and other.knots.shape == self.knots.shape
                         and bool(np.allclose(other.knots, self.knots, atol=1e-10, rtol=0)))))

    __hash__ = None  # type: ignore[assignment]


class Surface(IObj):
    """A Bezier or B-spline tensor-product surface, possibly rational."""

    TYPE_NAME = "surface"
    __slots__ = ("orders", "ptype", "ctlpts", "knots_u", "knots_v", "periodic_u", "periodic_v")

    def __init__(self, orders: tuple[int, int], ptype: str, ctlpts: Any, knots_u: Any = None,
                 knots_v: Any = None, periodic_u: bool = False, periodic_v: bool = False) -> None:
        super().__init__()
        self.orders = (int(orders[0]), int(orders[1]))
        self.ptype = ptype
        a = np.ascontiguousarray(ctlpts, dtype=np.float64)
        self.ctlpts = a.reshape(a.shape[0], a.shape[1], ptype_width(ptype))
        self.knots_u = None if knots_u is None else np.ascontiguousarray(knots_u, dtype=np.float64).reshape(-1)
        self.knots_v = None if knots_v is None else np.ascontiguousarray(knots_v, dtype=np.float64).reshape(-1)
        self.periodic_u = bool(periodic_u)
        self.periodic_v = bool(periodic_v)

    @property
    def is_bezier(self) -> bool:
        return self.knots_u is None and self.knots_v is None

    @property
    def size(self) -> tuple[int, int]:
        """(nu, nv): control points along u and along v."""
        return self.ctlpts.shape[1], self.ctlpts.shape[0]

    def summary(self) -> str:
        kind = "Bezier" if self.is_bezier else "B-spline"
        nu, nv = self.size
        return (f"{kind} surface: orders {self.orders[0]}x{self.orders[1]}, "
                f"{nu}x{nv} control points of type {self.ptype}")

    def __eq__(self, other: object) -> bool:
        def same(a: Any, b: Any) -> bool:
            if a is None or b is None:
                return a is None and b is None
            return a.shape == b.shape and bool(np.allclose(a, b, atol=1e-10, rtol=0))
        return (type(other) is Surface and other.orders == self.orders and other.ptype == self.ptype
                and same(other.ctlpts, self.ctlpts) and same(other.knots_u, self.knots_u)
                and same(other.knots_v, self.knots_v)
                and (other.periodic_u, other.periodic_v) == (self.periodic_u, self.periodic_v))

    __hash__ = None  # type: ignore[assignment]


class TrimSurface(IObj):
    """A surface trimmed by closed loops in its parameter space.

    ``surface`` is the untrimmed Surface; ``loops`` a list of trimming loops, each a
    list of curves (segments joined end to end) whose first two coordinates are
    (u, v) in the surface's domain.  The trimmed surface is what lies inside an odd
    number of loops (the outer loop and its holes).
    """

    TYPE_NAME = "trimmed surface"
    __slots__ = ("surface", "loops")

    def __init__(self, surface: Surface, loops: list[list[Curve]]) -> None:
        super().__init__()
        self.surface = surface
        self.loops = [list(loop) for loop in loops]

    def summary(self) -> str:
        n = len(self.loops)
        return f"trimmed {self.surface.summary()}, {n} trimming loop{'s' if n != 1 else ''}"

    def __eq__(self, other: object) -> bool:
        return (type(other) is TrimSurface and other.surface == self.surface
                and len(other.loops) == len(self.loops)
                and all(len(a) == len(b) and all(x == y for x, y in zip(a, b))
                        for a, b in zip(other.loops, self.loops)))

    __hash__ = None  # type: ignore[assignment]


class Trivar(IObj):
    """A Bezier or B-spline trivariate (a tensor-product volume), possibly rational.

    ``ctlpts`` (nw, nv, nu, w): u varies fastest, then v, then w, as in IRIT's
    files; ``knots`` holds three knot vectors (all None for a Bezier trivariate)
    and ``periodic`` three flags.
    """

    TYPE_NAME = "trivariate"
    __slots__ = ("orders", "ptype", "ctlpts", "knots", "periodic")

    def __init__(self, orders: tuple[int, int, int], ptype: str, ctlpts: Any,
                 knots: tuple[Any, Any, Any] | None = None,
                 periodic: tuple[bool, bool, bool] = (False, False, False)) -> None:
        super().__init__()
        self.orders = tuple(int(k) for k in orders)
        self.ptype = ptype
        a = np.ascontiguousarray(ctlpts, dtype=np.float64)
        self.ctlpts = a.reshape(a.shape[0], a.shape[1], a.shape[2], ptype_width(ptype))
        kv = knots if knots is not None else (None, None, None)
        self.knots = tuple(None if k is None else np.ascontiguousarray(k, dtype=np.float64).reshape(-1)
                           for k in kv)
        self.periodic = tuple(bool(p) for p in periodic)

    @property
    def is_bezier(self) -> bool:
        return all(k is None for k in self.knots)

    @property
    def size(self) -> tuple[int, int, int]:
        """(nu, nv, nw): control points along u, v and w."""
        nw, nv, nu, _ = self.ctlpts.shape
        return nu, nv, nw

    def summary(self) -> str:
        kind = "Bezier" if self.is_bezier else "B-spline"
        return (f"{kind} trivariate: orders {'x'.join(map(str, self.orders))}, "
                f"{'x'.join(map(str, self.size))} control points of type {self.ptype}")

    def __eq__(self, other: object) -> bool:
        def same(a: Any, b: Any) -> bool:
            if a is None or b is None:
                return a is None and b is None
            return a.shape == b.shape and bool(np.allclose(a, b, atol=1e-10, rtol=0))
        return (type(other) is Trivar and other.orders == self.orders and other.ptype == self.ptype
                and same(other.ctlpts, self.ctlpts) and other.periodic == self.periodic
                and all(same(a, b) for a, b in zip(other.knots, self.knots)))

    __hash__ = None  # type: ignore[assignment]


class Instance(IObj):
    """IRIT's instance: the object a variable holds, named by ``ref``, placed by the
    row-vector matrix ``m`` (4, 4).  The reference is by name, looked up when the
    instance is used (drawn, measured), so a changed original changes every instance."""

    TYPE_NAME = "instance"
    __slots__ = ("ref", "m")

    def __init__(self, ref: str, m: Any) -> None:
        super().__init__()
        self.ref = ref
        self.m = np.asarray(m, dtype=np.float64).reshape(4, 4)

    def summary(self) -> str:
        return f"instance of '{self.ref}'"

    def __eq__(self, other: object) -> bool:
        return (type(other) is Instance and other.ref.lower() == self.ref.lower()
                and bool(np.allclose(self.m, other.m, atol=1e-10, rtol=0)))

    __hash__ = None  # type: ignore[assignment]
