"""silhouette: contour curves of surfaces and polygonal objects for a view direction."""
from __future__ import annotations

import numpy as np
import pytest
from tests.compat.compat_helpers import run_vars

from irilike.lang.errors import IritError
from irilike.model.geom import POLYLINES


def test_sphere_surface_seen_from_above_is_the_equator():
    _, v = run_vars("s = spheresrf(2); c = silhouette(s, vector(0, 0, 1), 0.001);", "c")
    c = v["c"]
    assert c.kind == POLYLINES and c.n_records >= 1
    pts = c.verts[c.index]
    assert np.allclose(pts[:, 2], 0, atol=1e-6)
    assert np.allclose(np.linalg.norm(pts, axis=1), 2, atol=1e-6)
    # the loop goes all the way round
    ang = np.sort(np.arctan2(pts[:, 1], pts[:, 0]))
    assert np.max(np.diff(ang)) < 0.5


def test_polygonal_sphere_seen_from_above_is_near_the_equator():
    _, v = run_vars("resolution = 20; c = silhouette(sphere(point(0, 0, 0), 1), vector(0, 0, 1));", "c")
    c = v["c"]
    assert c.kind == POLYLINES and c.n_records >= 1
    pts = c.verts[c.index]
    # edges between up- and down-facing facets: the ring of vertices nearest z = 0
    assert np.abs(pts[:, 2]).max() < 0.16
    assert np.allclose(np.linalg.norm(pts, axis=1), 1, atol=1e-9)
    assert len(pts) >= 20


def test_list_and_errors():
    _, v = run_vars("l = silhouette(list(spheresrf(1), torussrf(2, 0.5)), vector(0, 0, 1));", "l")
    assert len(v["l"].items) == 2
    torus_pts = v["l"].items[1].verts
    r = np.hypot(torus_pts[:, 0], torus_pts[:, 1])
    # from above the torus outline is its outer and inner equators
    assert np.allclose(np.minimum(np.abs(r - 2.5), np.abs(r - 1.5)), 0, atol=1e-3)
    with pytest.raises(IritError, match="non-zero vector") as e:
        run_vars("c = silhouette(spheresrf(1), vector(0, 0, 0));")
    assert e.value.arg == 1
    with pytest.raises(IritError, match="surface or polygons") as e:
        run_vars("c = silhouette(circle(point(0, 0, 0), 1), vector(0, 0, 1));")
    assert e.value.arg == 0
