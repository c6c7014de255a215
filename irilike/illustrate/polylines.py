"""PolylineSet: the struct-of-arrays line data every illustration stage passes on.

A set holds M records over N points: record i is ``points[offsets[i]:offsets[i+1]]``.
A record is a polyline (two or more points), a single point (``FLAG_POINT``), or
a filled polygon (``FLAG_FILL``, drawn as a closed filled area).  Per-record
arrays: ``obj`` (index into the scene's style table) and ``flags`` (bits below).
Record order is drawing order.  Optional ``ends`` (M, 2): for a record that is a
part of a longer haloed polyline (cut by splitting, sorting or visibility), the
projected arc length from its first point back to that polyline's start and from
its last point on to its end, so trimmed-end cues (-w) are measured along the
whole trimmed polyline; None means zeros (each record is a whole polyline).
Optional ``phase`` (M,): the projected arc length from the start of the
polyline the record was cut from (by haloing, visibility or sorting) to its
first point, so a dash pattern runs on along the whole polyline; None means
zeros.  Optional ``uv`` (N, 2): for points lying on a surface, its parameters
(NaN for the others), kept up to the hidden-line stage, which tells a line's
own sheet from other sheets by them.
``FLAG_HIDDEN`` and ``FLAG_SILHOUETTE`` only choose a style; they do not change
how a record is processed (except that silhouettes are classified as contours by
the hidden-line stage).  Stages never modify a set in place.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

#: the flags' type (room for more marks than eight)
FLAG_DTYPE = np.uint16
FLAG_TRIM_START = 1   # the record's first point is a new end made by haloing
FLAG_TRIM_END = 2     # the record's last point is a new end made by haloing
FLAG_POINT = 4        # a single point decoration (vertex point)
FLAG_FILL = 8         # a closed polygon drawn filled (IllustrtShadeBG)
FLAG_NOPROCESS = 16   # passes through haloing, splitting and sorting untouched
FLAG_HIDDEN = 32      # a piece behind an opaque face (kept only to be drawn thin/dashed/grey)
FLAG_SILHOUETTE = 64  # a silhouette (contour) curve, drawn with its own style
FLAG_BACKFACE = 128   # an isocurve piece where its surface faces away (see facing.py)
FLAG_EDGEON = 256     # an isocurve piece along its surface's contour, seen edge-on
FLAG_OFFSURFACE = 512  # a line of a surface not lying on it (its control mesh)

_EMPTY3 = np.zeros((0, 3))


@dataclass(frozen=True, slots=True)
class PolylineSet:
    """Records of points with per-record object index and flags."""

    points: np.ndarray   # (N, 3) float64
    offsets: np.ndarray  # (M + 1,) int64
    obj: np.ndarray      # (M,) int32
    flags: np.ndarray    # (M,) FLAG_DTYPE
    ends: np.ndarray | None = None  # (M, 2) float64 or None (zeros)
    phase: np.ndarray | None = None  # (M,) float64 or None (zeros)
    uv: np.ndarray | None = None     # (N, 2) surface parameters of points on surfaces (NaN elsewhere)

    def phases(self) -> np.ndarray:
        """(M,) arc length from the source polyline's start (zeros if none)."""
        return self.phase if self.phase is not None else np.zeros(self.n_records)

    def end_offsets(self) -> np.ndarray:
        """(M, 2) arc length before the first and after the last point (zeros if none)."""
        return self.ends if self.ends is not None else np.zeros((self.n_records, 2))

    @staticmethod
    def empty() -> "PolylineSet":
        return PolylineSet(_EMPTY3, np.zeros(1, np.int64), np.zeros(0, np.int32),
                           np.zeros(0, FLAG_DTYPE))

    @staticmethod
    def from_records(records: list[np.ndarray], obj: int | list[int] = 0,
                     flags: int | list[int] = 0) -> "PolylineSet":
        """Build from a list of (k, 3) arrays (a convenience for tests and small inputs)."""
        recs = [np.asarray(r, dtype=np.float64).reshape(-1, 3) for r in records]
        counts = np.array([len(r) for r in recs], dtype=np.int64)
        offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        pts = np.concatenate(recs) if recs else _EMPTY3
        m = len(recs)
        o = np.broadcast_to(np.asarray(obj, dtype=np.int32), (m,)).copy()
        f = np.broadcast_to(np.asarray(flags, dtype=FLAG_DTYPE), (m,)).copy()
        return PolylineSet(pts, offsets, o, f)

    @staticmethod
    def from_csr(points: np.ndarray, offsets: np.ndarray, obj: int | np.ndarray = 0,
                 flags: int | np.ndarray = 0) -> "PolylineSet":
        offsets = np.asarray(offsets, dtype=np.int64)
        m = len(offsets) - 1
        o = np.broadcast_to(np.asarray(obj, dtype=np.int32), (m,)).copy()
        f = np.broadcast_to(np.asarray(flags, dtype=FLAG_DTYPE), (m,)).copy()
        return PolylineSet(np.asarray(points, dtype=np.float64).reshape(-1, 3), offsets, o, f)

    # sizes -------------------------------------------------------------------
    @property
    def n_records(self) -> int:
        return len(self.offsets) - 1

    @property
    def n_points(self) -> int:
        return len(self.points)

    def counts(self) -> np.ndarray:
        return np.diff(self.offsets)

    def record(self, i: int) -> np.ndarray:
        return self.points[self.offsets[i]:self.offsets[i + 1]]

    def is_line(self) -> np.ndarray:
        """Per record: a polyline (not a point, not a fill)."""
        return (self.flags & (FLAG_POINT | FLAG_FILL)) == 0

    # segments ----------------------------------------------------------------
    def segment_starts(self, mask: np.ndarray | None = None) -> np.ndarray:
        """Index of the first point of every segment of the line records (or of ``mask``)."""
        counts = self.counts()
        ok = self.is_line() if mask is None else mask
        nseg = np.where(ok, np.maximum(counts - 1, 0), 0)
        rec = np.repeat(np.arange(self.n_records), nseg)
        first = np.cumsum(nseg) - nseg
        local = np.arange(len(rec)) - np.repeat(first, nseg)
        return self.offsets[:-1][rec] + local

    def segment_records(self, mask: np.ndarray | None = None) -> np.ndarray:
        counts = self.counts()
        ok = self.is_line() if mask is None else mask
        nseg = np.where(ok, np.maximum(counts - 1, 0), 0)
        return np.repeat(np.arange(self.n_records), nseg)

    def n_segments(self) -> int:
        counts = self.counts()
        return int(np.sum(np.where(self.is_line(), np.maximum(counts - 1, 0), 0)))

    # selection and joining ------------------------------------------------------
    def take(self, idx: np.ndarray) -> "PolylineSet":
        """The records ``idx`` in that order (a new set)."""
        idx = np.asarray(idx, dtype=np.int64)
        counts = self.counts()[idx]
        new_off = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        starts = self.offsets[:-1][idx]
        pidx = np.repeat(starts - new_off[:-1], counts) + np.arange(new_off[-1])
        ends = self.ends[idx] if self.ends is not None else None
        phase = self.phase[idx] if self.phase is not None else None
        uv = self.uv[pidx] if self.uv is not None else None
        return PolylineSet(self.points[pidx], new_off, self.obj[idx], self.flags[idx], ends, phase, uv)

    def select(self, mask: np.ndarray) -> "PolylineSet":
        return self.take(np.flatnonzero(mask))

    def with_flags(self, flags: np.ndarray) -> "PolylineSet":
        return replace(self, flags=np.asarray(flags, FLAG_DTYPE))

    def with_points(self, points: np.ndarray) -> "PolylineSet":
        return replace(self, points=np.asarray(points, np.float64))

    def with_obj(self, obj: np.ndarray) -> "PolylineSet":
        return replace(self, obj=np.asarray(obj, np.int32))

    def with_ends(self, ends: np.ndarray | None) -> "PolylineSet":
        """The same records with new end offsets (None or all zeros: no offsets)."""
        if ends is not None:
            ends = np.asarray(ends, dtype=np.float64).reshape(self.n_records, 2)
            if not np.any(ends):
                ends = None
        return replace(self, ends=ends)

    def with_phase(self, phase: np.ndarray | None) -> "PolylineSet":
        """The same records with new phases (None or all zeros: none)."""
        if phase is not None:
            phase = np.asarray(phase, dtype=np.float64).reshape(self.n_records)
            if not np.any(phase):
                phase = None
        return replace(self, phase=phase)

    def with_uv(self, uv: np.ndarray | None) -> "PolylineSet":
        """The same points with surface parameters (None: none)."""
        if uv is not None:
            uv = np.asarray(uv, dtype=np.float64).reshape(self.n_points, 2)
        return replace(self, uv=uv)

    def uvs(self) -> np.ndarray:
        """(N, 2) surface parameters (NaN where none)."""
        return self.uv if self.uv is not None else np.full((self.n_points, 2), np.nan)


def concat(sets: list[PolylineSet]) -> PolylineSet:
    """Records of all sets, in order."""
    sets = [s for s in sets if s.n_records > 0]
    if not sets:
        return PolylineSet.empty()
    if len(sets) == 1:
        return sets[0]
    pts = np.concatenate([s.points for s in sets])
    base = np.cumsum([0] + [s.n_points for s in sets[:-1]])
    offs = np.concatenate([sets[0].offsets[:1]] + [s.offsets[1:] + b for s, b in zip(sets, base)])
    ends = None
    if any(s.ends is not None for s in sets):
        ends = np.concatenate([s.end_offsets() for s in sets])
    phase = None
    if any(s.phase is not None for s in sets):
        phase = np.concatenate([s.phases() for s in sets])
    uv = None
    if any(s.uv is not None for s in sets):
        uv = np.concatenate([s.uvs() for s in sets])
    return PolylineSet(pts, offs.astype(np.int64), np.concatenate([s.obj for s in sets]),
                       np.concatenate([s.flags for s in sets]), ends, phase, uv)


def arc_lengths_2d(ps: PolylineSet) -> np.ndarray:
    """Per point: the projected (xy) arc length from its record's first point."""
    if ps.n_points == 0:
        return np.zeros(0)
    d = np.zeros(ps.n_points)
    seg = np.hypot(np.diff(ps.points[:, 0]), np.diff(ps.points[:, 1]))
    d[1:] = seg
    # zero the step into each record's first point, then cumulative sums per record
    d[ps.offsets[:-1][ps.counts() > 0]] = 0.0
    c = np.cumsum(d)
    counts = ps.counts()
    base = np.repeat(c[np.minimum(ps.offsets[:-1], ps.n_points - 1)], counts)
    return c - base
