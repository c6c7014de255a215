"""Derived styles for hidden pieces and silhouette curves.

Records flagged ``FLAG_HIDDEN`` or ``FLAG_SILHOUETTE`` are drawn in a variant of
their object's style, added to the style table as an object of its own, so the
writers (which switch state per object) need to know nothing about them:

- hidden, "thin": width = the object's ``hiddenwidth`` (or -h), else
  ``HIDDEN_THIN_FACTOR`` times the object's width; no width cue (a thin line
  stays thin);
- hidden, "dashed": the object's width with the dash ``HIDDEN_DASH``, scaled up
  with lines wider than ``DEFAULT_WIDTH`` so the gaps stay as open as on a
  thin line (the writers also allow for the round caps, see ``dashes``);
- hidden, "gray": grey ``HIDDEN_GRAY`` (flat: no depth cue);
- silhouette (visible): width = the object's ``silwidth``, else
  ``SIL_WIDTH_FACTOR`` times the object's width; cued like the object.

A hidden silhouette piece takes the hidden variant.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .options import DEFAULT_WIDTH, Irit2psOptions
from .polylines import FLAG_HIDDEN, FLAG_SILHOUETTE, PolylineSet
from .styletable import ObjStyle, StyleTable

HIDDEN_THIN_FACTOR = 0.4
HIDDEN_DASH = ((0.02, 0.015), 0.0)
HIDDEN_GRAY = 0.6
SIL_WIDTH_FACTOR = 2.0


def _attr_width(s: ObjStyle, opts: Irit2psOptions) -> float:
    """The object's width in attribute units (style_drawing scales those by a negative -W)."""
    if s.width is not None:
        return s.width
    return opts.width if opts.width > 0 else DEFAULT_WIDTH


def hidden_variant(s: ObjStyle, opts: Irit2psOptions) -> ObjStyle:
    """The style hidden pieces of an object with style ``s`` are drawn in."""
    mode = s.hidden if s.hidden in ("thin", "dashed", "gray") else "thin"
    if mode == "dashed":
        drawn = opts.line_width() if s.width is None else s.width * (-opts.width if opts.width < 0 else 1.0)
        k = max(1.0, drawn / DEFAULT_WIDTH)
        return replace(s, dash=(tuple(k * x for x in HIDDEN_DASH[0]), HIDDEN_DASH[1]))
    if mode == "gray":
        return replace(s, gray=HIDDEN_GRAY, rgb=None, depth_cue=False)
    w = s.hidden_width
    if w is None:
        w = HIDDEN_THIN_FACTOR * _attr_width(s, opts)
    elif opts.width < 0:
        w = w / -opts.width          # an absolute -h width is not scaled by -W
    return replace(s, width=w, width_cue=False)


def silhouette_variant(s: ObjStyle, opts: Irit2psOptions) -> ObjStyle:
    """The style visible silhouette pieces of an object with style ``s`` are drawn in."""
    w = s.sil_width if s.sil_width is not None else SIL_WIDTH_FACTOR * _attr_width(s, opts)
    return replace(s, width=w)


def with_variants(ps: PolylineSet, styles: StyleTable, opts: Irit2psOptions
                  ) -> tuple[PolylineSet, StyleTable]:
    """Hidden and silhouette records moved to variant styles (a new set and table)."""
    if ps.n_records == 0:
        return ps, styles
    hid = (ps.flags & FLAG_HIDDEN) != 0
    sil = ((ps.flags & FLAG_SILHOUETTE) != 0) & ~hid
    if not (hid.any() or sil.any()):
        return ps, styles
    table = StyleTable(list(styles.styles))
    obj = ps.obj.copy()
    for mask, make in ((hid, hidden_variant), (sil, silhouette_variant)):
        used = np.unique(ps.obj[mask])
        if len(used) == 0:
            continue
        # one variant per object that has such records (a handful: a loop per object)
        new_ids = np.array([table.add(make(styles.styles[int(k)], opts)) for k in used],
                           dtype=np.int32)
        obj[mask] = new_ids[np.searchsorted(used, ps.obj[mask])]
    return ps.with_obj(obj), table
