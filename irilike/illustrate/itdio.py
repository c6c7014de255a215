"""illustrt's output as IRIT data objects (and the files irit2ps reads back).

The draw list becomes a unit VIEW_MAT (the data is in view space already)
followed by one object per run of consecutive records of the same source
object and kind, carrying that object's attributes: polylines (a record
attribute ``widenend`` = 1 start, 2 end marks trimmed ends, ``trimstart`` /
``trimend`` the arc length from a piece to the trimmed end it belongs to, ``hidden`` = 1 a
hidden piece, ``silhouette`` = 1 a silhouette piece, ``dashphase`` how far along its
polyline a piece drawn dashed starts; an object with such
records carries the resolved ``hidden`` mode and ``hiddenwidth``), point lists, and
filled polygons (attribute ``fill``).  irit2ps reads these through the normal
scene path, so the pipe draws what the one-process command draws.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from ..model.geom import POINTS, POLYGONS, POLYLINES, PolyObj
from ..model.recattrs import RecordAttrs
from ..model.values import Matrix
from .pipeline import Drawing
from .polylines import FLAG_FILL, FLAG_HIDDEN, FLAG_POINT, FLAG_SILHOUETTE, FLAG_TRIM_END, FLAG_TRIM_START

# attributes consumed by illustrt itself: not passed on to irit2ps
_CONSUMED = {"illustrtshadebg", "speedwave", "heatwave", "illustrtnoprocess", "speed", "halo",
             "num_of_isolines", "crv_resolution", "silhouette", "hidden", "hiddenwidth", "crease"}


def drawing_to_objects(d: Drawing) -> list[Any]:
    """The draw list as data objects, in drawing order."""
    ps = d.ps
    view = Matrix(np.eye(4))
    view.name = "VIEW_MAT"
    out: list[Any] = [view]
    m = ps.n_records
    if m == 0:
        return out
    kind = np.where(ps.flags & FLAG_POINT, 1, np.where(ps.flags & FLAG_FILL, 2, 0))
    # Z sorting interleaves the objects: consecutive records of objects that draw alike
    # (the same written attributes) share one output object, or a sorted scene of many
    # surfaces would become one data object per piece
    sig = _style_groups(d.styles.styles)
    brk = np.ones(m, dtype=bool)
    brk[1:] = (sig[ps.obj[1:]] != sig[ps.obj[:-1]]) | (kind[1:] != kind[:-1])
    starts = np.flatnonzero(brk)
    ends = np.append(starts[1:], m)
    rec_attrs_of = _all_record_attrs(d, kind, starts)
    for j, (r0, r1) in enumerate(zip(starts.tolist(), ends.tolist())):  # one step per output object
        style = d.styles.styles[int(ps.obj[r0])]
        p0, p1 = int(ps.offsets[r0]), int(ps.offsets[r1])
        verts = ps.points[p0:p1]
        offs = ps.offsets[r0:r1 + 1] - p0
        k = int(kind[r0])
        rec_attrs = None
        if k == 1:
            obj = PolyObj(POINTS, verts, [0, len(verts)], np.arange(len(verts)))
        elif k == 2:
            obj = PolyObj(POLYGONS, verts, offs, np.arange(len(verts)))
        else:
            rec_attrs = rec_attrs_of.get(j)
            obj = PolyObj(POLYLINES, verts, offs, np.arange(len(verts)), rec_attrs=rec_attrs)
        obj.name = style.name
        for key, (nm, val) in style.attrs.items():
            if key not in _CONSUMED:
                obj.set_attr(nm, val)
        if rec_attrs and k == 0:
            # how irit2ps draws the hidden pieces: the mode and width resolved here
            if style.hidden in ("thin", "dashed", "gray"):
                obj.set_attr("hidden", style.hidden)
            if style.hidden_width is not None:
                obj.set_attr("hiddenwidth", float(style.hidden_width))
        if k == 2:
            obj.set_attr("fill", 1.0)
            obj.set_attr("gray", float(style.gray))
            if style.rgb is not None:
                obj.set_attr("rgb", "%d,%d,%d" % style.rgb)
        out.append(obj)
    return out


def _style_groups(styles: list) -> np.ndarray:
    """Per style: a group id, equal for styles whose output attributes are the same."""
    ids: dict[tuple, int] = {}
    out = np.empty(max(len(styles), 1), dtype=np.int64)
    for i, st in enumerate(styles):                 # one step per object style (few)
        key = (tuple(sorted((k, repr(v)) for k, (_, v) in st.attrs.items() if k not in _CONSUMED)),
               st.hidden, st.hidden_width, st.gray, st.rgb)
        out[i] = ids.setdefault(key, len(ids))
    return out


def _all_record_attrs(d: Drawing, kind: np.ndarray, starts: np.ndarray) -> dict[int, RecordAttrs]:
    """``_record_attrs`` of every polyline output object at once: {object: table} for
    the objects (runs starting at ``starts``) whose records carry some."""
    ps = d.ps
    styles = d.styles.styles
    fl = ps.flags
    bits = np.where(fl & FLAG_TRIM_START, 1, 0) | np.where(fl & FLAG_TRIM_END, 2, 0)
    hid = (fl & FLAG_HIDDEN) != 0
    phase = None
    if ps.phase is not None:
        # pieces drawn dashed: their own dash, or hidden ones of a "dashed" object
        own = np.array([st.dash is not None for st in styles] or [False])
        hdash = np.array([st.hidden == "dashed" for st in styles] or [False])
        dashed = own[ps.obj] | (hid & hdash[ps.obj])
        phase = np.where(dashed, ps.phase, 0.0)
    has, vals = _record_columns(bits, hid, (fl & FLAG_SILHOUETTE) != 0, ps.ends, phase)
    code = has.astype(np.int64) @ (1 << np.arange(len(_REC_NAMES)))
    code[kind != 0] = 0
    marked = np.flatnonzero(code)
    if not len(marked):
        return {}
    obj = np.searchsorted(starts, marked, side="right") - 1
    key = obj * (1 << len(_REC_NAMES)) + code[marked]
    order = np.argsort(key, kind="stable")          # by object, then code; records in order
    marked, key, obj = marked[order], key[order], obj[order]
    cut = np.flatnonzero(np.diff(key)) + 1
    lo = np.concatenate([[0], cut]).tolist()
    hi = np.concatenate([cut, [len(key)]]).tolist()
    groups: dict[int, list] = {}
    cols_of: dict[int, tuple[tuple[str, ...], np.ndarray]] = {}
    for a, b in zip(lo, hi):                        # one step per (object, combination)
        c = int(key[a]) & ((1 << len(_REC_NAMES)) - 1)
        names_cols = cols_of.get(c)
        if names_cols is None:
            cols = np.array([i for i in range(len(_REC_NAMES)) if c >> i & 1])
            names_cols = cols_of[c] = (tuple(_REC_NAMES[i] for i in cols), cols)
        names, cols = names_cols
        j = int(obj[a])
        recs = marked[a:b]
        groups.setdefault(j, []).append((names, recs - int(starts[j]), vals[recs][:, cols]))
    return {j: RecordAttrs(g) for j, g in groups.items()}


def _record_columns(bits: np.ndarray, hidden: np.ndarray, sil: np.ndarray,
                    ends: np.ndarray | None, phase: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """Per record, which of _REC_NAMES it carries (n, 6) bool and their values (n, 6)."""
    n = len(bits)
    e = np.asarray(ends, dtype=np.float64) if ends is not None else np.zeros((n, 2))
    ph = np.asarray(phase, dtype=np.float64) if phase is not None else np.zeros(n)
    # both end offsets go with a trimmed end, whichever it is: together they give the
    # length of the whole trimmed polyline, which shortens the ramp of a short one
    has = np.stack([bits != 0, (bits != 0) & (e[:, 0] > 0), (bits != 0) & (e[:, 1] > 0),
                    np.asarray(hidden, bool), np.asarray(sil, bool), ph > 0], axis=1)
    vals = np.stack([bits.astype(np.float64), e[:, 0], e[:, 1], np.ones(n), np.ones(n), ph], axis=1)
    return has, vals


def _record_attrs(bits: np.ndarray, hidden: np.ndarray, sil: np.ndarray,
                  ends: np.ndarray | None = None, phase: np.ndarray | None = None) -> RecordAttrs | None:
    """Record attributes of one polyline object: ``widenend`` (trimmed ends), ``trimstart``
    / ``trimend`` (arc length from a piece of a trimmed polyline to its start / end),
    ``hidden`` (a hidden piece), ``silhouette`` (a silhouette piece) and ``dashphase`` (a
    dashed piece's start along its polyline), on the records that have them."""
    has, vals = _record_columns(bits, hidden, sil, ends, phase)
    ncol = len(_REC_NAMES)
    code = has.astype(np.int64) @ (1 << np.arange(ncol))
    marked = np.flatnonzero(code)
    if not len(marked):
        return None
    groups = []
    for c in np.unique(code[marked]).tolist():   # one step per combination (few)
        cols = [i for i in range(ncol) if c >> i & 1]
        recs = np.flatnonzero(code == c)
        groups.append((tuple(_REC_NAMES[i] for i in cols), recs, vals[np.ix_(recs, np.array(cols))]))
    return RecordAttrs(groups)


_REC_NAMES = ("widenend", "trimstart", "trimend", "hidden", "silhouette", "dashphase")


def dumps_objects(objs: list[Any]) -> str:
    """Data-file text of the objects (through irilike.io.itd)."""
    try:
        from ..io.itd import dumps_many_itd
    except ImportError:
        from ..lang.errors import IritError
        raise IritError("writing IRIT data files is not supported yet (irilike.io.itd has no writer)") from None
    return dumps_many_itd(objs)
