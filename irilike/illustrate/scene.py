"""Algorithm 1: a scene (value tree) to polylines in view space.

Polygonal objects give the boundary of each polygon, every shared edge once
(both copies with ``open_polys``); polylines and points pass as they are;
curves are sampled and surfaces give isocurves in both directions.  Objects
with ``IllustrtNoProcess`` skip the later stages (<= 0 drawn first, > 0
last); ``IllustrtShadeBG`` adds a grey copy drawn behind everything.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np

from ..lang.errors import IritError
from ..model.geom import POINTS, POLYGONS, POLYLINES, Curve, PolyObj, Surface, TrimSurface
from ..model.recattrs import column_or_dicts
from ..model.values import CtlPt, IritList, Matrix, Point, Vector, ptype_dim, ptype_rational, walk
from .decorations import anchor_points, object_decorations
from .options import IllustrtOptions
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
    concat,
)
from .styletable import ObjStyle, StyleTable, style_from_attrs
from .view import to_view


@dataclass
class Scene:
    """Polylines in view space, in four drawing groups, and the style table."""

    pre: PolylineSet       # no-process (<= 0) and shaded backgrounds: drawn first
    main: PolylineSet      # haloed, split and sorted
    waves: PolylineSet     # decorations: sorted with the main set, not trimmed or split
    post: PolylineSet      # no-process (> 0): drawn last
    styles: StyleTable
    matrix: np.ndarray
    counts: dict = field(default_factory=dict)


# polygon boundaries ------------------------------------------------------------------
def _vertex_ids(verts: np.ndarray) -> np.ndarray:
    """Ids equal for coincident vertices (the paper's unique vertex enumeration)."""
    if len(verts) == 0:
        return np.zeros(0, np.int64)
    from ..geom.polyops import position_ids
    return position_ids(np.round(verts, 9))


def polygon_boundaries(p: PolyObj, open_polys: bool = False,
                       show_internal: bool = False, exclude: np.ndarray | None = None,
                       crease: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Boundaries of a polygonal object as polylines, shared edges once.

    ``exclude`` (E, 2, 3): edges (by end positions) left out, e.g. the silhouette
    edges drawn as silhouette records instead.  With ``crease`` (degrees) only the
    edges that carry shape are kept: boundaries and creases, not the edges between
    polygons turning by less than that or sharing their normals (``smooth_edges``).
    Runs of consecutive kept edges of a polygon become one polyline (closed when
    the whole boundary is kept).  Returns (points (P, 3), offsets (R + 1,)).
    """
    counts = p.counts()
    good = counts >= 2
    if not np.all(good):
        p = PolyObj(POLYGONS, p.verts, *_keep_records(p, good),
                    internal=None if p.internal is None else p.internal[_corner_mask(p, good)])
        counts = p.counts()
    k = len(p.index)
    if k == 0:
        return np.zeros((0, 3)), np.zeros(1, np.int64)
    m = len(counts)
    rec = np.repeat(np.arange(m), counts)
    start = p.offsets[:-1][rec]
    cnt = counts[rec]
    pos = np.arange(k) - start
    nxt = start + (pos + 1) % cnt
    ex = np.zeros((0, 3)) if exclude is None else np.asarray(exclude, np.float64).reshape(-1, 3)
    all_ids = _vertex_ids(np.concatenate([p.verts, ex]))
    ids = all_ids[:len(p.verts)][p.index]
    a, b = ids, ids[nxt]
    kept = a != b
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    nid = int(all_ids.max()) + 1
    key = lo * nid + hi
    if len(ex):
        xe = all_ids[len(p.verts):].reshape(-1, 2)  # the excluded edges
        kept &= ~np.isin(key, np.minimum(xe[:, 0], xe[:, 1]) * nid + np.maximum(xe[:, 0], xe[:, 1]))
    if not show_internal and p.internal is not None and np.any(p.internal):
        # an edge is internal when any of its copies says so
        kept &= ~np.isin(key, key[p.internal])
    if crease is not None:
        from ..geom.polyops import smooth_edges
        kept &= ~smooth_edges(p, crease, all_ids[:len(p.verts)])
    if not open_polys:
        _, first = np.unique(np.where(kept, key, -1 - np.arange(k)), return_index=True)
        once = np.zeros(k, dtype=bool)
        once[first] = True
        kept &= once
    # rotate every polygon to start just after its first dropped edge, so that a
    # run never wraps around the polygon's first corner
    big = np.where(~kept, pos, cnt)
    first_bad = np.minimum.reduceat(big, p.offsets[:-1])
    shift = np.where(first_bad >= counts, 0, first_bad + 1)
    order = start + (pos + shift[rec]) % cnt
    kr = kept[order]
    prev = np.concatenate([[False], kr[:-1]])
    prev[pos == 0] = False
    run_start = kr & ~prev
    nxt_k = np.concatenate([kr[1:], [False]])
    nxt_k[pos == cnt - 1] = False
    run_end = kr & ~nxt_k
    e = np.flatnonzero(kr)
    if len(e) == 0:
        return np.zeros((0, 3)), np.zeros(1, np.int64)
    run_id = np.cumsum(run_start)[e] - 1
    n_runs = int(run_start.sum())
    out_pos = np.arange(len(e)) + run_id
    total = len(e) + n_runs
    vidx = np.empty(total, dtype=np.int64)
    vidx[out_pos] = p.index[order[e]]
    last = run_end[e]
    vidx[out_pos[last] + 1] = p.index[nxt[order[e[last]]]]
    run_len = np.bincount(run_id, minlength=n_runs) + 1
    offsets = np.concatenate([[0], np.cumsum(run_len)]).astype(np.int64)
    return p.verts[vidx], offsets


def _corner_mask(p: PolyObj, good: np.ndarray) -> np.ndarray:
    return np.repeat(good, p.counts())


def _keep_records(p: PolyObj, good: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    counts = p.counts()[good]
    return np.concatenate([[0], np.cumsum(counts)]), p.index[_corner_mask(p, good)]


# freeforms -------------------------------------------------------------------------
def _tess():
    try:
        from ..geom import tessellate
    except ImportError:
        raise IritError("illustrating curves and surfaces is not supported yet "
                        "(irilike.geom.tessellate is missing)") from None
    return tessellate


def _euclid(ptype: str, c: np.ndarray) -> np.ndarray:
    c = c.reshape(-1, c.shape[-1])
    dim = min(ptype_dim(ptype), 3)
    out = np.zeros((len(c), 3))
    if ptype_rational(ptype):
        w = np.where(c[:, :1] == 0, 1.0, c[:, :1])
        out[:, :dim] = c[:, 1:1 + dim] / w
    else:
        out[:, :dim] = c[:, :dim]
    return out


def _relative(attrs: dict, key: str) -> float | None:
    item = attrs.get(key)
    if item is None:
        return None
    try:
        v = float(item[1])
    except (TypeError, ValueError):
        raise IritError(f"attribute {item[0]} must be a number") from None
    if not np.isfinite(v) or v <= 0:
        raise IritError(f"attribute {item[0]} must be a positive number")
    return v


# Points one curve or surface may be sampled into (about 0.5 GB of coordinates); the
# request is checked before anything is allocated.
MAX_SAMPLED_POINTS = 20_000_000


def _check_samples(n_points: float, what: str) -> None:
    if n_points > MAX_SAMPLED_POINTS:
        raise IritError(f"{what} would sample {n_points:.3g} points, more than the limit of "
                        f"{MAX_SAMPLED_POINTS:.3g}: lower the illustrt -I (isolines) or -f "
                        "(samples per curve) values")


def curve_polylines(crv: Curve, opts: Any, attrs: dict) -> tuple[np.ndarray, np.ndarray]:
    """A curve sampled (uniform n samples, or adaptive to a tolerance), control polygon on -M."""
    recs = []
    res = _relative(attrs, "crv_resolution") or 1.0
    if opts.draw_surface:
        t = _tess()
        if opts.poly_opti == 0:
            _check_samples(opts.samples * res, f"-f {opts.samples:g} on a curve")
            recs.append(np.asarray(t.sample_curve(crv, max(2, int(opts.samples * res))), float))
        else:
            recs.append(np.asarray(t.curve_polyline_adaptive(crv, opts.samples / res), float))
    if opts.draw_mesh:
        recs.append(_euclid(crv.ptype, crv.ctlpts))
    return _stack(recs)


#: the side mark of a surface's lines that do not lie on it (see ``surface_polylines``)
OFF_SURFACE = 2


def surface_polylines(srf: Surface, opts: Any, attrs: dict,
                      facing: tuple[np.ndarray, int] | None = None
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Isocurves in both directions (-I, scaled by num_of_isolines); control mesh on -M.

    With ``facing`` (a view matrix, and -1 where the occluders' winding turns the
    surface's normals over: ``surface_orientation``) the isocurves are cut where
    the surface turns away from that view (``facing.split_at_contour``); the third
    result gives, per record, the side it shows: +1 near, -1 far, 0 edge-on (all +1
    without it), and ``OFF_SURFACE`` for the control mesh, which is not on the surface.
    An isocurve along a crease shows the side of the nearer of its two faces.  The
    fourth result holds the surface parameters of every point (NaN on the mesh).
    """
    pts_list, off_list, side_list, uv_list = [], [], [], []
    if opts.draw_surface:
        rel = _relative(attrs, "num_of_isolines") or 1.0
        res = _relative(attrs, "crv_resolution") or 1.0
        nu = max(2, int(opts.isolines[0] * rel))
        nv = max(2, int(opts.isolines[1] * rel))
        ns = max(2, int(opts.samples * res)) if opts.poly_opti == 0 else 32
        _check_samples(float(nu + nv) * ns, f"-I {opts.isolines[0]:g}:{opts.isolines[1]:g} with "
                       f"-f {ns} samples on a surface")
        pts, off = _isocurves(srf, nu, nv, ns)
        # the parameters only matter when cutting at the contour (their cost is the isocurves')
        uv = _tess().isocurve_params(srf, nu, nv, ns) if facing is not None else np.full((len(pts), 2), np.nan)
        side = np.ones(len(off) - 1, dtype=np.int8)
        if facing is not None:
            pts, off, side, uv = _cut_at_contour(srf, (nu, nv, ns), pts, off, uv, *facing)
        pts_list.append(pts)
        off_list.append(np.asarray(off, np.int64))
        side_list.append(side)
        uv_list.append(uv)
    if opts.draw_mesh:
        nv_, nu_, _ = srf.ctlpts.shape
        grid = _euclid(srf.ptype, srf.ctlpts).reshape(nv_, nu_, 3)
        rows = [grid[j] for j in range(nv_)] + [grid[:, i] for i in range(nu_)]
        p, o = _stack(rows)
        pts_list.append(p)
        off_list.append(o)
        side_list.append(np.full(len(o) - 1, OFF_SURFACE, dtype=np.int8))
        uv_list.append(np.full((len(p), 2), np.nan))
    pts, off = _merge_csr(pts_list, off_list)
    return (pts, off, np.concatenate(side_list) if side_list else np.zeros(0, dtype=np.int8),
            np.concatenate(uv_list) if uv_list else np.zeros((0, 2)))


def trimmed_polylines(ts: TrimSurface, opts: Any, attrs: dict,
                      facing: tuple[np.ndarray, int] | None = None
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``surface_polylines`` of a trimmed surface: its surface's isocurves cut to the
    trimmed region where they meet the trimming loops, and the loops themselves (on
    the surface, cut at contours as the isocurves are); the control mesh stays whole."""
    from ..geom import trim
    srf = ts.surface
    pts, off, side, uv = surface_polylines(srf, opts, attrs, facing)
    rings = trim.loop_polygons(ts)
    x, off, src, made = trim.clip_polylines(np.concatenate([pts, uv], axis=1), off, slice(3, 5),
                                            rings, side == OFF_SURFACE)
    x[made, :3] = trim.on_surface(srf, x[made, 3:])
    parts, offs, sides = [x], [off], [side[src]]
    if opts.draw_surface and rings:
        buv, boff = trim.boundary_uv(ts, max(2, int(opts.samples)))
        bp = trim.on_surface(srf, buv)
        b = np.concatenate([bp, buv], axis=1)
        if facing is not None:
            from .facing import split_at_contour, view_facing
            matrix, sign = facing
            f = view_facing(bp, _tess().surface_normals(srf, buv[:, 0], buv[:, 1]) * sign, matrix)
            b, boff, bside = split_at_contour(b, boff, f)
        else:
            bside = np.ones(len(boff) - 1, dtype=np.int8)
        parts.append(b)
        offs.append(boff)
        sides.append(bside)
    allp, o = _merge_csr(parts, offs)
    return (np.ascontiguousarray(allp[:, :3]), o, np.concatenate(sides).astype(np.int8),
            np.ascontiguousarray(allp[:, 3:]))


class _IsocurveCache:
    """The isocurves of recently drawn surfaces, by the identity of their arrays.

    A display device draws the same surfaces again at every new view; their isocurves
    do not depend on the view, and the arrays of a model value are never changed in
    place, so the same arrays give the same curves.  Bounded by points held; shared by
    threads (a lock).

    An entry holds its surface's arrays weakly and goes when they do: a surface no value
    refers to any more is never drawn again.  (Entries that held the arrays kept every
    surface drawn, and its curves, until 500 000 points had passed after it: in a session
    that replaces its surfaces, some 40 000 statements of the live view's soak, whose
    resident size crept by about 0.5 MB a minute; benchmarks/README.md.)  The weak
    references' callbacks run in whatever thread frees an array, at any moment, even
    inside this lock: they only note the key, and the next ``get`` drops the entry."""

    MAX_POINTS = 500_000

    def __init__(self) -> None:
        import threading
        from collections import OrderedDict, deque
        self._items: OrderedDict[tuple, tuple[tuple, np.ndarray, np.ndarray]] = OrderedDict()
        self._points = 0
        self._lock = threading.Lock()
        self._dead: deque[tuple] = deque()   # keys whose arrays were freed (appending takes no lock)

    def get(self, srf: Surface, nu: int, nv: int, ns: int) -> tuple[np.ndarray, np.ndarray]:
        arrays = (srf.ctlpts, srf.knots_u, srf.knots_v)
        key = (tuple(id(a) for a in arrays), srf.orders, srf.ptype, srf.periodic_u, srf.periodic_v, nu, nv, ns)
        with self._lock:
            self._drop_dead()
            hit = self._items.get(key)
            if hit is not None and all(_alive_as(r, a) for r, a in zip(hit[0], arrays)):
                self._items.move_to_end(key)
                return hit[1], hit[2]
        pts, off = _tess().surface_isocurves(srf, nu, nv, ns)
        pts = np.asarray(pts, float).reshape(-1, 3)
        off = np.asarray(off, np.int64)
        pts.flags.writeable = False   # shared by every drawing that gets it
        off.flags.writeable = False
        if len(pts) <= self.MAX_POINTS // 4:
            import weakref
            dead = self._dead

            def gone(_ref: Any, key: tuple = key) -> None:
                dead.append(key)
            refs = tuple(None if a is None else weakref.ref(a, gone) for a in arrays)
            with self._lock:
                old = self._items.pop(key, None)
                if old is not None:
                    self._points -= len(old[1])
                self._items[key] = (refs, pts, off)
                self._points += len(pts)
                while self._points > self.MAX_POINTS:
                    _k, (_r, p, _o) = self._items.popitem(last=False)
                    self._points -= len(p)
        return pts, off

    def _drop_dead(self) -> None:
        """Drop the entries whose arrays were freed (under the lock).  A key noted dead may
        have been filled again since by new arrays at the same addresses: that entry stays."""
        while self._dead:
            key = self._dead.popleft()
            hit = self._items.get(key)
            if hit is not None and any(r is not None and r() is None for r in hit[0]):
                del self._items[key]
                self._points -= len(hit[1])

    def held(self) -> tuple[int, int]:
        """Entries and points held now (after dropping those of freed surfaces)."""
        with self._lock:
            self._drop_dead()
            return len(self._items), self._points


def _alive_as(ref: Any, a: Any) -> bool:
    """Whether a weak reference of an entry (None for an absent array) is to ``a``."""
    return a is None if ref is None else ref() is a


_ISOCURVES = _IsocurveCache()


def _isocurves(srf: Surface, nu: int, nv: int, ns: int) -> tuple[np.ndarray, np.ndarray]:
    """``surface_isocurves`` of a surface, from the cache when it was drawn lately."""
    return _ISOCURVES.get(srf, nu, nv, ns)


def _cut_at_contour(srf: Surface, grid: tuple[int, int, int], pts: np.ndarray, off: np.ndarray,
                    uv: np.ndarray, matrix: np.ndarray, sign: int
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Isocurves cut where the surface turns away from the view, with the side each
    piece shows, in the sense of the occluders' winding (``leaf_triangles``), and the
    parameters of the points.  On a crease the nearer face decides (a crease between a
    face turned to the viewer and one turned away is an outline, seen)."""
    from .facing import split_at_contour, view_facing
    n_lo, n_hi = _tess().isocurve_side_normals(srf, *grid)
    f = np.maximum(view_facing(pts, n_lo * sign, matrix), view_facing(pts, n_hi * sign, matrix))
    x, o, side = split_at_contour(np.concatenate([pts, uv], axis=1), off, f)
    return np.ascontiguousarray(x[:, :3]), o, side, np.ascontiguousarray(x[:, 3:])


def _stack(recs: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    recs = [r.reshape(-1, 3) for r in recs if len(r) >= 1]
    if not recs:
        return np.zeros((0, 3)), np.zeros(1, np.int64)
    counts = [len(r) for r in recs]
    return np.concatenate(recs), np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


def _merge_csr(pts: list[np.ndarray], offs: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    if not pts:
        return np.zeros((0, 3)), np.zeros(1, np.int64)
    base = np.cumsum([0] + [len(p) for p in pts[:-1]])
    return (np.concatenate(pts),
            np.concatenate([offs[0][:1]] + [o[1:] + b for o, b in zip(offs, base)]).astype(np.int64))


# the scene --------------------------------------------------------------------------
def leaf_polylines(leaf: Any, attrs: dict, opts: Any,
                   facing: tuple[np.ndarray, int] | None = None
                   ) -> tuple[np.ndarray, np.ndarray, bool, np.ndarray | None, np.ndarray | None]:
    """(points, offsets, is_points, side per record, surface parameters per point) of
    one leaf in object space; None for non-geometry.  Only surfaces given ``facing``
    give sides and parameters (see ``surface_polylines``)."""
    if isinstance(leaf, PolyObj):
        if leaf.kind == POLYGONS:
            p, o = polygon_boundaries(leaf, opts.open_polys, opts.show_internal)
            return p, o, False, None, None
        if leaf.kind == POINTS:
            v = leaf.verts[leaf.index]
            return v, np.arange(len(v) + 1, dtype=np.int64), True, None, None
        return leaf.verts[leaf.index], leaf.offsets.copy(), False, None, None
    if isinstance(leaf, Curve):
        p, o = curve_polylines(leaf, opts, attrs)
        return p, o, False, None, None
    if isinstance(leaf, (Surface, TrimSurface)):
        make = surface_polylines if isinstance(leaf, Surface) else trimmed_polylines
        p, o, side, uv = make(leaf, opts, attrs, facing)  # type: ignore[arg-type]
        return (p, o, False, side, uv) if facing is not None else (p, o, False, None, None)
    if isinstance(leaf, (Point, Vector)):
        return leaf.xyz[None].copy(), np.array([0, 1], np.int64), True, None, None
    if isinstance(leaf, CtlPt):
        return _euclid(leaf.ptype, leaf.coords[None]), np.array([0, 1], np.int64), True, None, None
    return None  # type: ignore[return-value]


def _widen_flags(leaf: PolyObj) -> np.ndarray:
    """Record flags of polylines read back from a data file: trimmed ends ("widenend"
    1 start, 2 end), hidden pieces ("hidden" 1), silhouette pieces ("silhouette" 1)."""
    return _data_file_marks([leaf])[0]


def _trim_distances(leaf: PolyObj) -> np.ndarray | None:
    """End offsets of polylines read back from a data file (illustrt's ``trimstart`` /
    ``trimend``: arc length from a piece back to its trimmed start, on to its trimmed end)."""
    return _data_file_marks([leaf])[1]


def _data_file_marks(leaves: list[PolyObj]) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """What illustrt's data file says of each record of polyline objects read back, all
    records of ``leaves`` end to end: (flags: trimmed ends, hidden and silhouette
    pieces; end offsets (n, 2) or None; dash phases or None).  One pass over every
    record-attribute table."""
    nrec = [leaf.n_records for leaf in leaves]
    first_rec = np.concatenate([[0], np.cumsum(nrec)]).astype(np.int64)
    n = int(first_rec[-1])
    rr: list[int] = []
    kk: list[str] = []
    vv: list[float] = []
    wanted = [k for k, _ in _REC_FLAGS] + list(_REC_COLUMNS)
    for j, leaf in enumerate(leaves):
        table = leaf.rec_attrs
        if not table:
            continue
        base_r = int(first_rec[j])
        for key in wanted:
            r, v = column_or_dicts(table, key)
            if len(r):
                rr.extend((r + base_r).tolist())
                kk.extend([key] * len(r))
                vv.extend(v.tolist())
    flags = np.zeros(n, dtype=FLAG_DTYPE)
    ends = phase = None
    if not rr:
        return flags, ends, phase
    r_a = np.asarray(rr, dtype=np.int64)
    v_a = np.asarray(vv, dtype=np.float64)
    k_a = np.asarray(kk)
    ok = (r_a >= 0) & (r_a < n) & np.isfinite(v_a)
    for key, bit in _REC_FLAGS:
        sel = ok & (k_a == key)
        r, bits = r_a[sel], np.trunc(np.clip(v_a[sel], -2.0 ** 62, 2.0 ** 62)).astype(np.int64)
        if bit is None:
            f = np.where(bits & 1, FLAG_TRIM_START, 0) | np.where(bits & 2, FLAG_TRIM_END, 0)
        else:
            f = np.where(bits != 0, bit, 0)
        np.bitwise_or.at(flags, r, f.astype(FLAG_DTYPE))
    for col, key in enumerate(("trimstart", "trimend")):
        sel = ok & (k_a == key) & (v_a > 0)
        if sel.any():
            if ends is None:
                ends = np.zeros((n, 2))
            ends[r_a[sel], col] = v_a[sel]
    sel = ok & (k_a == "dashphase") & (v_a > 0)
    if sel.any():
        phase = np.zeros(n)
        phase[r_a[sel]] = v_a[sel]
    return flags, ends, phase


def _vertex_points(leaf: Any) -> np.ndarray:
    """Distinct vertices of a polygonal or polyline object (for -p)."""
    if not isinstance(leaf, PolyObj) or len(leaf.index) == 0:
        return np.zeros((0, 3))
    v = leaf.verts[leaf.index]
    keep = np.unique(_vertex_ids(v), return_index=True)[1]
    return v[np.sort(keep)]


class SeededRng:
    """``np.random.default_rng(seed)``, made when first used: importing numpy.random
    costs some 20 ms of a filter's start-up, and most scenes draw nothing at random
    (its numbers are the generator's own: the same sequence)."""

    __slots__ = ("_seed", "_gen")

    def __init__(self, seed: int) -> None:
        self._seed = seed
        self._gen: np.random.Generator | None = None

    def __getattr__(self, name: str) -> Any:
        gen = self._gen
        if gen is None:
            gen = self._gen = np.random.default_rng(self._seed)
        return getattr(gen, name)


def build_scene(value: Any, opts: IllustrtOptions, matrix: np.ndarray,
                rng: np.random.Generator | None = None) -> Scene:
    """Algorithm 1 plus the view transform: the value tree to grouped polylines."""
    rng = rng if rng is not None else cast("np.random.Generator",
                                           SeededRng(opts.seed if opts.seed is not None else 0))
    styles = StyleTable()
    groups: dict[str, list[PolylineSet]] = {"pre": [], "main": [], "waves": [], "post": []}
    counts = {"objects": 0}
    run: list[tuple[int, PolyObj, dict]] = []   # plain polylines waiting to go as one set
    cache: dict[Any, int] = {}   # the style index of plain lines' attributes
    for leaf_no, (leaf, attrs) in enumerate(walk(value)):
        if isinstance(leaf, (Matrix, float, str)) or leaf is None or isinstance(leaf, IritList):
            continue
        if _plain_lines(leaf, attrs, opts):
            run.append((leaf_no, leaf, attrs))
            continue
        if run:
            groups["main"].append(_lines_of_run(run, matrix, styles, cache))
            counts["objects"] += len(run)
            run = []
        if not isinstance(leaf, (PolyObj, Curve, Surface, TrimSurface, Point, Vector, CtlPt)):
            continue
        name = getattr(leaf, "name", None)
        style = style_from_attrs(attrs, name)
        style.polygonal = isinstance(leaf, PolyObj) and leaf.kind == POLYGONS
        style.leaf = leaf_no
        act = getattr(opts, "illustrt_attrs", True)
        # hidden lines ahead: cut isocurves at their contours (see facing.py)
        style.faced = isinstance(leaf, (Surface, TrimSurface)) and act \
            and "illustrtnoprocess" not in attrs \
            and (style.hidden or opts.hidden) is not None and "fill" not in attrs
        facing = None
        if style.faced:
            base = leaf.surface if isinstance(leaf, TrimSurface) else leaf
            style.closed_surface, sign = _tess().surface_orientation(base)
            style.closed_surface &= base is leaf  # a trimmed surface has holes
            facing = (matrix, sign)
        pts, off, is_pts, side, uv = leaf_polylines(leaf, attrs, opts, facing)
        crease = _crease(style, opts) if style.polygonal else None
        if crease is not None:
            assert isinstance(leaf, PolyObj)  # (style.polygonal)
            pts, off = polygon_boundaries(leaf, opts.open_polys, opts.show_internal, crease=crease)
        oi = styles.add(style)
        counts["objects"] += 1
        sil: tuple[np.ndarray, np.ndarray, np.ndarray | None] | None = None
        if act and "illustrtnoprocess" not in attrs and "fill" not in attrs and crease is not None \
                and style.silhouette is not False:
            # drawn by its creases, a faceted smooth solid needs its outline where the
            # smooth surface its normals describe turns away
            sil = _smooth_outline(leaf, matrix)
        elif act and "illustrtnoprocess" not in attrs and "fill" not in attrs and \
                _wants_silhouette(leaf, style, opts):
            sil = _silhouette(leaf, matrix, with_uv=style.faced)
            if style.polygonal and len(sil[0]):
                # the silhouette edges are drawn once, as silhouette records
                assert isinstance(leaf, PolyObj)  # (style.polygonal)
                pts, off = polygon_boundaries(leaf, opts.open_polys, opts.show_internal,
                                              _chain_segments(*sil[:2]))
        flag: Any = FLAG_POINT if is_pts else 0
        if side is not None:
            flag = np.select([side == OFF_SURFACE, side < 0, side == 0],
                             [FLAG_OFFSURFACE, FLAG_BACKFACE, FLAG_EDGEON], 0).astype(FLAG_DTYPE)
        if isinstance(leaf, PolyObj) and leaf.kind == POLYGONS and "fill" in attrs:
            # a filled polygon object (IRIT's IllustrtShadeBG output) stays filled
            pts, off, flag = leaf.verts[leaf.index], leaf.offsets, FLAG_FILL
        ends = phase = None
        if not is_pts and isinstance(leaf, PolyObj) and leaf.kind == POLYLINES and leaf.rec_attrs:
            flag, ends, phase = _data_file_marks([leaf])
        vpts = to_view(matrix, pts)
        nop = attrs.get("illustrtnoprocess") if act else None
        ps = PolylineSet.from_csr(vpts, off, oi, flag)
        if uv is not None:
            ps = ps.with_uv(uv)
        if ends is not None:
            ps = ps.with_ends(ends)
        if phase is not None:
            ps = ps.with_phase(phase)
        ps = ps.select(ps.counts() >= (1 if is_pts else 2))
        if nop is not None:
            try:
                first = float(nop[1]) <= 0
            except (TypeError, ValueError):
                first = True
            ps = ps.with_flags(ps.flags | FLAG_NOPROCESS)
            groups["pre" if first else "post"].append(ps)
        else:
            groups["main"].append(ps)
            if sil is not None and len(sil[0]):
                sps = PolylineSet.from_csr(to_view(matrix, sil[0]), sil[1], oi, FLAG_SILHOUETTE)
                groups["main"].append(sps.with_uv(sil[2]) if sil[2] is not None else sps)
            if opts.vertex_points and not is_pts:
                vp = to_view(matrix, _vertex_points(leaf))
                if len(vp):
                    groups["main"].append(PolylineSet.from_csr(
                        vp, np.arange(len(vp) + 1), oi, FLAG_POINT))
        if not act:
            continue
        if style.shade_bg is not None:
            groups["pre"].insert(0, _shade_copy(leaf, style, styles, vpts, off, matrix, opts))
        anchors = None
        if isinstance(leaf, (Curve, Surface, TrimSurface)):
            # IRIT's waves rise from the drawn lines' points, and from the control points
            # of the IllustrtShadeBG copy, which keeps the attribute
            anchors = pts
            if style.shade_bg is not None:
                anchors = np.concatenate([anchor_points(getattr(leaf, "surface", leaf)), pts])
        for wp, wo, w in object_decorations(leaf, attrs, name, rng, anchors):
            if len(wp) == 0:
                continue
            # the raw attributes too: illustrt's data file must draw the waves alike
            wattrs: dict = {"width": ("width", w)}
            if style.rgb is not None:
                wattrs["rgb"] = ("rgb", "%d,%d,%d" % style.rgb)
            if style.gray:
                wattrs["gray"] = ("gray", float(style.gray))
            ws = ObjStyle(name=(name or "") + "_waves", width=w, rgb=style.rgb, gray=style.gray,
                          attrs=wattrs)
            wi = styles.add(ws)
            groups["waves"].append(PolylineSet.from_csr(to_view(matrix, wp), wo, wi, 0))
    if run:
        groups["main"].append(_lines_of_run(run, matrix, styles, cache))
        counts["objects"] += len(run)
    sc = Scene(concat(groups["pre"]), concat(groups["main"]), concat(groups["waves"]), concat(groups["post"]),
               styles=styles, matrix=matrix, counts=counts)
    return sc


#: attributes that give a polyline object more than its lines (see build_scene)
_NOT_PLAIN = ("illustrtnoprocess", "illustrtshadebg", "speedwave", "speed", "heatwave")
#: record attributes read back from a data file: (key, flag bits or None for a column)
_REC_FLAGS = (("widenend", None), ("hidden", FLAG_HIDDEN), ("silhouette", FLAG_SILHOUETTE))
_REC_COLUMNS = ("trimstart", "trimend", "dashphase")


def _plain_lines(leaf: Any, attrs: dict, opts: Any) -> bool:
    """A polyline object that is only its lines (illustrt's own output read back, for
    one): drawn with others like it as one set (``_lines_of_run``)."""
    return (isinstance(leaf, PolyObj) and leaf.kind == POLYLINES and not opts.vertex_points
            and not any(k in attrs for k in _NOT_PLAIN))


def _lines_of_run(run: list[tuple[int, PolyObj, dict]], matrix: np.ndarray, styles: StyleTable,
                  cache: dict[Any, int]) -> PolylineSet:
    """Consecutive plain polyline objects as one PolylineSet, each record with its
    object's style (made once for all objects of equal attributes), the record
    attributes of data files (``_data_file_marks``) gathered in one pass over all of
    them: a file of many small objects (IRIT's illustrt writes one per polyline) costs
    little more than one object."""
    oi = np.empty(len(run), dtype=np.int32)
    pts_l, cnt_l = [], []
    for j, (leaf_no, leaf, attrs) in enumerate(run):
        name = leaf.name
        try:
            key: Any = (name, tuple((k, v[1]) for k, v in attrs.items()))
            hash(key)
        except TypeError:
            key = None
        got = cache.get(key) if key is not None else None
        if got is None:
            style = style_from_attrs(attrs, name)
            # one style for all objects of equal attributes: lines hide nothing, so
            # which of those leaves the style names does not matter
            style.leaf = leaf_no
            got = styles.add(style)
            if key is not None:
                cache[key] = got
        oi[j] = got
        pts_l.append(leaf.verts[leaf.index] if len(leaf.index) else np.zeros((0, 3)))
        cnt_l.append(leaf.offsets)
    # record counts of all objects at once: their offsets end to end, differences taken
    # inside each
    nrec = np.array([len(o) - 1 for o in cnt_l], dtype=np.int64)
    allo = np.concatenate(cnt_l) if cnt_l else np.zeros(1, np.int64)
    d = np.diff(allo)
    starts = np.concatenate([[0], np.cumsum(nrec + 1)])[:-1]
    keep = np.ones(len(d), dtype=bool)
    keep[(starts + nrec)[:-1]] = False   # the steps from one object's offsets to the next's
    counts = d[keep]
    obj = np.repeat(oi, nrec)
    off = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    pts = np.concatenate(pts_l) if pts_l else np.zeros((0, 3))
    flags, ends, phase = _data_file_marks([leaf for _, leaf, _ in run])
    ps = PolylineSet.from_csr(to_view(matrix, pts), off, obj, flags)
    if ends is not None:
        ps = ps.with_ends(ends)
    if phase is not None:
        ps = ps.with_phase(phase)
    return ps.select(ps.counts() >= 2)


def _crease(style: ObjStyle, opts: Any) -> float | None:
    """The crease angle of a polygonal object (its attribute, else -C); None: every edge."""
    c = style.crease if style.crease is not None else getattr(opts, "crease", None)
    return None if c is None or c < 0 else float(c)


def _smooth_outline(leaf: Any, matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """The outline of a faceted solid from its corner normals (``smooth_silhouette``)."""
    from .silhouette import eye_point, smooth_silhouette, view_direction
    eye = eye_point(matrix)
    pts, off = smooth_silhouette(leaf, view_direction(matrix) if eye is None else None, eye)
    return pts, off, None


def _wants_silhouette(leaf: Any, style: ObjStyle, opts: Any) -> bool:
    """Silhouettes asked for this leaf (its ``silhouette`` attribute, else -S), and it has one."""
    on = style.silhouette if style.silhouette is not None else getattr(opts, "silhouettes", False)
    return bool(on) and (isinstance(leaf, (Surface, TrimSurface)) or
                         (isinstance(leaf, PolyObj) and leaf.kind == POLYGONS))


def _silhouette(leaf: Any, matrix: np.ndarray, with_uv: bool = False
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Object-space silhouette polylines of a leaf for the scene matrix (perspective: from
    the eye point, else along the view direction), and with ``with_uv`` the surface
    parameters of their points (None for polygons)."""
    from .silhouette import eye_point, leaf_silhouette, view_direction
    eye = eye_point(matrix)
    vd = view_direction(matrix) if eye is None else None
    if isinstance(leaf, TrimSurface):  # the surface's, cut to the trimmed region
        from ..geom import trim
        from .silhouette import surface_silhouette
        pts, off = surface_silhouette(leaf.surface, vd, eye, with_uv=True)
        x, off, _, made = trim.clip_polylines(pts, off, slice(3, 5), trim.loop_polygons(leaf))
        x[made, :3] = trim.on_surface(leaf.surface, x[made, 3:])
        return (np.ascontiguousarray(x[:, :3]), off,
                np.ascontiguousarray(x[:, 3:]) if with_uv else None)
    if with_uv and isinstance(leaf, Surface):
        from .silhouette import surface_silhouette
        pts, off = surface_silhouette(leaf, vd, eye, with_uv=True)
        return np.ascontiguousarray(pts[:, :3]), off, np.ascontiguousarray(pts[:, 3:])
    pts, off = leaf_silhouette(leaf, vd, eye)
    return pts, off, None


def _chain_segments(pts: np.ndarray, off: np.ndarray) -> np.ndarray:
    """(E, 2, 3) segments of CSR polylines."""
    ps = PolylineSet.from_csr(pts, off)
    st = ps.segment_starts()
    return np.stack([pts[st], pts[st + 1]], axis=1)


def _shade_copy(leaf: Any, style: ObjStyle, styles: StyleTable, vpts: np.ndarray,
                off: np.ndarray, matrix: np.ndarray, opts: Any) -> PolylineSet:
    """The IllustrtShadeBG copy: polygons filled (grey g, colour times g), else grey lines."""
    g = style.shade_bg or 0.0
    rgb = None if style.rgb is None else cast(tuple[int, int, int], tuple(int(min(255, c * g)) for c in style.rgb))
    bg = ObjStyle(name=style.name, width=style.width, gray=g, rgb=rgb, depth_cue=False,
                  attrs={k: v for k, v in style.attrs.items() if k != "illustrtshadebg"})
    bi = styles.add(bg)
    if isinstance(leaf, TrimSurface):
        from ..geom.trim import trimmed_facets
        tris = trimmed_facets(leaf, 24)[0]
        leaf = PolyObj.from_triangles(tris.reshape(-1, 3), np.arange(3 * len(tris)).reshape(-1, 3))
    if isinstance(leaf, Surface):
        # a freeform's shaded copy: its tessellation, filled
        leaf = _tess().surface_triangles(leaf, 24)
    if isinstance(leaf, PolyObj) and leaf.kind == POLYGONS:
        pts = to_view(matrix, leaf.verts[leaf.index])
        return PolylineSet.from_csr(pts, leaf.offsets, bi, FLAG_FILL | FLAG_NOPROCESS)
    return PolylineSet.from_csr(vpts, off, bi, FLAG_NOPROCESS)
