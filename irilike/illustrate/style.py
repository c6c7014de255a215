"""Per-piece style: widths, greys and colours from depth, attributes and flags.

With t = (z - zmin) / (zmax - zmin) clamped to [eps, 1] (larger z is nearer):
width cue (-d) gives width = W * t, grey cue (-D) grey = (1 - g)(1 - t) (0 is
black), colour cue (-D -c) rgb * t + (1 - t).  Near trimmed ends (-w len f)
the factor rises to f: wider with -d, darker with -D.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .options import Irit2psOptions
from .polylines import FLAG_FILL, FLAG_POINT, FLAG_TRIM_END, FLAG_TRIM_START, PolylineSet, arc_lengths_2d
from .styletable import StyleTable
from .variants import with_variants

DEPTH_EPS = 1e-3
MODE_PATH, MODE_SEGMENTS, MODE_POINT, MODE_FILL = 0, 1, 2, 3


@dataclass
class Styled:
    """A draw list with everything a writer needs, all arrays."""

    ps: PolylineSet
    mode: np.ndarray          # (M,) per record: MODE_*
    rec_width: np.ndarray     # (M,) path / fill records
    rec_color: np.ndarray     # (M, 3) grey as r = g = b unless colour output
    seg_start: np.ndarray     # (S,) point index of each segment of MODE_SEGMENTS records
    seg_rec: np.ndarray       # (S,)
    seg_width: np.ndarray     # (S,)
    seg_color: np.ndarray     # (S, 3)
    pt_radius: np.ndarray     # (M,) radius of point records (0 elsewhere)
    zrange: tuple[float, float]
    color: bool               # colour output (-c)
    styles: StyleTable
    opts: Irit2psOptions
    rec_phase: np.ndarray | None = None   # (M,) dash phase at each record's start (dashed objects)
    seg_phase: np.ndarray | None = None   # (S,) ... at each segment's start

    def dashed(self) -> np.ndarray:
        """Per object: drawn with a dash pattern."""
        return np.array([s.dash is not None and len(s.dash[0]) > 0 for s in self.styles.styles] or [False])

    def stats(self) -> dict:
        return {"records": self.ps.n_records, "segments": int(self.ps.n_segments()),
                "points": int(np.sum(self.mode == MODE_POINT))}


def depth_range(ps: PolylineSet, opts: Irit2psOptions) -> tuple[float, float]:
    if opts.depth_range is not None:
        return opts.depth_range
    if ps.n_points == 0:
        return (0.0, 1.0)
    z = ps.points[:, 2]
    lo, hi = float(z.min()), float(z.max())
    return (lo, hi) if hi > lo else (lo - 1.0, hi)


def _depth_t(z: np.ndarray, zr: tuple[float, float]) -> np.ndarray:
    return np.clip((z - zr[0]) / (zr[1] - zr[0]), DEPTH_EPS, 1.0)


def _widen_scale(ps: PolylineSet, seg_start: np.ndarray, seg_rec: np.ndarray,
                 opts: Irit2psOptions) -> np.ndarray:
    """Per segment: the -w factor near trimmed ends (1 elsewhere)."""
    scale = np.ones(len(seg_start))
    if opts.widen is None or len(seg_start) == 0:
        return scale
    fl = ps.flags[seg_rec]
    has = (fl & (FLAG_TRIM_START | FLAG_TRIM_END)) != 0
    if not np.any(has):
        return scale
    arc = arc_lengths_2d(ps)
    # positions along the whole trimmed polyline: a record cut out of it by splitting
    # or sorting starts ends[:, 0] after its start and stops ends[:, 1] before its end
    e = ps.end_offsets()[seg_rec]
    length = arc[ps.offsets[1:] - 1][seg_rec] + e[:, 0] + e[:, 1]
    mid = 0.5 * (arc[seg_start] + arc[seg_start + 1]) + e[:, 0]
    wl, wf = opts.widen
    # a short polyline gets a shorter, lower ramp (half its length at most)
    half = 0.5 * length
    eff_len = np.minimum(wl, half)
    with np.errstate(divide="ignore", invalid="ignore"):
        eff_f = np.where(wl > half, np.maximum(1.0, wf * half / wl), wf)
        ramp_s = np.clip(1.0 - mid / eff_len, 0.0, 1.0)
        ramp_e = np.clip(1.0 - (length - mid) / eff_len, 0.0, 1.0)
    ramp_s = np.where((fl & FLAG_TRIM_START) != 0, np.nan_to_num(ramp_s), 0.0)
    ramp_e = np.where((fl & FLAG_TRIM_END) != 0, np.nan_to_num(ramp_e), 0.0)
    return 1.0 + (eff_f - 1.0) * np.maximum(ramp_s, ramp_e)


def style_drawing(ps: PolylineSet, styles: StyleTable, opts: Irit2psOptions) -> Styled:
    """Compute the style of every record, segment and point of a draw list (hidden and
    silhouette records in their derived styles, see ``variants``)."""
    ps, styles = with_variants(ps, styles, opts)
    m = ps.n_records
    base_w = opts.line_width()
    ow = styles.array("width", np.nan)
    obj_w = np.where(np.isnan(ow), base_w, ow * (-opts.width if opts.width < 0 else 1.0))
    obj_g = styles.array("gray", 0.0)
    obj_cue = np.array([s.depth_cue for s in styles.styles] or [True])
    obj_wcue = np.array([s.width_cue for s in styles.styles] or [True])
    rgb, has_rgb = styles.rgb_array()
    color = opts.color
    flags = ps.flags
    obj = ps.obj if m else np.zeros(0, np.int32)
    is_pt = (flags & FLAG_POINT) != 0
    is_fill = (flags & FLAG_FILL) != 0
    cue_rec = opts.depth_cue & obj_cue[obj] if m else np.zeros(0, bool)
    widen_rec = ((flags & (FLAG_TRIM_START | FLAG_TRIM_END)) != 0) & (opts.widen is not None)
    mode = np.full(m, MODE_PATH, dtype=np.int8)
    mode[(cue_rec | widen_rec) & ~is_pt & ~is_fill] = MODE_SEGMENTS
    mode[is_pt] = MODE_POINT
    mode[is_fill] = MODE_FILL
    # record-level colour: object grey or colour
    plain = np.repeat(obj_g[obj][:, None], 3, axis=1) if m else np.zeros((0, 3))
    if color:
        # an object without a colour keeps its grey level (0: black)
        rec_color = np.where(has_rgb[obj][:, None], rgb[obj], plain) if m else plain
    else:
        rec_color = plain
    rec_width = obj_w[obj] if m else np.zeros(0)
    zr = depth_range(ps, opts)
    # segments of depth-cued records
    seg_mask = mode == MODE_SEGMENTS
    seg_start = ps.segment_starts(seg_mask)
    seg_rec = ps.segment_records(seg_mask)
    zmid = 0.5 * (ps.points[seg_start, 2] + ps.points[seg_start + 1, 2])
    t = _depth_t(zmid, zr)
    t = np.where(cue_rec[seg_rec], t, 1.0) if len(seg_rec) else t
    scale = _widen_scale(ps, seg_start, seg_rec, opts)
    so = obj[seg_rec]
    seg_width = obj_w[so].copy()
    if opts.depth_width:
        wt = np.where(obj_wcue[so], t, 1.0)
        seg_width = seg_width * wt * scale
        seg_color = rec_color[seg_rec]
    else:
        seg_color = rec_color[seg_rec].copy()
        if opts.depth_gray:
            tt = np.clip(t * scale, DEPTH_EPS, 1.0)
            cued = cue_rec[seg_rec]
            if color:
                c = np.where(has_rgb[so][:, None], rgb[so], obj_g[so][:, None])
                val = c * tt[:, None] + (1.0 - tt[:, None])
            else:
                val = np.repeat(((1.0 - obj_g[so]) * (1.0 - tt))[:, None], 3, axis=1)
            seg_color = np.where(cued[:, None], val, seg_color)
    # points: radius (and grey) by depth
    pt_radius = np.zeros(m)
    if np.any(is_pt):
        pr = np.flatnonzero(is_pt)
        zp = ps.points[ps.offsets[:-1][pr], 2]
        tp = np.where(cue_rec[pr], _depth_t(zp, zr), 1.0)
        pt_radius[pr] = opts.point_size * (tp if opts.depth_width else 1.0)
        # as in IRIT's irit2ps, an object's width attribute is its points' radius
        has_w = ~np.isnan(ow[obj[pr]])
        pt_radius[pr] = np.where(has_w, ow[obj[pr]], pt_radius[pr])
        if opts.depth_gray:
            po = obj[pr]
            if color:
                c = np.where(has_rgb[po][:, None], rgb[po], obj_g[po][:, None])
                val = c * tp[:, None] + (1.0 - tp[:, None])
            else:
                val = np.repeat(((1.0 - obj_g[po]) * (1.0 - tp))[:, None], 3, axis=1)
            rec_color[pr] = np.where(cue_rec[pr][:, None], val, rec_color[pr])
    rec_phase = seg_phase = None
    if any(s.dash is not None for s in styles.styles):
        rec_phase = ps.phases()
        seg_phase = rec_phase[seg_rec] + arc_lengths_2d(ps)[seg_start] if len(seg_rec) else np.zeros(0)
    return Styled(ps, mode, rec_width, rec_color, seg_start, seg_rec, seg_width, seg_color,
                  pt_radius, zr, color, styles, opts, rec_phase, seg_phase)
