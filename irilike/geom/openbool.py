"""Booleans with open operands, as IRIT does them (``booleans.boolean`` and ``cut``
hand them here when an operand is not a closed solid): the open operand is closed by
caps (``openclose``), manifold3d splits and sides every piece of both surfaces, and
the caps' pieces are left out, as IRIT's result has only the operands' own faces; a
cut of an open first operand by convex pieces is done by clipping."""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from ..lang import progress
from ..model.geom import POLYGONS, PolyObj
from . import polyops
from .booleans import (
    DIFFERENCE,
    INTERSECTION,
    UNION,
    BooleanError,
    _apply,
    _as_polyobj,
    _build_poly,
    _Mesh,
    _mesh_arrays,
    _OpenOperand,
    _read_mesh,
    _Solid,
    _solid,
    operand_label,
)


def _closed_options(objs: Sequence[Any], resolution: int) -> tuple[list[list[Any]], list[PolyObj], list[str]]:
    """Per operand, the ways to present it to manifold3d, each (polygons, mesh arrays,
    n_keep): a closed operand has one (n_keep -1), an open one each closure of openclose
    (its first n_keep polygons its own, the rest caps), its mesh made when tried."""
    from . import openclose

    n = len(objs)
    labels = [operand_label(i, n) for i in range(n)]
    polys = [_as_polyobj(o, labels[i], i, resolution) for i, o in enumerate(objs)]
    allv = np.concatenate([p.verts for p in polys if len(p.verts)] + [np.zeros((1, 3))])
    depth = 2.0 * float(np.linalg.norm(allv.max(axis=0) - allv.min(axis=0))) + 1.0
    options: list[list[Any]] = []
    for i, p in enumerate(polys):
        try:
            options.append([(p, _mesh_arrays(p, labels[i], i), -1)])
            continue
        except _OpenOperand as e:
            why = e
        w, closed = openclose.closures(p, depth)
        if not closed:
            raise _OpenOperand(f"{why}; its boundary cannot be closed for the Boolean (its "
                               "edges do not form loops)", i)
        options.append([_LazyOption(c, labels[i], i, w.n_records) for c in closed])
    return options, polys, labels


def open_boolean(objs: Sequence[Any], op: str, resolution: int, cut: bool = False) -> PolyObj:
    """``a op b`` when an operand is open, as IRIT does it.

    IRIT needs only the curves where the two surfaces cross to be closed: each
    face of one operand lies inside or outside the other by the side of the
    other's faces it meets there, and keeps that side until it crosses such a
    curve again.  Here every open operand is closed (see openclose), manifold3d
    splits both surfaces and sides every piece against the closed forms (a union
    and an intersection give all the pieces), the caps' pieces are dropped, and
    each piece of the other operand takes the side it has next to the open
    operand's own faces: across a curve where it only met a cap, its side is
    carried over (a cap may pass anywhere the open operand does not).  A
    stretch that meets the open operand's faces on both sides of an unclosed
    curve is IRIT's failure, an error here.  Operands whose own faces never meet
    follow IRIT's rule for disjoint objects: their union is both, their
    intersection and difference are empty.  With ``cut`` (op DIFFERENCE) only the
    first operand's faces are kept: IRIT's ``a / b``."""
    options, polys, labels = _closed_options(objs, resolution)
    failure: BooleanError | None = None
    for k in range(max(len(o) for o in options)):  # closures in turn, until one works
        try:
            with progress.task("boolean: operands") as task:
                picks = [_nth(o, k) for o in options]
                solids = [_solid(c, arr, i, labels[i], task, keep) for i, (c, arr, keep) in enumerate(picks)]
            return _open_attempt(solids, objs[0], polys, labels, op, cut)
        except _Unclosed as e:
            failure = e        # (a cap crossed the other operand: the next closure may not)
        except BooleanError as e:
            failure = failure or e
    assert failure is not None
    raise failure


def open_solids(objs: Sequence[Any], resolution: int, task: Any) -> list[_Solid]:
    """The operands as solids, each open one closed by the first of its closures that is one."""
    options, _, labels = _closed_options(objs, resolution)
    failure: BooleanError | None = None
    for k in range(max(len(o) for o in options)):
        try:
            picks = [_nth(o, k) for o in options]
            return [_solid(c, arr, i, labels[i], task, keep) for i, (c, arr, keep) in enumerate(picks)]
        except BooleanError as e:
            failure = failure or e
    assert failure is not None
    raise failure


class _Unclosed(BooleanError):
    """The curves where an open operand meets the other are not closed."""


def _open_attempt(solids: list[_Solid], first: Any, polys: list[PolyObj], labels: list[str], op: str,
                  cut: bool) -> PolyObj:
    """One try of open_boolean with the operands closed one way."""
    sa, sb = solids
    union = _read_mesh(_apply(UNION, sa.manifold, sb.manifold), solids, False)
    inter = _read_mesh(_apply(INTERSECTION, sa.manifold, sb.manifold), solids, False)
    both = _Mesh(np.concatenate([union.verts, inter.verts]),
                 np.concatenate([union.tris, inter.tris + len(union.verts)]),
                 np.concatenate([union.operand, inter.operand]), np.concatenate([union.poly, inter.poly]),
                 np.concatenate([union.known, inter.known]))
    # per triangle: inside the other operand's closed form (union: outside, intersection: inside)
    inside = np.r_[np.zeros(len(union.tris), bool), np.ones(len(inter.tris), bool)]
    cap = both.caps(solids)
    real = ~cap & both.known
    _, vid = np.unique(both.verts, axis=0, return_inverse=True)  # one vertex per position
    t = vid.reshape(-1)[both.tris]
    # each corner's edge to the next corner, undirected, as one key
    ea, eb = t.reshape(-1), np.roll(t, -1, axis=1).reshape(-1)
    nv = int(t.max()) + 1 if len(t) else 1
    ekey = np.minimum(ea, eb) * nv + np.maximum(ea, eb)
    tri_of = np.repeat(np.arange(len(t)), 3)
    owner = np.where(real, both.operand, -1)[tri_of]
    # edges where the two operands' own faces meet (the intersection curves)
    keys0, keys1 = np.unique(ekey[owner == 0]), np.unique(ekey[owner == 1])
    curve = np.intersect1d(keys0, keys1)
    if len(curve) == 0:
        # IRIT's rule for operands whose surfaces do not cross
        if op == UNION and not cut:
            return polyops.merge([polys[0], polys[1]])
        out = PolyObj(POLYGONS, np.zeros((0, 3)), np.zeros(1, np.int64), np.zeros(0, np.int64))
        out.copy_attrs_from(polys[0])
        return out
    on_curve = np.isin(ekey, curve)
    for k in (0,) if cut else (0, 1):  # (a cut keeps the first operand's faces only)
        if solids[1 - k].n_keep >= 0:  # the other operand was closed by caps
            inside = _carry_sides(k, inside, real & (both.operand == k), ekey, on_curve, tri_of, labels)
    # the original operands: a complement's inside is the plain solid's outside
    inv = np.array([sd.inverted for sd in solids])
    opnd = np.maximum(both.operand, 0)
    in_other = inside ^ inv[1 - opnd]
    if op == UNION:
        keep = ~in_other
    elif op == INTERSECTION:
        keep = in_other
    else:
        keep = np.where(opnd == 0, ~in_other, in_other)
        if cut:
            keep &= opnd == 0
    keep &= real
    # each triangle as its original operand faces (inside out for a complement, and for the
    # second operand's faces in a difference)
    flip = inv[opnd] ^ ((op == DIFFERENCE) & (opnd == 1))
    tris = np.where(flip[:, None], both.tris[:, ::-1], both.tris)
    result = _Mesh(both.verts, tris, both.operand, both.poly, both.known).select(keep)
    return _build_poly(result, solids, first)


class _LazyOption:
    """A closure of an open operand; its mesh arrays are made when it is tried."""

    def __init__(self, poly: PolyObj, label: str, i: int, n_keep: int) -> None:
        self.args = (poly, label, i, n_keep)

    def __iter__(self) -> Any:
        poly, label, i, n_keep = self.args
        return iter((poly, _mesh_arrays(poly, label, i), n_keep))


def _nth(options: list[Any], k: int) -> Any:
    return options[min(k, len(options) - 1)]


def _carry_sides(k: int, inside: np.ndarray, mine: np.ndarray, ekey: np.ndarray, on_curve: np.ndarray,
                 tri_of: np.ndarray, labels: list[str]) -> np.ndarray:
    """Operand k's pieces (``mine``) take the side they have next to the other operand's
    own faces, carried across the curves where they met only its caps (see open_boolean)."""
    ntri = len(inside)
    corner_mine = mine[tri_of]
    # join k's triangles that share an edge off the intersection curves
    sel = np.flatnonzero(corner_mine & ~on_curve)
    order = sel[np.argsort(ekey[sel], kind="stable")]
    ks = ekey[order]
    same = ks[1:] == ks[:-1]
    comp = polyops.component_labels(ntri, tri_of[order[:-1][same]], tri_of[order[1:][same]])
    seeds = np.flatnonzero(corner_mine & on_curve)
    if len(seeds) == 0:
        return inside
    seed_tri = tri_of[seeds]
    seed_comp, seed_side = comp[seed_tri], inside[seed_tri]
    n = int(comp.max()) + 1
    votes_in = np.bincount(seed_comp, weights=seed_side, minlength=n)
    votes_all = np.bincount(seed_comp, minlength=n)
    mixed = (votes_in > 0) & (votes_in < votes_all)
    if mixed.any():
        raise _Unclosed(f"the curves where the {labels[k]} meets the open {labels[1 - k]} are not "
                           "closed (its open boundary passes through the other): IRIT's Booleans need "
                           "them closed", 1 - k)
    decided = votes_all > 0
    out = inside.copy()
    tri = np.flatnonzero(mine)
    d = decided[comp[tri]]
    out[tri[d]] = votes_in[comp[tri[d]]] > 0
    return out


def _convex_pieces(b: PolyObj, why: BooleanError) -> list[np.ndarray]:
    """The outward planes (k, 4) of each connected piece of ``b``; every piece must be
    a closed convex polyhedron (the cut of an open object is done by clipping)."""
    w = polyops.weld(b)
    if w.n_records == 0:
        raise BooleanError("right operand is empty", 1)
    rec, _, nxt = polyops.corner_layout(w)
    vlab = polyops.component_labels(len(w.verts), w.index, w.index[nxt])
    rlab = vlab[w.index[w.offsets[:-1]]]
    planes = w.planes if w.planes is not None else polyops.compute_planes(w)
    size = float(np.linalg.norm(w.verts.max(axis=0) - w.verts.min(axis=0))) or 1.0
    pieces = []
    for lab in np.unique(rlab):  # one pass per piece (a handful of boxes)
        sel = rlab == lab
        piece = polyops.select_records(w, sel)
        boundary, _ = polyops.edge_stats(piece)
        pv = w.verts[np.unique(piece.index)]
        pl = planes[sel]
        if boundary or np.any(pv @ pl[:, :3].T + pl[:, 3] > 1e-9 * size):
            raise BooleanError(f"{why}; cutting an open "
                               "object is supported by closed convex cutters (or several "
                               "disjoint ones) only", 0)
        pieces.append(pl)
    return pieces


def _clip(rows: np.ndarray, s: np.ndarray, keep_positive: bool) -> np.ndarray:
    """Sutherland-Hodgman: the part of one polygon (rows: xyz and any per-corner data)
    where the signed distance s is >= 0 (or <= 0)."""
    side = s >= 0 if keep_positive else s <= 0
    if side.all():
        return rows
    if not side.any():
        return rows[:0]
    out = []
    n = len(rows)
    for i in range(n):  # a polygon's corners: a handful
        j = (i + 1) % n
        if side[i]:
            out.append(rows[i])
        if side[i] != side[j] and s[i] != s[j]:
            t = s[i] / (s[i] - s[j])
            if 0.0 < t < 1.0:
                out.append(rows[i] + t * (rows[j] - rows[i]))
    return np.array(out) if out else rows[:0]


def cut_open(a: PolyObj, b: PolyObj, why: BooleanError) -> PolyObj:
    """``a / b`` for an open ``a``: a's polygons clipped to the outside of each convex
    piece of ``b``.  Polygons away from every piece's box are kept as they are."""
    pieces = _convex_pieces(b, why)
    size = float(np.linalg.norm(np.ptp(np.concatenate([a.verts, b.verts]), axis=0))) or 1.0
    eps = 1e-9 * size
    cur = a
    for pl in pieces:
        corner_v = cur.verts[cur.index]
        rec = np.repeat(np.arange(cur.n_records), cur.counts())
        dist = corner_v @ pl[:, :3].T + pl[:, 3]  # (corners, planes): > 0 outside
        # a polygon is clear of the piece when all its corners are outside (or on) one plane
        above = np.ones((cur.n_records, len(pl)), dtype=bool)
        np.logical_and.at(above, rec, dist >= -eps)
        hit = np.asarray(~above.any(axis=1), dtype=bool)
        if not hit.any():
            continue
        has_n = cur.normals is not None
        keep = polyops.select_records(cur, ~hit)
        new_recs: list[np.ndarray] = []
        new_planes: list[np.ndarray] = []
        plane_of = cur.planes if cur.planes is not None else polyops.compute_planes(cur)
        for r in np.flatnonzero(hit):  # the polygons that reach into the piece
            c0, c1 = cur.offsets[r], cur.offsets[r + 1]
            rows = cur.verts[cur.index[c0:c1]]
            if has_n:
                assert cur.normals is not None
                rows = np.hstack([rows, cur.normals[c0:c1]])
            rem = rows
            for k in range(len(pl)):  # the piece's planes (six for a box)
                sk = rem[:, :3] @ pl[k, :3] + pl[k, 3]
                sk = np.where(np.abs(sk) <= eps, 0.0, sk)
                if np.all(sk == 0.0):
                    new_recs.append(rem)  # lies on the piece's boundary: kept
                    new_planes.append(plane_of[r])
                    rem = rem[:0]
                    break
                part = _clip(rem, sk, True)
                if len(part) >= 3 and np.any(sk > 0):
                    new_recs.append(part)
                    new_planes.append(plane_of[r])
                rem = _clip(rem, sk, False)
                if len(rem) < 3:
                    break
        parts = [keep]
        if new_recs:
            counts = np.array([len(x) for x in new_recs])
            allrows = np.concatenate(new_recs)
            piece_obj = PolyObj(POLYGONS, allrows[:, :3], np.concatenate([[0], np.cumsum(counts)]),
                                np.arange(len(allrows)), planes=np.array(new_planes),
                                normals=allrows[:, 3:6] if has_n else None)
            parts.append(piece_obj)
        cur = polyops.merge(parts, keep_source=True, track=False) if len(parts) > 1 else keep
    out = cur.copy()
    out.copy_attrs_from(a)
    return out
