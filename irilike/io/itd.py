"""IRIT text data files (.itd, .itd.gz): reading and writing.

Reading goes in vectorized passes over the whole text and a small Python walk
over the objects:

1. *Tokenize*: the bytes are classified with ``bytes.translate`` and token
   starts and ends found with numpy; short decimal numbers (nearly all of a
   file) are decoded exactly, eight digits per integer operation
   (irilike.io.itd_numbers); the rest in one ``np.fromstring`` call.
2. *Brackets*: depths come from a cumulative sum and every ``[`` is matched
   with its ``]`` level by level, so the walk can jump over any sub-tree.
3. *Walk*: objects, attributes, curves and surfaces are read in Python (control
   points as one array slice); polygonal bodies are only noted.
4. *Polygons*: a big body whose records are mostly plain ``[KW n [x y z] ...]``
   is checked by token positions and sliced out directly, its few other
   records decoded apart; every other polygonal body of the file is decoded in
   one batch with array operations grouped by bracket depth (no Python loop
   per vertex; simple ``[name number]`` record attributes without parsing).

Writing collects every number and the id of the text that follows it; all
numbers are formatted in one vectorized fixed-point call that is exact (every
number reads back bit for bit; numbers with no exact fixed-point form, i.e.
full-precision ones, use repr) and laid out with their texts as the rows of
one byte matrix.
"""
from __future__ import annotations

import functools
import gzip
import math
import re
import zlib
from collections.abc import Iterator, Mapping
from typing import Any, NoReturn

import numpy as np

from irilike.io.itd_numbers import fast_decimals, fixed_rows, words_view
from irilike.lang.errors import IritError
from irilike.model.geom import POINTS, POLYGONS, POLYLINES, Curve, PolyObj, Surface
from irilike.model.recattrs import RecordAttrs
from irilike.model.values import PTYPES, CtlPt, IObj, IritList, Matrix, Plane, Point, Vector, ptype_width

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
_HEAD_ATTRS_MAX = 6  # '[name number]' attributes a record head may have in the plain path
_PLAIN_MIN = 64  # bodies of at least this many tokens try the plain fast path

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
_CLS_TABLE = bytes(_LUT.tolist())
_SCAN_PIECE = 1 << 18  # bytes classified per pass of _scan_chunks
_NUMBUF_TABLE = bytes(32 if c in b" \t\r\n\f\v\x00[]" else c for c in range(256))
_DELTA = np.zeros(8, dtype=np.int32)
_DELTA[OPEN], _DELTA[CLOSE] = 1, -1
_U40 = np.uint64((1 << 40) - 1)  # the low five bytes
_VERTEX_KINDS = np.uint64(sum(v << (8 * i) for i, v in enumerate((OPEN, NUM, NUM, NUM, CLOSE))))
_KIND_OF_CLASS = np.array([0, OPEN, CLOSE, STR, 0, NUM, NUM], dtype=np.uint8)


def _strings_and_comments(data: bytes, pos: int) -> Iterator[tuple[int, int]]:
    """(start, end) of each string ('"' to the next '"', or to the end of the data when
    unterminated) and each comment ('#' to the end of its line) from pos on.

    Two bytes.find scans (memchr speed) instead of a regular expression, which tries
    its alternatives at every byte of a large file."""
    n = len(data)
    q = data.find(b'"', pos)
    h = data.find(b"#", pos)
    while q >= 0 or h >= 0:
        if h < 0 or 0 <= q < h:  # a string comes first
            e = data.find(b'"', q + 1)
            e = n if e < 0 else e + 1
            yield q, e
        else:  # a comment
            e = data.find(b"\n", h)
            e = n if e < 0 else e
            yield h, e
        if q >= 0 and q < e:
            q = data.find(b'"', e)
        if h >= 0 and h < e:
            h = data.find(b"#", e)


# ---------------------------------------------------------------------------
# tokenizer
# ---------------------------------------------------------------------------
class _Tokens:
    """The token arrays of one file (positions are byte offsets into ``data``)."""

    def __init__(self, data: bytes, source: str) -> None:
        self.data = data
        self.source = source
        self.u64 = np.zeros(0, dtype=np.uint64)  # unaligned uint64 view: bytes i..i+7 at i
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
        # bytes.translate classifies at memory speed (numpy lookups do not)
        clsb = body.translate(_CLS_TABLE)
        cls = np.frombuffer(clsb, dtype=np.uint8)
        str_ends: list[int] = []
        blanks: list[tuple[int, int]] = []  # strings and comments: no numbers in there
        if b'"' in body or b"#" in body:
            cls = cls.copy()  # writable
            # strings and comments are few: bytes.find jumps between them, the rest
            # stays numpy
            for ms, me in _strings_and_comments(data, base):
                s, e = ms - base, me - base
                blanks.append((s, e))
                if data[ms] == ord("#"):
                    cls[s:e] = 0
                    continue
                if e - s < 2 or data[me - 1] != ord('"'):
                    raise self.err(ms, "unterminated string")
                cls[s] = 3
                cls[s + 1:e] = 4
                str_ends.append(e)
            clsb = cls.tobytes()  # blanks inside strings are no longer blanks
        # one unaligned uint64 view of the file serves the number decoder and _word_keys
        words = words_view(data)
        self.u64 = words[8:]
        starts, ends, kinds, run_idx, run_starts, run_ends, numeric, vals, ok = \
            self._scan_chunks(cls, clsb, data, base, words)
        if str_ends:
            ends[kinds == 3] = np.asarray(str_ends, dtype=ends.dtype)
        # file positions (the arrays themselves when the objects start the file)
        self.starts = starts + base if base else starts
        self.ends = ends + base if base else ends
        cand = run_idx[numeric]
        if not ok.all():
            # other shapes (exponents, long mantissas, words): the general conversion
            vals, numeric = self._convert_rest(body, cls, blanks, starts, ends, run_idx,
                                               numeric, run_starts, cand, vals, ok)
        if not np.all(np.isfinite(vals)):
            t = int(run_idx[numeric][np.flatnonzero(~np.isfinite(vals))[0]])
            raise self.err(int(starts[t]) + base, f"number '{self.text(t)}' is out of range")
        out = _KIND_OF_CLASS[kinds]
        out[run_idx[~numeric]] = WORD
        self.kinds = out
        self.nums = vals
        # token -> index into nums
        self.numidx: np.ndarray = np.cumsum(out == NUM, dtype=np.int64 if len(out) >> 31 else np.int32) - 1
        self._brackets()

    @staticmethod
    def _scan_chunks(cls: np.ndarray, clsb: bytes, data: bytes, base: int,
                     words: np.ndarray) -> tuple:
        """Token and number arrays of the classified text, a cache-sized piece at a time.

        ``clsb`` holds the same classes as bytes (for finding blanks quickly).

        Pieces end just before a blank byte, so no token spans two of them; working on
        a few hundred kilobytes at once keeps every temporary in the processor cache,
        which makes the byte passes several times faster than over the whole file.
        """
        n = len(cls)
        raw = np.frombuffer(data, dtype=np.uint8)[base:]
        # 32-bit positions halve the memory traffic of everything after this
        pos_t: type[np.signedinteger] = np.int32 if len(data) < (1 << 31) - 64 else np.int64
        parts = []
        pos = ntok = 0
        while pos < n:
            e = pos + _SCAN_PIECE
            if e >= n:
                e = n
            else:
                z = clsb.find(b"\0", e)
                e = n if z < 0 else z
            c = cls[pos:e]
            other = c >= 5
            edges = np.flatnonzero(other[1:] != other[:-1]).astype(pos_t) + 1
            if other[0]:
                edges = np.concatenate([np.zeros(1, pos_t), edges])
            if other[-1]:
                edges = np.concatenate([edges, np.full(1, e - pos, pos_t)])
            rs, re_ = edges[0::2], edges[1::2]
            # token starts: every bracket and string start, and the first byte of each run
            sm = (c - np.uint8(1)) < 3  # classes 1..3 (0 wraps around to 255)
            sm[rs] = True
            st = np.flatnonzero(sm).astype(pos_t)
            kd = c[st]
            ri = np.flatnonzero(kd >= 5).astype(pos_t)
            en = st + 1
            en[ri] = re_
            rs += pos
            re_ += pos
            # a number starts like one; a word like "200,0,200" fails the conversion
            # and goes to the exact (slower) classification
            num = _NUMSTART[raw[rs]]
            ns = rs[num]
            vals, ok = fast_decimals(data, ns + base, re_[num] - ns, words)
            parts.append((st + pos, en + pos, kd, ri + ntok, rs, re_, num, vals, ok))
            ntok += len(st)
            pos = e
        if not parts:
            z0 = np.zeros(0, dtype=np.int64)
            return (z0, z0, np.zeros(0, dtype=np.uint8), z0, z0, z0, np.zeros(0, dtype=bool),
                    np.zeros(0), np.zeros(0, dtype=bool))
        if len(parts) == 1:
            return parts[0]
        return tuple(np.concatenate(col) for col in zip(*parts))

    def _convert_rest(self, body: bytes, cls: np.ndarray, blanks: list[tuple[int, int]],
                      starts: np.ndarray, ends: np.ndarray, run_idx: np.ndarray,
                      numeric: np.ndarray, run_s: np.ndarray, cand: np.ndarray,
                      vals: np.ndarray, ok: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Values of the number tokens the fast decoder left, and the final number mask:
        few of them are converted one by one, many (a full-precision file) with one
        fromstring over the whole text (which also sorts out words that look numeric)."""
        rest = cand[~ok]
        if len(rest) * 8 < len(cand):
            rs, re_ = starts[rest].tolist(), ends[rest].tolist()
            try:
                # float() also takes '1_0' and 'infinity': those go the general way
                rv = [float(body[a:b]) if b"_" not in body[a:b] else None for a, b in zip(rs, re_)]
            except ValueError:
                rv = [None]
            if None not in rv:
                vals = vals.copy()
                vals[~ok] = rv
                return vals, numeric
        numbuf = bytearray(body.translate(_NUMBUF_TABLE))
        for s, e in blanks:
            numbuf[s:e] = b" " * (e - s)
        out = self._convert(numbuf, starts, ends, run_idx, numeric)
        if out is None:
            numeric = numeric & ~np.logical_or.reduceat(cls == 6, run_s)
            out = self._convert(numbuf, starts, ends, run_idx, numeric)
            if out is None:
                self._bad_number(run_idx[numeric])
        return out, numeric

    @staticmethod
    def _convert(numbuf: bytearray, starts: np.ndarray, ends: np.ndarray, run_idx: np.ndarray,
                 numeric: np.ndarray) -> np.ndarray | None:
        """All number tokens in one fromstring call, or None when that fails."""
        if not np.any(numeric):
            return np.zeros(0)
        wt = run_idx[~numeric]
        if len(wt):
            buf = np.frombuffer(numbuf, dtype=np.uint8)
            ws = starts[wt]
            wl = ends[wt] - ws
            buf[np.repeat(ws - (np.cumsum(wl) - wl), wl) + np.arange(int(wl.sum()))] = 32
        try:
            vals = np.fromstring(bytes(numbuf), dtype=np.float64, sep=" ")
        except ValueError:
            return None
        return vals if len(vals) == int(np.count_nonzero(numeric)) else None

    def _bad_number(self, num_tok: np.ndarray) -> NoReturn:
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
        match = np.full(T, -1, dtype=np.int32 if T < (1 << 31) else np.int64)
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
        self.obj_attrs = False  # whether some attribute holds an object (stubs may hide there)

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
            out = [_replace_stubs(v, done, self.obj_attrs) for v in out]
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
            self.obj_attrs = True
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
            parts: list[Curve | Surface] = []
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
        """Decode polygonal bodies: big plain ones alone (plain_poly), the others at once
        (vectorized over every record and vertex of the batch, so many small objects
        cost little more than one big one)."""
        out: dict[int, PolyObj] = {}
        rest = []
        for stub in stubs:
            obj = self.plain_poly(stub) if stub.end - stub.t >= _PLAIN_MIN else None
            if obj is None:
                rest.append(stub)
            else:
                out[id(stub)] = obj
        if rest:
            out.update(self.batch_polys(rest))
        return out

    def plain_poly(self, stub: "_PolyStub") -> PolyObj | None:
        """The body when most records have the plain shape '[KW n [x y z] ...]', else None
        (the general decoder takes it all).

        A record is plain when its tokens sit exactly where that shape puts them (a
        few gathers over the body, no per-record Python); the other records (with
        attributes) go through the general decoder one record each and are merged in.
        """
        tk = self.tk
        t0, t1 = stub.t, stub.end
        if not len(tk.nums):
            return None
        k = tk.kinds[t0:t1]
        n = len(k)
        d = tk.depth[t0:t1]
        rec = np.flatnonzero((k == OPEN) & (d == d[0]))
        R = len(rec)
        if R == 0 or rec[0] != 0:
            return None
        span = np.diff(np.append(rec, n))
        kw_word = k[np.minimum(rec + 1, n - 1)] == WORD
        na = self.head_attr_counts(t0, k, rec, kw_word)
        hrec = rec + 4 * na  # the record as if its head attributes were not there
        at = np.minimum(hrec + 2, n - 1)
        cand = kw_word & (k[at] == NUM) & (span >= 4 + 4 * na)
        cnt_f = np.where(cand, tk.nums[tk.numidx[at + t0]], 0.0)
        counts = np.clip(cnt_f, 0, 2 ** 40).astype(np.int64)
        plain = cand & (counts == cnt_f) & (span == 4 + 4 * na + 5 * counts)
        counts = np.where(plain, counts, 0)
        first = np.cumsum(counts) - counts
        Kp = int(counts.sum())
        vrec = np.repeat(np.arange(R), counts)
        vo = np.repeat(hrec + 3 - 5 * first, counts) + 5 * np.arange(Kp)
        # a vertex is the five kinds '[' n n n ']': one unaligned 8-byte gather each
        k8 = np.ndarray(shape=(n,), dtype="<u8", buffer=np.concatenate([k, np.zeros(8, np.uint8)]),
                        strides=(1,))
        bad_v = (k8[vo] & _U40) != _VERTEX_KINDS
        bad = np.bincount(vrec[bad_v], minlength=R) > 0
        bad |= k[np.minimum(hrec + 3 + 5 * counts, n - 1)] != CLOSE
        kw_ok = (_word_keys(tk, rec + 1 + t0) == _key(stub.kw)) & \
            (tk.ends[rec + 1 + t0] - tk.starts[rec + 1 + t0] == len(stub.kw))
        plain &= ~bad & kw_ok
        odd = np.flatnonzero(~plain)
        if len(odd) * 4 > R:
            return None
        subs = {}
        if len(odd):
            stubs = [_PolyStub(int(rec[r]) + t0, int(rec[r] + span[r]) + t0, stub.kw)
                     for r in odd.tolist()]
            done = self.batch_polys(stubs)
            for r, st_ in zip(odd.tolist(), stubs):
                q = done[id(st_)]
                if q.planes is not None or q.normals is not None or q.internal is not None:
                    return None
                subs[r] = q
        cnt = np.where(plain, counts, 0)
        for r, q in subs.items():
            cnt[r] = len(q.verts)
        offsets = np.zeros(R + 1, dtype=np.int64)
        np.cumsum(cnt, out=offsets[1:])
        K = int(offsets[-1])
        if not subs and K == Kp:  # every record plain: the vertices in file order
            verts = tk.nums[tk.numidx[vo + 1 + t0][:, None] + np.arange(3)]
        else:
            verts = np.empty((K, 3))
            keep_v = plain[vrec]
            vn = tk.numidx[vo[keep_v] + 1 + t0]
            dest = offsets[vrec[keep_v]] + (np.arange(Kp) - first[vrec])[keep_v]
            verts[dest] = tk.nums[vn[:, None] + np.arange(3)]
        rec_attrs = self.head_attrs(t0, rec, np.where(plain, na, 0))
        corner_attrs: dict[int, dict] = {}
        if any(q.rec_attrs for q in subs.values()):
            rec_attrs = dict(rec_attrs)  # a few odd records: back to plain dicts
        for r, q in subs.items():
            o = int(offsets[r])
            verts[o:o + len(q.verts)] = q.verts
            if q.rec_attrs and 0 in q.rec_attrs:
                assert isinstance(rec_attrs, dict)  # made a dict above
                rec_attrs[r] = q.rec_attrs[0]
            for c, ad in (q.corner_attrs or {}).items():
                corner_attrs[o + c] = ad
        obj = PolyObj(_REC_KINDS[stub.kw], verts, offsets, np.arange(K, dtype=np.int64),
                      rec_attrs=rec_attrs or None, corner_attrs=corner_attrs or None)
        obj.name = stub.name
        obj.attrs = stub.attrs
        return obj

    def head_attr_counts(self, t0: int, k: np.ndarray, rec: np.ndarray,
                         live: np.ndarray) -> np.ndarray:
        """Per record (token offsets rec into a body starting at token t0, kinds k): how
        many '[name number]' attributes open its head, names of at most 16 bytes other
        than PLANE (up to _HEAD_ATTRS_MAX; a record with more goes the general way)."""
        tk = self.tk
        n = len(k)
        na = np.zeros(len(rec), dtype=np.int64)
        live = live.copy()
        for _ in range(_HEAD_ATTRS_MAX):
            p0 = np.minimum(rec + 2 + 4 * na, n - 4)
            ok = live & (rec + 5 + 4 * na < n)
            ok &= (k[p0] == OPEN) & (k[p0 + 1] == WORD) & (k[p0 + 2] == NUM) & (k[p0 + 3] == CLOSE)
            if not ok.any():
                break
            w = p0[ok] + 1 + t0
            ok[ok] = (tk.ends[w] - tk.starts[w] <= 16) & (_word_keys(tk, w) != _K_PLANE)
            na += ok
            live &= ok
        return na

    def head_attrs(self, t0: int, rec: np.ndarray, na: np.ndarray) -> Mapping:
        """rec_attrs of records whose heads open with na[r] '[name number]' attributes
        (see head_attr_counts): names decoded once per distinct spelling, values in
        one gather, kept by column (a RecordAttrs: no Python per record)."""
        tk = self.tk
        A = int(na.sum())
        if not A:
            return {}
        ar = np.repeat(np.arange(len(rec)), na)
        j = np.arange(A) - np.repeat(np.cumsum(na) - na, na)
        w = rec[ar] + 3 + 4 * j + t0  # the name tokens; the values follow them
        lw = tk.ends[w] - tk.starts[w]
        ws = tk.starts[w]
        key = np.stack([tk.u64[ws] & _LEN_MASK[np.minimum(lw, 8)],
                        tk.u64[ws + 8] & _LEN_MASK[np.clip(lw - 8, 0, 8)]], axis=1)
        # one integer per spelling: unique 1-D sorts are far cheaper than row sorts
        _, i0 = np.unique(key[:, 0], return_inverse=True)
        _, i1 = np.unique(key[:, 1], return_inverse=True)
        _, first, inv = np.unique(i0.reshape(-1) * (int(i1.max()) + 1) + i1.reshape(-1),
                                  return_index=True, return_inverse=True)
        inv = inv.reshape(-1)
        names = [tk.text(int(w[i])) for i in first.tolist()]
        vals = tk.nums[tk.numidx[w + 1]]
        # records alike (the same names in the same order) share their keys
        has = np.flatnonzero(na)
        width = int(na.max())
        sig = np.full((len(rec), width), -1, dtype=np.int64)
        sig[ar, j] = inv
        vmat = np.zeros((len(rec), width))
        vmat[ar, j] = vals
        base = len(names) + 1
        if base ** width < 2 ** 62:  # a list of names as one integer
            code = (sig[has] + 1) @ (base ** np.arange(width, dtype=np.int64))
            _, gfirst, ginv = np.unique(code, return_index=True, return_inverse=True)
            usig = sig[has][gfirst]
        else:
            usig, ginv = np.unique(sig[has], axis=0, return_inverse=True)
        ginv = ginv.reshape(-1)
        groups = []
        for g, row in enumerate(usig.tolist()):  # one step per distinct list of names
            nm = tuple(names[i] for i in row if i >= 0)
            rs = has[ginv == g]
            groups.append((nm, rs, vmat[rs, :len(nm)]))
        if all(len({n.lower() for n in nm}) == len(nm) for nm, _, _ in groups):
            return RecordAttrs(groups)
        out: dict[int, dict] = {}  # a name given twice in one head: the last one counts
        for nm, rs, vm in groups:
            lk = [x.lower() for x in nm]
            for r, vs in zip(rs.tolist(), vm.tolist()):
                out[r] = dict(zip(lk, zip(nm, vs)))
        return out

    def simple_attrs(self, br: np.ndarray) -> list[tuple[str, float] | None]:
        """(name, value) of each '[name number]' attribute at brackets br whose name has
        at most 16 bytes, None for the others (parse_attr reads those): the names are
        decoded once per distinct spelling, so many attributes cost no Python parsing."""
        tk = self.tk
        out: list[tuple[str, float] | None] = [None] * len(br)
        if not len(br):
            return out
        nt = np.minimum(br + 3, len(tk.kinds) - 1)
        ln = tk.ends[br + 1] - tk.starts[br + 1]
        ok = ((tk.match[br] == br + 3) & (tk.kinds[br + 1] == WORD) & (tk.kinds[br + 2] == NUM)
              & (ln <= 16) & (nt == br + 3))
        idx = np.flatnonzero(ok)
        if not len(idx):
            return out
        w = br[idx] + 1
        lw = ln[idx]
        ws = tk.starts[w]
        # the exact bytes of the name (case kept) as two words
        key = np.stack([tk.u64[ws] & _LEN_MASK[np.minimum(lw, 8)],
                        tk.u64[ws + 8] & _LEN_MASK[np.clip(lw - 8, 0, 8)]], axis=1)
        _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
        names = [tk.text(int(w[i])) for i in first.tolist()]
        vals = tk.nums[tk.numidx[w + 1]].tolist()
        for i, j, v in zip(idx.tolist(), inv.reshape(-1).tolist(), vals):
            out[i] = (names[j], v)
        return out

    def batch_polys(self, stubs: list["_PolyStub"]) -> dict[int, PolyObj]:
        """Decode polygonal bodies at once (vectorized over every record and vertex)."""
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
        g1 = np.flatnonzero(gen1)
        simple = self.simple_attrs(c1[g1])
        for b, r, sa in zip(g1.tolist(), rank_rec[c1_pos[g1]].tolist(), simple):
            a = sa if sa is not None else self.parse_attr(int(c1[b]))
            if a is not None:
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


def _replace_stubs(v: Any, done: dict[int, PolyObj], in_attrs: bool = True) -> Any:
    """The value with every _PolyStub swapped for its decoded object (lists, and, when
    ``in_attrs`` says some attribute of the file holds an object, attributes)."""
    if isinstance(v, _PolyStub):
        v = done[id(v)]
    if isinstance(v, IritList):
        v.items = [_replace_stubs(x, done, in_attrs) for x in v.items]
    if not in_attrs:
        return v
    tables = [v.attrs] if isinstance(v, IObj) else []
    if isinstance(v, PolyObj):
        if not isinstance(v.rec_attrs, RecordAttrs):  # (those hold numbers only)
            tables += list((v.rec_attrs or {}).values())
        tables += list((v.corner_attrs or {}).values())
    for table in tables:
        for key, (an, av) in list(table.items()):
            if isinstance(av, IObj):
                table[key] = (an, _replace_stubs(av, done, in_attrs))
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
    def obj(self, v: Any, ind: int = 0) -> None:
        pre = " " * (4 * ind)
        name = v.name if isinstance(v, IObj) else None
        attrs = self.attrs_literal(v.attr_items(), ind) if isinstance(v, IObj) else ""
        self.lit(f"{pre}[OBJECT {attrs + ' ' if attrs else ''}{_safe_name(name)}\n")
        self.body(v, ind + 1)
        self.lit(f"{pre}]\n")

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

    def poly(self, p: PolyObj, ind: int) -> None:
        """Records and their vertices: the numbers in file order and the id of the text
        after each, built with array indexing (Python work only for attributes)."""
        pre = " " * (4 * ind)
        vpre = pre + "    "
        kw = {POLYGONS: "POLYGON", POLYLINES: "POLYLINE", POINTS: "POINTLIST"}[p.kind]
        M = p.n_records
        if M == 0:
            return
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
        shut = np.array([self.sid("]\n" + close + h) for h in prefixes + [""]], dtype=np.int32)
        shut0 = np.array([self.sid("\n" + close + h) for h in prefixes + [""]], dtype=np.int32)
        has = counts > 0
        zl = zpos[np.maximum(last_corner, 0)] if K else np.zeros(M, dtype=np.int64)
        ids[np.where(has, zl, cnt_pos)] = np.where(has, shut[nxt], shut0[nxt])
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
