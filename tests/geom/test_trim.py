"""Trimmed regions in parameter space: the inside test, clipping polylines to the
region, and the region's facets (their area against the analytic one)."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import trim
from irilike.model.geom import Curve, Surface, TrimSurface


def _square_loop(u0: float, v0: float, u1: float, v1: float) -> Curve:
    pts = np.array([[u0, v0], [u1, v0], [u1, v1], [u0, v1], [u0, v0]], float)
    return Curve(2, "E2", pts, np.array([0, 0, 1, 2, 3, 4, 4], float))


def _circle_loop(cu: float, cv: float, r: float) -> Curve:
    # a rational quadratic circle, nine points
    w = np.sqrt(0.5)
    sq = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]], float)
    wt = np.array([1, w, 1, w, 1, w, 1, w, 1])
    p = np.column_stack([wt, wt * (cu + r * sq[:, 0]), wt * (cv + r * sq[:, 1])])
    return Curve(3, "P2", p, np.array([0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4], float))


def _plane() -> Surface:
    # the unit square in x, y: (u, v) -> (u, v, 0)
    pts = np.array([[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 0]]], float)
    return Surface((2, 2), "E3", pts)


HOLED = TrimSurface(_plane(), [[_square_loop(0, 0, 1, 1)], [_circle_loop(0.5, 0.5, 0.3)]])


@settings(max_examples=60, deadline=None)
@given(st.floats(0.05, 0.45), st.floats(-0.2, 1.2), st.floats(-0.2, 1.2))
def test_inside_a_square_with_a_round_hole(r, u, v):
    t = TrimSurface(_plane(), [[_square_loop(0, 0, 1, 1)], [_circle_loop(0.5, 0.5, r)]])
    rings = trim.loop_polygons(t)
    d = np.hypot(u - 0.5, v - 0.5)
    got = bool(trim.inside(np.array([[u, v]]), rings)[0])
    if abs(d - r) > 2e-3 and 1e-6 < u < 1 - 1e-6 and 1e-6 < v < 1 - 1e-6:
        assert got == (d > r)
    if u < -1e-6 or u > 1 + 1e-6 or v < -1e-6 or v > 1 + 1e-6:
        assert not got


def test_points_on_the_domain_edge_are_inside():
    rings = trim.loop_polygons(HOLED)
    edge = np.array([[0, 0.2], [1, 0.7], [0.3, 0], [0.9, 1], [0, 0], [1, 1]], float)
    assert trim.inside(edge, rings).all()


@settings(max_examples=40, deadline=None)
@given(st.floats(0.02, 0.98), st.integers(5, 200))
def test_a_line_across_the_hole_is_cut_on_the_circle(v, n):
    u = np.linspace(0, 1, n)
    pts = np.column_stack([u, np.full(n, v)])
    x, off, src, made = trim.clip_polylines(pts, np.array([0, n]), slice(0, 2),
                                            trim.loop_polygons(HOLED))
    assert np.all(src == 0)
    half = np.sqrt(max(0.0, 0.3 ** 2 - (v - 0.5) ** 2))
    # every cut point lies on the (sampled) circle, and no point inside it
    r = np.hypot(x[:, 0] - 0.5, x[:, 1] - 0.5)
    assert np.all(r >= 0.3 - 2e-3)
    assert np.allclose(r[made], 0.3, atol=2e-3)
    # the pieces cover the line minus the chord
    length = np.diff(x[:, 0])
    keep = np.ones(len(x) - 1, bool)
    keep[off[1:-1] - 1] = False
    if n >= 20 or half == 0:
        assert abs(length[keep].sum() - (1 - 2 * half)) < 0.02


def test_records_kept_whole_are_not_cut():
    pts = np.array([[0.5, 0.5], [0.6, 0.5], [0.05, 0.5], [0.1, 0.5]])  # in the hole, in the region
    x, off, src, _ = trim.clip_polylines(pts, np.array([0, 2, 4]), slice(0, 2), trim.loop_polygons(HOLED),
                                         np.array([True, False]))
    assert src.tolist() == [0, 1] and np.allclose(x[:2], pts[:2])


def test_facets_cover_the_region_area():
    tris, mids, closed, fp = trim.trimmed_facets(HOLED, 16)
    area = 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1).sum()
    assert not closed and len(fp.boxes) == len(tris)
    assert abs(area - (1 - np.pi * 0.09)) < 0.01
    # every facet centre is in the region
    c = tris.mean(axis=1)[:, :2]
    assert np.all(np.hypot(c[:, 0] - 0.5, c[:, 1] - 0.5) > 0.3 - 0.03)


def test_a_small_island_inside_one_cell_is_found():
    t = TrimSurface(_plane(), [[_circle_loop(0.51, 0.49, 0.02)]])  # only a little disc stays
    tris = trim.trimmed_facets(t, 4)[0]
    area = 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1).sum()
    assert abs(area - np.pi * 0.02 ** 2) < 0.5 * np.pi * 0.02 ** 2


def test_boundary_skips_the_domain_edge_and_is_fine():
    uv, off = trim.boundary_uv(HOLED, 32)
    assert len(off) == 2  # the outer loop runs along the domain edge: only the hole
    assert np.allclose(np.hypot(uv[:, 0] - 0.5, uv[:, 1] - 0.5), 0.3, atol=2e-3)
    assert np.hypot(*np.diff(uv, axis=0).T).max() <= 1 / 64 + 1e-12
