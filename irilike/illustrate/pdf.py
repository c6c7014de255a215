"""The PDF writer: the EPS drawing as one PDF page, written by us (no Ghostscript).

The content stream holds the same pieces in the same order as the EPS, in PDF's
own operators: a uniform-style polyline is one path (``m``, ``l``, then ``S`` or
``f``), a depth-cued segment sets its width and colour (only where they differ
from the segment drawn just before) and strokes itself, and a point paints one
of three unit forms (full, hollow, cross) scaled to its radius.  The page is the
EPS BoundingBox moved to the origin.  The stream is compressed with zlib in
pieces, in a worker thread while the next piece of text is made, so the PDF
costs no more than the EPS.  Every number comes from checked arrays and the
title is written as a hex string, so no attribute text reaches the file.
"""
from __future__ import annotations

import math
import queue
import threading
import time
import zlib
from collections.abc import Callable

import numpy as np

from .dashes import per_item
from .emit import assemble_padded, drawn_extent, fmt_rows, layout, text_cols, text_matrix
from .output import write_output
from .postscript import page_transform
from .style import MODE_FILL, Styled

#: content units per view unit: coordinates are whole numbers of 1e-4 view units (the
#: EPS's precision, 0.025 pt at the default size), so they need no decimal point; a
#: drawing reaching past 100 view units takes a coarser unit (see content_unit)
UNIT = 10000.0
MAX_CONTENT = 999999.0    # fixed_matrix's range
#: zlib level of the content stream: 1 already packs drawing text 3-4 times, at a
#: fraction of the default level's time
ZLIB_LEVEL = 1
_LINES = 1 << 14     # lines of text made (and handed to the compressor) at a time

# unit circle as four Bezier arcs (k: the usual 4/3 (sqrt 2 - 1) control distance)
_K = 0.5523
_CIRCLE = (f"1 0 m 1 {_K} {_K} 1 0 1 c -{_K} 1 -1 {_K} -1 0 c "
           f"-1 -{_K} -{_K} -1 0 -1 c {_K} -1 1 -{_K} 1 0 c h")
# the three point marks of irit2ps -p (f full, h hollow, c cross) in a unit radius, as
# Form XObjects painted with the caller's colours; the EPS's H and X draw at 0.25 r
_FORMS = {
    "f": _CIRCLE + " f",
    "h": "[] 0 d 0.25 w 1 g " + _CIRCLE + " B",
    "c": "[] 0 d 0.25 w -1 -1 m 1 1 l -1 1 m 1 -1 l S",
}


def _xy(points: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """x, y of the points idx (np.take: a row gather several times faster than points[idx])."""
    return np.take(points, idx, axis=0)[:, :2]


def content_unit(st: Styled) -> float:
    """Content units per view unit: UNIT, or a tenth of it as often as needed for the
    farthest point, radius or clip corner to stay within MAX_CONTENT."""
    far = 1.0
    if st.ps.n_points:
        far = max(far, float(np.max(np.abs(st.ps.points[:, :2]))))
    if len(st.pt_radius):
        far = max(far, float(np.max(st.pt_radius)))
    if st.opts.clip is not None:
        far = max(far, max(abs(v) for v in st.opts.clip))
    u = UNIT
    while far * u > MAX_CONTENT and u > 1e-6:
        u /= 10.0
    return u


def page_box(st: Styled) -> tuple[tuple[int, int, int, int], float, float, float]:
    """(EPS BoundingBox, cx, cy, k): the page box in points and the view-to-page transform."""
    opts = st.opts
    cx, cy, k = page_transform(opts.size)
    ext = drawn_extent(st)
    if opts.clip is not None:
        x1, y1, x2, y2 = opts.clip
        ext = (x1, y1, x2, y2) if ext is None else (max(ext[0], x1), max(ext[1], y1),
                                                      min(ext[2], x2), min(ext[3], y2))
    if ext is None or ext[0] > ext[2] or ext[1] > ext[3]:
        ext = (0.0, 0.0, 0.0, 0.0)
    bb = (math.floor(cx + k * ext[0]) - 1, math.floor(cy + k * ext[1]) - 1,
          math.ceil(cx + k * ext[2]) + 1, math.ceil(cy + k * ext[3]) + 1)
    return bb, cx, cy, k


def _head(st: Styled, bb: tuple[int, int, int, int], cx: float, cy: float, k: float, u: float) -> str:
    opts = st.opts
    w, h = bb[2] - bb[0], bb[3] - bb[1]
    lines = ["q"]
    if opts.background is not None:
        r, g, b = (c / 255.0 for c in opts.background)
        col = f"{r:.4f} {g:.4f} {b:.4f} rg" if opts.color else f"{0.3 * r + 0.59 * g + 0.11 * b:.4f} g"
        lines.append(f"{col} 0 0 {w} {h} re f")
    ku = k / u
    lines.append(f"{ku:.8f} 0 0 {ku:.8f} {cx - bb[0]:.4f} {cy - bb[1]:.4f} cm")
    lines.append(f"1 J 1 j {opts.line_width() * u:.1f} w")
    if opts.clip is not None:
        x1, y1, x2, y2 = (v * u for v in opts.clip)
        lines.append(f"{x1:.0f} {y1:.0f} {x2 - x1:.0f} {y2 - y1:.0f} re W n")
    return "\n".join(lines) + "\n"


def _blocks(st: Styled, u: float) -> tuple[int, list[tuple[np.ndarray, Callable[[np.ndarray], np.ndarray]]]]:
    """The body's line count and its blocks (positions, rows(sel)) for assemble."""
    ps = st.ps
    if ps.n_records == 0:
        return 0, []
    styles = st.styles.styles
    tub = np.array([s.tubular for s in styles] or [0.0])
    lay = layout(st, tub, state_always=False)
    blocks: list[tuple[np.ndarray, Callable[[np.ndarray], np.ndarray]]] = []
    color = st.color
    obj = ps.obj
    phase = st.rec_phase if st.rec_phase is not None else np.zeros(ps.n_records)

    def text_rows(rows: list[str]) -> Callable[[np.ndarray], np.ndarray]:
        return lambda sel: text_matrix([rows[i] for i in sel.tolist()])

    r = lay.state_rec
    if len(r):
        w, c = st.rec_width[r] * u, st.rec_color[r]
        d = per_item(styles, obj[r], st.rec_width[r], phase[r], "pdf", u)
        if color:
            fmt = "%.1f w %.4f %.4f %.4f RG %.4f %.4f %.4f rg %s"
            vals = [w, c[:, 0], c[:, 1], c[:, 2], c[:, 0], c[:, 1], c[:, 2], d]
        else:
            fmt = "%.1f w %.4f G %.4f g %s"
            vals = [w, c[:, 0], c[:, 0], d]
        flat = np.column_stack([np.asarray(v, dtype=object) for v in vals])
        rows = ((fmt + "\n") * len(r) % tuple(flat.ravel().tolist())).split("\n")[:-1]
        blocks.append((lay.state_pos, text_rows(rows)))
    r = lay.inner_state_rec
    if len(r):
        wv = st.rec_width[r] * tub[obj[r]]
        di = per_item(styles, obj[r], wv, phase[r], "pdf", u)
        rows = [f"{a:.1f} w 1 G {b}" for a, b in zip((wv * u).tolist(), di.tolist())]
        blocks.append((lay.inner_state_pos, text_rows(rows)))
    if len(lay.path_pt):
        counts = ps.counts()

        def path_rows(sl: np.ndarray) -> np.ndarray:
            xy = _xy(ps.points, lay.path_pt[sl]) * u
            rec = lay.path_rec[sl]
            kind = lay.path_kind[sl]
            m = text_cols([(xy[:, 0], 0), (xy[:, 1], 0), " l  "], len(sl), blank=0, zeros=True)
            last = (kind == 2) | ((kind == 0) & (counts[rec] == 1))
            op = np.where(kind == 0, ord("m"), ord("l"))
            end = np.where(st.mode[rec] == MODE_FILL, ord("f"), ord("S"))
            # a lone point starts no painted path: 'x y m n' ends it unpainted
            end = np.where(kind == 0, ord("n"), end)
            m[:, -3] = op
            m[:, -2] = np.where(last, ord(" "), 0)
            m[:, -1] = np.where(last, end, 0)
            return m
        blocks.append((lay.path_pos, path_rows))
    seg_dashed = st.dashed()[obj[st.seg_rec[lay.seg_idx]]] if st.seg_phase is not None and len(lay.seg_idx) \
        else np.zeros(len(lay.seg_idx), dtype=bool)
    if seg_dashed.any():
        # a dashed depth-cued segment sets everything itself, its dash and phase too
        ds = np.flatnonzero(seg_dashed)
        i = lay.seg_idx[ds]
        inner = lay.seg_inner[ds]
        so = obj[st.seg_rec[i]]
        wv = np.where(inner, st.seg_width[i] * tub[so], st.seg_width[i])
        cd = np.where(inner[:, None], 1.0, st.seg_color[i])
        assert st.seg_phase is not None
        dd = per_item(styles, so, wv, st.seg_phase[i], "pdf", u)
        p0 = _xy(ps.points, st.seg_start[i]) * u
        p1 = _xy(ps.points, st.seg_start[i] + 1) * u
        if color:
            drows = fmt_rows("%.1f w %.4f %.4f %.4f RG %s %.0f %.0f m %.0f %.0f l S",
                             [wv * u, cd[:, 0], cd[:, 1], cd[:, 2], dd, p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1]])
        else:
            drows = fmt_rows("%.1f w %.4f G %s %.0f %.0f m %.0f %.0f l S",
                             [wv * u, cd[:, 0], dd, p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1]])
        blocks.append((lay.seg_pos[ds], text_rows(drows)))
    plain = np.flatnonzero(~seg_dashed)
    if len(plain):
        i_all = lay.seg_idx[plain]
        inner_all = lay.seg_inner[plain]
        seg_pos = lay.seg_pos[plain]
        so_all = obj[st.seg_rec[i_all]]
        w_all = np.where(inner_all, st.seg_width[i_all] * tub[so_all], st.seg_width[i_all]) * u
        c_all = np.where(inner_all[:, None], 1.0, st.seg_color[i_all])
        # a segment line right after another segment line with the same (written) width or
        # colour need not set it again: the previous one left it so
        wq = np.rint(w_all * 10).astype(np.int64)
        cq = np.rint(c_all * 1e4).astype(np.int64) @ np.array([1, 1 << 20, 1 << 40], np.int64)
        by_pos = np.argsort(seg_pos, kind="stable")
        sp = seg_pos[by_pos]
        after = np.zeros(len(sp), bool)
        after[1:] = sp[1:] == sp[:-1] + 1
        same_w = np.zeros(len(sp), bool)
        same_c = np.zeros(len(sp), bool)
        same_w[by_pos[1:]] = after[1:] & (wq[by_pos[1:]] == wq[by_pos[:-1]])
        same_c[by_pos[1:]] = after[1:] & (cq[by_pos[1:]] == cq[by_pos[:-1]])

        def seg_rows(sl: np.ndarray) -> np.ndarray:
            i = i_all[sl]
            n = len(sl)
            p0 = _xy(ps.points, st.seg_start[i]) * u
            p1 = _xy(ps.points, st.seg_start[i] + 1) * u
            parts: list[tuple[np.ndarray, int] | str] = []
            new_w = ~same_w[sl]
            any_w = bool(np.any(new_w))
            if any_w:
                parts += [(w_all[sl], 1), " w"]
            new_c = ~same_c[sl]
            any_c = bool(np.any(new_c))
            if any_c:
                c = c_all[sl]
                parts += ([(c[:, 0], 4), (c[:, 1], 4), (c[:, 2], 4), " RG"] if color
                          else [(c[:, 0], 4), " G"])
            n_state = len(parts)
            parts += [(p0[:, 0], 0), (p0[:, 1], 0), " m", (p1[:, 0], 0), (p1[:, 1], 0), " l S"]
            spans: list[tuple[int, int]] = []
            m = text_cols(parts, n, spans, blank=0, zeros=True)
            # NUL bytes (which assemble drops) where the line before left the state so
            if any_w:
                m[~new_w, :spans[1][1]] = 0
            if any_c:
                m[~new_c, spans[2 if any_w else 0][0]:spans[n_state - 1][1]] = 0
            return m
        blocks.append((seg_pos, seg_rows))
    if len(lay.pt_rec):
        form = "/P" + st.opts.point_type

        def pt_rows(sl: np.ndarray) -> np.ndarray:
            r = lay.pt_rec[sl]
            n = len(sl)
            p = _xy(ps.points, ps.offsets[:-1][r]) * u
            rad = st.pt_radius[r] * u
            c = st.rec_color[r]
            if color:
                col: list[tuple[np.ndarray, int] | str] = [
                    (c[:, 0], 4), (c[:, 1], 4), (c[:, 2], 4), " rg", (c[:, 0], 4), (c[:, 1], 4), (c[:, 2], 4), " RG"]
            else:
                col = [(c[:, 0], 4), " g", (c[:, 0], 4), " G"]
            return text_cols(["q"] + col + [(rad, 1), " 0 0", (rad, 1), (p[:, 0], 0), (p[:, 1], 0),
                                            " cm " + form + " Do Q"], n, blank=0, zeros=True)
        blocks.append((lay.pt_pos, pt_rows))
    return lay.n_lines, blocks


class _Deflater:
    """zlib in a worker thread: pieces go in as they are made, the stream comes out at
    the end (zlib and most numpy work release the GIL, so the two overlap)."""

    def __init__(self) -> None:
        self._q: queue.Queue[bytes | None] = queue.Queue(maxsize=4)
        self._out: list[bytes] = []
        self._err: BaseException | None = None
        self._t = threading.Thread(target=self._run, daemon=True)
        self._t.start()

    def _run(self) -> None:
        z = zlib.compressobj(ZLIB_LEVEL)
        try:
            while True:
                piece = self._q.get()
                if piece is None:
                    break
                self._out.append(z.compress(piece))
            self._out.append(z.flush())
        except BaseException as e:  # handed to the caller's thread in finish()
            self._err = e

    def add(self, piece: bytes) -> None:
        if piece:
            self._q.put(piece)

    def finish(self) -> bytes:
        self._q.put(None)
        self._t.join()
        if self._err is not None:
            raise self._err
        return b"".join(self._out)


def _content(st: Styled, head: str, u: float) -> tuple[bytes, int]:
    """The page's content stream compressed, and its length before compression."""
    n_lines, blocks = _blocks(st, u)
    ordered = []
    for pos, rows in blocks:
        order = np.argsort(pos, kind="stable")
        ordered.append((pos[order], order, rows))
    z = _Deflater()
    raw = 0
    try:
        piece = head.encode("ascii")
        z.add(piece)
        raw += len(piece)
        for l0 in range(0, n_lines, _LINES):
            l1 = min(l0 + _LINES, n_lines)
            part = []
            for spos, order, rows in ordered:
                a, b = np.searchsorted(spos, [l0, l1])
                if b > a:
                    part.append((spos[a:b] - l0, rows(order[a:b])))
            piece = assemble_padded(l1 - l0, part)
            z.add(piece)
            raw += len(piece)
        z.add(b"Q\n")
        raw += 2
    finally:
        data = z.finish()
    return data, raw


def _hex_text(s: str) -> str:
    """A PDF text string as hex (UTF-16BE with its byte-order mark): inert whatever ``s``
    holds; control characters become '?'."""
    clean = "".join(ch if ch.isprintable() else "?" for ch in s)[:200]
    return "<FEFF" + clean.encode("utf-16-be").hex().upper() + ">"


def pdf_bytes(st: Styled, title: str = "irilike") -> bytes:
    """The whole PDF file."""
    bb, cx, cy, k = page_box(st)
    w, h = max(bb[2] - bb[0], 1), max(bb[3] - bb[1], 1)
    u = content_unit(st)
    content, _ = _content(st, _head(st, bb, cx, cy, k, u), u)
    objs: list[bytes] = []
    forms = {}
    has_points = bool(np.any(st.pt_radius > 0))
    n_fixed = 5
    if has_points:
        kind = st.opts.point_type
        forms[kind] = n_fixed + 1
    xobj = " ".join(f"/P{kd} {num} 0 R" for kd, num in forms.items())
    res = f"/Resources << /XObject << {xobj} >> >>" if forms else "/Resources << >>"
    objs.append(b"<< /Type /Catalog /Pages 2 0 R >>")
    objs.append(b"<< /Type /Pages /Kids [3 0 R] /Count 1 >>")
    objs.append(f"<< /Type /Page /Parent 2 0 R /MediaBox [0 0 {w} {h}] {res} /Contents 4 0 R >>"
                .encode("ascii"))
    objs.append(f"<< /Length {len(content)} /Filter /FlateDecode >>\nstream\n".encode("ascii")
                + content + b"\nendstream")
    date = time.strftime("D:%Y%m%d%H%M%S")
    objs.append(f"<< /Title {_hex_text(title)} /Creator (irilike illustrate) /Producer (irilike) "
                f"/CreationDate ({date}) >>".encode("ascii"))
    for kd in forms:
        body = _FORMS[kd].encode("ascii")
        objs.append(f"<< /Type /XObject /Subtype /Form /BBox [-1.2 -1.2 1.2 1.2] /Length {len(body)} >>"
                    f"\nstream\n".encode("ascii") + body + b"\nendstream")
    out = bytearray(b"%PDF-1.4\n%\xe2\xe3\xcf\xd3\n")
    offsets = []
    for num, body in enumerate(objs, start=1):
        offsets.append(len(out))
        out += f"{num} 0 obj\n".encode("ascii") + body + b"\nendobj\n"
    xref = len(out)
    out += f"xref\n0 {len(objs) + 1}\n0000000000 65535 f \n".encode("ascii")
    out += "".join(f"{o:010d} 00000 n \n" for o in offsets).encode("ascii")
    out += (f"trailer\n<< /Size {len(objs) + 1} /Root 1 0 R /Info 5 0 R >>\nstartxref\n{xref}\n%%EOF\n"
            .encode("ascii"))
    return bytes(out)


def write_pdf(st: Styled, path: str | None, title: str = "irilike") -> int:
    """Write the PDF to ``path`` atomically (stdout when None); returns its size in bytes."""
    data = pdf_bytes(st, title)
    write_output(path, data)
    return len(data)
