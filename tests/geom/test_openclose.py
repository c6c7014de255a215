"""Closing open polygon sets for Booleans (irilike.geom.openclose)."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.geom import booleans as boo
from irilike.geom import openclose, polyops
from irilike.geom import primitives as prim


def _loops_of(obj):
    w = polyops.weld(obj)
    a, b = openclose.boundary_edges(w)
    return w, a, b, openclose.boundary_loops(a, b)


def test_tube_has_two_loops_and_closes_to_the_capped_volume():
    tube = prim.cylin((0, 0, -1), (0, 0, 2), 0.5, 0, 16)
    w, a, b, loops = _loops_of(tube)
    assert len(a) == 32 and sorted(len(x) for x in loops) == [16, 16]
    _, closed = openclose.closures(tube, 10.0)
    capped = prim.cylin((0, 0, -1), (0, 0, 2), 0.5, 3, 16)
    assert polyops.volume(closed[0]) == pytest.approx(polyops.volume(capped), rel=1e-12)
    # the tube's own polygons come first, in order
    assert closed[0].n_records == w.n_records + 2
    assert np.array_equal(closed[0].verts[closed[0].index[:len(w.index)]], w.verts[w.index])


def test_pinched_loops_are_split():
    # two squares touching at one corner: the boundary passes that vertex twice
    a = prim.poly([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], False)
    b = prim.poly([(1, 1, 0), (2, 1, 0), (2, 2, 0), (1, 2, 0)], False)
    _, _, _, loops = _loops_of(polyops.merge([a, b]))
    assert sorted(len(x) for x in loops) == [4, 4]


def test_unbalanced_boundary_is_not_loops():
    assert openclose.boundary_loops(np.array([0, 1]), np.array([1, 2])) is None


def test_lone_polygon_becomes_the_prism_behind_it():
    p = prim.poly([(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], False)
    _, closed = openclose.closures(p, 5.0)
    vols = [polyops.volume(c) for c in closed]
    # the prism: 2 x 2 x depth, on the side the polygon bounds (IRIT's inside: +z)
    assert vols[0] == pytest.approx(20.0, rel=1e-12)
    lo, hi = polyops.bbox(closed[0])
    assert lo[2] == pytest.approx(0.0) and hi[2] == pytest.approx(5.0)


def test_arch_closes_by_sweeping_its_feet_away():
    # an arch (half a tube) standing on y = -0.01, a box on y >= 0: IRIT's puz4pcs
    half = prim.cylin((0, -0.01, -0.1), (0, 0, 0.7), 0.3, 0, 32)
    keep = polyops.polygon_centroids(half)[:, 1] > -0.01
    arch = polyops.select_records(half, keep)
    box = prim.box((-0.5, 0, 0), 1, 1, 0.5)
    inner = boo.boolean(box, arch, boo.INTERSECTION)
    outer = boo.boolean(box, arch, boo.DIFFERENCE)
    # the two pieces of the box, on either side of the arch, make up the box
    v_in, v_out = abs(polyops.volume(inner)), abs(polyops.volume(outer))
    assert v_in + v_out == pytest.approx(0.5, rel=1e-9)
    # the piece under the arch: half the 32-gon less the strip below y = 0, by 0.5
    half_gon = 16 * 0.5 * 0.3 ** 2 * np.sin(2 * np.pi / 32)
    assert min(v_in, v_out) == pytest.approx((half_gon - 0.6 * 0.01) * 0.5, rel=1e-3)


@settings(max_examples=3, deadline=None)
@given(st.floats(-0.8, 0.8), st.booleans())
def test_a_half_space_polygon_splits_a_box(z, flip):
    # IRIT: the polygon's inside is the side its (IRIT-order) normal points to
    pts = [(-3, -3, z), (3, -3, z), (3, 3, z), (-3, 3, z)]
    p = prim.poly(pts[::-1] if flip else pts, False)
    box = prim.box((-1, -1, -1), 2, 2, 2)
    kept = boo.boolean(box, p, boo.INTERSECTION)
    rest = boo.boolean(box, p, boo.DIFFERENCE)
    above = 4 * (1 - z)
    want = (8 - above, above) if flip else (above, 8 - above)
    assert (polyops.volume(kept), polyops.volume(rest)) == pytest.approx(want, rel=1e-9)
    # the union is open: the box's other half and the polygon around it
    assert polyops.area(boo.boolean(box, p, boo.UNION)) == pytest.approx(
        36 - 4 + 4 + 8 * (1 - z if flip else 1 + z), rel=1e-9)
