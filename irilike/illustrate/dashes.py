"""Dash patterns as they are drawn: phase carried along the polyline, caps allowed for.

A dashed polyline reaches the writers as many short records (haloing,
visibility, splitting and sorting cut it); each record knows how far along
its source polyline it starts (``PolylineSet.phase``), so its pattern is set
to start that far in and the dashes run on as if the polyline were whole.

Lines are drawn with round caps, which add half the line width at both ends
of every dash: a dash grows by the width and a gap shrinks by it, so with a
wide line the gaps close up.  The pattern given (in view units) is the one
seen: the drawn dashes are shortened by the width and the gaps lengthened by
it, and the phase moves by half the width, so every visible dash starts where
the pattern puts it (a dash shorter than the width becomes a dot).
"""
from __future__ import annotations

import numpy as np

from .emit import fmt_rows


def even_pattern(lengths: tuple[float, ...]) -> np.ndarray:
    """The pattern as on, off pairs (an odd-length pattern repeats once, as PostScript
    and SVG read it)."""
    a = np.asarray(lengths, dtype=np.float64)
    return np.concatenate([a, a]) if len(a) % 2 else a


def drawn_dashes(lengths: tuple[float, ...], offset: float, width: np.ndarray, phase: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Per item of ``width`` and ``phase``: the dash array to draw (n, L) and its offset (n,)."""
    a = even_pattern(lengths)
    period = float(a.sum())
    w = np.asarray(width, dtype=np.float64).reshape(-1, 1)
    on = np.maximum(a[0::2][None, :] - w, 0.0)
    off = a[1::2][None, :] + (a[0::2][None, :] - on)   # what a dash loses, its gap gains
    arr = np.empty((len(w), len(a)))
    arr[:, 0::2] = on
    arr[:, 1::2] = off
    start = offset + np.asarray(phase, dtype=np.float64) - 0.5 * np.minimum(w[:, 0], a[0])
    return arr, np.mod(start, period) if period > 0 else np.zeros(len(w))


def ps_dash_text(lengths: tuple[float, ...], offset: float, width: np.ndarray,
                 phase: np.ndarray) -> np.ndarray:
    """PostScript "[a b ...] off" per item (object array of str)."""
    arr, off = drawn_dashes(lengths, offset, width, phase)
    fmt = "[" + " ".join(["%.6f"] * arr.shape[1]) + "] %.6f"
    return np.array(fmt_rows(fmt, [arr[:, i] for i in range(arr.shape[1])] + [off]), dtype=object)


def svg_dash_text(lengths: tuple[float, ...], offset: float, width: np.ndarray,
                  phase: np.ndarray) -> np.ndarray:
    """SVG stroke-dasharray / stroke-dashoffset attributes per item (object array of str)."""
    arr, off = drawn_dashes(lengths, offset, width, phase)
    fmt = ' stroke-dasharray="' + " ".join(["%.6f"] * arr.shape[1]) + '" stroke-dashoffset="%.6f"'
    return np.array(fmt_rows(fmt, [arr[:, i] for i in range(arr.shape[1])] + [off]), dtype=object)


def pdf_dash_text(lengths: tuple[float, ...], offset: float, width: np.ndarray,
                  phase: np.ndarray, unit: float = 1.0) -> np.ndarray:
    """PDF "[a b ...] off d" per item, lengths in content units (``unit`` per view unit)."""
    arr, off = drawn_dashes(lengths, offset, width, phase)
    fmt = "[" + " ".join(["%.2f"] * arr.shape[1]) + "] %.2f d"
    return np.array(fmt_rows(fmt, [arr[:, i] * unit for i in range(arr.shape[1])] + [off * unit]),
                    dtype=object)


def per_item(styles: list, obj: np.ndarray, width: np.ndarray, phase: np.ndarray,
             text: str = "ps", unit: float = 1.0) -> np.ndarray:
    """Dash text for items of objects ``obj`` drawn ``width`` wide (view units) starting
    ``phase`` along their polyline: the undashed get "[] 0" (PostScript), "" (SVG) or
    "[] 0 d" (PDF, in content units of ``unit`` per view unit)."""
    blank = {"ps": "[] 0", "svg": "", "pdf": "[] 0 d"}[text]
    out = np.full(len(obj), blank, dtype=object)
    def fn(lengths: tuple[float, ...], offset: float, w: np.ndarray, ph: np.ndarray) -> np.ndarray:
        if text == "pdf":
            return pdf_dash_text(lengths, offset, w, ph, unit)
        return (ps_dash_text if text == "ps" else svg_dash_text)(lengths, offset, w, ph)
    dashed = [i for i, s in enumerate(styles) if s.dash is not None and len(s.dash[0])]
    for o in dashed:                       # one step per dashed object style (few)
        sel = np.flatnonzero(obj == o)
        if len(sel):
            lengths, offset = styles[o].dash
            out[sel] = fn(lengths, offset, width[sel], phase[sel])
    return out
