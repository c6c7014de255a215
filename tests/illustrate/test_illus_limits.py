"""Coordinates the writers cannot draw give a clear IritError (never NaN / inf in a file),
and the closed-mesh test of tessellation (sort-based edge count)."""
from __future__ import annotations

import time

import numpy as np
import pytest

from irilike.geom.tessellate import _is_closed_mesh
from irilike.illustrate.options import parse_illustrt, parse_irit2ps
from irilike.illustrate.pipeline import render
from irilike.lang.errors import IritError
from irilike.model.geom import PolyObj
from irilike.model.values import IritList, Point
from support import run


def _line(pts) -> PolyObj:
    pts = np.asarray(pts, dtype=np.float64)
    return PolyObj("polylines", pts, [0, len(pts)], np.arange(len(pts)))


@pytest.mark.parametrize("value", [
    Point(1e308, 0.0, 0.0),
    _line([[0.0, 0.0, 0.0], [1e300, 0.0, 0.0]]),
    _line([[0.0, 0.0, 0.0], [0.0, 0.0, 1e200]]),
    _line([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]]),
    _line([[0.0, 0.0, 0.0], [np.inf, 1.0, 0.0]]),
])
@pytest.mark.parametrize("suffix", [".ps", ".svg"])
@pytest.mark.parametrize("iflags", ["", "-s -l 0.1 -t 0.05"])
def test_huge_or_nan_coordinates_raise_and_write_nothing(tmp_path, value, suffix, iflags):
    io, _ = parse_illustrt(iflags.split())
    po, _ = parse_irit2ps([])
    out = tmp_path / ("o" + suffix)
    scene = IritList([value, _line([[0.0, -1.0, 1.0], [0.0, 1.0, 1.0]])])
    with pytest.raises(IritError, match="coordinates too large to draw"):
        render(scene, str(out), io, po)
    assert not out.exists()


def test_large_but_drawable_coordinates_still_draw(tmp_path):
    io, _ = parse_illustrt([])
    io.unit_matrix = True
    po, _ = parse_irit2ps([])
    out = tmp_path / "o.ps"
    render(IritList([_line([[-50.0, 0.0, 0.0], [50.0, 3.0, 0.0]])]), str(out), io, po)
    text = out.read_text()
    assert "50.0000" in text and "nan" not in text.lower() and "inf" not in text.lower()


def test_illustrate_builtin_reports_the_error(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(IritError, match="coordinates too large to draw"):
        run("illustrate(point(1e308, 0, 0));")
    assert not (tmp_path / "illustrate.ps").exists()


def _sphere_faces(n: int) -> np.ndarray:
    """Triangles of a closed UV sphere-like grid (poles as single vertices)."""
    rows, cols = n, 2 * n
    idx = 1 + np.arange((rows - 1) * cols).reshape(rows - 1, cols)
    top, bot = 0, 1 + (rows - 1) * cols
    nxt = np.roll(idx, -1, axis=1)
    faces = [np.stack([np.full(cols, top), idx[0], nxt[0]], axis=1),
             np.stack([np.full(cols, bot), nxt[-1], idx[-1]], axis=1)]
    a, b, c, d = idx[:-1], nxt[:-1], nxt[1:], idx[1:]
    faces.append(np.stack([a, d, b], axis=-1).reshape(-1, 3))
    faces.append(np.stack([b, d, c], axis=-1).reshape(-1, 3))
    return np.concatenate(faces)


def test_closed_mesh_by_edge_count():
    f = _sphere_faces(8)
    assert _is_closed_mesh(f)
    assert not _is_closed_mesh(f[:-1])                      # a hole
    assert not _is_closed_mesh(np.concatenate([f, f[:1]]))   # an edge used 3+ times
    assert not _is_closed_mesh(np.zeros((0, 3), np.int64))
    assert not _is_closed_mesh(np.array([[0, 1, 2]]))


def test_closed_mesh_is_fast_on_100k_triangles():
    f = _sphere_faces(230)                                  # about 105 000 triangles
    assert len(f) > 100_000
    t = time.perf_counter()
    assert _is_closed_mesh(f)
    assert time.perf_counter() - t < 0.25                   # np.unique(axis=0) took 0.5 s
