"""IRIT text data files (.itd, .itd.gz): reading and writing.

Reading goes in vectorized passes over the whole text and a small Python walk
over the objects:

1. *Tokenize*: the bytes are classified with ``bytes.translate`` and token
   starts and ends found with numpy; every number token of the file is
   converted in one ``np.fromstring`` call.
2. *Brackets*: depths come from a cumulative sum and every ``[`` is matched
   with its ``]`` level by level, so the walk can jump over any sub-tree.
3. *Walk*: objects, attributes, curves and surfaces are read in Python (control
   points as one array slice); polygonal bodies are only noted.
4. *Polygons*: every polygonal body of the file is decoded in one batch with
   array operations grouped by bracket depth (no Python loop per vertex), then
   cut into its objects.

Writing builds one template (``%s`` per number) and formats all numbers in one
vectorized fixed-point call that is exact: every number reads back bit for bit
(numbers with no exact fixed-point form, i.e. full-precision ones, use repr).
"""
from __future__ import annotations

import gzip
import math
import re
import zlib
from typing import Any

import numpy as np

from irilike.lang.errors import IritError
from irilike.model.geom import POINTS, POLYGONS, POLYLINES, Curve, PolyObj, Surface
from irilike.model.values import (PTYPES, CtlPt, IObj, IritList, Matrix, Plane, Point, Vector,
                                  ptype_width)

__all__ = ["load_itd", "loads_itd", "read_bytes_itd", "save_itd", "dumps_itd", "dumps_bytes_itd",
           "format_numbers"]

# token kinds
OPEN, CLOSE, WORD, NUM, STR = 1, 2, 3, 4, 5

# body keywords of bulk data and of single-bracket values
_BULK_KW = {"OBJECT", "POLYGON", "POLYLINE", "POINTLIST", "CURVE", "SURFACE"}
_SIMPLE_KW = {"NUMBER", "POINT", "VECTOR", "PLANE", "CTLPT", "MATRIX", "STRING"}
# objects IRIT writes that irilike does not model yet: skipped with a warning
_UNSUPPORTED_KW = {"TRIMSRF", "TRIVAR", "MODEL", "MDLTSRF", "MULTIVAR", "TRIANGSRF",
                   "INSTANCE", "VMODEL", "TRISRF", "MULTIVARIATE", "TRIMCRV"}
_BODY_KW = _BULK_KW | _SIMPLE_KW | _UNSUPPORTED_KW
_REC_KINDS = {"POLYGON": POLYGONS, "POLYLINE": POLYLINES, "POINTLIST": POINTS}

# byte classes: 0 space, 1 '[', 2 ']', 3 string start, 4 string body (set later),
# 5 a character numbers use, 6 any other character
_LUT = np.full(256, 6, dtype=np.uint8)
for _c in b" \t\r\n\f\v\x00":
    _LUT[_c] = 0
_LUT[ord("[")] = 1
_LUT[ord("]")] = 2
for _c in b"0123456789.+-eE":
    _LUT[_c] = 5
_NUMSTART = np.zeros(256, dtype=bool)
for _c in b"0123456789.+-":
    _NUMSTART[_c] = True
_STR_OR_COMMENT = re.compile(rb'"[^"]*"|"[^"]*\Z|#[^\n]*')
_CLS_TABLE = bytes(_LUT.tolist())
_NUMBUF_TABLE = bytes(32 if c in b" \t\r\n\f\v\x00[]" else c for c in range(256))
_DELTA = np.zeros(8, dtype=np.int32)
_DELTA[OPEN], _DELTA[CLOSE] = 1, -1
_KIND_OF_CLASS = np.array([0, OPEN, CLOSE, STR, 0, NUM, NUM], dtype=np.uint8)


# ---------------------------------------------------------------------------
# tokenizer
# ---------------------------------------------------------------------------
class _Tokens:
    """The token arrays of one file (positions are byte offsets into ``data``)."""

    def __init__(self, data: bytes, source: str) -> None:
        self.data = data
        self.source = source
        self.u64: np.ndarray | None = None  # unaligned uint64 view, made on first use
        self._scan(self._first_bracket(data))

    @staticmethod
    def _first_bracket(data: bytes) -> int:
        """Where the objects start: the first '[' that is not in a comment."""
        start = 0
        while True:
            pos = data.find(b"[", start)
            if pos < 0:  # only a banner (or nothing): no objects
                return len(data)
            line = data.rfind(b"\n", 0, pos) + 1
            if b"#" not in data[line:pos]:
                return pos
            nl = data.find(b"\n", pos)
            if nl < 0:
                return len(data)
            start = nl + 1

    def line_of(self, pos: int) -> int:
        return self.data.count(b"\n", 0, max(0, min(pos, len(self.data)))) + 1

    def err(self, pos: int, what: str) -> IritError:
        return IritError(f"{self.source}:{self.line_of(pos)}: {what}")

    def _scan(self, base: int) -> None:
        data = self.data
        body = data[base:]
        # bytes.translate classifies and blanks at memory speed (numpy lookups do not)
        cls = np.frombuffer(bytearray(body.translate(_CLS_TABLE)), dtype=np.uint8)
        numbuf = bytearray(body.translate(_NUMBUF_TABLE))
        str_ends: list[int] = []
        if b'"' in body or b"#" in body:
            # strings and comments are few: a regex finds them, the rest stays numpy
            for m in _STR_OR_COMMENT.finditer(data, base):
                s, e = m.start() - base, m.end() - base
                numbuf[s:e] = b" " * (e - s)
                if data[m.start()] == ord("#"):
                    cls[s:e] = 0
                    continue
                if e - s < 2 or data[m.end() - 1] != ord('"'):
                    raise self.err(m.start(), "unterminated string")
                cls[s] = 3
                cls[s + 1:e] = 4
                str_ends.append(e)
        n = len(cls)
        other = cls >= 5
        # runs of word/number bytes: their edges alternate start, end, start, ...
        edges = np.flatnonzero(other[1:] != other[:-1]) + 1
        if n and other[0]:
            edges = np.concatenate([[0], edges])
        if n and other[-1]:
            edges = np.concatenate([edges, [n]])
        run_starts, run_ends = edges[0::2], edges[1::2]
        # token starts: every bracket and string start, and the first byte of each run
        start_mask = (cls - np.uint8(1)) < 3  # classes 1..3 (0 wraps around to 255)
        start_mask[run_starts] = True
        starts = np.flatnonzero(start_mask)
        kinds = cls[starts]
        ends = starts + 1
        is_run = kinds >= 5
        ends[is_run] = run_ends
        if str_ends:
            ends[kinds == 3] = np.asarray(str_ends, dtype=np.int64)
        run_idx = np.flatnonzero(is_run)
        run_s = starts[run_idx]
        raw = np.frombuffer(body, dtype=np.uint8)
        self.starts = starts + base
        self.ends = ends + base
        # a number starts like one; a word like "200,0,200" fails the conversion
        # below and sends us to the exact (slower) classification
        numeric = _NUMSTART[raw[run_s]]
        vals = self._convert(numbuf, starts, ends, run_idx, numeric)
        if vals is None:
            numeric = numeric & ~np.logical_or.reduceat(cls == 6, run_s)
            vals = self._convert(numbuf, starts, ends, run_idx, numeric)
            if vals is None:
                self._bad_number(run_idx[numeric])
        if not np.all(np.isfinite(vals)):
            t = int(run_idx[numeric][np.flatnonzero(~np.isfinite(vals))[0]])
            raise self.err(int(starts[t]) + base, f"number '{self.text(t)}' is out of range")
        out = _KIND_OF_CLASS[kinds]
        out[run_idx[~numeric]] = WORD
        self.kinds = out
        self.nums = vals
        self.numidx = np.cumsum(out == NUM, dtype=np.int64) - 1  # token -> index into nums
        self._brackets()

    @staticmethod
    def _convert(numbuf: bytearray, starts: np.ndarray, ends: np.ndarray, run_idx: np.ndarray,
                 numeric: np.ndarray) -> np.ndarray | None:
        """All number tokens in one fromstring call, or None when that fails."""
        if not np.any(numeric):
            return np.zeros(0)
        wt = run_idx[~numeric]
        if len(wt):
            buf = np.frombuffer(bytearray(numbuf), dtype=np.uint8)
            ws = starts[wt]
            wl = ends[wt] - ws
            buf[np.repeat(ws - (np.cumsum(wl) - wl), wl) + np.arange(int(wl.sum()))] = 32
            text = buf.tobytes()
        else:
            text = bytes(numbuf)
        try:
            vals = np.fromstring(text, dtype=np.float64, sep=" ")
        except ValueError:
            return None
        return vals if len(vals) == int(np.count_nonzero(numeric)) else None

    def _bad_number(self, num_tok: np.ndarray) -> None:
        for t in num_tok.tolist():
            text = self.text(t)
            try:
                float(text)
            except ValueError:
                raise self.err(int(self.starts[t]), f"'{text}' is not a number") from None
        raise self.err(0, "malformed numbers")  # pragma: no cover - defensive

    def _brackets(self) -> None:
        k = self.kinds
        is_o = k == OPEN
        is_c = k == CLOSE
        cd = np.cumsum(_DELTA[k], dtype=np.int32)
        self.depth = cd  # for OPEN: its inner level; else the level it sits in
        T = len(k)
        if T and cd.min() < 0:
            t = int(np.flatnonzero(cd < 0)[0])
            raise self.err(int(self.starts[t]), "unexpected ']'")
        if T and cd[-1] != 0:
            lvl1 = np.flatnonzero(is_o & (cd == 1))
            first = int(lvl1[-1]) if len(lvl1) else 0
            raise IritError(f"{self.source}:{self.line_of(len(self.data))}: unexpected end of "
                            f"file: '[' opened at line {self.line_of(int(self.starts[first]))} "
                            f"is never closed")
        match = np.full(T, -1, dtype=np.int64)
        ob = np.flatnonzero(is_o)
        cb = np.flatnonzero(is_c)
        olev = cd[ob]
        clev = cd[cb] + 1
        # per level the brackets alternate, so the k-th '[' of a level matches the
        # k-th ']' of the same level
        top = int(olev.max()) if len(ob) else 0
        if top <= 32:  # the usual shallow file: a pass per level beats sorting
            for lev in range(1, top + 1):
                match[ob[olev == lev]] = cb[clev == lev]
        else:
            match[ob[np.argsort(olev, kind="stable")]] = cb[np.argsort(clev, kind="stable")]
        self.match = match

    # token access ---------------------------------------------------------
    def text(self, t: int) -> str:
        return self.data[int(self.starts[t]):int(self.ends[t])].decode("utf-8", "replace")

    def word(self, t: int) -> str | None:
        """The upper-cased word at token t, or None when it is not a word."""
        if t < len(self.kinds) and self.kinds[t] == WORD:
            return self.text(t).upper()
        return None

    def num(self, t: int) -> float:
        return float(self.nums[self.numidx[t]])


_FOLD = np.uint64(0xDFDFDFDFDFDFDFDF)  # clears the lower-case bit of ASCII letters
_LEN_MASK = np.array([(1 << (8 * i)) - 1 for i in range(8)] + [(1 << 64) - 1], dtype=np.uint64)


def _word_keys(tk: _Tokens, toks: np.ndarray) -> np.ndarray:
    """A uint64 key per word token: its first 8 bytes, case-folded, for keyword tests.

    The data is viewed as one unaligned uint64 per byte offset, so a key is a single
    gather; bytes past the word are masked off and longer words are flagged.
    """
    if not len(toks):
        return np.zeros(0, dtype=np.uint64)
    if tk.u64 is None:
        padded = tk.data + bytes(8)
        tk.u64 = np.ndarray(shape=(len(tk.data),), dtype="<u8", buffer=padded, strides=(1,))
    s = tk.starts[toks]
    ln = tk.ends[toks] - s
    key = tk.u64[s] & _LEN_MASK[np.minimum(ln, 8)] & _FOLD
    key[ln > 8] ^= np.uint64(1) << np.uint64(63)  # long words never equal a short keyword
    return key


def _key(word: str) -> np.uint64:
    """The _word_keys key of a keyword."""
    v = 0
    for i, ch in enumerate(word.upper().encode()[:8]):
        v |= ch << (8 * i)
    v &= 0xDFDFDFDFDFDFDFDF
    if len(word) > 8:
        v ^= 1 << 63
    return np.uint64(v)


_K_NORMAL, _K_INTERNAL, _K_PLANE = _key("NORMAL"), _key("INTERNAL"), _key("PLANE")


# ---------------------------------------------------------------------------
# parser
# ---------------------------------------------------------------------------
class _Skip:
    """Marker for an object that was skipped (unsupported) with a warning."""


_SKIP = _Skip()


class _Parser:
    def __init__(self, tk: _Tokens, warnings: list[str]) -> None:
        self.tk = tk
        self.warnings = warnings
        self.cur = 0  # token being parsed, for messages about Python-level failures
        self.polys: list[_PolyStub] = []

    def err(self, t: int, what: str) -> IritError:
        t = min(max(t, 0), len(self.tk.starts) - 1)
        return self.tk.err(int(self.tk.starts[t]) if len(self.tk.starts) else 0, what)

    def warn(self, t: int, what: str) -> None:
        tk = self.tk
        self.warnings.append(f"{tk.source}:{tk.line_of(int(tk.starts[t]))}: {what}")

    # top level ------------------------------------------------------------
    def parse_file(self) -> list[Any]:
        tk = self.tk
        out: list[Any] = []
        t, T = 0, len(tk.kinds)
        while t < T:
            if tk.kinds[t] != OPEN or tk.word(t + 1) != "OBJECT":
                raise self.err(t, f"expected '[OBJECT', found {self.describe(t)}")
            v = self.parse_object(t)
            t = int(tk.match[t]) + 1
            if v is _SKIP:
                continue
            if isinstance(v, IritList) and (v.name or "").upper() == "MATRICES":
                out.extend(v.items)  # the view matrices, each with its name
            else:
                out.append(v)
        done: dict[int, PolyObj] = {}
        while self.polys:  # attributes of records may hold polygonal objects: rounds
            batch, self.polys = self.polys, []
            done.update(self.build_polys(batch))
        if done:
            out = [_replace_stubs(v, done) for v in out]
        return out

    def describe(self, t: int) -> str:
        tk = self.tk
        k = tk.kinds[t]
        if k == OPEN:
            w = tk.word(t + 1)
            return f"'[{w}'" if w else "'['"
        if k == CLOSE:
            return "']'"
        return f"'{tk.text(t)[:40]}'"

    def children(self, a: int, end: int) -> list[int]:
        """The brackets directly inside, from token a up to token end."""
        tk = self.tk
        out = []
        t = a
        while t < end:
            if tk.kinds[t] != OPEN:
                raise self.err(t, f"unexpected {self.describe(t)}")
            out.append(t)
            t = int(tk.match[t]) + 1
        return out

    # objects ----------------------------------------------------------------
    def parse_object(self, o: int) -> Any:
        tk = self.tk
        self.cur = o
        end = int(tk.match[o])
        t = o + 2
        attrs: list[tuple[str, Any]] = []
        name: str | None = None
        while t < end:
            k = tk.kinds[t]
            if k == OPEN:
                kw = tk.word(t + 1)
                # a body keyword starts the body, unless a name still follows (then this
                # bracket is an attribute that happens to share the keyword's spelling)
                if kw in _BODY_KW and (name is not None or not self._name_follows(t, end)):
                    break
                a = self.parse_attr(t)
                if a is not None:
                    attrs.append(a)
                t = int(tk.match[t]) + 1
            elif name is None:
                name = tk.text(t).strip('"') if k == STR else tk.text(t)
                t += 1
            else:
                raise self.err(t, f"unexpected {self.describe(t)} after the object name")
        value = self.parse_body(t, end, o)
        if value is _SKIP:
            return _SKIP
        if isinstance(value, IObj):
            value.name = None if name is None or name.upper() == "NONE" else name
            for an, av in attrs:
                value.set_attr(an, av)
        return value

    def _name_follows(self, t: int, end: int) -> bool:
        """Whether a bare name comes after the brackets starting at t (so they are attributes).

        An object has a few attributes: after 64 brackets with no name they are its body.
        """
        tk = self.tk
        for _ in range(64):
            if t >= end:
                return False
            if tk.kinds[t] != OPEN:
                return True
            t = int(tk.match[t]) + 1
        return False

    def parse_attr(self, a: int) -> tuple[str, Any] | None:
        tk = self.tk
        end = int(tk.match[a])
        if tk.kinds[a + 1] not in (WORD, NUM) or a + 1 >= end:
            raise self.err(a, "an attribute must start with its name")
        name = tk.text(a + 1)
        t = a + 2
        if t == end:
            return name, ""
        if tk.kinds[t] == OPEN:
            if tk.word(t + 1) != "OBJECT" or int(tk.match[t]) + 1 != end:
                raise self.err(a, f"unknown object type '{name}' (or a bad attribute value)")
            v = self.parse_object(t)
            return None if v is _SKIP else (name, v)
        ks = tk.kinds[t:end]
        if np.any((ks == OPEN) | (ks == CLOSE)):
            raise self.err(a, f"unknown object type '{name}' (or a bad attribute value)")
        if end - t == 1:
            k = ks[0]
            if k == NUM:
                return name, tk.num(t)
            if k == STR:
                return name, tk.text(t)[1:-1]
            return name, tk.text(t)
        texts = [tk.text(i) for i in range(t, end)]
        sep = "," if np.all(ks == NUM) else " "  # [RGB 255 0 0] -> "255,0,0" as IRIT spells it
        return name, sep.join(x[1:-1] if x.startswith('"') else x for x in texts)

    def parse_body(self, t: int, end: int, o: int) -> Any:
        tk = self.tk
        kids = self.children(t, end) if t < end and tk.word(t + 1) not in _REC_KINDS else None
        if t >= end:
            return IritList()
        kw = tk.word(t + 1)
        if kw in _REC_KINDS:
            return self.parse_poly(t, end, kw)
        assert kids is not None
        if kw == "OBJECT":
            items = []
            for c in kids:
                if tk.word(c + 1) != "OBJECT":
                    raise self.err(c, f"a list object holds objects, found {self.describe(c)}")
                v = self.parse_object(c)
                if v is not _SKIP:
                    items.append(v)
            return IritList(items)
        if kw in _UNSUPPORTED_KW:
            self.warn(t, f"{kw.lower()} objects are not supported yet; object skipped")
            return _SKIP
        if kw in ("CURVE", "SURFACE"):
            parts = []
            for c in kids:
                w = tk.word(c + 1)
                if w == "CURVE":
                    parts.append(self.parse_curve(c))
                elif w == "SURFACE":
                    parts.append(self.parse_surface(c))
                elif w in _UNSUPPORTED_KW:
                    self.warn(c, f"{w.lower()} objects are not supported yet; object skipped")
                    return _SKIP
                else:
                    raise self.err(c, f"unexpected {self.describe(c)} among freeform shapes")
            if any(p is _SKIP for p in parts):
                return _SKIP
            return parts[0] if len(parts) == 1 else IritList(parts)
        if kw in _SIMPLE_KW:
            if len(kids) != 1:
                raise self.err(kids[1], f"unexpected {self.describe(kids[1])} after a "
                                        f"{kw.lower()}")
            return self.parse_simple(t, kw)
        if kw is None:
            raise self.err(t, "expected an object body keyword after '['")
        raise self.err(t, f"unknown object type '{kw}'")

    # small values -----------------------------------------------------------
    def numbers(self, a: int, end: int, count: int | None, what: str) -> np.ndarray:
        """The numbers between tokens a and end (all must be numbers)."""
        tk = self.tk
        ks = tk.kinds[a:end]
        if np.any(ks != NUM):
            bad = a + int(np.flatnonzero(ks != NUM)[0])
            raise self.err(bad, f"{what}: expected a number, found {self.describe(bad)}")
        if count is not None and end - a != count:
            raise self.err(a if end > a else a - 1,
                           f"{what}: expected {count} numbers, found {end - a}")
        i = int(tk.numidx[a]) if end > a else 0
        return tk.nums[i:i + (end - a)].copy()

    def parse_simple(self, b: int, kw: str) -> Any:
        tk = self.tk
        end = int(tk.match[b])
        t = b + 2
        if kw == "NUMBER":
            return float(self.numbers(t, end, 1, "number")[0])
        if kw == "STRING":
            if end - t != 1 or tk.kinds[t] not in (STR, WORD):
                raise self.err(t, "string: expected one quoted string")
            s = tk.text(t)
            return s[1:-1] if tk.kinds[t] == STR else s
        if kw in ("POINT", "VECTOR"):
            v = self.numbers(t, end, 3, kw.lower())
            return Point(v) if kw == "POINT" else Vector(v)
        if kw == "PLANE":
            return Plane(self.numbers(t, end, 4, "plane"))
        if kw == "MATRIX":
            return Matrix(self.numbers(t, end, 16, "matrix").reshape(4, 4))
        if kw == "CTLPT":
            pt = self.ptype(t)
            return CtlPt(pt, self.numbers(t + 1, end, ptype_width(pt), "ctlpt"))
        raise self.err(b, f"unknown object type '{kw}'")  # pragma: no cover

    def ptype(self, t: int) -> str:
        w = self.tk.word(t)
        if w not in PTYPES:
            raise self.err(t, f"expected a point type (E1..E9, P1..P9), found {self.describe(t)}")
        return w

    def count(self, t: int, what: str, lo: int = 1) -> int:
        tk = self.tk
        if tk.kinds[t] != NUM:
            raise self.err(t, f"{what}: expected a number, found {self.describe(t)}")
        v = tk.num(t)
        if v != int(v) or v < lo or v > 1e9:
            raise self.err(t, f"{what}: expected a whole number of at least {lo}, found {tk.text(t)}")
        return int(v)

    # freeform ---------------------------------------------------------------
    def knots(self, t: int, end: int, expect_open: int, expect_per: int,
              what: str) -> tuple[np.ndarray, bool, int]:
        tk = self.tk
        if t >= end or tk.kinds[t] != OPEN or tk.word(t + 1) not in ("KV", "KVP"):
            raise self.err(t, f"{what}: expected a knot vector '[KV ...]'")
        periodic = tk.word(t + 1) == "KVP"
        e = int(tk.match[t])
        want = expect_per if periodic else expect_open
        kv = self.numbers(t + 2, e, want, f"{what} knot vector")
        if np.any(np.diff(kv) < 0):
            raise self.err(t, f"{what}: knot vector is not non-decreasing")
        return kv, periodic, e + 1

    def ctl_rows(self, t: int, end: int, n: int, width: int, what: str) -> np.ndarray:
        """n control points '[c1 .. cw]' from token t; the bracket must end right after."""
        tk = self.tk
        step = width + 2
        if end - t == n * step:
            ks = tk.kinds[t:end].reshape(n, step)
            if np.all(ks[:, 0] == OPEN) and np.all(ks[:, -1] == CLOSE) and np.all(ks[:, 1:-1] == NUM):
                i = int(tk.numidx[t + 1])
                rows = tk.nums[i:i + n * width]
                return rows.reshape(n, width).copy()
        # find the first bad point for the message
        p = t
        for j in range(n):
            if p >= end or tk.kinds[p] != OPEN:
                raise self.err(min(p, end), f"{what}: expected {n} control points, found {j}")
            e = int(tk.match[p])
            self.numbers(p + 1, e, width, f"{what} control point {j + 1}")
            p = e + 1
        raise self.err(p, f"{what}: more than {n} control points")

    def parse_curve(self, c: int) -> Curve:
        tk = self.tk
        self.cur = c
        end = int(tk.match[c])
        kind = tk.word(c + 2)
        if kind == "BEZIER":
            n = self.count(c + 3, "curve length", 1)
            pt = self.ptype(c + 4)
            rows = self.ctl_rows(c + 5, end, n, ptype_width(pt), "curve")
            return Curve(n, pt, rows)
        if kind == "BSPLINE":
            n = self.count(c + 3, "curve length", 1)
            k = self.count(c + 4, "curve order", 1)
            if k > n:
                raise self.err(c + 4, f"curve order {k} is larger than its length {n}")
            pt = self.ptype(c + 5)
            kv, per, t = self.knots(c + 6, end, n + k, n + 2 * k - 1, "curve")
            rows = self.ctl_rows(t, end, n, ptype_width(pt), "curve")
            return Curve(k, pt, rows, kv, per)
        if kind == "POWER":
            self.warn(c, "power basis curves are not supported yet; object skipped")
            return _SKIP  # type: ignore[return-value]
        raise self.err(c + 2, f"curve: expected BEZIER or BSPLINE, found {self.describe(c + 2)}")

    def parse_surface(self, s: int) -> Surface:
        tk = self.tk
        self.cur = s
        end = int(tk.match[s])
        kind = tk.word(s + 2)
        if kind == "BEZIER":
            nu = self.count(s + 3, "surface u length")
            nv = self.count(s + 4, "surface v length")
            pt = self.ptype(s + 5)
            w = ptype_width(pt)
            rows = self.ctl_rows(s + 6, end, nu * nv, w, "surface")
            return Surface((nu, nv), pt, rows.reshape(nv, nu, w))
        if kind == "BSPLINE":
            nu = self.count(s + 3, "surface u length")
            nv = self.count(s + 4, "surface v length")
            ku = self.count(s + 5, "surface u order")
            kv_ = self.count(s + 6, "surface v order")
            if ku > nu or kv_ > nv:
                raise self.err(s + 5, "surface order is larger than its length")
            pt = self.ptype(s + 7)
            w = ptype_width(pt)
            knu, pu, t = self.knots(s + 8, end, nu + ku, nu + 2 * ku - 1, "surface u")
            knv, pv, t = self.knots(t, end, nv + kv_, nv + 2 * kv_ - 1, "surface v")
            rows = self.ctl_rows(t, end, nu * nv, w, "surface")
            return Surface((ku, kv_), pt, rows.reshape(nv, nu, w), knu, knv, pu, pv)
        if kind == "POWER":
            self.warn(s, "power basis surfaces are not supported yet; object skipped")
            return _SKIP  # type: ignore[return-value]
        raise self.err(s + 2, f"surface: expected BEZIER or BSPLINE, found {self.describe(s + 2)}")

    # polygonal objects --------------------------------------------------------
    def parse_poly(self, t: int, end: int, kw0: str) -> "_PolyStub":
        """A placeholder: every polygonal body of the file is decoded in one batch."""
        stub = _PolyStub(t, end, kw0)
        self.polys.append(stub)
        return stub

    def build_polys(self, stubs: list["_PolyStub"]) -> dict[int, PolyObj]:
        """Decode polygonal bodies at once (vectorized over every record and vertex of
        the file, so many small objects cost little more than one big one)."""
        tk = self.tk
        if not stubs:
            return {}
        S = len(stubs)
        b_start = np.array([s.t for s in stubs], dtype=np.int64)
        b_end = np.array([s.end for s in stubs], dtype=np.int64)
        b_len = b_end - b_start
        # depth relative to each body: records at 1, their brackets at 2, vertex brackets at 3
        if S == 1:  # one body: slices, no gathers
            t0, t1 = int(b_start[0]), int(b_end[0])
            idx = np.arange(t0, t1)
            body_of = np.zeros(t1 - t0, dtype=np.int64)
            d = tk.depth[t0:t1] - (tk.depth[t0] - 1)
            k = tk.kinds[t0:t1]
        else:
            idx = np.repeat(b_start - (np.cumsum(b_len) - b_len), b_len) + np.arange(int(b_len.sum()))
            body_of = np.repeat(np.arange(S), b_len)
            d = tk.depth[idx] - (tk.depth[b_start] - 1)[body_of]
            k = tk.kinds[idx]
        isopen = k == OPEN
        self.cur = int(b_start[0])

        # positions in idx of the brackets of each level; a running count of them gives,
        # for any token, the bracket of that level it sits in (cheaper than searching)
        rec_mask = isopen & (d == 1)
        rec_pos = np.flatnonzero(rec_mask)
        rec = idx[rec_pos]
        rank_rec = np.cumsum(rec_mask, dtype=np.int32) - 1
        others = idx[(d == 0) & ~isopen & (k != CLOSE)]
        if len(others):
            raise self.err(int(others[0]), f"unexpected {self.describe(int(others[0]))}")
        rec_body = body_of[rec_pos]
        if np.any(tk.kinds[rec + 1] != WORD):
            bad = int(rec[np.flatnonzero(tk.kinds[rec + 1] != WORD)[0]])
            raise self.err(bad, f"expected a record keyword, found {self.describe(bad)}")
        want_kw = [s.kw for s in stubs]
        want_key = np.array([_key(w) for w in want_kw], dtype=np.uint64)[rec_body]
        want_len = np.array([len(w) for w in want_kw], dtype=np.int64)[rec_body]
        rkeys = _word_keys(tk, rec + 1)
        wrong = (rkeys != want_key) | (tk.ends[rec + 1] - tk.starts[rec + 1] != want_len)
        if np.any(wrong):
            i = int(np.flatnonzero(wrong)[0])
            raise self.err(int(rec[i]), f"expected '[{want_kw[rec_body[i]]}' like the records "
                                        f"before it, found {self.describe(int(rec[i]))}")
        nrec = len(rec)
        what = "polygonal object"

        # brackets one and two levels down: attributes or vertices, then vertex attributes
        c1_mask = isopen & (d == 2)
        c1_pos = np.flatnonzero(c1_mask)
        c1 = idx[c1_pos]
        rank_c1 = np.cumsum(c1_mask, dtype=np.int32) - 1
        head1 = tk.kinds[c1 + 1]
        if np.any(head1 == CLOSE):
            bad = int(c1[np.flatnonzero(head1 == CLOSE)[0]])
            raise self.err(bad, "empty brackets '[]'")
        is_attr1 = head1 == WORD
        key1 = np.zeros(len(c1), dtype=np.uint64)
        key1[is_attr1] = _word_keys(tk, c1[is_attr1] + 1)
        is_plane = is_attr1 & (key1 == _K_PLANE)
        gen1 = is_attr1 & ~is_plane
        is_vert = ~is_attr1
        c2_mask = isopen & (d == 3)
        c2_pos = np.flatnonzero(c2_mask)
        c2 = idx[c2_pos]
        rank_c2 = np.cumsum(c2_mask, dtype=np.int32) - 1
        par2 = rank_c1[c2_pos]
        head2 = tk.kinds[c2 + 1]
        key2 = np.zeros(len(c2), dtype=np.uint64)
        w2 = head2 == WORD
        key2[w2] = _word_keys(tk, c2[w2] + 1)
        in_vert2 = is_vert[par2] if len(c2) else np.zeros(0, bool)
        is_norm = in_vert2 & (key2 == _K_NORMAL)
        is_int = in_vert2 & (key2 == _K_INTERNAL) & (tk.match[c2] == c2 + 2)
        gen2 = in_vert2 & ~is_norm & ~is_int
        if np.any(in_vert2 & ~w2):
            bad = int(c2[np.flatnonzero(in_vert2 & ~w2)[0]])
            raise self.err(bad, f"{what}: a vertex holds attributes and three numbers, "
                                f"found {self.describe(bad)}")

        # everything inside a general attribute is parsed the slow way, below
        gen = np.concatenate([c1[gen1], c2[gen2]])
        keep = np.ones(len(idx), dtype=bool)
        if len(gen):
            mark = np.zeros(len(idx) + 1, dtype=np.int32)
            gpos = np.concatenate([c1_pos[gen1], c2_pos[gen2]])
            np.add.at(mark, gpos, 1)
            np.add.at(mark, gpos + (tk.match[gen] - gen) + 1, -1)
            keep = np.cumsum(mark[:-1]) == 0
        deep = keep & (d >= 4) & ~((k == CLOSE) & (d == 3))
        if np.any(deep):
            bad = int(idx[np.flatnonzero(deep)[0]])
            raise self.err(bad, f"{what}: unexpected {self.describe(bad)} inside a vertex attribute")
        heads = np.zeros(len(idx), dtype=bool)
        heads[rec_pos + 1] = True  # a body is one run of idx: the next token is at pos + 1
        heads[c1_pos[is_attr1] + 1] = True
        heads[c2_pos[w2] + 1] = True
        stray = keep & ~heads & ((k == WORD) | (k == STR)) & (d >= 1)
        if np.any(stray):
            bad = int(idx[np.flatnonzero(stray)[0]])
            raise self.err(bad, f"{what}: unexpected {self.describe(bad)}")

        # vertex counts: one number directly in each record
        cnt_pos = np.flatnonzero(keep & (k == NUM) & (d == 1))
        cnt_tok = idx[cnt_pos]
        cnt_rec = rank_rec[cnt_pos]
        per = np.bincount(cnt_rec, minlength=nrec)
        if np.any(per != 1):
            r = int(np.flatnonzero(per != 1)[0])
            msg = "missing vertex count" if per[r] == 0 else "more than one vertex count"
            raise self.err(int(rec[r]), f"{what}: {msg}")
        counts_f = tk.nums[tk.numidx[cnt_tok]]
        counts = np.clip(counts_f, -1, 2 ** 40).astype(np.int64)
        vrec = rank_rec[c1_pos[is_vert]]
        have = np.bincount(vrec, minlength=nrec)
        if np.any((counts != counts_f) | (counts != have)):
            r = int(np.flatnonzero((counts != counts_f) | (counts != have))[0])
            raise self.err(int(rec[r]), f"{what}: vertex count says {tk.text(int(cnt_tok[r]))} "
                                        f"but {int(have[r])} vertices follow")

        # numbers one level down: vertex coordinates and polygon planes
        n1_pos = np.flatnonzero(keep & (k == NUM) & (d == 2))
        n1 = idx[n1_pos]
        box1 = rank_c1[n1_pos]
        nper1 = np.bincount(box1, minlength=len(c1))
        bad1 = (is_vert & (nper1 != 3)) | (is_plane & (nper1 != 4)) | (gen1 & (nper1 != 0))
        if np.any(bad1):
            b = int(np.flatnonzero(bad1)[0])
            need = 3 if is_vert[b] else 4
            raise self.err(int(c1[b]), f"{what}: expected {need} numbers in "
                                       f"{'a vertex' if is_vert[b] else 'a plane'}, found {int(nper1[b])}")
        v1 = tk.nums[tk.numidx[n1]]
        verts = v1[is_vert[box1]].reshape(-1, 3)
        K = len(verts)
        offsets = np.zeros(nrec + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        planes = np.zeros((nrec, 4))
        has_plane = np.zeros(nrec, dtype=bool)
        if np.any(is_plane):
            prec = rank_rec[c1_pos[is_plane]]
            if np.any(np.bincount(prec, minlength=nrec) > 1):
                r = int(np.flatnonzero(np.bincount(prec, minlength=nrec) > 1)[0])
                raise self.err(int(rec[r]), f"{what}: more than one plane")
            planes[prec] = v1[is_plane[box1]].reshape(-1, 4)
            has_plane[prec] = True

        # vertex attributes: normals and internal-edge flags
        vert_of_c1 = np.cumsum(is_vert) - 1
        n2_pos = np.flatnonzero(keep & (k == NUM) & (d == 3))
        n2 = idx[n2_pos]
        box2 = rank_c2[n2_pos]
        nper2 = np.bincount(box2, minlength=len(c2))
        if np.any(is_norm & (nper2 != 3)):
            b = int(np.flatnonzero(is_norm & (nper2 != 3))[0])
            raise self.err(int(c2[b]), f"{what}: expected 3 numbers in a normal, found {int(nper2[b])}")
        normals = np.zeros((K, 3))
        has_normal = np.zeros(K, dtype=bool)
        if np.any(is_norm):
            nvert = vert_of_c1[par2[is_norm]]
            if np.any(np.bincount(nvert, minlength=K) > 1):
                raise self.err(int(c2[is_norm][0]), f"{what}: a vertex with two normals")
            normals[nvert] = tk.nums[tk.numidx[n2]][is_norm[box2]].reshape(-1, 3)
            has_normal[nvert] = True
        internal = np.zeros(K, dtype=bool)
        if np.any(is_int):
            internal[vert_of_c1[par2[is_int]]] = True

        rec_attrs: dict[int, dict] = {}
        corner_attrs: dict[int, dict] = {}
        for b in np.flatnonzero(gen1).tolist():
            a = self.parse_attr(int(c1[b]))
            if a is not None:
                r = int(rank_rec[c1_pos[b]])
                rec_attrs.setdefault(r, {})[a[0].lower()] = a
        for b in np.flatnonzero(gen2).tolist():
            a = self.parse_attr(int(c2[b]))
            if a is not None:
                corner_attrs.setdefault(int(vert_of_c1[par2[b]]), {})[a[0].lower()] = a

        # cut the batch into its objects
        r_lo = np.searchsorted(rec, b_start)
        r_hi = np.searchsorted(rec, b_end)
        out: dict[int, PolyObj] = {}
        newell = None
        for i, stub in enumerate(stubs):
            ra, rb = int(r_lo[i]), int(r_hi[i])
            va, vb = int(offsets[ra]), int(offsets[rb])
            v = verts[va:vb]
            cnt = counts[ra:rb]
            pl = None
            hp = has_plane[ra:rb]
            if hp.any():
                pl = planes[ra:rb]
                if not hp.all():  # some polygons lack a plane: compute theirs
                    if newell is None:
                        newell = _newell_planes(verts, counts)
                    pl = np.where(hp[:, None], pl, newell[ra:rb])
            nm = None
            hn = has_normal[va:vb]
            if hn.any():
                nm = normals[va:vb]
                if not hn.all():  # some vertices lack a normal: use their polygon's
                    if pl is None:
                        if newell is None:
                            newell = _newell_planes(verts, counts)
                        src = newell[ra:rb]
                    else:
                        src = pl
                    nm = np.where(hn[:, None], nm, np.repeat(src[:, :3], cnt, axis=0))
            it = internal[va:vb]
            ra_d = {r - ra: v_ for r, v_ in rec_attrs.items() if ra <= r < rb} if rec_attrs else {}
            ca_d = ({c - va: v_ for c, v_ in corner_attrs.items() if va <= c < vb}
                    if corner_attrs else {})
            obj = PolyObj(_REC_KINDS[stub.kw], v, offsets[ra:rb + 1] - va,
                          np.arange(vb - va, dtype=np.int64), planes=pl, normals=nm,
                          internal=it if it.any() else None,
                          rec_attrs=ra_d or None, corner_attrs=ca_d or None)
            obj.name = stub.name
            obj.attrs = stub.attrs
            out[id(stub)] = obj
        return out


class _PolyStub(IObj):
    """Stands in for a polygonal object until the batch decoding replaces it."""

    TYPE_NAME = "poly"
    __slots__ = ("t", "end", "kw")

    def __init__(self, t: int, end: int, kw: str) -> None:
        super().__init__()
        self.t, self.end, self.kw = t, end, kw


def _replace_stubs(v: Any, done: dict[int, PolyObj]) -> Any:
    """The value with every _PolyStub swapped for its decoded object (lists, attributes)."""
    if isinstance(v, _PolyStub):
        v = done[id(v)]
    if isinstance(v, IritList):
        v.items = [_replace_stubs(x, done) for x in v.items]
    tables = [v.attrs] if isinstance(v, IObj) else []
    if isinstance(v, PolyObj):
        tables += list((v.rec_attrs or {}).values()) + list((v.corner_attrs or {}).values())
    for table in tables:
        for key, (an, av) in list(table.items()):
            if isinstance(av, IObj):
                table[key] = (an, _replace_stubs(av, done))
    return v


def _newell_planes(verts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Plane (a, b, c, d) of each polygon by Newell's method (unit normal, a.p + d = 0)."""
    m = len(counts)
    out = np.zeros((m, 4))
    if m == 0 or len(verts) == 0:
        return out
    start = np.concatenate([[0], np.cumsum(counts)[:-1]])
    nxt = np.arange(len(verts)) + 1
    last = start + counts - 1
    ok = counts > 0
    nxt[last[ok]] = start[ok]
    p, q = verts, verts[nxt]
    cr = np.cross(p, q)
    nz = np.flatnonzero(ok)
    n = np.zeros((m, 3))
    n[nz] = np.add.reduceat(cr, start[nz], axis=0)
    c = np.zeros((m, 3))
    c[nz] = np.add.reduceat(verts, start[nz], axis=0) / counts[nz, None]
    ln = np.linalg.norm(n, axis=1)
    n = np.where(ln[:, None] > 0, n / np.where(ln > 0, ln, 1)[:, None], 0.0)
    out[:, :3] = n
    out[:, 3] = -np.einsum("ij,ij->i", n, c)
    return out


# ---------------------------------------------------------------------------
# public reading API
# ---------------------------------------------------------------------------
def read_bytes_itd(data: bytes, source_name: str = "<string>",
                   warnings: list[str] | None = None) -> list[Any]:
    """Parse the bytes of a data file into its top-level objects."""
    warns: list[str] = [] if warnings is None else warnings
    tk = _Tokens(data, source_name)
    p = _Parser(tk, warns)
    try:
        return p.parse_file()
    except IritError:
        raise
    except RecursionError:
        raise p.err(p.cur, "objects nested too deeply") from None
    except (IndexError, ValueError, TypeError, KeyError, OverflowError) as e:
        # a shape the checks above did not foresee: still the user's file at fault
        raise p.err(p.cur, f"malformed data ({e})") from None


def loads_itd(text: str, source_name: str = "<string>",
              warnings: list[str] | None = None) -> list[Any]:
    """Parse data-file text into its top-level objects (names set on each object).

    Unsupported objects are skipped; a message naming the line is appended to
    ``warnings`` when given.  A MATRICES list is flattened into its matrices
    (VIEW_MAT, PRSP_MAT).  Bad input raises IritError("source:line: ...").
    """
    return read_bytes_itd(text.encode("utf-8"), source_name, warnings)


def load_itd(path: str, warnings: list[str] | None = None) -> list[Any]:
    """Read a .itd or .itd.gz file (gzip is recognised by its magic bytes)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise IritError(f"cannot read '{path}': {e.strerror or e}") from None
    if data[:2] == b"\x1f\x8b":
        try:
            data = gzip.decompress(data)
        except (OSError, EOFError, zlib.error) as e:
            raise IritError(f"{path}: bad gzip data ({e})") from None
    return read_bytes_itd(data, path, warnings)


# ---------------------------------------------------------------------------
# number formatting (vectorized, exact)
# ---------------------------------------------------------------------------
_P10 = 10.0 ** np.arange(23)
_I10 = 10 ** np.arange(16, dtype=np.int64)
_TWO53 = float(2 ** 53)


_CHUNK = 1 << 17


def _num_matrix(a: np.ndarray, digits: int | None = None) -> np.ndarray:
    """Each number of ``a`` as right-aligned ASCII in a (N, W) uint8 matrix (0 = padding).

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
    """Each number of ``a`` as right-aligned ASCII in a (N, W) uint8 matrix (0 = padding).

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
    if x != x or x in (float("inf"), float("-inf")):
        return format_numbers([x], digits)[0]  # raises the writer's error
    if digits is not None and x != 0:
        x = round(x, max(0, min(22, digits - 1 - math.floor(math.log10(abs(x))))))
    if x == int(x) and abs(x) < 1e15:
        return "-0" if (x == 0 and str(x)[0] == "-") else str(int(x))
    return repr(x)


def _interleave(blocks: list[tuple[np.ndarray, np.ndarray]], order_block: np.ndarray,
                order_row: np.ndarray) -> np.ndarray:
    """Concatenate variable-length rows taken from several blocks, in the given order.

    A block is (data, row lengths); row i of block b is data[start_i : start_i + len_i].
    """
    data = np.concatenate([b for b, _ in blocks])
    lens_all = np.concatenate([ln for _, ln in blocks]).astype(np.int64)
    base = np.cumsum([0] + [len(ln) for _, ln in blocks])[:-1]
    src_off = np.cumsum(lens_all) - lens_all
    g = base[order_block] + order_row
    lens = lens_all[g]
    total = int(lens.sum())
    dst = np.cumsum(lens) - lens
    gather = np.repeat(src_off[g] - dst, lens) + np.arange(total)
    return data[gather]


# ---------------------------------------------------------------------------
# writer
# ---------------------------------------------------------------------------
_NAME_BAD = re.compile(r"[^A-Za-z0-9_.\-]")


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


def _is_number(v: Any) -> bool:
    return isinstance(v, (bool, int, float, np.floating, np.integer))


class _Writer:
    """Builds one template string, where every '%s' stands for the next number, and
    the list of those numbers; all numbers are formatted in one vectorized call."""

    def __init__(self, digits: int | None) -> None:
        self.digits = digits
        self.tpl: list[str] = []
        self.nums: list[np.ndarray] = []

    def put(self, text: str, nums: Any = None) -> None:
        self.tpl.append(text)
        if nums is not None:
            self.nums.append(np.asarray(nums, dtype=np.float64).reshape(-1))

    def finish(self) -> str:
        allnums = np.concatenate(self.nums) if self.nums else np.zeros(0)
        return "".join(self.tpl) % tuple(format_numbers(allnums, self.digits))

    # attributes -------------------------------------------------------------
    def attr_literal(self, name: str, v: Any, ind: int) -> str | None:
        """'[name value]' as finished text with '%' escaped (None: value not writable)."""
        n = _safe_name(name)
        if _is_number(v):
            text = f"[{n} {_fmt_scalar(float(v), self.digits)}]"
        elif isinstance(v, str):
            text = f"[{n}]" if v == "" else f"[{n} {_quote(v)}]"
        elif isinstance(v, IObj):
            sub = _Writer(self.digits)
            sub.obj(v, ind + 1)
            text = f"[{n}\n" + sub.finish() + " " * (4 * ind) + "]"
        else:
            return None
        return text.replace("%", "%%")

    def attrs_literal(self, items: Any, ind: int) -> str:
        parts = [self.attr_literal(n, v, ind) for n, v in items]
        return " ".join(p for p in parts if p is not None)

    # objects ------------------------------------------------------------------
    def obj(self, v: Any, ind: int = 0) -> None:
        pre = " " * (4 * ind)
        name = v.name if isinstance(v, IObj) else None
        attrs = self.attrs_literal(v.attr_items(), ind) if isinstance(v, IObj) else ""
        self.put(f"{pre}[OBJECT {attrs + ' ' if attrs else ''}{_safe_name(name)}\n")
        self.body(v, ind + 1)
        self.put(f"{pre}]\n")

    def body(self, v: Any, ind: int) -> None:
        pre = " " * (4 * ind)
        if _is_number(v):
            self.put(f"{pre}[NUMBER %s]\n", [float(v)])
        elif isinstance(v, str):
            self.put(f"{pre}[STRING {_quote(v)}]\n".replace("%", "%%"))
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
        else:
            tn = getattr(v, "TYPE_NAME", type(v).__name__)
            raise IritError(f"cannot write a value of type {tn} to a data file")

    def rows(self, a: np.ndarray, pre: str) -> None:
        """Control points, one '[c1 c2 ...]' per line."""
        a = np.asarray(a, dtype=np.float64)
        a = a.reshape(len(a), -1)
        self.put((f"{pre}[" + " ".join(["%s"] * a.shape[1]) + "]\n") * len(a), a)

    def knots(self, kv: np.ndarray, periodic: bool, pre: str) -> None:
        self.put(f"{pre}[{'KVP' if periodic else 'KV'}" + " %s" * len(kv) + "]\n", kv)

    def curve(self, c: Curve, ind: int) -> None:
        pre = " " * (4 * ind)
        if c.knots is None:
            self.put(f"{pre}[CURVE BEZIER {c.n} {c.ptype}\n")
        else:
            self.put(f"{pre}[CURVE BSPLINE {c.n} {c.order} {c.ptype}\n")
            self.knots(c.knots, c.periodic, pre + "    ")
        self.rows(c.ctlpts, pre + "    ")
        self.put(f"{pre}]\n")

    def surface(self, s: Surface, ind: int) -> None:
        pre = " " * (4 * ind)
        nu, nv = s.size
        if s.knots_u is None and s.knots_v is None:
            self.put(f"{pre}[SURFACE BEZIER {nu} {nv} {s.ptype}\n")
        else:
            if s.knots_u is None or s.knots_v is None:
                raise IritError("cannot write a surface with a knot vector in one direction only")
            self.put(f"{pre}[SURFACE BSPLINE {nu} {nv} {s.orders[0]} {s.orders[1]} {s.ptype}\n")
            self.knots(s.knots_u, s.periodic_u, pre + "    ")
            self.knots(s.knots_v, s.periodic_v, pre + "    ")
        self.rows(s.ctlpts.reshape(-1, s.ctlpts.shape[2]), pre + "    ")
        self.put(f"{pre}]\n")

    def poly(self, p: PolyObj, ind: int) -> None:
        """Records and their vertices: templates and numbers interleaved with array indexing."""
        pre = " " * (4 * ind)
        vpre = pre + "    "
        kw = {POLYGONS: "POLYGON", POLYLINES: "POLYLINE", POINTS: "POINTLIST"}[p.kind]
        M = p.n_records
        counts = p.counts()
        K = int(counts.sum())
        corner_v = p.verts[p.index[p.offsets[0]:p.offsets[-1]]] if K else np.zeros((0, 3))
        planes = p.planes if (p.kind == POLYGONS and p.planes is not None
                              and len(p.planes) == M) else None
        normals = p.normals if p.normals is not None and len(p.normals) == K else None
        internal = p.internal if p.internal is not None and len(p.internal) == K else None
        if planes is not None:
            htpl = f"{pre}[{kw} [PLANE %s %s %s %s] %s\n"
            hnum = np.hstack([planes, counts[:, None].astype(np.float64)])
        else:
            htpl = f"{pre}[{kw} %s\n"
            hnum = counts[:, None].astype(np.float64)
        vbody = ("[NORMAL %s %s %s] " if normals is not None else "") + "%s %s %s]\n"
        vnum = np.hstack([normals, corner_v]) if normals is not None else corner_v
        if M == 0:
            return
        nums_blocks = [(hnum.reshape(-1), np.full(M, hnum.shape[1])),
                       (vnum.reshape(-1), np.full(K, vnum.shape[1])),
                       (np.zeros(0), np.zeros(M, dtype=np.int64))]
        plain = (not p.rec_attrs and not p.corner_attrs
                 and (internal is None or not internal.any()))
        if plain:
            # every record looks alike but for its vertex count: no per-corner pieces
            vtpl = f"{vpre}[" + vbody
            ctpl = f"{pre}]\n"
            if np.all(counts == counts[0]):
                self.tpl.append((htpl + vtpl * int(counts[0]) + ctpl) * M)
            else:
                self.tpl.append("".join([htpl + vtpl * c + ctpl for c in counts.tolist()]))
            if counts.min() > 0 and np.all(counts == counts[0]):
                c0 = int(counts[0])
                self.nums.append(np.hstack([hnum, vnum.reshape(M, c0 * vnum.shape[1])]).reshape(-1))
            else:
                ob, orow = self._row_order(p.offsets, counts, M, K)
                self.nums.append(_interleave(nums_blocks, ob, orow))
            return
        heads = [htpl] * M
        for ri, ad in sorted((p.rec_attrs or {}).items()):
            if 0 <= ri < M and ad:
                extra = self.attrs_literal(ad.values(), ind + 1)
                if extra:
                    heads[ri] = htpl.replace(f"[{kw}", f"[{kw} {extra}", 1)
        vt = np.full(K, f"{vpre}[" + vbody, dtype=object)
        if internal is not None and internal.any():
            vt[internal] = f"{vpre}[[INTERNAL] " + vbody
        for ci, ad in sorted((p.corner_attrs or {}).items()):
            if 0 <= ci < K and ad:
                extra = self.attrs_literal(ad.values(), ind + 2)
                if extra:
                    vt[ci] = vt[ci].replace(f"{vpre}[", f"{vpre}[{extra} ", 1)
        ob, orow = self._row_order(p.offsets, counts, M, K)
        pieces = np.concatenate([np.array(heads, dtype=object), vt,
                                 np.full(M, f"{pre}]\n", dtype=object)])
        base = np.array([0, M, M + K])
        self.tpl.append("".join(pieces[base[ob] + orow].tolist()))
        self.nums.append(_interleave(nums_blocks, ob, orow))

    @staticmethod
    def _row_order(offsets: np.ndarray, counts: np.ndarray, M: int,
                   K: int) -> tuple[np.ndarray, np.ndarray]:
        """Row order (block, row) of header r, the vertices of r, the closing bracket of r."""
        total = 2 * M + K
        ob = np.empty(total, dtype=np.int64)
        orow = np.empty(total, dtype=np.int64)
        r = np.arange(M)
        off = offsets - offsets[0]
        hpos = off[:-1] + 2 * r
        cpos = off[1:] + 2 * r + 1
        ob[hpos], orow[hpos] = 0, r
        ob[cpos], orow[cpos] = 2, r
        j = np.arange(K)
        vpos = j + 2 * np.repeat(r, counts) + 1
        ob[vpos], orow[vpos] = 1, j
        return ob, orow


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


def dumps_bytes_itd(obj: Any, digits: int | None = None) -> bytes:
    """Like dumps_itd, as UTF-8 bytes."""
    return dumps_itd(obj, digits).encode("utf-8")


def save_itd(path: str, obj: Any, digits: int | None = None) -> None:
    """Write one object to ``path`` atomically; a name ending in .gz is gzipped."""
    from irilike.io.atomic import atomic_write

    data = dumps_bytes_itd(obj, digits)
    if path.lower().endswith(".gz"):
        data = gzip.compress(data, compresslevel=6)
    try:
        atomic_write(path, data)
    except OSError as e:
        raise IritError(f"cannot write '{path}': {e.strerror or e}") from None
