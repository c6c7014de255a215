"""Hidden lines of a cube: 9 visible and 3 hidden edges, and exact cut points."""
from __future__ import annotations

import numpy as np

from hidden_helpers import IRIT_VIEW, convex_hull_2d, cube_mesh, quads_to_tris
from irilike.illustrate.hidden import classify_visibility
from irilike.illustrate.occluders import mesh_edge_owner
from irilike.model.transform import rot_axis


def _cube_lines(m: np.ndarray):
    v, quads, edges = cube_mesh()
    w = v @ m[:3, :3]
    pts = w[edges.reshape(-1)]
    off = np.arange(0, 2 * len(edges) + 1, 2)
    tris = w[quads_to_tris(quads)]
    return w, pts, off, tris, edges


def test_cube_irit_view_nine_visible_three_hidden():
    w, pts, off, tris, edges = _cube_lines(IRIT_VIEW)
    vis = classify_visibility(pts, off, tris, edge_owner=mesh_edge_owner(pts, off, tris))
    assert vis.n_pieces == 12                      # no edge is cut: each whole
    assert np.array_equal(vis.record, np.arange(12))
    assert int(vis.hidden.sum()) == 3
    # the hidden ones are the three edges at the far corner (0, 0, 0)
    hidden_edges = edges[vis.record[vis.hidden]]
    assert np.all(np.any(hidden_edges == 0, axis=1))


def test_cube_general_direction():
    m = rot_axis(2, 27.0) @ rot_axis(0, -61.0)     # a view with no edge-on faces
    w, pts, off, tris, edges = _cube_lines(m)
    vis = classify_visibility(pts, off, tris, edge_owner=mesh_edge_owner(pts, off, tris))
    assert vis.n_pieces == 12
    assert int((~vis.hidden).sum()) == 9
    far = int(np.argmin(w[:, 2]))                  # the vertex farthest from the viewer
    assert np.all(np.any(edges[vis.record[vis.hidden]] == far, axis=1))


def test_without_edge_owner_the_depth_tolerance_keeps_edges_visible():
    w, pts, off, tris, edges = _cube_lines(IRIT_VIEW)
    vis = classify_visibility(pts, off, tris)
    assert int(vis.hidden.sum()) == 3 and vis.n_pieces == 12


def _hull_crossings(hull_xy: np.ndarray, y: float) -> tuple[float, float]:
    """Analytic x range of a convex polygon on the line at height y."""
    xs = []
    n = len(hull_xy)
    for i in range(n):
        (x0, y0), (x1, y1) = hull_xy[i], hull_xy[(i + 1) % n]
        if (y0 - y) * (y1 - y) < 0:
            xs.append(x0 + (y - y0) * (x1 - x0) / (y1 - y0))
    assert len(xs) == 2
    return min(xs), max(xs)


def test_square_behind_cube_cut_at_the_silhouette():
    w, cpts, coff, ctris, _ = _cube_lines(IRIT_VIEW)
    zback = w[:, 2].min() - 1.0
    y_edge = 0.1
    sq = np.array([[-3.0, y_edge, zback], [3.0, y_edge, zback], [3.0, 6.0, zback], [-3.0, 6.0, zback]])
    sq_lines = sq[[0, 1, 1, 2, 2, 3, 3, 0]]
    sq_tris = sq[[[0, 1, 2], [0, 2, 3]]]
    pts = np.concatenate([cpts, sq_lines])
    off = np.concatenate([coff, coff[-1] + np.arange(2, 9, 2)])
    tris = np.concatenate([ctris, sq_tris])
    vis = classify_visibility(pts, off, tris, edge_owner=mesh_edge_owner(pts, off, tris))
    # cube: still 9 / 3, uncut
    cube = vis.record < 12
    assert int(cube.sum()) == 12 and int(vis.hidden[cube].sum()) == 3
    # the square's bottom edge: visible, hidden behind the cube, visible
    bottom = np.flatnonzero(vis.record == 12)
    assert list(vis.hidden[bottom]) == [False, True, False]
    hull = convex_hull_2d(w[:, :2])
    xa, xb = _hull_crossings(hull, y_edge)
    hp = vis.points[vis.offsets[bottom[1]]:vis.offsets[bottom[1] + 1]]
    assert abs(hp[0, 0] - xa) < 1e-9 and abs(hp[-1, 0] - xb) < 1e-9
    assert np.all(hp[:, 1] == y_edge) and np.all(hp[:, 2] == zback)
    # the neighbours meet it exactly
    first = vis.points[vis.offsets[bottom[0]]:vis.offsets[bottom[0] + 1]]
    last = vis.points[vis.offsets[bottom[2]]:vis.offsets[bottom[2] + 1]]
    assert np.array_equal(first[-1], hp[0]) and np.array_equal(last[0], hp[-1])
    assert first[0, 0] == -3.0 and last[-1, 0] == 3.0
    # the other three square edges stay whole and visible
    others = np.isin(vis.record, [13, 14, 15])
    assert int(others.sum()) == 3 and not vis.hidden[others].any()


def test_trimmed_edges_lose_their_owners_but_stay_right():
    # haloing shortens lines, so they no longer match triangle corners: the depth rule
    # alone must keep the nine visible ones visible and the three far ones hidden
    w, pts, off, tris, edges = _cube_lines(rot_axis(2, 27.0) @ rot_axis(0, -61.0))
    a, b = pts[0::2], pts[1::2]
    trimmed = np.stack([a + 0.1 * (b - a), b - 0.1 * (b - a)], axis=1).reshape(-1, 3)
    assert (mesh_edge_owner(trimmed, off, tris) == -1).all()
    vis = classify_visibility(trimmed, off, tris)
    assert vis.n_pieces == 12 and int(vis.hidden.sum()) == 3
