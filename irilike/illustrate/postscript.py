"""The EPS writer: compact PostScript with shared procedures and a tight BoundingBox.

Coordinates are written in view units (the [-1, 1] square spans ``size``
inches); uniform-style polylines become paths, depth-cued pieces one short
procedure call each.  Every number written is formatted by us from checked
arrays (in bulk, as fixed-point ASCII built with numpy), so no attribute text
reaches the file.
"""
from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from .dashes import per_item
from .emit import assemble_lines, drawn_extent, fmt_rows, layout, row_matrix, text_matrix
from .output import write_output
from .style import Styled

_PROCS = """/m {moveto} bind def
/l {lineto} bind def
/s {lineto stroke} bind def
/f {lineto closepath fill} bind def
/L {setgray setlinewidth 4 2 roll moveto lineto stroke} bind def
/K {setrgbcolor setlinewidth 4 2 roll moveto lineto stroke} bind def
/LD {setdash L} bind def
/KD {setdash K} bind def
/F {setgray newpath 0 360 arc fill} bind def
/FK {setrgbcolor newpath 0 360 arc fill} bind def
/H {setgray [] 0 setdash dup 0.25 mul setlinewidth newpath 0 360 arc gsave 1 setgray fill grestore stroke} bind def
/HK {setrgbcolor [] 0 setdash dup 0.25 mul setlinewidth newpath 0 360 arc gsave 1 setgray fill grestore stroke} bind def
/X {setgray [] 0 setdash dup 0.25 mul setlinewidth 3 dict begin /r exch def /y exch def /x exch def
 newpath x r sub y r sub moveto x r add y r add lineto x r sub y r add moveto x r add y r sub lineto
 stroke end} bind def
/XK {setrgbcolor [] 0 setdash dup 0.25 mul setlinewidth 3 dict begin /r exch def /y exch def /x exch def
 newpath x r sub y r sub moveto x r add y r add lineto x r sub y r add moveto x r add y r sub lineto
 stroke end} bind def
1 setlinecap 1 setlinejoin"""


def _clean_title(t: str) -> str:
    return "".join(ch if 32 <= ord(ch) < 127 else "?" for ch in t)[:200]


def page_transform(size: float) -> tuple[float, float, float]:
    """(cx, cy, k): page point of the view origin and points per view unit."""
    k = 36.0 * size
    return 4.0 * 72.0, 72.0 * (1.0 + size / 2.0), k


def postscript_text(st: Styled, title: str = "irilike") -> str:
    """The whole EPS file as text."""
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
    head = [
        "%!PS-Adobe-3.0 EPSF-3.0",
        "%%BoundingBox: {} {} {} {}".format(*bb),
        f"%%Title: {_clean_title(title)}",
        "%%Creator: irilike illustrate",
        f"%%CreationDate: {time.strftime('%Y-%m-%d')}",
        "%%Pages: 1",
        "%%EndComments",
        "%%BeginProlog",
        _PROCS,
        "%%EndProlog",
        "%%Page: 1 1",
        "gsave",
        f"{cx:.4f} {cy:.4f} translate {k:.4f} {k:.4f} scale",
        f"{opts.line_width():.6f} setlinewidth",
    ]
    if opts.background is not None:
        r, g, b = (c / 255.0 for c in opts.background)
        col = (f"{r:.4f} {g:.4f} {b:.4f} setrgbcolor" if opts.color
               else f"{0.3 * r + 0.59 * g + 0.11 * b:.4f} setgray")
        x0, y0 = (bb[0] - cx) / k, (bb[1] - cy) / k
        x1, y1 = (bb[2] - cx) / k, (bb[3] - cy) / k
        head.append(f"{col} newpath {x0:.4f} {y0:.4f} moveto {x1:.4f} {y0:.4f} lineto "
                    f"{x1:.4f} {y1:.4f} lineto {x0:.4f} {y1:.4f} lineto closepath fill")
    if opts.clip is not None:
        x1, y1, x2, y2 = opts.clip
        head.append(f"newpath {x1:.4f} {y1:.4f} moveto {x2:.4f} {y1:.4f} lineto {x2:.4f} {y2:.4f} "
                    f"lineto {x1:.4f} {y2:.4f} lineto closepath clip newpath")
    body = _body(st)
    tail = ["grestore", "showpage", "%%Trailer", "%%EOF", ""]
    return "\n".join(head) + "\n" + body + "\n".join(tail)


def _rows_of(rows: list[str]) -> Callable[[np.ndarray], np.ndarray]:
    """sel -> the text rows of the entries sel (a block's rows for assemble_lines)."""
    return lambda sel: text_matrix([rows[i] for i in sel.tolist()])


def _body(st: Styled) -> str:
    ps = st.ps
    if ps.n_records == 0:
        return ""
    styles = st.styles.styles
    tub = np.array([s.tubular for s in styles] or [0.0])
    lay = layout(st, tub, state_always=False)
    # each block: (line positions, rows(sel) -> the text rows of its entries sel);
    # assemble_lines asks for a cache-sized run of lines at a time
    blocks: list[tuple[np.ndarray, Callable[[np.ndarray], np.ndarray]]] = []
    color = st.color
    phase = st.rec_phase if st.rec_phase is not None else np.zeros(ps.n_records)
    # state lines (few): width, colour, dash of the record's object
    r = lay.state_rec
    if len(r):
        w = st.rec_width[r]
        c = st.rec_color[r]
        d = per_item(styles, st.ps.obj[r], w, phase[r], "ps")
        if color:
            rows = fmt_rows("%.6f setlinewidth %.4f %.4f %.4f setrgbcolor %s setdash",
                            [w, c[:, 0], c[:, 1], c[:, 2], d])
        else:
            rows = fmt_rows("%.6f setlinewidth %.4f setgray %s setdash", [w, c[:, 0], d])
        blocks.append((lay.state_pos, _rows_of(rows)))
    r = lay.inner_state_rec
    if len(r):
        w = st.rec_width[r] * tub[ps.obj[r]]
        rows = fmt_rows("%.6f setlinewidth 1 setgray %s setdash", [w, per_item(styles, ps.obj[r], w, phase[r], "ps")])
        blocks.append((lay.inner_state_pos, _rows_of(rows)))
    # path points: "x y m", "x y l", and "x y s" (stroke) or "x y f" (fill) to close
    if len(lay.path_pt):
        def path_rows(sl: np.ndarray) -> np.ndarray:
            xy = ps.points[lay.path_pt[sl], :2]
            fill = st.mode[lay.path_rec[sl]] == 3
            kind = lay.path_kind[sl]
            m = row_matrix([(xy[:, 0], 4), (xy[:, 1], 4)], " l")
            m[:, -1] = np.where(kind == 0, ord("m"), np.where(kind == 1, ord("l"),
                                                               np.where(fill, ord("f"), ord("s"))))
            return m
        blocks.append((lay.path_pos, path_rows))
    # depth-cued segments: "x0 y0 x1 y1 width grey L" (or "... r g b K"); a dashed one
    # carries its dash, phase and all: "... [on off] offset LD"
    seg_dashed = st.dashed()[ps.obj[st.seg_rec[lay.seg_idx]]] if st.seg_phase is not None and len(lay.seg_idx) \
        else np.zeros(len(lay.seg_idx), dtype=bool)
    if seg_dashed.any():
        ds = np.flatnonzero(seg_dashed)
        i = lay.seg_idx[ds]
        p0 = ps.points[st.seg_start[i], :2]
        p1 = ps.points[st.seg_start[i] + 1, :2]
        inner = lay.seg_inner[ds]
        so = ps.obj[st.seg_rec[i]]
        w = np.where(inner, st.seg_width[i] * tub[so], st.seg_width[i])
        c = np.where(inner[:, None], 1.0, st.seg_color[i])
        assert st.seg_phase is not None
        d = per_item(styles, so, w, st.seg_phase[i], "ps")
        if color:
            drows = fmt_rows("%.4f %.4f %.4f %.4f %.5f %.4f %.4f %.4f %s KD",
                             [p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1], w, c[:, 0], c[:, 1], c[:, 2], d])
        else:
            drows = fmt_rows("%.4f %.4f %.4f %.4f %.5f %.4f %s LD",
                             [p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1], w, c[:, 0], d])
        blocks.append((lay.seg_pos[ds], _rows_of(drows)))
    plain_seg = np.flatnonzero(~seg_dashed)
    if len(plain_seg):
        def seg_rows(sl: np.ndarray) -> np.ndarray:
            sl = plain_seg[sl]
            i = lay.seg_idx[sl]
            p0 = ps.points[st.seg_start[i], :2]
            p1 = ps.points[st.seg_start[i] + 1, :2]
            inner = lay.seg_inner[sl]
            w = np.where(inner, st.seg_width[i] * tub[ps.obj[st.seg_rec[i]]], st.seg_width[i])
            c = np.where(inner[:, None], 1.0, st.seg_color[i])
            xy = [(p0[:, 0], 4), (p0[:, 1], 4), (p1[:, 0], 4), (p1[:, 1], 4), (w, 5)]
            if color:
                return row_matrix(xy + [(c[:, 0], 4), (c[:, 1], 4), (c[:, 2], 4)], " K")
            return row_matrix(xy + [(c[:, 0], 4)], " L")
        blocks.append((lay.seg_pos[plain_seg], seg_rows))
    # points: "x y radius grey F|H|X" (K variants in colour)
    if len(lay.pt_rec):
        op = {"f": "F", "h": "H", "c": "X"}[st.opts.point_type]

        def pt_rows(sl: np.ndarray) -> np.ndarray:
            r = lay.pt_rec[sl]
            p = ps.points[ps.offsets[:-1][r]]
            rad = st.pt_radius[r]
            c = st.rec_color[r]
            if color:
                return row_matrix([(p[:, 0], 4), (p[:, 1], 4), (rad, 5), (c[:, 0], 4),
                                   (c[:, 1], 4), (c[:, 2], 4)], " " + op + "K")
            return row_matrix([(p[:, 0], 4), (p[:, 1], 4), (rad, 5), (c[:, 0], 4)], " " + op)
        blocks.append((lay.pt_pos, pt_rows))
    return assemble_lines(lay.n_lines, blocks).decode("ascii")


def write_postscript(st: Styled, path: str | None, title: str = "irilike") -> int:
    """Write the EPS to ``path`` atomically (stdout when None); returns its size in bytes."""
    text = postscript_text(st, title)
    data = text.encode("ascii")
    write_output(path, data)
    return len(data)
