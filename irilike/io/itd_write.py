"""IRIT data files, writing.

Every number and the id of the text that follows it are collected; all numbers
are formatted in one vectorized fixed-point call that is exact (every number
reads back bit for bit; numbers with no exact fixed-point form, i.e.
full-precision ones, use repr) and laid out with their texts as the rows of one
byte matrix.
"""
from __future__ import annotations

import functools
import math
import re
from typing import Any

import numpy as np

from irilike.geom.polyops import to_irit_orientation
from irilike.io.itd_numbers import fixed_rows
from irilike.lang.errors import IritError
from irilike.model.geom import POINTS, POLYGONS, POLYLINES, Curve, Instance, PolyObj, Surface, TrimSurface, Trivar
from irilike.model.recattrs import RecordAttrs
from irilike.model.values import CtlPt, IObj, IritList, Matrix, Plane, Point, Vector

# ---------------------------------------------------------------------------
# number formatting (vectorized, exact)
# ---------------------------------------------------------------------------
_P10 = 10.0 ** np.arange(23)
_I10 = 10 ** np.arange(16, dtype=np.int64)
_TWO53 = float(2 ** 53)


_CHUNK = 1 << 17
_SEP_MAX = 40  # longer texts between numbers are spliced in, not put in the matrix


def _num_matrix(a: np.ndarray, digits: int | None = None) -> np.ndarray:
    """Each number of ``a`` as ASCII in a (N, W) uint8 matrix (0 bytes are padding, to be
    dropped; they may sit inside a row).

    Works in chunks that stay in the processor cache (several times faster on
    big arrays than whole-array passes).
    """
    a = np.asarray(a, dtype=np.float64).reshape(-1)
    if len(a) <= _CHUNK:
        return _num_matrix_chunk(a, digits)
    parts = [_num_matrix_chunk(a[i:i + _CHUNK], digits) for i in range(0, len(a), _CHUNK)]
    W = max(p.shape[1] for p in parts)
    out = np.zeros((len(a), W), dtype=np.uint8)
    i = 0
    for p in parts:
        out[i:i + len(p), W - p.shape[1]:] = p
        i += len(p)
    return out


def _num_matrix_chunk(a: np.ndarray, digits: int | None = None) -> np.ndarray:
    """Each number of ``a`` as ASCII in a (N, W) uint8 matrix (0 bytes are padding).

    Exact mode (digits None) picks the fewest decimals d (0..22) for which the
    integer m = round(|x| 10^d) satisfies m / 10^d == |x| with m < 2^53: both
    m and 10^d are then exact doubles, so the division is correctly rounded and
    any correct reader gets x back bit for bit.  Numbers with no such d use
    repr().  With ``digits`` the fraction is first rounded to keep that many
    significant digits (the integer part is never rounded; shorter output, not exact).
    """
    a = np.asarray(a, dtype=np.float64).reshape(-1)
    n = len(a)
    if n and not np.all(np.isfinite(a)):
        raise IritError("cannot write a number that is not finite (nan or infinity)")
    neg = np.signbit(a)
    ax = np.abs(a)
    if digits is not None and n:
        with np.errstate(divide="ignore"):
            mag = np.floor(np.log10(np.where(ax > 0, ax, 1.0))).astype(np.int64)
        dd = np.clip(digits - 1 - mag, 0, 22)
        with np.errstate(over="ignore", invalid="ignore"):
            r = np.rint(ax * _P10[dd]) / _P10[dd]
        ax = np.where((r < _TWO53) & np.isfinite(r), r, ax)
    # At dmax decimals, the most that keep m = round(|x| 10^dmax) below 10^15, the
    # rounding interval of x holds at most one such m: if m / 10^dmax == |x| this m
    # is the number, and its trailing zeros give the fewest decimals.  If the test
    # fails no fixed-point form works (full-precision numbers): repr() below.
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        mag = np.floor(np.log10(np.where(ax > 0, ax, 1.0))).astype(np.int64)
        dmax = np.clip(14 - mag, 0, 22)
        mm = np.rint(ax * _P10[dmax])
        pre = (mm < _TWO53) & (mm / _P10[dmax] == ax)
    mm = np.where(pre, mm, 0.0)
    tz = np.zeros(n, dtype=np.int64)
    for k in (16, 8, 4, 2, 1):  # trailing decimal zeros, greedily
        # m < 10^15: m / 10^k is a whole number exactly when 10^k divides m
        q = mm / _P10[k]
        ok = (np.rint(q) == q) & (tz + k <= dmax)
        mm = np.where(ok, q, mm)
        tz += np.where(ok, k, 0)
    dec = np.where(pre, dmax - tz, -1)
    m = mm
    fall = np.flatnonzero(dec < 0)  # no exact fixed-point form: repr() below
    mi = m.astype(np.int64)
    if not len(fall):
        rows = fixed_rows(neg, mi, dec)  # the common case: eight digits per operation
        if rows is not None:
            return rows
    ndig = np.maximum(np.searchsorted(_I10, mi, side="right"), 1)
    nd = np.maximum(ndig, dec + 1)
    haspt = dec > 0
    L = nd + haspt + neg
    W = int(L.max()) if n else 1
    if len(fall):
        # one str.join over all the repr()s, then placed with index arithmetic
        fl = a[fall].tolist()
        joined = " ".join(map(repr, fl)).encode()
        jb = np.frombuffer(joined, dtype=np.uint8)
        sp = np.flatnonzero(jb == 32)
        r_start = np.concatenate([[0], sp + 1])
        r_end = np.concatenate([sp, [len(jb)]])
        r_len = r_end - r_start
        W = max(W, int(r_len.max()))
    mat = np.zeros((n, W), dtype=np.uint8)
    maxnd = int(nd.max()) if n else 0
    digs = []  # digit t (from the right) of every number, as ASCII
    q = mi.copy()
    for _ in range(maxnd):
        q, r = np.divmod(q, 10)
        digs.append((r + 48).astype(np.uint8))
    zero = np.zeros(n, dtype=np.uint8)
    d16 = dec.astype(np.int16)
    L16 = L.astype(np.int16)
    is_pt_any = bool(haspt.any())
    for p in range(W):
        cur = digs[p] if p < maxnd else zero
        if is_pt_any and p:
            prv = digs[p - 1] if p - 1 < maxnd else zero
            ch = np.where(haspt & (d16 < p), prv, cur)
            ch = np.where(haspt & (d16 == p), np.uint8(46), ch)
        else:
            ch = cur
        ch = np.where(L16 > p, ch, np.uint8(0))
        ch = np.where(neg & (L16 == p + 1), np.uint8(45), ch)
        mat[:, W - 1 - p] = ch
    if len(fall):
        mat[fall] = 0
        rows_f = np.repeat(fall, r_len)
        within = np.arange(int(r_len.sum())) - np.repeat(np.cumsum(r_len) - r_len, r_len)
        cols_f = W - np.repeat(r_len, r_len) + within
        mat[rows_f, cols_f] = jb[np.repeat(r_start, r_len) + within]
    return mat


def format_numbers(a: Any, digits: int | None = None) -> list[str]:
    """Numbers as the strings the writer uses (exact unless ``digits`` is given)."""
    a = np.asarray(a, dtype=np.float64).reshape(-1)
    if not len(a):
        return []
    mat = _num_matrix(a, digits)
    nl = np.full((len(a), 1), 10, dtype=np.uint8)  # a newline after each number
    full = np.hstack([mat, nl])
    text = full[full != 0].tobytes().decode("ascii")
    return text.split("\n")[:-1]


def _fmt_scalar(x: float, digits: int | None = None) -> str:
    """One number, exact, without numpy's per-call cost (attributes are many and small)."""
    if not math.isfinite(x):
        return format_numbers([x], digits)[0]  # raises the writer's error
    if digits is not None and x != 0:
        x = round(x, max(0, min(22, digits - 1 - math.floor(math.log10(abs(x))))))
    if x.is_integer() and abs(x) < 1e15:
        return "-0" if (x == 0 and math.copysign(1.0, x) < 0) else str(int(x))
    return repr(x)


# ---------------------------------------------------------------------------
# writer
# ---------------------------------------------------------------------------
_NAME_BAD = re.compile(r"[^A-Za-z0-9_.\-]")


@functools.lru_cache(maxsize=4096)  # names repeat over many records
def _safe_name(name: str | None) -> str:
    """An object or attribute name as one bare word of the file."""
    if not name:
        return "NONE"
    s = _NAME_BAD.sub("_", str(name))
    if not s or s[0] in "0123456789.+-":
        s = "_" + s
    return s


def _quote(s: str) -> str:
    # the format has no escape for '"': the nearest character keeps the file readable
    return '"' + s.replace('"', "'") + '"'


_FLOAT_ONLY = {float}
_LITERAL = object()  # marks a head group written as literal text


def _is_number(v: Any) -> bool:
    return isinstance(v, (bool, int, float, np.floating, np.integer))


class _Writer:
    """Collects the numbers of the output and, for each, the text that follows it (as an
    id into a small table of distinct texts); finish() formats all numbers in one
    vectorized call and lays numbers and texts out as rows of one byte matrix."""

    def __init__(self, digits: int | None) -> None:
        self.digits = digits
        self.table: dict[str, int] = {}
        self.nums: list[np.ndarray] = []
        self.ids: list[np.ndarray] = []  # per number: the id of the text after it
        self.lead = ""  # the text before the first number
        self.pending: list[str] = []  # the text after the last number so far

    def sid(self, text: str) -> int:
        """The table id of a separator text."""
        i = self.table.get(text)
        if i is None:
            i = self.table[text] = len(self.table)
        return i

    def lit(self, text: str) -> None:
        """Literal text (no number places)."""
        self.pending.append(text)

    def put(self, text: str, nums: Any = None) -> None:
        """A template where every '%s' stands for the next of ``nums``."""
        if nums is None:
            self.pending.append(text)
            return
        pieces = text.split("%s")
        nums = np.asarray(nums, dtype=np.float64).reshape(-1)
        if len(nums) != len(pieces) - 1:  # pragma: no cover - a writer bug
            raise AssertionError("template and numbers disagree")
        if not len(nums):
            self.pending.append(text)
            return
        ids = np.array([self.sid(p) for p in pieces[1:-1]] + [0], dtype=np.int32)
        self.block(pieces[0], nums, ids, pieces[-1])

    def block(self, before: str, nums: np.ndarray, ids: np.ndarray, after: str) -> None:
        """Numbers with the ids of the texts after each (the last one's is ``after``)."""
        self.pending.append(before)
        text = "".join(self.pending)
        if self.ids:
            self.ids[-1][-1] = self.sid(text)
        else:
            self.lead = text
        self.nums.append(nums)
        self.ids.append(ids)
        self.pending = [after]

    def finish(self) -> str:
        tail = "".join(self.pending)
        if not self.nums:
            return self.lead + tail
        self.ids[-1][-1] = self.sid(tail)
        nums = np.concatenate(self.nums)
        ids = np.concatenate(self.ids)
        texts = [t.encode("utf-8") for t in self.table]
        # long texts (and any with a NUL byte, which the matrix uses as padding) are
        # spliced in afterwards instead of widening every row
        long_ = np.array([len(t) > _SEP_MAX or b"\0" in t for t in texts])
        S = max([len(t) for t, lg in zip(texts, long_) if not lg] + [1])
        tab = np.zeros((len(texts), S), dtype=np.uint8)
        for i, t in enumerate(texts):
            if not long_[i]:
                tab[i, :len(t)] = np.frombuffer(t, dtype=np.uint8)
        out: list[bytes] = [self.lead.encode("utf-8")]
        for c0 in range(0, len(nums), _CHUNK):
            mat = _num_matrix(nums[c0:c0 + _CHUNK], self.digits)
            cid = ids[c0:c0 + _CHUNK]
            W = mat.shape[1]
            full = np.empty((len(mat), W + S), dtype=np.uint8)
            full[:, :W] = mat
            full[:, W:] = tab[cid]
            nz = full != 0
            flat = full[nz].tobytes()
            lr = np.flatnonzero(long_[cid])
            if not len(lr):
                out.append(flat)
                continue
            ends = np.cumsum(np.count_nonzero(nz, axis=1))[lr].tolist()
            a = 0
            for e, r in zip(ends, lr.tolist()):
                out.append(flat[a:e])
                out.append(texts[int(cid[r])])
                a = e
            out.append(flat[a:])
        return b"".join(out).decode("utf-8")

    # attributes -------------------------------------------------------------
    def attr_literal(self, name: str, v: Any, ind: int) -> str | None:
        """'[name value]' as finished text (None: value not writable)."""
        n = _safe_name(name)
        if type(v) is float or _is_number(v):
            return f"[{n} {_fmt_scalar(float(v), self.digits)}]"
        if isinstance(v, str):
            return f"[{n}]" if v == "" else f"[{n} {_quote(v)}]"
        if isinstance(v, IObj):
            sub = _Writer(self.digits)
            sub.obj(v, ind + 1)
            return f"[{n}\n" + sub.finish() + " " * (4 * ind) + "]"
        return None

    def attrs_literal(self, items: Any, ind: int) -> str:
        parts = [self.attr_literal(n, v, ind) for n, v in items]
        return " ".join(p for p in parts if p is not None)

    # objects ------------------------------------------------------------------
    def head(self, v: Any, ind: int = 0) -> str:
        """The line that opens an object: '[OBJECT <attributes> NAME'."""
        pre = " " * (4 * ind)
        name = v.name if isinstance(v, IObj) else None
        attrs = self.attrs_literal(v.attr_items(), ind) if isinstance(v, IObj) else ""
        return f"{pre}[OBJECT {attrs + ' ' if attrs else ''}{_safe_name(name)}\n"

    def obj(self, v: Any, ind: int = 0) -> None:
        pre = " " * (4 * ind)
        self.lit(self.head(v, ind))
        self.body(v, ind + 1)
        self.lit(f"{pre}]\n")

    def polyline_run(self, run: list[PolyObj]) -> None:
        """Top-level polyline objects one after another (``plain_polylines``), written
        as one body with the objects' heads between their records: the same text as
        each written alone, at the cost of one (illustrt's output of tens of thousands
        of small objects)."""
        heads = [self.head(o, 0) for o in run]
        nrec = np.array([o.n_records for o in run], dtype=np.int64)
        first = np.concatenate([[0], np.cumsum(nrec)])
        verts = np.concatenate([o.verts[o.index[o.offsets[0]:o.offsets[-1]]] for o in run])
        counts = np.concatenate([np.diff(o.offsets) for o in run])
        offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        by_names: dict[tuple[str, ...], tuple[list, list]] = {}
        for o, base in zip(run, first[:-1].tolist()):   # one step per object
            if isinstance(o.rec_attrs, RecordAttrs):  # (plain_polylines: columns or none)
                for names, recs, vals in o.rec_attrs.groups:
                    r, v = by_names.setdefault(names, ([], []))
                    r.append(recs + base)
                    v.append(vals)
        ra = RecordAttrs([(n, np.concatenate(r), np.concatenate(v)) for n, (r, v) in by_names.items()])
        merged = PolyObj.from_arrays(POLYLINES, verts, offsets, np.arange(len(verts), dtype=np.int64),
                                     rec_attrs=ra if ra.groups else None)
        self.lit(heads[0])
        self.poly(merged, 1, first[1:-1], ["]\n" + h for h in heads[1:]])
        self.lit("]\n")

    def body(self, v: Any, ind: int) -> None:
        pre = " " * (4 * ind)
        if _is_number(v):
            self.put(f"{pre}[NUMBER %s]\n", [float(v)])
        elif isinstance(v, str):
            self.lit(f"{pre}[STRING {_quote(v)}]\n")
        elif isinstance(v, (Point, Vector, Plane)):
            kw = {Point: "POINT", Vector: "VECTOR", Plane: "PLANE"}[type(v)]
            self.put(f"{pre}[{kw} " + " ".join(["%s"] * len(v.xyz)) + "]\n", v.xyz)
        elif isinstance(v, CtlPt):
            self.put(f"{pre}[CTLPT {v.ptype} " + " ".join(["%s"] * len(v.coords)) + "]\n",
                     v.coords)
        elif isinstance(v, Matrix):
            self.put(f"{pre}[MATRIX\n" + f"{pre}    %s %s %s %s\n" * 4 + f"{pre}]\n", v.m)
        elif isinstance(v, IritList):
            for it in v.items:
                self.obj(it, ind)
        elif isinstance(v, PolyObj):
            self.poly(v, ind)
        elif isinstance(v, Curve):
            self.curve(v, ind)
        elif isinstance(v, Surface):
            self.surface(v, ind)
        elif isinstance(v, TrimSurface):
            self.trimsrf(v, ind)
        elif isinstance(v, Trivar):
            self.trivar(v, ind)
        elif isinstance(v, Instance):
            # the referenced name as IRIT writes names: upper case
            row = f"{pre}    %s %s %s %s"
            self.put(f"{pre}[INSTANCE {_safe_name(v.ref.upper())}\n" + (row + "\n") * 3 + row
                     + "]\n", v.m)
        else:
            tn = getattr(v, "TYPE_NAME", type(v).__name__)
            raise IritError(f"cannot write a value of type {tn} to a data file")

    def rows(self, a: np.ndarray, pre: str) -> None:
        """Control points, one '[c1 c2 ...]' per line."""
        a = np.asarray(a, dtype=np.float64)
        a = a.reshape(len(a), -1)
        n, w = a.shape
        if n == 0 or w == 0:
            return
        ids = np.full((n, w), self.sid(" "), dtype=np.int32)
        ids[:, -1] = self.sid(f"]\n{pre}[")
        self.block(f"{pre}[", a.reshape(-1), ids.reshape(-1), "]\n")

    def knots(self, kv: np.ndarray, periodic: bool, pre: str) -> None:
        self.put(f"{pre}[{'KVP' if periodic else 'KV'}" + " %s" * len(kv) + "]\n", kv)

    def curve(self, c: Curve, ind: int) -> None:
        pre = " " * (4 * ind)
        if c.knots is None:
            self.lit(f"{pre}[CURVE BEZIER {c.n} {c.ptype}\n")
        else:
            self.lit(f"{pre}[CURVE BSPLINE {c.n} {c.order} {c.ptype}\n")
            self.knots(c.knots, c.periodic, pre + "    ")
        self.rows(c.ctlpts, pre + "    ")
        self.lit(f"{pre}]\n")

    def surface(self, s: Surface, ind: int) -> None:
        pre = " " * (4 * ind)
        nu, nv = s.size
        if s.knots_u is None and s.knots_v is None:
            self.lit(f"{pre}[SURFACE BEZIER {nu} {nv} {s.ptype}\n")
        else:
            if s.knots_u is None or s.knots_v is None:
                raise IritError("cannot write a surface with a knot vector in one direction only")
            self.lit(f"{pre}[SURFACE BSPLINE {nu} {nv} {s.orders[0]} {s.orders[1]} {s.ptype}\n")
            self.knots(s.knots_u, s.periodic_u, pre + "    ")
            self.knots(s.knots_v, s.periodic_v, pre + "    ")
        self.rows(s.ctlpts.reshape(-1, s.ctlpts.shape[2]), pre + "    ")
        self.lit(f"{pre}]\n")

    def trimsrf(self, t: TrimSurface, ind: int) -> None:
        pre = " " * (4 * ind)
        self.lit(f"{pre}[TRIMSRF\n")
        self.surface(t.surface, ind + 1)
        for loop in t.loops:
            self.lit(f"{pre}    [TRIMCRV\n")
            for seg in loop:
                self.lit(f"{pre}        [TRIMCRVSEG\n")
                self.curve(seg, ind + 3)
                self.lit(f"{pre}        ]\n")
            self.lit(f"{pre}    ]\n")
        self.lit(f"{pre}]\n")

    def trivar(self, t: Trivar, ind: int) -> None:
        pre = " " * (4 * ind)
        sizes = " ".join(map(str, t.size))
        if t.is_bezier:
            self.lit(f"{pre}[TRIVAR BEZIER {sizes} {t.ptype}\n")
        else:
            if any(k is None for k in t.knots):
                raise IritError("cannot write a trivariate with knot vectors in some directions only")
            self.lit(f"{pre}[TRIVAR BSPLINE {sizes} {' '.join(map(str, t.orders))} {t.ptype}\n")
            for kv, per in zip(t.knots, t.periodic):
                assert kv is not None
                self.knots(kv, per, pre + "    ")
        self.rows(t.ctlpts.reshape(-1, t.ctlpts.shape[3]), pre + "    ")
        self.lit(f"{pre}]\n")

    def poly(self, p: PolyObj, ind: int, starts: np.ndarray | None = None,
             heads: list[str] | None = None) -> None:
        """Records and their vertices: the numbers in file order and the id of the text
        after each, built with array indexing (Python work only for attributes).

        With ``starts`` (record numbers) and ``heads`` (texts), heads[k] is written
        before record starts[k]: how a run of objects goes out as one body
        (``polyline_run``)."""
        pre = " " * (4 * ind)
        vpre = pre + "    "
        kw = {POLYGONS: "POLYGON", POLYLINES: "POLYLINE", POINTS: "POINTLIST"}[p.kind]
        M = p.n_records
        if M == 0:
            return
        p = to_irit_orientation(p)  # IRIT's vertex order, PLANE and normals point inside
        counts = p.counts().astype(np.int64)
        K = int(counts.sum())
        corner_v = p.verts[p.index[p.offsets[0]:p.offsets[-1]]] if K else np.zeros((0, 3))
        planes = p.planes if (p.kind == POLYGONS and p.planes is not None
                              and len(p.planes) == M) else None
        normals = p.normals if p.normals is not None and len(p.normals) == K else None
        internal = p.internal if p.internal is not None and len(p.internal) == K else None
        # the texts that open a record: one per head group (record_heads)
        plane_open = "[PLANE " if planes is not None else ""
        prefixes, rec_grp, anums = self.record_heads(p, M, ind, f"{pre}[{kw} ", plane_open)
        norm_open = "[NORMAL " if normals is not None else ""
        lead_def = f"{vpre}[{norm_open}"
        leads: dict[int, str] = {}
        if internal is not None and internal.any():
            for ci in np.flatnonzero(internal).tolist():
                leads[ci] = f"{vpre}[[INTERNAL] {norm_open}"
        for ci, ad in sorted((p.corner_attrs or {}).items()):
            if 0 <= ci < K and ad:
                extra = self.attrs_literal(ad.values(), ind + 2)
                if extra:
                    leads[ci] = leads.get(ci, lead_def).replace(f"{vpre}[", f"{vpre}[{extra} ", 1)
        close = f"{pre}]\n"
        # numbers per record: [4 plane] count, then per vertex [3 normal] 3 coordinates
        hw = 5 if planes is not None else 1
        vw = 6 if normals is not None else 3
        na = np.zeros(M, dtype=np.int64)  # numeric head attributes of each record
        for recs, vals, _ in anums:
            na[recs] = vals.shape[1]
        rec_len = na + hw + counts * vw
        n_tot = int(rec_len.sum())
        nums = np.empty(n_tot)
        ids = np.full(n_tot, self.sid(" "), dtype=np.int32)
        # first number of record r (its attributes), then its plane and count
        rec_start = np.cumsum(rec_len) - rec_len
        for recs, vals, seps in anums:
            pos = rec_start[recs][:, None] + np.arange(vals.shape[1])
            nums[pos] = vals
            ids[pos] = np.array([self.sid(t) for t in seps], dtype=np.int32)
        rec_start = rec_start + na
        hcols = np.hstack([planes, counts[:, None].astype(np.float64)]) if planes is not None \
            else counts[:, None].astype(np.float64)
        hpos = rec_start[:, None] + np.arange(hw)
        nums[hpos] = hcols
        rec_of_corner = np.repeat(np.arange(M), counts)
        first_corner = np.cumsum(counts) - counts
        last_corner = first_corner + counts - 1
        vstart = rec_start[rec_of_corner] + hw + (np.arange(K) - first_corner[rec_of_corner]) * vw
        vcols = np.hstack([normals, corner_v]) if normals is not None else corner_v
        nums[vstart[:, None] + np.arange(vw)] = vcols
        if planes is not None:
            ids[rec_start + 3] = self.sid("] ")
        if normals is not None:
            ids[vstart + 2] = self.sid("] ")
        # text after the count: a vertex lead (or, with no vertices, the close)
        cnt_pos = rec_start + hw - 1
        ids[cnt_pos] = self.sid("\n" + lead_def)
        zpos = vstart + vw - 1
        if K:
            ids[zpos] = self.sid("]\n" + lead_def)  # the next vertex's lead
        # after a record's last number: its close and the next record's head (or nothing)
        nxt = np.append(rec_grp[1:], len(prefixes))
        has = counts > 0
        zl = zpos[np.maximum(last_corner, 0)] if K else np.zeros(M, dtype=np.int64)
        after = prefixes + [""]
        if starts is None or heads is None or not len(starts):
            shut = np.array([self.sid("]\n" + close + h) for h in after], dtype=np.int32)
            shut0 = np.array([self.sid("\n" + close + h) for h in after], dtype=np.int32)
            ids[np.where(has, zl, cnt_pos)] = np.where(has, shut[nxt], shut0[nxt])
        else:
            # the text after a record: its close, the head of an object starting at the
            # next record, that record's own head; one table entry per combination
            before = np.full(M + 1, -1, dtype=np.int64)
            before[np.asarray(starts, dtype=np.int64)] = np.arange(len(starts))
            key = (before[1:] + 1) * len(after) + nxt
            uk, inv = np.unique(key, return_inverse=True)
            t1, t0 = [], []
            for k in uk.tolist():   # one step per object of the run
                b, g = divmod(k, len(after))
                h = (heads[b - 1] if b else "") + after[g]
                t1.append(self.sid("]\n" + close + h))
                t0.append(self.sid("\n" + close + h))
            ids[np.where(has, zl, cnt_pos)] = np.where(has, np.array(t1, dtype=np.int32)[inv],
                                                       np.array(t0, dtype=np.int32)[inv])
        for c in sorted(leads):
            r = int(rec_of_corner[c])
            if c == first_corner[r]:
                ids[cnt_pos[r]] = self.sid("\n" + leads[c])
            else:
                ids[zpos[c - 1]] = self.sid("]\n" + leads[c])
        # the last number's text is the block's tail: fix it through block()
        tail_id = int(ids[-1])
        tail = list(self.table)[tail_id] if tail_id >= 0 else ""
        self.block(prefixes[int(rec_grp[0])], nums, ids, tail)

    def record_heads(self, p: PolyObj, M: int, ind: int, open_: str,
                     plane_open: str) -> tuple[list[str], np.ndarray, list]:
        """How each record head is written: (prefixes, rec_grp, anums).

        Records whose attributes are all numbers are grouped by their attribute names;
        the values go into the number stream (formatted in bulk with the vertices), so a
        group needs only its texts: prefixes[g] is the text before the first number of
        a record of group g, and anums holds per group (records, values (n, a), the
        texts after each value).  Records with other attributes get their whole head
        as a literal prefix.  Group 0 is the plain head.
        """
        prefixes = [open_ + plane_open]
        rec_grp = np.zeros(M, dtype=np.int64)
        if isinstance(p.rec_attrs, RecordAttrs):  # already grouped by names: no loop
            anums = []
            for names, recs, gvals in p.rec_attrs.groups:
                keep = (recs >= 0) & (recs < M)
                rec_grp[recs[keep]] = len(prefixes)
                prefixes.append(f"{open_}[{_safe_name(names[0])} ")
                seps = [f"] [{_safe_name(n)} " for n in names[1:]] + ["] " + plane_open]
                anums.append((recs[keep], gvals[keep], seps))
            return prefixes, rec_grp, anums
        groups: dict[Any, int] = {(): 0}
        members: list[list[int]] = [[]]
        values: list[list[tuple[float, ...]]] = [[]]
        for ri, ad in (p.rec_attrs or {}).items():  # one step per record with attributes
            if not ad or not 0 <= ri < M:
                continue
            names, vals = zip(*ad.values())
            tps = set(map(type, vals))
            if tps == _FLOAT_ONLY or all(_is_number(v) and not isinstance(v, bool)
                                         for v in vals):
                g = groups.get(names)
                if g is None:
                    g = groups[names] = len(prefixes)
                    prefixes.append(f"{open_}[{_safe_name(names[0])} ")
                    members.append([])
                    values.append([])
                members[g].append(ri)
                values[g].append(vals)
            else:
                extra = self.attrs_literal(ad.values(), ind + 1)
                if not extra:
                    continue
                key = (_LITERAL, extra)
                g = groups.get(key)
                if g is None:
                    g = groups[key] = len(prefixes)
                    prefixes.append(f"{open_}{extra} {plane_open}")
                    members.append([])
                    values.append([])
                members[g].append(ri)
            rec_grp[ri] = g
        anums = []
        for key, g in groups.items():
            if g == 0 or key[0] is _LITERAL:
                continue
            seps = [f"] [{_safe_name(n)} " for n in key[1:]] + ["] " + plane_open]
            anums.append((np.array(members[g], dtype=np.int64),
                          np.array(values[g], dtype=np.float64).reshape(len(members[g]), -1),
                          seps))
        return prefixes, rec_grp, anums


def dumps_itd(obj: Any, digits: int | None = None) -> str:
    """The data-file text of one object (with its name and attributes).

    Numbers are written exactly (they read back bit for bit) unless ``digits``
    asks for that many significant digits (shorter and faster output).
    """
    w = _Writer(digits)
    try:
        w.obj(obj, 0)
    except RecursionError:
        raise IritError("cannot write: objects nested too deeply") from None
    return w.finish()


def plain_polylines(obj: Any) -> bool:
    """A polyline object that ``_Writer.polyline_run`` writes with others: records, no
    per-corner data, record attributes in columns (or none)."""
    if type(obj) is not PolyObj or obj.kind != POLYLINES or obj.n_records == 0:
        return False
    return (obj.normals is None and obj.internal is None and not obj.corner_attrs
            and (obj.rec_attrs is None or isinstance(obj.rec_attrs, RecordAttrs)))


def dumps_many_itd(objs: list[Any], digits: int | None = None) -> str:
    """The data-file text of several objects, one after another: ``dumps_itd`` of each,
    joined, with every number of them formatted in one pass (many small objects, as
    illustrt writes, cost little more than one big one)."""
    w = _Writer(digits)
    try:
        i = 0
        while i < len(objs):
            j = i
            while j < len(objs) and plain_polylines(objs[j]):
                j += 1
            if j - i >= 2:
                w.polyline_run(objs[i:j])
                i = j
                continue
            w.obj(objs[i], 0)
            i += 1
    except RecursionError:
        raise IritError("cannot write: objects nested too deeply") from None
    return w.finish()


def dumps_bytes_itd(obj: Any, digits: int | None = None) -> bytes:
    """Like dumps_itd, as UTF-8 bytes."""
    return dumps_itd(obj, digits).encode("utf-8")


def save_itd(path: str, obj: Any, digits: int | None = None) -> None:
    """Write one object to ``path`` atomically; a name ending in .gz is gzipped, one
    ending in .ibd is irilike's binary form (``irilike.io.ibd``)."""
    from irilike.io import ibd
    from irilike.io.atomic import atomic_write

    data = dumps_bytes_itd(obj, digits)
    if ibd.is_binary_name(path):
        data = ibd.pack(data)
    if path.lower().endswith(".gz"):
        import gzip  # (here: most files are not compressed)
        data = gzip.compress(data, compresslevel=6)
    try:
        atomic_write(path, data)
    except OSError as e:
        raise IritError(f"cannot write '{path}': {e.strerror or e}") from None
