"""Text layout shared by the writers: where each record's lines go, vectorized.

A writer turns a styled draw list into lines of text: an optional state line
per record, one line per path point (first 'move', others 'line', the last
closing the path), one line per depth-cued segment, one per point.  Tubular
records are drawn twice (outer, then inner in white).  ``layout`` computes the
line index of every item so each kind can be formatted in one batch and
dropped into place, with no Python loop per segment.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..io.itd_numbers import digits8
from .style import MODE_FILL, MODE_PATH, MODE_POINT, MODE_SEGMENTS, Styled


@dataclass
class Layout:
    n_lines: int
    state_rec: np.ndarray      # records with a state line
    state_pos: np.ndarray
    inner_state_rec: np.ndarray  # tubular path records: the inner pass's state line
    inner_state_pos: np.ndarray
    path_pt: np.ndarray        # point index of every path/fill point line
    path_rec: np.ndarray
    path_pos: np.ndarray
    path_kind: np.ndarray      # 0 first, 1 middle, 2 last
    path_inner: np.ndarray     # bool: inner tubular pass
    seg_idx: np.ndarray        # index into styled.seg_* of every segment line
    seg_pos: np.ndarray
    seg_inner: np.ndarray
    pt_rec: np.ndarray
    pt_pos: np.ndarray


def fmt_rows(fmt: str, cols: list[np.ndarray]) -> list[str]:
    """One formatted line per row, with one C-level formatting call for all rows."""
    n = len(cols[0]) if cols else 0
    if n == 0:
        return []
    flat = np.column_stack([np.asarray(c, dtype=object) if c.dtype == object else c for c in cols])
    vals = flat.ravel().tolist()
    text = ((fmt + "\n") * n) % tuple(vals)
    return text.split("\n")[:-1]


def layout(st: Styled, tubular: np.ndarray, state_always: bool) -> Layout:
    """Line positions for every record of ``st``; ``tubular`` is the per-object tube ratio."""
    ps = st.ps
    m = ps.n_records
    counts = ps.counts()
    mode = st.mode
    obj = ps.obj
    tub = (tubular[obj] > 0) & ((mode == MODE_PATH) | (mode == MODE_SEGMENTS)) if m else np.zeros(0, bool)
    is_path = (mode == MODE_PATH) | (mode == MODE_FILL)
    prev_same = np.zeros(m, dtype=bool)
    if m > 1:
        # a dashed record sets its own dash phase: a state line each
        dashed = st.dashed()[obj] if st.rec_phase is not None else np.zeros(m, dtype=bool)
        prev_same[1:] = (obj[1:] == obj[:-1]) & (mode[1:] == mode[:-1]) & ~tub[:-1] & ~dashed[1:]
    if state_always:
        need = is_path | (mode == MODE_SEGMENTS)
    else:
        # a depth-cued segment sets its own width and colour: a run of such records
        # needs a state line only where the dash changes (Z sorting interleaves the
        # objects, and one state line per record was most of a sorted file's lines)
        is_seg = mode == MODE_SEGMENTS
        dash_id = np.unique(np.array([repr(s.dash) for s in st.styles.styles] or ["None"]),
                            return_inverse=True)[1].reshape(-1)
        seg_same = np.zeros(m, dtype=bool)
        if m > 1:
            seg_same[1:] = (is_seg[1:] & is_seg[:-1] & (dash_id[obj[1:]] == dash_id[obj[:-1]])
                            & ~tub[:-1])
        need = (is_path & ~prev_same) | (is_seg & ~seg_same) | tub
    need &= counts >= 1
    npath = np.where(is_path, counts, 0)
    nseg = np.where(mode == MODE_SEGMENTS, np.maximum(counts - 1, 0), 0)
    lines = (need.astype(np.int64) + npath * (1 + tub) + tub * is_path + nseg * (1 + tub)
             + (mode == MODE_POINT))
    start = np.concatenate([[0], np.cumsum(lines)]).astype(np.int64)
    state_rec = np.flatnonzero(need)
    state_pos = start[state_rec]
    # path points (outer pass, and inner pass for tubes)
    pr = np.repeat(np.arange(m), npath)
    k = np.arange(int(npath.sum())) - np.repeat(np.cumsum(npath) - npath, npath)
    ppt = ps.offsets[:-1][pr] + k
    ppos = start[pr] + need[pr] + k
    kind = np.where(k == 0, 0, np.where(k == counts[pr] - 1, 2, 1)).astype(np.int8)
    inner_r = np.flatnonzero(tub & is_path)
    inner_state_pos = start[inner_r] + need[inner_r] + counts[inner_r]
    ti = np.repeat(inner_r, counts[inner_r])
    first_k = np.cumsum(counts[inner_r]) - counts[inner_r]
    tk = np.arange(int(counts[inner_r].sum())) - np.repeat(first_k, counts[inner_r])
    path_pt = np.concatenate([ppt, ps.offsets[:-1][ti] + tk])
    path_rec = np.concatenate([pr, ti])
    path_pos = np.concatenate([ppos, start[ti] + need[ti] + counts[ti] + 1 + tk])
    path_kind = np.concatenate([kind, np.where(tk == 0, 0, np.where(tk == counts[ti] - 1, 2, 1)).astype(np.int8)])
    path_inner = np.concatenate([np.zeros(len(ppt), bool), np.ones(len(tk), bool)])
    # segments: st.seg_* are in record order already
    srec = st.seg_rec
    first = np.concatenate([[0], np.cumsum(nseg)])[:-1]
    sk = np.arange(len(srec)) - first[srec] if len(srec) else np.zeros(0, np.int64)
    mult = 1 + tub[srec] if len(srec) else np.zeros(0, np.int64)
    spos = start[srec] + need[srec] + sk * mult
    ts = np.flatnonzero(tub[srec]) if len(srec) else np.zeros(0, np.int64)
    seg_idx = np.concatenate([np.arange(len(srec)), ts])
    seg_pos = np.concatenate([spos, spos[ts] + 1])
    seg_inner = np.concatenate([np.zeros(len(srec), bool), np.ones(len(ts), bool)])
    pt_rec = np.flatnonzero(mode == MODE_POINT)
    return Layout(int(start[-1]), state_rec, state_pos, inner_r, inner_state_pos, path_pt,
                  path_rec, path_pos, path_kind, path_inner, seg_idx, seg_pos, seg_inner,
                  pt_rec, start[pt_rec])


def drawn_extent(st: Styled) -> tuple[float, float, float, float] | None:
    """xmin, ymin, xmax, ymax of what is drawn, stroke half-widths and point radii included."""
    ps = st.ps
    if ps.n_points == 0:
        return None
    xy = ps.points[:, :2]
    pad = 0.0
    if len(st.rec_width):
        pad = float(np.max(st.rec_width)) * 0.5
    if len(st.seg_width):
        pad = max(pad, float(np.max(st.seg_width)) * 0.5)
    if len(st.pt_radius):
        pad = max(pad, float(np.max(st.pt_radius)) * 1.1)
    lo = xy.min(axis=0) - pad
    hi = xy.max(axis=0) + pad
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


# fast fixed-point text: numbers to ASCII matrices, lines scattered into one buffer ------
_SPACE, _NL = 32, 10


def fixed_matrix(x: np.ndarray, decimals: int, blank: int = _SPACE) -> np.ndarray:
    """(n, W) uint8: each number in fixed point with ``decimals`` digits, right aligned.

    The same text as '%.{decimals}f' up to ties (which round to even here) and
    without a sign on zero; every row has the same width so columns line up.
    The digits come eight at a time from one integer multiply-shift pass
    (itd_numbers.digits8), not one numpy pass per digit.  ``blank`` fills the
    alignment (NUL for text whose padding is dropped rather than squeezed).
    """
    if not 0 <= decimals <= 8:
        raise ValueError("decimals must be in 0..8")
    # keep the integer conversion in range whatever a projection produced
    x = np.clip(np.nan_to_num(np.asarray(x, dtype=np.float64)), -1e6, 1e6)
    n = len(x)
    scale = 10 ** decimals
    v = np.rint(x * scale).astype(np.int64)
    neg = v < 0
    a = np.abs(v)
    ip = a // scale
    fp = a - ip * scale
    nd = np.searchsorted(_POW10, ip, side="right") + 1  # digits of the integer part
    iw = int(nd.max()) if n else 1
    w = 1 + iw + (1 + decimals if decimals else 0)
    m = np.empty((n, w), dtype=np.uint8)
    m[:, 0] = blank
    m[:, 1:1 + iw] = digits8(ip)[:, 8 - iw:]
    # leading zeros of the integer part are blanks (np.where: a boolean-mask assignment
    # into the block costs several times more once the numbers have a few digits)
    if iw > 1:
        block = m[:, 1:1 + iw]
        m[:, 1:1 + iw] = np.where(np.arange(iw) < (iw - nd)[:, None], np.uint8(blank), block)
    if decimals:
        m[:, 1 + iw] = 46  # '.'
        m[:, 2 + iw:] = digits8(fp)[:, 8 - decimals:]
    rows = np.flatnonzero(neg)
    m[rows, iw - nd[rows]] = 45  # '-' just before the first digit
    return m


_POW10 = 10 ** np.arange(1, 19, dtype=np.int64)


def int_matrix(x: np.ndarray, blank: int = _SPACE, zeros: bool = False) -> np.ndarray:
    """(n, W) uint8: each number rounded to a whole number, right aligned after a blank
    column (fixed_matrix with no decimals, for checked finite |x| < 10^8, in fewer passes).
    With ``zeros`` the digits keep their leading zeros ("-0042": PDF reads it as -42)
    and the sign (or ``blank``) takes the first column: half the passes."""
    v = np.rint(np.asarray(x, dtype=np.float64)).astype(np.int64)
    a = np.abs(v)
    n = len(v)
    top = int(a.max()) if n else 0
    if top >= 10 ** 8:
        raise ValueError("int_matrix takes numbers below 10^8")
    iw = len(str(top))
    if zeros:
        m = np.empty((n, 1 + iw), dtype=np.uint8)
        m[:, 0] = np.where(v < 0, np.uint8(45), np.uint8(blank))
        m[:, 1:] = digits8(a)[:, 8 - iw:]
        return m
    m = np.empty((n, 1 + iw), dtype=np.uint8)
    m[:, 0] = blank
    d = digits8(a)[:, 8 - iw:]
    if iw > 1:
        nd = np.searchsorted(_POW10, a, side="right") + 1
        lead = np.arange(iw) < (iw - nd)[:, None]
        m[:, 1:] = np.where(lead, np.uint8(blank), d)
        rows = np.flatnonzero(v < 0)
        m[rows, iw - nd[rows]] = 45  # '-' just before the first digit
    else:
        m[:, 1:] = d
        m[v < 0, 0] = 45
    return m


def text_matrix(lines: list[str]) -> np.ndarray:
    """(n, W) uint8 of ASCII lines, padded with NUL bytes."""
    if not lines:
        return np.zeros((0, 1), dtype=np.uint8)
    s = np.array([ln.encode("ascii") for ln in lines])
    w = s.dtype.itemsize
    # padded with NUL bytes, which assemble drops
    return np.frombuffer(s.tobytes(), dtype=np.uint8).reshape(len(lines), w).copy()


def row_matrix(cols: list[tuple[np.ndarray, int]], suffix: str) -> np.ndarray:
    """Rows of fixed-point numbers separated by spaces, then ``suffix``."""
    n = len(cols[0][0])
    parts = []
    sep = np.full((n, 1), _SPACE, dtype=np.uint8)
    for i, (c, d) in enumerate(cols):
        if i:
            parts.append(sep)
        parts.append(fixed_matrix(c, d))
    suf = np.frombuffer(suffix.encode("ascii"), dtype=np.uint8)
    parts.append(np.broadcast_to(suf, (n, len(suf))))
    return np.concatenate(parts, axis=1)


def text_cols(parts: list[tuple[np.ndarray, int] | str], n: int,
              spans: list[tuple[int, int]] | None = None, blank: int = _SPACE,
              zeros: bool = False) -> np.ndarray:
    """(n, W) uint8 rows: numbers in fixed point, (array, decimals), each after a space
    (assemble squeezes repeated spaces), and literal text; written into one matrix.
    ``spans`` (when given) receives the columns each part took; ``blank`` pads the
    numbers (see fixed_matrix), ``zeros`` keeps whole numbers' leading zeros (int_matrix)."""
    mats: list[np.ndarray | bytes] = []
    col = 0
    for p in parts:
        if isinstance(p, str):
            mats.append(p.encode("ascii"))
        else:
            mats.append(b" ")
            mats.append(int_matrix(p[0], blank, zeros) if p[1] == 0 else fixed_matrix(p[0], p[1], blank))
        if spans is not None:
            w = sum(len(m) if isinstance(m, bytes) else m.shape[1] for m in mats[-2:]) \
                if not isinstance(p, str) else len(mats[-1])
            spans.append((col, col + w))
            col += w
    width = sum(len(m) if isinstance(m, bytes) else m.shape[1] for m in mats)
    out = np.empty((n, width), dtype=np.uint8)
    c = 0
    for m in mats:
        if isinstance(m, bytes):
            out[:, c:c + len(m)] = np.frombuffer(m, dtype=np.uint8)
            c += len(m)
        else:
            out[:, c:c + m.shape[1]] = m
            c += m.shape[1]
    return out


def assemble(n_lines: int, blocks: list[tuple[np.ndarray, np.ndarray]]) -> bytes:
    """Lines from (positions, row matrix) blocks, joined in position order with newlines.

    Padding is squeezed out as the rows are placed: spaces at a line's start and
    runs of spaces inside it become nothing and one space; NUL bytes are dropped
    (text_matrix pads with them).  When the rows have similar widths (the usual
    drawing: one big block of segments) they are placed whole into one matrix and
    squeezed in one pass; otherwise byte by byte, by computed offsets.
    """
    blocks = [(pos, m) for pos, m in blocks if len(pos)]
    if not blocks:
        return b""
    W = max(m.shape[1] for _, m in blocks)
    used = sum(m.size for _, m in blocks)
    if n_lines * (W + 1) <= 2 * used + 4096:
        return _assemble_matrix(n_lines, W, blocks)
    return _assemble_scatter(n_lines, blocks)


#: lines made and squeezed at a time by assemble_lines (the temporaries stay in cache)
LINE_CHUNK = 1 << 14


def assemble_lines(n_lines: int, blocks: list[tuple[np.ndarray, Callable[[np.ndarray], np.ndarray]]]
                   ) -> bytes:
    """Like assemble, with blocks (positions, rows) whose rows(sel) makes the row matrix
    of the block's entries sel (an index array) only: the text is made LINE_CHUNK lines
    at a time, so a drawing of a million segments never holds more than a few megabytes
    of rows.  Positions need not be in order within a block (tubes add their inner
    pass after the outer one)."""
    ordered = []
    for pos, rows in blocks:
        order = np.argsort(pos, kind="stable")
        ordered.append((pos[order], order, rows))
    out = []
    for l0 in range(0, max(n_lines, 1), LINE_CHUNK):
        l1 = min(l0 + LINE_CHUNK, n_lines)
        part = []
        for spos, order, rows in ordered:
            a, b = np.searchsorted(spos, [l0, l1])
            if b > a:
                part.append((spos[a:b] - l0, rows(order[a:b])))
        out.append(assemble(l1 - l0, part))
    return b"".join(out)


def assemble_padded(n_lines: int, blocks: list[tuple[np.ndarray, np.ndarray]]) -> bytes:
    """Like assemble for rows whose only padding is NUL bytes (numbers formatted with
    blank=0): the rows are placed and the NUL bytes dropped, in one pass each, with
    no squeezing of spaces.  A line no block wrote is an empty line."""
    blocks = [(pos, m) for pos, m in blocks if len(pos)]
    if not blocks:
        return b""
    W = max(m.shape[1] for _, m in blocks)
    big = np.zeros((n_lines, W + 1), dtype=np.uint8)
    for pos, m in blocks:
        big[pos, :m.shape[1]] = m
    big[:, W] = _NL
    return big[big != 0].tobytes()


def _squeeze(m: np.ndarray) -> np.ndarray:
    """Which bytes of a row matrix to keep (see assemble)."""
    sp = m == _SPACE
    prev = np.empty_like(sp)
    prev[:, 0] = True
    prev[:, 1:] = sp[:, :-1]
    ink = ~sp & (m != 0)
    keep = ~(sp & prev) & (m != 0)
    # spaces after a line's last character go too
    last = m.shape[1] - 1 - np.argmax(ink[:, ::-1], axis=1)
    keep &= np.arange(m.shape[1]) <= last[:, None]
    return keep


def _assemble_matrix(n_lines: int, W: int, blocks: list[tuple[np.ndarray, np.ndarray]]) -> bytes:
    big = np.zeros((n_lines, W + 1), dtype=np.uint8)
    for pos, m in blocks:
        big[pos, :m.shape[1]] = m
    big[:, W] = _NL
    keep = _squeeze(big[:, :W])
    full = np.empty(big.shape, dtype=bool)
    full[:, :W] = keep
    # a line no block wrote is no line at all
    full[:, W] = keep.any(axis=1)
    return big[full].tobytes()


def _assemble_scatter(n_lines: int, blocks: list[tuple[np.ndarray, np.ndarray]]) -> bytes:
    length = np.zeros(n_lines, dtype=np.int64)
    packed = []
    for pos, m in blocks:
        keep = _squeeze(m)
        lens = keep.sum(axis=1)
        length[pos] = lens
        packed.append((pos, m[keep], lens))
    start = np.concatenate([[0], np.cumsum(length + 1)])
    buf = np.full(int(start[-1]), _NL, dtype=np.uint8)
    for pos, flat, lens in packed:
        row_start = np.repeat(start[:-1][pos], lens)
        within = np.arange(len(flat)) - np.repeat(np.cumsum(lens) - lens, lens)
        buf[row_start + within] = flat
    empty = np.flatnonzero(length == 0)
    if len(empty):
        keep_b = np.ones(len(buf), dtype=bool)
        keep_b[start[:-1][empty]] = False
        return buf[keep_b].tobytes()
    return buf.tobytes()
