"""The surface rules of the hidden-line kernel (``hidden.py``): how far in front a
facet must be to hide a line, given what the line and the facet know of their
surfaces (which side a line shows, its object, its parameters, its normal, whether
it runs along its own contour), and the fill past a contour where the facets stop
short of the true outline.  The kernel finds candidate pairs and intervals; these
rules only say, per pair, the tolerance and the slope cap it is judged by."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: largest slope factor on the depth tolerance (see classify_visibility)
_SLOPE_CAP = 4.0
#: the slope factor for a facet facing the other way from the line's own surface
_OPPOSITE_CAP = 1.0
#: ... and for a facet of the line's own side and object (steep facets of its own
#: surface next to it would hide it otherwise)
_OWN_CAP = 16.0
#: lines with known sides: tolerance = _FIT_FLOOR * tol + _FIT_FACTOR * (the line's
#: and the facet's own distance from the true surface)
_FIT_FLOOR = 0.2
_FIT_FACTOR = 3.0
#: a line along its own contour is not hidden by its own object's facets in front by less
#: than this many times their size
_CONTOUR_REACH = 1.0
#: a facet of a line's own surface is of its own sheet when its parameter cell lies within
#: this many cell widths of the line's parameters (the facets rising beside a contour are
#: the next row; another wall of the surface is farther round it)
_NEAR_CELLS = 1.0
#: ... and for a line along its contour, the facets rising beside its chords: several
#: rows, provided they face the way the surface does at the line (within 60 degrees)
_CONTOUR_CELLS = 4.0
_CONTOUR_COS = 0.5
#: how far past a contour (in typical facet sizes) the occluders may start late
FOLD_REACH = 2.0


@dataclass(frozen=True, slots=True)
class PairRules:
    """How far in front a triangle must be to hide a segment, per pair (see
    ``classify_visibility``): per segment a tolerance, a slope cap, the side of its
    surface it shows (0 unknown), its object, whether it lies along its contour; per
    prepared triangle its object, the tolerance its deviation adds and its size (0
    for flat facets)."""

    seg_tol: np.ndarray
    seg_cap: np.ndarray
    seg_side: np.ndarray | None = None
    seg_obj: np.ndarray | None = None
    seg_along: np.ndarray | None = None
    tri_obj: np.ndarray | None = None
    tri_tol: np.ndarray | None = None
    tri_size: np.ndarray | None = None
    seg_uv: np.ndarray | None = None      # (S, 4) u at both ends, v at both ends (NaN: none)
    tri_uv: np.ndarray | None = None      # (T', 4) parameter cell, (T', 2) pole marks and
    tri_free: np.ndarray | None = None    # periods of the prepared triangles
    tri_period: np.ndarray | None = None
    seg_normal: np.ndarray | None = None  # (S, 3) unit surface normal at the segment (NaN: none)
    tri_normal: np.ndarray | None = None  # (T', 3) unit facet normals, wound like the surfaces

    def near(self, s: np.ndarray, t: np.ndarray, cells: float = _NEAR_CELLS) -> np.ndarray:
        """Per pair: the triangle's parameter cell lies next to the segment's parameters
        (within ``cells`` of its width), so it is the segment's own sheet rather than another part of the surface
        folded over it; wrapping round closed directions, any u or v at a pole."""
        assert self.seg_uv is not None and self.tri_uv is not None
        assert self.tri_free is not None and self.tri_period is not None
        ok = np.ones(len(s), dtype=bool)
        for k in range(2):                      # u, then v
            a, b = self.seg_uv[s, 2 * k], self.seg_uv[s, 2 * k + 1]
            lo, hi = np.minimum(a, b), np.maximum(a, b)
            c0, c1 = self.tri_uv[t, 2 * k], self.tri_uv[t, 2 * k + 1]
            per = self.tri_period[t, k]
            # a segment crossing a closed seam runs the short way round
            wrap = (per > 0) & (hi - lo > 0.5 * per)
            lo, hi = np.where(wrap, hi, lo), np.where(wrap, lo + per, hi)
            gap = np.maximum(np.maximum(c0 - hi, lo - c1), 0.0)
            for shift in (-1.0, 1.0):
                g = np.maximum(np.maximum(c0 + shift * per - hi, lo - c1 - shift * per), 0.0)
                gap = np.where(per > 0, np.minimum(gap, g), gap)
            reach = cells * (c1 - c0) + 1e-9 * np.maximum(np.abs(c0), np.abs(c1))
            ok &= self.tri_free[t, k] | (gap <= reach)
        return ok

    def pairs(self, s: np.ndarray, t: np.ndarray, tri_side: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
        """(tolerance, slope cap) of the pairs (segment s, triangle t)."""
        tol, cap = self.seg_tol[s], self.seg_cap[s]
        mine = beside = None
        if self.seg_obj is not None:
            assert self.tri_obj is not None  # the objects of both sides come together
            mine = self.seg_obj[s] == self.tri_obj[t]
            beside = mine.copy()
            if self.seg_uv is not None and mine.any():
                # of its own object, only the facets of its own sheet are the line's own
                m = np.flatnonzero(mine)
                mine[m] = self.near(s[m], t[m])
                beside[m] = mine[m]
                if self.seg_along is not None and self.seg_normal is not None and self.tri_normal is not None:
                    a = m[self.seg_along[s[m]]]
                    if len(a):
                        same_way = np.einsum("ij,ij->i", self.seg_normal[s[a]], self.tri_normal[t[a]]) > _CONTOUR_COS
                        beside[a] = same_way & self.near(s[a], t[a], _CONTOUR_CELLS)
        if self.seg_side is not None:
            ss = self.seg_side[s]
            # a facet on the line's own side of its own surface hides it only when in
            # front along the facet's normal, however steep (up to _OWN_CAP); a facet
            # facing the other way (the near sheet over a line just past a rim) is no
            # facet the line lies on: the depth gap itself counts
            own = (ss != 0) if mine is None else (ss != 0) & mine
            cap = np.where(ss * tri_side[t] < 0, _OPPOSITE_CAP, np.where(own, _OWN_CAP, cap))
            if self.tri_tol is not None:
                tol = tol + np.where(ss != 0, self.tri_tol[t], 0.0)
        if self.seg_along is not None and beside is not None and self.tri_size is not None:
            # a line along its own contour lies on the outline, which its sampled chords
            # cut inside: the facets rising next to it there are its own, however high
            tol = np.where(self.seg_along[s] & beside,
                           np.maximum(tol, _CONTOUR_REACH * self.tri_size[t]), tol)
        return tol, cap


def build_rules(pts: np.ndarray, off: np.ndarray, tri: np.ndarray, tri_index: np.ndarray,
                seg_start: np.ndarray, seg_rec: np.ndarray, real: np.ndarray, tol: float,
                scale: float, *, contour: np.ndarray | None = None,
                facing: np.ndarray | None = None, line_obj: np.ndarray | None = None,
                tri_obj: np.ndarray | None = None, tri_dev: np.ndarray | None = None,
                edge_on: np.ndarray | None = None, line_uv: np.ndarray | None = None,
                tri_uv: np.ndarray | None = None, tri_free: np.ndarray | None = None,
                tri_period: np.ndarray | None = None, line_normal: np.ndarray | None = None
                ) -> tuple[PairRules, np.ndarray | None, np.ndarray | None]:
    """The rules of ``classify_visibility``'s keyword arrays (checked for shape) for its
    segments and prepared triangles (``tri_index``: the input triangle of each), with
    the records' facing signs and objects (None when not given) for the fold fill."""
    seg_cap = np.full(len(seg_start), _SLOPE_CAP)
    if contour is not None:
        cm = np.asarray(contour, dtype=bool).reshape(-1)
        if cm.shape != (len(off) - 1,):
            raise ValueError(f"contour must be ({len(off) - 1},) bool, got {cm.shape}")
        seg_cap = np.where(cm[seg_rec], np.inf, seg_cap)
    seg_side = fc = None
    if facing is not None:
        fc = np.sign(np.asarray(facing).reshape(-1)).astype(np.int8)
        if fc.shape != (len(off) - 1,):
            raise ValueError(f"facing must be ({len(off) - 1},), got {fc.shape}")
        seg_side = fc[seg_rec]
    seg_obj = tri_ids = rec_obj = None
    if line_obj is not None:
        rec_obj = np.asarray(line_obj, dtype=np.int64).reshape(-1)
        if rec_obj.shape != (len(off) - 1,):
            raise ValueError(f"line_obj must be ({len(off) - 1},), got {rec_obj.shape}")
    if rec_obj is not None and tri_obj is not None:
        to_ = np.asarray(tri_obj, dtype=np.int64).reshape(-1)
        if to_.shape != (len(tri),):
            raise ValueError(f"tri_obj must be ({len(tri)},), got {to_.shape}")
        seg_obj, tri_ids = rec_obj[seg_rec], to_[tri_index]
    seg_tol, tri_tol = np.full(len(seg_start), tol), None
    if seg_side is not None and tri_dev is not None:
        # lines on surfaces with known sides: the tolerance is what the line and
        # the facet may stray from the true surface, not a share of the scene
        dv = np.asarray(tri_dev, dtype=np.float64).reshape(-1)
        if dv.shape != (len(tri),):
            raise ValueError(f"tri_dev must be ({len(tri)},), got {dv.shape}")
        fit = seg_side != 0
        sag = sagitta(pts, seg_start, seg_rec, real)
        seg_tol = np.where(fit, _FIT_FLOOR * tol + _FIT_FACTOR * sag, tol)
        tri_tol = _FIT_FACTOR * dv[tri_index]
    seg_along = tri_size = None
    if edge_on is not None and tri_ids is not None and tri_dev is not None:
        eo = np.asarray(edge_on, dtype=bool).reshape(-1)
        if eo.shape != (len(off) - 1,):
            raise ValueError(f"edge_on must be ({len(off) - 1},) bool, got {eo.shape}")
        seg_along = eo[seg_rec]
        # only the facets of curved objects rise beside a chord cut inside the outline
        # (a flat cap of a faceted cylinder too: the outline drawn over the side's facets
        # runs just inside the cap's rim as it ends there)
        dev_t = np.asarray(tri_dev, dtype=np.float64).reshape(-1)[tri_index]
        curved = np.zeros(int(tri_ids.max(initial=-1)) + 2, dtype=bool)
        curved[tri_ids[dev_t > 1e-9 * scale]] = True
        tri_size = np.where(curved[tri_ids], longest_edges(tri[tri_index]), 0.0)
    seg_uv = t_uv = t_free = t_per = None
    if line_uv is not None and tri_uv is not None and tri_free is not None \
            and tri_period is not None and seg_obj is not None:
        luv = np.asarray(line_uv, dtype=np.float64).reshape(-1, 2)
        if luv.shape != (len(pts), 2):
            raise ValueError(f"line_uv must be ({len(pts)}, 2), got {luv.shape}")
        a_uv, b_uv = luv[seg_start], luv[seg_start + real]
        seg_uv = np.stack([a_uv[:, 0], b_uv[:, 0], a_uv[:, 1], b_uv[:, 1]], axis=1)
        t_uv = np.asarray(tri_uv, dtype=np.float64).reshape(-1, 4)[tri_index]
        t_free = np.asarray(tri_free, dtype=bool).reshape(-1, 2)[tri_index]
        t_per = np.asarray(tri_period, dtype=np.float64).reshape(-1, 2)[tri_index]
    seg_n = tri_n = None
    if line_normal is not None and seg_uv is not None:
        ln_ = np.asarray(line_normal, dtype=np.float64).reshape(-1, 3)
        seg_n = ln_[seg_start] + ln_[seg_start + real]
        seg_n /= np.linalg.norm(seg_n, axis=1, keepdims=True) + 1e-300
        tt = tri[tri_index]
        tri_n = np.cross(tt[:, 1] - tt[:, 0], tt[:, 2] - tt[:, 0])
        tri_n /= np.linalg.norm(tri_n, axis=1, keepdims=True) + 1e-300
    return PairRules(seg_tol, seg_cap, seg_side, seg_obj, seg_along, tri_ids, tri_tol,
                     tri_size, seg_uv, t_uv, t_free, t_per, seg_n, tri_n), fc, rec_obj


def sagitta(pts: np.ndarray, seg_start: np.ndarray, seg_rec: np.ndarray, real: np.ndarray
            ) -> np.ndarray:
    """Per segment, how far the curve it samples may bulge from it: length times the
    larger turning angle at its two ends, over 8 (a circle's sagitta)."""
    n = len(seg_start)
    d = pts[seg_start + real] - pts[seg_start]
    ln = np.linalg.norm(d, axis=1)
    turn = np.zeros(n + 1)              # turn[i]: the angle between segments i - 1 and i
    if n > 1:
        joined = (seg_rec[1:] == seg_rec[:-1]) & real[1:] & real[:-1]
        cosang = np.einsum("ij,ij->i", d[1:], d[:-1]) / np.maximum(ln[1:] * ln[:-1], 1e-300)
        turn[1:n] = np.where(joined, np.arccos(np.clip(cosang, -1.0, 1.0)), 0.0)
    return ln * np.maximum(turn[:-1], turn[1:]) / 8.0


def longest_edges(tris: np.ndarray) -> np.ndarray:
    """(T,) the longest edge of each triangle."""
    return np.linalg.norm(tris - np.roll(tris, -1, axis=1), axis=2).max(axis=1)


def facet_size(longest: np.ndarray) -> float:
    """A typical occluder size: the median over triangles of the longest edge."""
    e = longest[np.isfinite(longest)]
    return float(np.median(e)) if len(e) else 0.0


def fold_fill(pts: np.ndarray, off: np.ndarray, seg_start: np.ndarray, seg_rec: np.ndarray,
               real: np.ndarray, fc: np.ndarray, ms: np.ndarray, ma: np.ndarray, mb: np.ndarray,
               reach: float, rec_obj: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hidden intervals to add where an isocurve passes a contour (two records of one
    object, of opposite facing, meeting at one point): the piece that goes away from
    the viewer there lies under the near sheet, but the near sheet's facets stop
    short of the true contour (by the faceting error), so the occluders cover that
    piece only from some way on.  When they begin within ``reach`` of the contour
    point, the stretch before is hidden too.  (A piece they never cover is left
    alone: past a contour of an open surface, the far side may well show.)"""
    counts = np.diff(off)
    m = len(counts)
    empty = (np.zeros(0, np.int64), np.zeros(0), np.zeros(0))
    if m < 2 or reach <= 0 or len(ms) == 0:
        return empty
    r = np.arange(1, m)
    ok = (counts[r - 1] >= 2) & (counts[r] >= 2) & (fc[r - 1].astype(np.int16) * fc[r] < 0)
    if rec_obj is not None:
        ok &= rec_obj[r - 1] == rec_obj[r]
    r = r[ok]
    r = r[np.all(pts[off[r] - 1] == pts[off[r]], axis=1)]
    if len(r) == 0:
        return empty
    zc = pts[off[r], 2]
    d_prev = pts[off[r] - 2, 2] - zc           # the record ending at the contour point
    d_next = pts[off[r] + 1, 2] - zc           # the record starting there
    nseg = len(seg_start)
    seglen = np.where(real, np.linalg.norm(pts[seg_start + real] - pts[seg_start], axis=1), 0.0)
    c = np.cumsum(seglen)
    first_seg = np.searchsorted(seg_rec, np.arange(m))
    last_seg = np.searchsorted(seg_rec, np.arange(m), side="right") - 1
    at = c - seglen - (c - seglen)[np.minimum(first_seg, nseg - 1)][seg_rec]   # arc at seg start
    total = np.zeros(m)
    has = last_seg >= first_seg
    total[has] = at[last_seg[has]] + seglen[last_seg[has]]
    # far piece starting at the contour: hidden up to its first hidden interval
    rn = r[(d_next < 0) & (d_prev > 0)]
    i = np.minimum(np.searchsorted(ms, first_seg[rn]), len(ms) - 1)
    i, rn = i[ms[i] >= first_seg[rn]], rn[ms[i] >= first_seg[rn]]
    i, rn = i[ms[i] <= last_seg[rn]], rn[ms[i] <= last_seg[rn]]
    gap = at[ms[i]] + ma[i] * seglen[ms[i]]
    go = (gap > 0) & (gap <= reach)
    k0, k1, kt = first_seg[rn[go]], ms[i[go]], ma[i[go]]
    n_full = k1 - k0
    full = np.repeat(k0 - np.cumsum(n_full) + n_full, n_full) + np.arange(int(n_full.sum()))
    parts_s, parts_a, parts_b = [full, k1], [np.zeros(len(full)), np.zeros(len(k1))], \
        [np.ones(len(full)), kt]
    # far piece ending at the contour: hidden from its last hidden interval on
    rp = r[(d_prev < 0) & (d_next > 0)] - 1
    i = np.maximum(np.searchsorted(ms, last_seg[rp], side="right") - 1, 0)
    i, rp = i[ms[i] <= last_seg[rp]], rp[ms[i] <= last_seg[rp]]
    i, rp = i[ms[i] >= first_seg[rp]], rp[ms[i] >= first_seg[rp]]
    gap = total[rp] - (at[ms[i]] + mb[i] * seglen[ms[i]])
    go = (gap > 0) & (gap <= reach)
    k0, k1, kt = ms[i[go]], last_seg[rp[go]], mb[i[go]]
    n_full = k1 - k0
    full = np.repeat(k0 + 1 - np.cumsum(n_full) + n_full, n_full) + np.arange(int(n_full.sum()))
    parts_s += [k0, full]
    parts_a += [kt, np.zeros(len(full))]
    parts_b += [np.ones(len(k0)), np.ones(len(full))]
    return (np.concatenate(parts_s).astype(np.int64), np.concatenate(parts_a),
            np.concatenate(parts_b))
