"""The SVG writer: the same drawing as the PostScript one (widths, greys, colours, dashes, points).

View units throughout; the root group flips y so larger y is up, as on the page.
"""
from __future__ import annotations

import numpy as np

from .dashes import per_item
from .emit import drawn_extent, fmt_rows, layout
from .output import write_output
from .style import MODE_FILL, MODE_SEGMENTS, Styled


def _rgb_cols(c: np.ndarray) -> list[np.ndarray]:
    v = np.clip(np.round(c * 255.0), 0, 255).astype(np.int64)
    return [v[:, 0], v[:, 1], v[:, 2]]


def svg_text(st: Styled, title: str = "irilike") -> str:
    """The whole SVG document."""
    opts = st.opts
    ext = drawn_extent(st) or (-1.0, -1.0, 1.0, 1.0)
    if opts.clip is not None:
        x1, y1, x2, y2 = opts.clip
        ext = (max(ext[0], x1), max(ext[1], y1), min(ext[2], x2), min(ext[3], y2))
    x0, y0, x1, y1 = ext
    w, h = max(x1 - x0, 1e-6), max(y1 - y0, 1e-6)
    inch = opts.size / 2.0
    # Control and format characters (ESC, NUL, bidi overrides) would make the XML
    # ill-formed or the title misleading: they become '?', then XML escapes apply.
    printable = "".join(ch if ch.isprintable() else "?" for ch in title)[:200]
    safe_title = (printable.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;"))
    head = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w * inch:.4f}in" height="{h * inch:.4f}in" '
        f'viewBox="{x0:.5f} {-y1:.5f} {w:.5f} {h:.5f}">',
        f"<title>{safe_title}</title>",
    ]
    if opts.background is not None:
        r, g, b = opts.background
        if not opts.color:
            r = g = b = int(round(0.3 * r + 0.59 * g + 0.11 * b))
        head.append(f'<rect x="{x0:.5f}" y="{-y1:.5f}" width="{w:.5f}" height="{h:.5f}" '
                    f'fill="rgb({r},{g},{b})"/>')
    if opts.clip is not None:
        cx1, cy1, cx2, cy2 = opts.clip
        head.append(f'<clipPath id="clip"><rect x="{cx1:.5f}" y="{cy1:.5f}" width="{cx2 - cx1:.5f}" '
                    f'height="{cy2 - cy1:.5f}"/></clipPath>')
    clip = ' clip-path="url(#clip)"' if opts.clip is not None else ""
    head.append(f'<g transform="scale(1,-1)" fill="none" stroke-linecap="round" '
                f'stroke-linejoin="round"{clip}>')
    tail = ["</g>", "</svg>", ""]
    return "\n".join(head) + "\n" + _body(st) + "\n".join(tail)


def _body(st: Styled) -> str:
    ps = st.ps
    if ps.n_records == 0:
        return ""
    styles = st.styles.styles
    tub = np.array([s.tubular for s in styles] or [0.0])
    phase = st.rec_phase if st.rec_phase is not None else np.zeros(ps.n_records)
    lay = layout(st, tub, state_always=True)
    out = np.full(lay.n_lines, "", dtype=object)
    obj = ps.obj
    r = lay.state_rec
    if len(r):
        is_fill = st.mode[r] == MODE_FILL
        is_seg = st.mode[r] == MODE_SEGMENTS
        c = _rgb_cols(st.rec_color[r])
        lines = np.array(fmt_rows('<path stroke="rgb(%d,%d,%d)" stroke-width="%.6f"%s d="',
                                  [*c, st.rec_width[r], per_item(styles, obj[r], st.rec_width[r], phase[r], "svg")]),
                         dtype=object)
        fills = np.array(fmt_rows('<path fill="rgb(%d,%d,%d)" stroke="none" d="', c), dtype=object)
        lines = np.where(is_fill, fills, lines)
        lines = np.where(is_seg, "", lines)
        out[lay.state_pos] = lines
    r = lay.inner_state_rec
    if len(r):
        w = st.rec_width[r] * tub[obj[r]]
        out[lay.inner_state_pos] = fmt_rows('<path stroke="rgb(255,255,255)" stroke-width="%.6f"%s d="',
                                            [w, per_item(styles, obj[r], w, phase[r], "svg")])
    if len(lay.path_pt):
        xy = ps.points[lay.path_pt, :2]
        fill = st.mode[lay.path_rec] == MODE_FILL
        op = np.where(lay.path_kind == 0, "M", "L").astype(object)
        end = np.where(lay.path_kind == 2, np.where(fill, ' Z"/>', '"/>'), "").astype(object)
        out[lay.path_pos] = fmt_rows("%s%.5f %.5f%s", [op, xy[:, 0], xy[:, 1], end])
    if len(lay.seg_idx):
        i = lay.seg_idx
        p0 = ps.points[st.seg_start[i], :2]
        p1 = ps.points[st.seg_start[i] + 1, :2]
        inner = lay.seg_inner
        so = obj[st.seg_rec[i]]
        w = np.where(inner, st.seg_width[i] * tub[so], st.seg_width[i])
        c = _rgb_cols(np.where(inner[:, None], 1.0, st.seg_color[i]))
        sph = st.seg_phase[i] if st.seg_phase is not None else np.zeros(len(i))
        out[lay.seg_pos] = fmt_rows('<line x1="%.5f" y1="%.5f" x2="%.5f" y2="%.5f" '
                                    'stroke="rgb(%d,%d,%d)" stroke-width="%.6f"%s/>',
                                    [p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1], *c, w,
                                     per_item(styles, so, w, sph, "svg")])
    if len(lay.pt_rec):
        r = lay.pt_rec
        p = ps.points[ps.offsets[:-1][r]]
        rad = st.pt_radius[r]
        c = _rgb_cols(st.rec_color[r])
        kind = st.opts.point_type
        if kind == "f":
            out[lay.pt_pos] = fmt_rows('<circle cx="%.5f" cy="%.5f" r="%.5f" fill="rgb(%d,%d,%d)"/>',
                                       [p[:, 0], p[:, 1], rad, *c])
        elif kind == "h":
            out[lay.pt_pos] = fmt_rows('<circle cx="%.5f" cy="%.5f" r="%.5f" fill="white" '
                                       'stroke="rgb(%d,%d,%d)" stroke-width="%.5f"/>',
                                       [p[:, 0], p[:, 1], rad, *c, rad * 0.25])
        else:
            x, y = p[:, 0], p[:, 1]
            out[lay.pt_pos] = fmt_rows('<path d="M%.5f %.5fL%.5f %.5fM%.5f %.5fL%.5f %.5f" '
                                       'stroke="rgb(%d,%d,%d)" stroke-width="%.5f"/>',
                                       [x - rad, y - rad, x + rad, y + rad, x - rad, y + rad,
                                        x + rad, y - rad, *c, rad * 0.25])
    keep = out != ""
    return "\n".join(out[keep].tolist()) + "\n"


def write_svg(st: Styled, path: str | None, title: str = "irilike") -> int:
    """Write the SVG to ``path`` atomically (stdout when None); returns its size in bytes."""
    data = svg_text(st, title).encode("utf-8")
    write_output(path, data)
    return len(data)
