"""Boolean set operations on polygonal solids through manifold3d.

Each operand is checked and converted once: triangulated, welded, its edges
counted (so an open or non-manifold mesh gets an error that says what is
wrong and with which operand), then handed to manifold3d as a 64-bit mesh so
coordinates keep double precision.  manifold3d never raises: after every
construction and operation its ``status()`` is checked.

Inside-out operands (negative volume, e.g. ``-a``) are complements, as in
IRIT: ``a * -b`` is ``a - b``.  Every combination of plain and inside-out
operands is rewritten to an operation on plain solids, flipping the result
when it is itself a complement.

Provenance: each operand is one triangle run with its own reserved
``run_original_id``, and each triangle's ``face_id`` is its input face (its
polygon, or for an operand that is itself a Boolean result the smallest
polygon of the triangles joined to it through internal edges);
manifold3d keeps both through the operation, so the result knows for every
face which operand and which input polygon it came from.  ``source`` of the
result numbers operands left to right, continuing an operand's own
numbering, so ``(a + b) + c`` gives 0, 1, 2.  Edges between two
triangles from the same input face are flagged ``internal``.

IRIT also accepts open operands (an uncapped cylinder, a lone polygon, a
surface patch), as long as the curves where the two surfaces cross are
closed: ``openbool.open_boolean`` closes them with caps (openclose), lets manifold3d
split and side every piece, and leaves the caps out, as IRIT's result has
only the operands' own faces.  Such a result is open and read back at once.

Results stay manifold3d's own objects (``LazySolid``) until something needs their
polygons (drawing, saving, measuring, printing, a changed array): a running
``m = m + ...`` builds one CSG tree, which manifold3d evaluates once, and the
polygons come back once, with every leaf operand's provenance, exactly as a
batch of the same operations would give them.

``intersection_curves`` gives IRIT's InterCrv result: the edges where the
operands' boundaries cross, chained into polylines.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np

from ..lang import progress
from ..model.geom import POLYGONS, PolyObj, Surface
from ..model.values import IObj
from . import polyops
from .chains import chain_edges

UNION, INTERSECTION, DIFFERENCE = "union", "intersection", "difference"
_OPS = (UNION, INTERSECTION, DIFFERENCE)
DEFAULT_RESOLUTION = 20


class BooleanError(polyops.GeometryError):
    """A Boolean operand or result is unusable; the message names the operand.

    ``operand`` is the 0-based position of the operand at fault, or None.
    """

    def __init__(self, message: str, operand: int | None = None) -> None:
        super().__init__(message)
        self.operand = operand


class _OpenOperand(BooleanError):
    """An operand has boundary edges (it may still be closed by capping planar holes)."""


@dataclass
class _Solid:
    """One operand, ready for manifold3d."""

    manifold: Any
    original_id: int       # the manifold3d run id reserved for this operand
    obj: PolyObj           # the operand as a polygon object (surfaces tessellated)
    planes: np.ndarray     # planes of obj's polygons
    source: np.ndarray     # obj's own per-polygon source numbers (zeros if none)
    inverted: bool         # the operand is inside out (a complement)
    n_keep: int = -1       # polygons after the first n_keep are caps that closed it (-1: none)


@dataclass
class Timing:
    """Where the time of one Boolean went (seconds); pass one in to have it filled."""

    convert_in: float = 0.0    # our checks and conversion, plus building manifold3d's meshes
    manifold: float = 0.0      # manifold3d computing the operation (it is lazy: on read-back)
    convert_out: float = 0.0   # reading the result back into a PolyObj


class _Lazy:
    """What a Boolean result is before its polygons are read back.

    ``recipe`` says how ``manifold`` was built from the operands' own meshes: a leaf
    manifold, ``("op", op, (a, b))`` or ``("add", (a, b, ...))`` of recipes.  A Ctrl-C
    cancels manifold3d's evaluation, and manifold3d keeps every node it was evaluating
    cancelled for good; the tree is then built again from the recipe (``_rebuild``)."""

    __slots__ = ("manifold", "leaves", "complement", "poly", "recipe")

    def __init__(self, manifold: Any, leaves: list[_Solid], complement: bool, recipe: Any) -> None:
        self.manifold = manifold          # the plain solid (the complement of it when complement)
        self.leaves = leaves              # the original operands, left to right
        self.complement = complement
        self.poly: PolyObj | None = None  # the polygons, once read back
        self.recipe = recipe


_ARRAYS = ("verts", "offsets", "index", "planes", "normals", "internal", "source", "rec_attrs",
           "corner_attrs")
_SLOTS = {name: PolyObj.__dict__[name] for name in _ARRAYS}


def _lazy_property(name: str) -> property:
    slot = _SLOTS[name]

    def get(self: "LazySolid") -> Any:
        if not self._filled:
            self.materialize()
        return slot.__get__(self, PolyObj)

    def put(self: "LazySolid", value: Any) -> None:
        if not self._filled:
            self.materialize()
        slot.__set__(self, value)
        self._lazy = None            # the arrays may now differ from the manifold

    return property(get, put)


class LazySolid(PolyObj):
    """A Boolean result held as manifold3d's object; a PolyObj whose arrays are read
    back from it on first use (see the module text)."""

    __slots__ = ("_lazy", "_filled")

    def __init__(self, lazy: _Lazy, first: Any) -> None:
        IObj.__init__(self)
        self.kind = POLYGONS
        self._lazy: _Lazy | None = lazy
        self._filled = False
        if isinstance(first, (PolyObj, Surface)):
            self.copy_attrs_from(first)

    def live(self) -> _Lazy | None:
        """The manifold3d form, while the polygons are still its own."""
        return self._lazy

    def materialize(self) -> None:
        """Read the polygons back (once for every copy of this result)."""
        lazy = self._lazy
        assert lazy is not None
        if lazy.poly is None:
            lazy.poly = _read_back(lazy)
        for name in _ARRAYS:
            _SLOTS[name].__set__(self, getattr(lazy.poly, name))
        self._filled = True

    def copy(self) -> "LazySolid":
        new = object.__new__(LazySolid)
        new.kind = POLYGONS
        new._lazy = self._lazy
        new._filled = self._filled
        if self._filled:
            for name in _ARRAYS:
                _SLOTS[name].__set__(new, _SLOTS[name].__get__(self, PolyObj))
        new.attrs = dict(self.attrs)
        new.name = self.name
        return new


for _name in _ARRAYS:
    setattr(LazySolid, _name, _lazy_property(_name))


def operand_label(i: int, n: int) -> str:
    """How error messages name operand i of n ("left operand", "operand 3")."""
    if n == 2:
        return ("left", "right")[i] + " operand"
    if n == 1:
        return "operand"
    return f"operand {i + 1}"


def _as_polyobj(obj: Any, label: str, i: int, resolution: int) -> PolyObj:
    if isinstance(obj, Surface):
        from . import tessellate  # lazy: written by the freeform side

        res = tessellate.surface_triangles(obj, resolution)
        if isinstance(res, PolyObj):
            poly = res
        else:
            verts, tris = res[0], res[1]
            poly = PolyObj.from_triangles(verts, tris)
        poly.copy_attrs_from(obj)
        return poly
    if not isinstance(obj, PolyObj):
        tname = ("number" if isinstance(obj, (int, float)) else "string" if isinstance(obj, str)
                 else getattr(type(obj), "TYPE_NAME", type(obj).__name__))
        raise BooleanError(f"{label} is a {tname}, not a polygonal solid", i)
    if obj.kind != POLYGONS:
        what = {"polylines": "a polyline object", "points": "a point list"}[obj.kind]
        raise BooleanError(f"{label} is {what}, not a closed solid", i)
    return obj


def _mesh_arrays(obj: PolyObj, label: str, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Welded (V, 3) vertices, (T, 3) triangles and (T,) source polygon of a closed solid."""
    if obj.n_records == 0 or len(obj.index) == 0:
        raise BooleanError(f"{label} is empty", i)
    if not np.all(np.isfinite(obj.verts)):
        raise BooleanError(f"{label} has a vertex with a non-finite coordinate", i)
    corners, src = polyops.triangle_corners(obj)
    tri = PolyObj(POLYGONS, obj.verts, np.arange(0, 3 * len(corners) + 1, 3), obj.index[corners].reshape(-1),
                  source=src)
    welded = polyops.weld(tri)
    boundary, nonmanifold = polyops.edge_stats(welded)
    if boundary:
        # Vertices that differ by rounding only (computed two ways) still belong together.
        lo, hi = welded.verts.min(axis=0), welded.verts.max(axis=0)
        tol = 1e-9 * max(float(np.linalg.norm(hi - lo)), 1e-300)
        welded = polyops.weld(tri, tol)
        boundary, nonmanifold = polyops.edge_stats(welded)
    if boundary:
        raise _OpenOperand(f"{label} is not a closed solid: {boundary} boundary edge"
                           f"{'s' if boundary != 1 else ''} (an open primitive such as a cylinder "
                           "without caps, or a single surface, has no inside)", i)
    if nonmanifold:
        raise BooleanError(f"{label} is not a 2-manifold: {nonmanifold} edge"
                           f"{'s are' if nonmanifold != 1 else ' is'} shared by more than two faces "
                           "or used twice in one direction (inconsistent orientation)", i)
    if welded.n_records == 0:
        raise BooleanError(f"{label} has no area (all its polygons are degenerate)", i)
    assert welded.source is not None  # welding keeps tri's source
    return welded.verts, welded.index.reshape(-1, 3), welded.source.astype(np.int64)


def _mesh_arrays_many(polys: list[PolyObj], labels: list[str]) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """:func:`_mesh_arrays` of several operands at once (one triangulation, weld and edge count).

    Doing the work on the concatenation saves numpy's per-call overhead, which
    dominates for many small operands.  Vertices weld only within an operand.
    An operand that is not clean at once (boundary edges, non-manifold, empty)
    goes through :func:`_mesh_arrays` alone, which fixes rounding or reports it.
    """
    k = len(polys)
    for i, p in enumerate(polys):
        if p.n_records == 0 or len(p.index) == 0 or not np.all(np.isfinite(p.verts)):
            _mesh_arrays(p, labels[i], i)  # raises the right error
    voff = np.cumsum([0] + [len(p.verts) for p in polys])
    roff = np.cumsum([0] + [p.n_records for p in polys])
    coff = np.cumsum([0] + [len(p.index) for p in polys])
    merged = PolyObj(POLYGONS, np.concatenate([p.verts for p in polys]),
                     np.concatenate([[0]] + [p.offsets[1:] + coff[i] for i, p in enumerate(polys)]),
                     np.concatenate([p.index + voff[i] for i, p in enumerate(polys)]))
    corners, src = polyops.triangle_corners(merged)
    tri = PolyObj(POLYGONS, merged.verts, np.arange(0, 3 * len(corners) + 1, 3),
                  merged.index[corners].reshape(-1), source=src)
    vgroup = np.repeat(np.arange(k), np.diff(voff))
    welded, new_group = polyops.weld_groups(tri, vgroup)
    boundary, nonmanifold = polyops.edge_stats_by_group(welded, new_group, k)
    tris = welded.index.reshape(-1, 3)
    tri_group = new_group[tris[:, 0]]
    vstart = np.searchsorted(new_group, np.arange(k + 1))
    tstart = np.searchsorted(tri_group, np.arange(k + 1))  # triangles stay in operand order
    assert welded.source is not None  # welding keeps tri's source
    out = []
    for i in range(k):  # per operand: slicing only
        t = tris[tstart[i]:tstart[i + 1]]
        if boundary[i] or nonmanifold[i] or len(t) == 0:
            out.append(_mesh_arrays(polys[i], labels[i], i))
            continue
        out.append((welded.verts[vstart[i]:vstart[i + 1]], t - vstart[i],
                    welded.source[tstart[i]:tstart[i + 1]].astype(np.int64) - roff[i]))
    return out


def _status_text(status: Any) -> str:
    name = getattr(status, "name", str(status)).split(".")[-1]
    words = {"NotManifold": "is not an oriented 2-manifold",
             "NonFiniteVertex": "has a non-finite vertex",
             "VertexOutOfBounds": "refers to a missing vertex",
             "ResultTooLarge": "is too large for manifold3d"}
    return words.get(name, f"was rejected by manifold3d ({name})")


def _solids(objs: Sequence[Any], resolution: int, task: Any = progress.QUIET) -> list[_Solid]:
    """Check and convert every operand (polygon objects or surfaces)."""
    n = len(objs)
    labels = [operand_label(i, n) for i in range(n)]
    polys = [_as_polyobj(o, labels[i], i, resolution) for i, o in enumerate(objs)]
    arrays = _mesh_arrays_many(polys, labels)
    return [_solid(polys[i], arrays[i], i, labels[i], task) for i in range(n)]


def _solid(poly: PolyObj, arrays: tuple[np.ndarray, np.ndarray, np.ndarray], i: int, label: str,
           task: Any = progress.QUIET, n_keep: int = -1) -> _Solid:
    import manifold3d as m3d  # lazy: heavy import

    verts, tris, src = arrays
    original_id = int(m3d.Manifold.reserve_ids(1))
    # One face id per face, not per triangle: an operand that is itself a Boolean
    # result is triangles joined by internal edges, which must stay internal.
    face_id = np.ascontiguousarray(polyops.internal_face_groups(poly)[src], dtype=np.uint64)
    run_index = np.array([0, 3 * len(tris)], dtype=np.uint64)
    run_id = np.array([original_id], dtype=np.uint32)
    verts64 = np.ascontiguousarray(verts, dtype=np.float64)

    def build(t: np.ndarray) -> Any:
        mesh = m3d.Mesh64(vert_properties=verts64, tri_verts=np.ascontiguousarray(t, dtype=np.uint64),
                          run_index=run_index, run_original_id=run_id, face_id=face_id)
        # (ingesting a big mesh takes long too; the context's ingest gives the same manifold)
        return _cancellable(lambda ctx: m3d.Manifold(mesh) if ctx is None else ctx.from_mesh(mesh),
                            task, f"boolean: {label}")

    man = build(tris)
    if man.status() != m3d.Error.NoError:
        raise BooleanError(f"{label} {_status_text(man.status())}", i)
    vol = man.volume()
    if man.is_empty() or vol == 0.0:
        raise BooleanError(f"{label} encloses no volume", i)
    inverted = vol < 0
    if inverted:
        # Keep the complement's boundary as a plain solid; the operation table below
        # accounts for the complement.
        man = build(tris[:, ::-1])
        if man.status() != m3d.Error.NoError or man.volume() <= 0:
            raise BooleanError(f"{label} is inside out and cannot be flipped", i)
    planes = poly.planes if poly.planes is not None else polyops.compute_planes(poly)
    source = poly.source.astype(np.int64) if poly.source is not None else np.zeros(poly.n_records, np.int64)
    return _Solid(man, original_id, poly, planes, source, inverted, n_keep)


# (op, left inverted, right inverted) -> (op on the plain solids, swap operands, result is a complement)
_COMPLEMENT_TABLE = {
    (UNION, False, False): (UNION, False, False),
    (UNION, False, True): (DIFFERENCE, True, True),        # a + ~b = ~(b - a)
    (UNION, True, False): (DIFFERENCE, False, True),       # ~a + b = ~(a - b)
    (UNION, True, True): (INTERSECTION, False, True),      # ~a + ~b = ~(a * b)
    (INTERSECTION, False, False): (INTERSECTION, False, False),
    (INTERSECTION, False, True): (DIFFERENCE, False, False),  # a * ~b = a - b
    (INTERSECTION, True, False): (DIFFERENCE, True, False),   # ~a * b = b - a
    (INTERSECTION, True, True): (UNION, False, True),          # ~a * ~b = ~(a + b)
    (DIFFERENCE, False, False): (DIFFERENCE, False, False),
    (DIFFERENCE, False, True): (INTERSECTION, False, False),  # a - ~b = a * b
    (DIFFERENCE, True, False): (UNION, False, True),          # ~a - b = ~(a + b)
    (DIFFERENCE, True, True): (DIFFERENCE, True, False),      # ~a - ~b = b - a
}


def _cancellable(call: Callable[[Any], Any], task: Any, label: str) -> Any:
    """``call(ctx)`` in a worker thread under a manifold3d ExecutionContext ``ctx`` while
    this thread waits: manifold3d works in C++, where a Ctrl-C (or --timeout) would wait
    until it is done (16 s for a Boolean at resolution 1500); this way it cancels through
    the context within moments, and the progress line shows the context's own fraction.

    With a manifold3d before 4 (no ExecutionContext) ``call(None)`` runs here, unstoppable."""
    import manifold3d as m3d

    ctx_type = getattr(m3d, "ExecutionContext", None)
    if ctx_type is None:
        return call(None)
    ctx = ctx_type()
    done = threading.Event()
    box: list[Any] = []
    failure: list[BaseException] = []

    def work() -> None:
        try:
            box.append(call(ctx))
        except BaseException as e:  # handed to the waiting thread
            failure.append(e)
        finally:
            done.set()

    task.rename(label)
    task.watch(ctx.progress)
    worker = threading.Thread(target=work, name="irilike-manifold", daemon=True)
    worker.start()
    try:
        while not done.wait(0.1):
            pass
    except BaseException:
        # Ctrl-C or a timeout: cancel, and wait for the worker (it stops in moments;
        # manifold3d must not be left running when the interpreter exits)
        ctx.cancel()
        while not done.is_set():
            try:
                done.wait(0.1)
            except BaseException:  # a second Ctrl-C: still wait for the worker
                continue
        raise
    finally:
        task.watch(None)
    worker.join()
    if failure:
        raise failure[0]
    return box[0]


def _evaluate(result: Any, task: Any = progress.QUIET) -> Any:
    """Run manifold3d's lazy work on ``result`` now (a Boolean is done when first read),
    stoppable (see _cancellable); returns the manifold to read back."""
    def run(ctx: Any) -> Any:
        r = result if ctx is None else result.with_context(ctx)
        r.status()
        return r
    out = _cancellable(run, task, "boolean")
    task.rename("boolean: reading the result")
    return out


def _apply(op: str, a: Any, b: Any) -> Any:
    import manifold3d as m3d

    opt = {UNION: m3d.OpType.Add, INTERSECTION: m3d.OpType.Intersect, DIFFERENCE: m3d.OpType.Subtract}[op]
    return m3d.Manifold.batch_boolean([a, b], opt)


@dataclass
class _Part:
    """An operand as manifold3d sees it: its solid, whether it is a complement, and the
    original operands (leaves) its triangles come from."""

    manifold: Any
    inverted: bool
    leaves: list[_Solid]
    recipe: Any  # how manifold is built (see _Lazy)


def _parts(objs: Sequence[Any], resolution: int, task: Any = progress.QUIET) -> list[_Part]:
    """Every operand ready for manifold3d: Boolean results still in manifold3d's form as
    they are, the others checked and converted (``_solids``)."""
    live = [o.live() if isinstance(o, LazySolid) else None for o in objs]
    if not any(live):
        return [_Part(s.manifold, s.inverted, [s], s.manifold) for s in _solids(objs, resolution, task)]
    n = len(objs)
    labels = [operand_label(i, n) for i in range(n)]
    rest = [i for i, lz in enumerate(live) if lz is None]
    polys = {i: _as_polyobj(objs[i], labels[i], i, resolution) for i in rest}
    # (every operand may be a Boolean result still in manifold3d's form; an open one
    # raises _OpenOperand, and the caller takes the open path)
    arrays = _mesh_arrays_many([polys[i] for i in rest], [labels[i] for i in rest]) if rest else []
    parts = []
    for i, lz in enumerate(live):
        if lz is not None:
            # (an empty result stays an operand, as in IRIT: asking would make manifold3d
            # evaluate every step of a running union at once)
            parts.append(_Part(lz.manifold, lz.complement, lz.leaves, lz.recipe))
        else:
            s = _solid(polys[i], arrays[rest.index(i)], i, labels[i], task)
            parts.append(_Part(s.manifold, s.inverted, [s], s.manifold))
    return parts


def boolean(a: Any, b: Any, op: str, resolution: int = DEFAULT_RESOLUTION,
            timing: Timing | None = None) -> PolyObj:
    """``a op b`` for op in union / intersection / difference; keeps ``a``'s attributes.

    The result is a ``LazySolid``: its polygons are read back when first needed (at
    once when ``timing`` is given, so that it measures every stage)."""
    if op not in _OPS:
        raise ValueError(f"unknown Boolean operation {op!r}")
    t0 = time.perf_counter()
    try:
        with progress.task("boolean: operands") as task:
            pa, pb = _parts([a, b], resolution, task)
    except _OpenOperand:
        from .openbool import open_boolean  # (it imports this module)
        return open_boolean([a, b], op, resolution)
    t1 = time.perf_counter()
    real_op, swap, complement = _COMPLEMENT_TABLE[(op, pa.inverted, pb.inverted)]
    x, y = (pb, pa) if swap else (pa, pb)
    result = _apply(real_op, x.manifold, y.manifold)
    out = LazySolid(_Lazy(result, pa.leaves + pb.leaves, complement, ("op", real_op, (x.recipe, y.recipe))),
                    first=a)
    if timing is not None:
        timing.convert_in = t1 - t0
        _materialize_timed(out, timing)
    return out


def cut(a: Any, b: Any, resolution: int = DEFAULT_RESOLUTION) -> PolyObj:
    """IRIT's Boolean cut ``a / b``: the boundary of ``a`` that lies outside ``b``,
    without ``b``'s faces (so the result is open where ``b`` took a bite).

    Computed as ``a - b`` with the faces that came from ``b`` left out."""
    try:
        pa, pb = _parts([a, b], resolution)
    except _OpenOperand as e:
        if e.operand == 0:
            # an open first operand (a surface, or the result of an earlier cut)
            try:
                from .openbool import cut_open
                return cut_open(_as_polyobj(a, "left operand", 0, resolution),
                                 _as_polyobj(b, "right operand", 1, resolution), e)
            except BooleanError as not_convex:
                if not_convex.operand != 0:
                    raise
        from .openbool import open_boolean
        return open_boolean([a, b], DIFFERENCE, resolution, cut=True)
    real_op, swap, complement = _COMPLEMENT_TABLE[(DIFFERENCE, pa.inverted, pb.inverted)]
    x, y = (pb, pa) if swap else (pa, pb)
    full = _from_manifold(_apply(real_op, x.manifold, y.manifold), pa.leaves + pb.leaves,
                          complement, first=a)
    # source numbers run over a's leaves first, then b's (see _from_manifold)
    wa = sum(int(sd.source.max()) + 1 if len(sd.source) else 1 for sd in pa.leaves)
    assert full.source is not None
    return polyops.select_records(full, full.source < wa)


def _materialize_timed(out: LazySolid, timing: Timing) -> None:
    lazy = out.live()
    assert lazy is not None
    lazy.poly = _read_back(lazy, timing)
    out.materialize()


def union_all(objs: Sequence[Any], resolution: int = DEFAULT_RESOLUTION,
              timing: Timing | None = None) -> PolyObj:
    """The union of many solids in one manifold3d batch operation."""
    import manifold3d as m3d

    objs = list(objs)
    if not objs:
        raise BooleanError("nothing to unite")
    t0 = time.perf_counter()
    try:
        with progress.task("boolean: operands") as task:
            parts = _parts(objs, resolution, task)
    except _OpenOperand:
        # an open operand: one pair at a time, each as IRIT does it (see openbool.open_boolean)
        acc = objs[0]
        for o in objs[1:]:
            acc = boolean(acc, o, UNION, resolution)
        return acc
    t1 = time.perf_counter()
    leaves = [leaf for p in parts for leaf in p.leaves]
    if any(p.inverted for p in parts):
        # Complements do not batch; fold pairwise through the complement table.
        acc, acc_inv, recipe = parts[0].manifold, parts[0].inverted, parts[0].recipe
        for p in parts[1:]:
            real_op, swap, comp = _COMPLEMENT_TABLE[(UNION, acc_inv, p.inverted)]
            x, y = (p.manifold, acc) if swap else (acc, p.manifold)
            acc, acc_inv = _apply(real_op, x, y), comp
            recipe = ("op", real_op, (p.recipe, recipe) if swap else (recipe, p.recipe))
        out = LazySolid(_Lazy(acc, leaves, acc_inv, recipe), first=objs[0])
    else:
        result = m3d.Manifold.batch_boolean([p.manifold for p in parts], m3d.OpType.Add)
        out = LazySolid(_Lazy(result, leaves, False, ("add", tuple(p.recipe for p in parts))),
                        first=objs[0])
    if timing is not None:
        timing.convert_in = t1 - t0
        _materialize_timed(out, timing)
    return out


def _read_back(lazy: _Lazy, timing: Timing | None = None) -> PolyObj:
    """A Boolean result's polygons (manifold3d evaluates it now).  Interrupted (Ctrl-C,
    a time limit), the result is built again from its operands for the next try; a tree
    that holds a node an earlier interruption left cancelled is built again and read."""
    import manifold3d as m3d

    try:
        return _from_manifold(lazy.manifold, lazy.leaves, lazy.complement, first=None, timing=timing)
    except m3d.ManifoldCancelled:
        lazy.manifold = _rebuild(lazy.recipe)
        return _from_manifold(lazy.manifold, lazy.leaves, lazy.complement, first=None, timing=timing)
    except BaseException:
        lazy.manifold = _rebuild(lazy.recipe)
        raise


def _rebuild(recipe: Any) -> Any:
    """The manifold of a recipe (see _Lazy), made anew from the leaves: no node of it is
    shared with the tree built before.  Iterative: a running union is a deep recipe."""
    import manifold3d as m3d

    if type(recipe) is not tuple:
        return recipe
    made: dict[int, Any] = {}
    stack: list[tuple[Any, bool]] = [(recipe, False)]
    while stack:
        node, ready = stack.pop()
        if id(node) in made:
            continue
        kids = node[2] if node[0] == "op" else node[1]
        if not ready:
            stack.append((node, True))
            stack.extend((k, False) for k in kids if type(k) is tuple and id(k) not in made)
            continue
        ms = [made[id(k)] if type(k) is tuple else k for k in kids]
        made[id(node)] = (_apply(node[1], ms[0], ms[1]) if node[0] == "op"
                          else m3d.Manifold.batch_boolean(ms, m3d.OpType.Add))
    return made[id(recipe)]


def _from_manifold(result: Any, solids: list[_Solid], complement: bool, first: Any,
                   timing: Timing | None = None) -> PolyObj:
    """Read the result back (this is when manifold3d does the work, stoppable and with a
    progress line: wherever a LazySolid's polygons are first needed) into a PolyObj."""
    t0 = time.perf_counter()
    mesh = _read_mesh(result, solids, complement)
    t1 = time.perf_counter()
    out = _build_poly(mesh, solids, first)
    if timing is not None:
        timing.manifold = t1 - t0
        timing.convert_out = time.perf_counter() - t1
    return out


@dataclass
class _Mesh:
    """A Boolean result as triangles, each with the operand and input polygon it came from."""

    verts: np.ndarray
    tris: np.ndarray
    operand: np.ndarray   # per triangle: its operand (-1 if unknown)
    poly: np.ndarray      # per triangle: its polygon in that operand
    known: np.ndarray     # per triangle: operand and polygon are known

    def caps(self, solids: list[_Solid]) -> np.ndarray:
        """Per triangle: it comes from a cap that closed an open operand."""
        n_keep = np.array([sd.n_keep if sd.n_keep >= 0 else np.iinfo(np.int64).max for sd in solids])
        return self.known & (self.poly >= n_keep[np.maximum(self.operand, 0)])

    def select(self, keep: np.ndarray) -> "_Mesh":
        return _Mesh(self.verts, self.tris[keep], self.operand[keep], self.poly[keep], self.known[keep])


def _read_mesh(result: Any, solids: list[_Solid], complement: bool) -> _Mesh:
    import manifold3d as m3d

    with progress.task("boolean") as task:
        result = _evaluate(result, task)
        mesh = result.to_mesh64()
    if result.status() != m3d.Error.NoError:
        raise BooleanError(f"the Boolean operation failed in manifold3d: {_status_text(result.status())}")
    verts = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3]
    tris = np.asarray(mesh.tri_verts, dtype=np.int64).reshape(-1, 3)
    if complement:
        tris = tris[:, ::-1]
    poly = np.asarray(mesh.face_id, dtype=np.int64).reshape(-1)
    if len(poly) != len(tris):
        poly = np.zeros(len(tris), dtype=np.int64)
    operand = _triangle_operands(mesh, solids, len(tris))
    npoly = np.array([len(sd.source) for sd in solids])
    known = (operand >= 0) & (poly >= 0)
    known[known] &= poly[known] < npoly[operand[known]]
    return _Mesh(verts, tris, operand, poly, known)


def _build_poly(m: _Mesh, solids: list[_Solid], first: Any) -> PolyObj:
    """The triangles of m as a PolyObj with provenance: source, planes, internal edges."""
    verts, tris, operand, poly, known = m.verts, m.tris, m.operand, m.poly, m.known
    # One table of every operand's polygons: source numbers continue from operand to operand.
    widths = np.array([int(sd.source.max()) + 1 if len(sd.source) else 1 for sd in solids])
    base = np.concatenate([[0], np.cumsum(widths)[:-1]])
    npoly = np.array([len(sd.source) for sd in solids])
    first_poly = np.concatenate([[0], np.cumsum(npoly)[:-1]])
    all_source = np.concatenate([sd.source + base[k] for k, sd in enumerate(solids)] + [np.zeros(1, np.int64)])
    all_planes = np.concatenate([sd.planes for sd in solids] + [np.zeros((1, 4))])
    row = np.where(known, first_poly[np.maximum(operand, 0)] + poly, len(all_source) - 1)
    source = all_source[row]
    planes = all_planes[row].copy()
    # The input polygon each triangle came from, unique across operands (unknown: unique too).
    fid = np.where(known, row, -1 - np.arange(len(row)))
    out = PolyObj.from_triangles(verts, tris)
    # A face keeps its input polygon's plane, flipped when the face now points the other way.
    tri_n = polyops.newell_vectors(out)
    flip = np.einsum("ij,ij->i", tri_n, planes[:, :3]) < 0
    planes[flip] *= -1.0
    missing = ~np.any(planes[:, :3] != 0, axis=1)
    if missing.any():
        planes[missing] = polyops.compute_planes(out)[missing]
    out.planes = planes
    out.source = source.astype(np.int32)
    out.internal = _same_face_edges(tris, fid, operand, planes)
    if isinstance(first, (PolyObj, Surface)):
        out.copy_attrs_from(first)
    return out


def _triangle_operands(mesh: Any, solids: list[_Solid], ntris: int) -> np.ndarray:
    """Per result triangle: the operand it came from (-1 if unknown)."""
    # Runs are contiguous triangle ranges, each from one original mesh (operand).
    run_start = np.asarray(mesh.run_index, dtype=np.int64).reshape(-1) // 3
    run_ids = np.asarray(mesh.run_original_id, dtype=np.int64).reshape(-1)
    ids = np.array([sd.original_id for sd in solids], dtype=np.int64)
    order = np.argsort(ids)
    pos = np.clip(np.searchsorted(ids[order], run_ids), 0, len(ids) - 1)
    run_operand = np.where(ids[order][pos] == run_ids, order[pos], -1)
    run_len = np.diff(run_start)[:len(run_ids)] if len(run_start) > len(run_ids) else np.zeros(len(run_ids), np.int64)
    operand = np.repeat(run_operand, run_len)
    return np.concatenate([operand, np.full(max(ntris - len(operand), 0), -1, np.int64)])[:ntris]


def intersection_curves(a: Any, b: Any, op: str = UNION, resolution: int = DEFAULT_RESOLUTION) -> PolyObj:
    """IRIT's InterCrv mode: where the boundaries of a and b cross, as polylines.

    The Boolean is computed as usual; the result's edges between a triangle
    of ``a`` and one of ``b`` are the intersection curve, chained into
    polylines (closed loops end on their first point).  Empty when the two
    do not meet.
    """
    import manifold3d as m3d


    if op not in _OPS:
        raise ValueError(f"unknown Boolean operation {op!r}")
    with progress.task("boolean: operands") as task:
        try:
            sa, sb = _solids([a, b], resolution, task)
        except _OpenOperand:
            # an open operand (IRIT's contours: a solid against one polygon) is closed by
            # caps, whose crossings are no part of the curves
            from .openbool import open_solids
            sa, sb = open_solids([a, b], resolution, task)
        real_op, swap, _ = _COMPLEMENT_TABLE[(op, sa.inverted, sb.inverted)]
        x, y = (sb, sa) if swap else (sa, sb)
        result = _evaluate(_apply(real_op, x.manifold, y.manifold), task)
    mesh = result.to_mesh64()
    if result.status() != m3d.Error.NoError:
        raise BooleanError(f"the Boolean operation failed in manifold3d: {_status_text(result.status())}")
    verts = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3]
    tris = np.asarray(mesh.tri_verts, dtype=np.int64).reshape(-1, 3)
    operand = _triangle_operands(mesh, [sa, sb], len(tris))
    face = np.asarray(mesh.face_id, dtype=np.int64).reshape(-1)
    if len(face) == len(tris):
        n_keep = np.array([sd.n_keep if sd.n_keep >= 0 else np.iinfo(np.int64).max for sd in (sa, sb)])
        operand = np.where((operand >= 0) & (face >= n_keep[np.maximum(operand, 0)]), -1, operand)
    if len(tris) == 0:
        return PolyObj("polylines", np.zeros((0, 3)), np.zeros(1, np.int64), np.zeros(0, np.int64))
    # manifold3d may split a vertex by property; weld by position so edges match.
    _, vid = np.unique(verts, axis=0, return_inverse=True)
    vid = vid.reshape(-1)
    t = vid[tris]
    ea, eb = t.reshape(-1), np.roll(t, -1, axis=1).reshape(-1)
    owner = np.repeat(operand, 3)
    nv = int(vid.max()) + 1
    key, twin = ea * nv + eb, eb * nv + ea
    order = np.argsort(key, kind="stable")
    pos = np.minimum(np.searchsorted(key[order], twin), len(key) - 1)
    found = key[order][pos] == twin
    other = np.where(found, owner[order][pos], -1)
    # Each crossing edge once: as the triangle of the first operand walks it.
    keep = (owner == 0) & (other == 1)
    coords = np.zeros((nv, 3))
    coords[vid] = verts
    pts, offs = chain_edges(ea[keep], eb[keep], coords)
    out = PolyObj("polylines", pts, offs, np.arange(len(pts), dtype=np.int64))
    if isinstance(a, (PolyObj, Surface)):
        out.copy_attrs_from(a)
    return out


def _same_face_edges(tris: np.ndarray, fid: np.ndarray, operand: np.ndarray | None = None,
                     planes: np.ndarray | None = None) -> np.ndarray:
    """Per corner: the edge to the next corner lies inside one face, so it is not drawn.

    That is, it separates two triangles of one input face, or two coplanar
    triangles from different operands (where coincident faces of the two meet,
    as when a solid loses a piece it had already lost).
    """
    if len(tris) == 0:
        return np.zeros(0, bool)
    a = tris.reshape(-1)
    b = np.roll(tris, -1, axis=1).reshape(-1)
    owner = np.repeat(np.arange(len(tris)), 3)
    nv = int(tris.max()) + 1
    key = a * nv + b
    twin = b * nv + a
    order = np.argsort(key)
    pos = np.searchsorted(key[order], twin)
    pos = np.minimum(pos, len(key) - 1)
    found = key[order][pos] == twin
    other = owner[order][pos]
    same = fid[owner] == fid[other]
    if operand is not None and planes is not None:
        n = planes[:, :3]
        ln = np.linalg.norm(n, axis=1)
        ln[ln == 0] = 1.0
        nu = n / ln[:, None]
        du = planes[:, 3] / ln
        scale = float(np.abs(du).max()) + 1.0
        coplanar = ((np.einsum("ij,ij->i", nu[owner], nu[other]) > 1 - 1e-9)
                    & (np.abs(du[owner] - du[other]) <= 1e-9 * scale))
        same |= (operand[owner] != operand[other]) & coplanar
    return found & same


def inside_out(obj: PolyObj) -> PolyObj:
    """The object with every polygon reversed (planes and normals negated)."""
    if obj.kind != POLYGONS:
        what = {"polylines": "a polyline object", "points": "a point list"}[obj.kind]
        raise BooleanError(f"cannot turn {what} inside out: it has no inside", 0)
    out = polyops.reverse_records(obj)
    if out.planes is not None:
        out.planes = -out.planes
    if out.normals is not None:
        out.normals = -out.normals
    return out


def merge(a: PolyObj, b: PolyObj) -> PolyObj:
    """IRIT's ``a ^ b``: both polygon sets in one object, without intersecting them."""
    for i, o in enumerate((a, b)):
        if not isinstance(o, PolyObj):
            raise BooleanError(f"{operand_label(i, 2)} is not a polygonal object", i)
    try:
        return polyops.merge([a, b])
    except polyops.GeometryError as e:
        raise BooleanError(str(e)) from None
