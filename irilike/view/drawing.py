"""What the live view draws and sends: snapshots of the session's display, the views
pages ask for, and the binary messages that carry pictures and wireframes.

Nothing here touches the interpreter: a snapshot is taken on the shell's thread (inside
a display listener) from ``Session.display_items()``, whose values are never changed in
place, so the server's worker draws from it while the shell goes on.
"""
from __future__ import annotations

import json
import math
import struct
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..illustrate.view import ISOMETRIC, find_view_matrices
from ..model.values import IritList, Matrix

#: segments of the scene drawn as the full illustration; a larger display list is drawn
#: from this budget (every k-th line, whole) and the page says so
DRAW_BUDGET = 200_000
#: segments of the drag wireframe sent to a page (beyond: every k-th line)
WIRE_BUDGET = 1_000_000
#: the largest entry a view matrix from a page may have (view units are about 1)
MAX_MATRIX_ENTRY = 1e6


class BadMessage(ValueError):
    """A page's message that is not what the protocol allows (refused, logged)."""


def matrix_from(value: Any) -> np.ndarray:
    """A page's view matrix (16 numbers, row-major, row vectors as view_mat) as a 4x4 array:
    finite, moderate, affine (last column 0 0 0 1) and not singular; else BadMessage."""
    if not isinstance(value, list) or len(value) != 16:
        raise BadMessage("a view matrix is a list of 16 numbers")
    if not all(type(v) in (int, float) for v in value):
        raise BadMessage("a view matrix holds numbers only")
    m = np.array(value, dtype=np.float64).reshape(4, 4)
    if not np.all(np.isfinite(m)) or np.abs(m).max() > MAX_MATRIX_ENTRY:
        raise BadMessage("a view matrix must be finite and moderate")
    if not np.allclose(m[:, 3], [0.0, 0.0, 0.0, 1.0], atol=1e-9):
        raise BadMessage("a view matrix must be affine (last column 0 0 0 1)")
    if abs(np.linalg.det(m[:3, :3])) < 1e-12:
        raise BadMessage("a view matrix must not be singular")
    return m


def strip_view(items: list[Any]) -> list[Any]:
    """The items without the matrices named view_mat (also inside lists): the page's own view
    replaces them.  New list wrappers only; the values themselves are shared, unchanged."""
    out: list[Any] = []
    for v in items:
        if isinstance(v, Matrix) and (v.name or "").lower() == "view_mat":
            continue
        if isinstance(v, IritList) and _has_view(v):
            inner = IritList(strip_view(v.items))
            inner.attrs, inner.name = dict(v.attrs), v.name
            v = inner
        out.append(v)
    return out


def _has_view(lst: IritList) -> bool:
    stack: list[Any] = [lst]
    while stack:
        v = stack.pop()
        if isinstance(v, IritList):
            stack.extend(v.items)
        elif isinstance(v, Matrix) and (v.name or "").lower() == "view_mat":
            return True
    return False


@dataclass(frozen=True)
class Snapshot:
    """The session's display at one moment, as the pages draw it."""

    version: int                 # Session.display_version
    items: tuple[Any, ...]       # the display list, view_mat matrices taken out
    iflags: str                  # the display flags
    pflags: str
    toggles: dict[str, str]      # the flags as the page's toggles
    view: np.ndarray             # the session's view: a view_mat in the list, else the variable
    prsp: np.ndarray | None      # a prsp_mat in the list (applied after the view)

    @staticmethod
    def take(session: Any) -> "Snapshot":
        """A snapshot of ``session`` (on the thread running its text, or between statements)."""
        items = session.display_items()
        view, prsp = find_view_matrices(IritList(items))
        if view is None:
            vm = session.get("view_mat")
            view = vm.m if isinstance(vm, Matrix) else ISOMETRIC
        iflags, pflags = session.display_flags()
        return Snapshot(session.display_version, tuple(strip_view(items)), iflags, pflags,
                        session.display_toggles(), np.array(view, dtype=np.float64),
                        None if prsp is None else np.array(prsp, dtype=np.float64))

    def state_header(self) -> dict[str, Any]:
        """What a page learns of the snapshot (the "state" message)."""
        return {"ver": self.version, "flags": [self.iflags, self.pflags], "toggles": self.toggles,
                "sview": matrix_list(self.view), "prsp": None if self.prsp is None else matrix_list(self.prsp),
                "items": len(self.items)}


def matrix_list(m: np.ndarray) -> list[float]:
    """A 4x4 array as the 16 numbers of the protocol."""
    return [float(x) for x in np.asarray(m, dtype=np.float64).reshape(-1)]


def view_key(m: np.ndarray) -> bytes:
    """A cache key of a view: its numbers rounded far below anything visible."""
    return np.round(np.asarray(m, dtype=np.float64), 9).tobytes()


def envelope(header: dict[str, Any], payload: bytes = b"") -> bytes:
    """One server message: a 4-byte little-endian header length, the header as JSON, the
    payload (an SVG's bytes, or a wireframe's arrays)."""
    head = json.dumps(header, separators=(",", ":"), allow_nan=False).encode("utf-8")
    return struct.pack("<I", len(head)) + head + payload


@dataclass(frozen=True)
class Wire:
    """A snapshot's lines in world space, packed for a page: float32 xyz per point, then
    uint32 record offsets (the header says how many of each)."""

    version: int
    payload: bytes
    points: int
    records: int
    segments: int        # segments in the scene
    sent: int            # segments in the payload (fewer past WIRE_BUDGET)

    def header(self) -> dict[str, Any]:
        return {"t": "wire", "ver": self.version, "points": self.points, "records": self.records,
                "segments": self.segments, "sent": self.sent}


def pack_wire(version: int, points: np.ndarray, offsets: np.ndarray, budget: int = WIRE_BUDGET) -> Wire:
    """The wireframe message of a snapshot's lines (``Session.wireframe``), every k-th line
    past ``budget`` segments."""
    offsets = np.asarray(offsets, dtype=np.int64)
    counts = np.diff(offsets)
    segments = int(np.maximum(counts - 1, 0).sum())
    if segments > budget:
        k = math.ceil(segments / budget)
        keep = np.arange(0, len(counts), k)
        starts = offsets[:-1][keep]
        kc = counts[keep]
        idx = np.repeat(starts - np.concatenate([[0], np.cumsum(kc)[:-1]]), kc) + np.arange(int(kc.sum()))
        points = np.asarray(points)[idx]
        offsets = np.concatenate([[0], np.cumsum(kc)])
        counts = kc
    pts = np.ascontiguousarray(np.asarray(points, dtype=np.float32).reshape(-1, 3))
    off = np.ascontiguousarray(offsets, dtype=np.uint32)
    sent = int(np.maximum(counts - 1, 0).sum())
    return Wire(version, pts.tobytes() + off.tobytes(), len(pts), len(off) - 1, segments, sent)


def budget_note(info: dict[str, int]) -> str:
    """What the page says of a drawing made from the budget ("" for a whole one)."""
    seg, drawn = info.get("segments", 0), info.get("drawn", 0)
    if drawn >= seg:
        return ""
    return (f"large display list: {seg:,} segments; the illustration shows {drawn:,} of them "
            f"(every {math.ceil(seg / max(drawn, 1))}th line, the budget is {DRAW_BUDGET:,}); "
            "export draws them all")
