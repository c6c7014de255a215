"""Chained Booleans keep whole faces: an operand that is itself a Boolean result
must not bring its triangulation diagonals into the next result."""
from __future__ import annotations

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from irilike.geom import booleans as boo
from irilike.geom import polyops
from irilike.geom import primitives as prim


def _boxes():
    b = prim.box((-1, -0.7, 0), 2, 1.4, 1)
    c = prim.box((0.35, -0.8, 0.55), 0.8, 1.6, 0.6)
    d = prim.box((-0.9, -0.8, -0.1), 0.3, 0.5, 0.6)
    return b, c, d


def _visible_coplanar_edges(obj) -> int:
    """Drawn (non-internal) edges whose two triangles lie in one plane: diagonals."""
    tris = obj.index.reshape(-1, 3)
    a = tris.reshape(-1)
    b = np.roll(tris, -1, axis=1).reshape(-1)
    owner = np.repeat(np.arange(len(tris)), 3)
    nv = len(obj.verts)
    key, twin = a * nv + b, b * nv + a
    order = np.argsort(key)
    pos = np.minimum(np.searchsorted(key[order], twin), len(key) - 1)
    other = owner[order][pos]
    n = obj.planes[:, :3] / np.linalg.norm(obj.planes[:, :3], axis=1, keepdims=True)
    same_plane = (np.einsum("ij,ij->i", n[owner], n[other]) > 1 - 1e-9) & \
        (np.abs(obj.planes[owner, 3] - obj.planes[other, 3]) < 1e-9)
    return int(np.sum(~obj.internal & same_plane))


def test_chained_difference_has_no_diagonals():
    b, c, d = _boxes()
    for r in (boo.boolean(boo.boolean(b, c, boo.DIFFERENCE), d, boo.DIFFERENCE),
              boo.boolean(b, boo.boolean(c, d, boo.UNION), boo.DIFFERENCE)):
        # b minus a step (c) minus a corner pocket (d): 8 + 4 flat faces
        assert len(np.unique(polyops.internal_face_groups(r))) == 12
        assert _visible_coplanar_edges(r) == 0
        assert abs(polyops.volume(r) - (2.8 - 0.65 * 1.4 * 0.45 - 0.3 * 0.4 * 0.5)) < 1e-9


def test_face_groups_of_a_triangulated_box():
    tri = polyops.triangulate(prim.box((0, 0, 0), 1, 2, 3))
    groups = polyops.internal_face_groups(tri)
    assert len(tri.index) // 3 == 12
    assert len(np.unique(groups)) == 6
    # each group is named by its smallest polygon and holds the two triangles of a face
    assert np.all(np.bincount(groups)[np.unique(groups)] == 2)
    assert np.all(groups <= np.arange(len(groups)))


def test_face_groups_without_internal_marks_are_singletons():
    box = prim.box((0, 0, 0), 1, 1, 1)
    assert np.array_equal(polyops.internal_face_groups(box), np.arange(6))



@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(-0.8, 0.6), st.floats(-0.8, 0.6), st.floats(-0.8, 0.6),
                          st.floats(0.2, 0.9)), min_size=2, max_size=3))
# two cutters 1e-12 apart leave slivers whose normals point anywhere (manifold3d 4.0)
@example([(0, 0, 1e-12, 0.5), (0, 0, 0, 0.5)])
def test_face_groups_of_chained_results_are_flat(cuts):
    r = prim.box((-1, -1, -1), 2, 2, 2)
    for x, y, z, s in cuts:
        r = boo.boolean(r, prim.box((x, y, z), s, s, s), boo.DIFFERENCE)
    g = polyops.internal_face_groups(r)
    n = polyops.newell_vectors(r)
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    # every triangle faces the same way as the first triangle of its group
    assert np.all(np.einsum("ij,ij->i", n, n[g]) > 1 - 1e-9)
    assert _visible_coplanar_edges(r) == 0
