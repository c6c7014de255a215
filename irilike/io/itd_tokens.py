"""IRIT data files, step 1 and 2 of reading: tokens and brackets.

The bytes are classified with ``bytes.translate`` and token starts and ends
found with numpy; short decimal numbers (nearly all of a file) are decoded
exactly, eight digits per integer operation (irilike.io.itd_numbers), the rest
in one ``np.fromstring`` call.  Bracket depths come from a cumulative sum and
every ``[`` is matched with its ``]`` level by level, so the parser can jump
over any sub-tree.
"""
from __future__ import annotations

from collections.abc import Iterator
from typing import NoReturn

import numpy as np

from irilike.io.itd_numbers import fast_decimals, words_view
from irilike.lang.errors import IritError
from irilike.model.geom import POINTS, POLYGONS, POLYLINES

# token kinds
OPEN, CLOSE, WORD, NUM, STR = 1, 2, 3, 4, 5

# body keywords of bulk data and of single-bracket values
_BULK_KW = {"OBJECT", "POLYGON", "POLYLINE", "POINTLIST", "POLYSTRIP", "CURVE", "SURFACE",
            "TRIMSRF", "TRIVAR"}
_SIMPLE_KW = {"NUMBER", "POINT", "VECTOR", "PLANE", "CTLPT", "MATRIX", "STRING", "INSTANCE"}
# objects IRIT writes that irilike does not model yet: skipped with a warning
_UNSUPPORTED_KW = {"MODEL", "MDLTSRF", "MULTIVAR", "TRIANGSRF",
                   "VMODEL", "TRISRF", "MULTIVARIATE", "TRIMCRV"}
_BODY_KW = _BULK_KW | _SIMPLE_KW | _UNSUPPORTED_KW
# a POLYSTRIP record is a triangle strip: read as its triangles (_strip_triangles)
_REC_KINDS = {"POLYGON": POLYGONS, "POLYLINE": POLYLINES, "POINTLIST": POINTS,
              "POLYSTRIP": POLYGONS}
_HEAD_ATTRS_MAX = 6  # '[name number]' attributes a record head may have in the plain path
_PLAIN_MIN = 5000  # bodies of at least this many tokens try the plain path alone (smaller: the batch)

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
    unterminated) and each comment ('#' to the end of its line, or C's '/* ... */',
    which IRIT writes after closing brackets) from pos on.

    bytes.find scans (memchr speed) instead of a regular expression, which tries
    its alternatives at every byte of a large file."""
    n = len(data)
    marks = [b'"', b"#", b"/*"]
    nxt = [data.find(m, pos) for m in marks]
    while True:
        live = [(p, k) for k, p in enumerate(nxt) if p >= 0]
        if not live:
            return
        s, k = min(live)
        if k == 0:  # a string
            e = data.find(b'"', s + 1)
            e = n if e < 0 else e + 1
        elif k == 1:  # a comment to the end of the line
            e = data.find(b"\n", s)
            e = n if e < 0 else e
        else:  # a C comment (unterminated: to the end)
            e = data.find(b"*/", s + 2)
            e = n if e < 0 else e + 2
        yield s, e
        nxt = [p if p < 0 or p >= e else data.find(m, e) for p, m in zip(nxt, marks)]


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
        if b'"' in body or b"#" in body or b"/*" in body:
            cls = cls.copy()  # writable
            # strings and comments are few: bytes.find jumps between them, the rest
            # stays numpy
            for ms, me in _strings_and_comments(data, base):
                s, e = ms - base, me - base
                blanks.append((s, e))
                if data[ms] != ord('"'):  # a comment: blanks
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
