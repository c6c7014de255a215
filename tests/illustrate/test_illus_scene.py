"""Algorithm 1: scene objects to polylines (shared edges once, isocurves, points, no-process)."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom.primitives import box, sphere
from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.polylines import FLAG_FILL, FLAG_NOPROCESS, FLAG_POINT
from irilike.illustrate.scene import build_scene, polygon_boundaries
from irilike.illustrate.view import ISOMETRIC
from irilike.model.geom import Curve, PolyObj, Surface
from irilike.model.values import IritList, Matrix

I4 = np.eye(4)


def _segments(ps):
    s = ps.segment_starts()
    return ps.points[s], ps.points[s + 1]


def _edge_set(a, b):
    def key(p):
        return tuple(np.round(p, 6))
    return {tuple(sorted((key(p), key(q)))) for p, q in zip(a, b)}


def test_cube_gives_twelve_edges_once_and_24_when_open():
    cube = box([0, 0, 0], 1, 1, 1)
    sc = build_scene(cube, IllustrtOptions(), I4)
    a, b = _segments(sc.main)
    assert len(a) == 12
    assert len(_edge_set(a, b)) == 12
    lengths = np.linalg.norm(b - a, axis=1)
    assert np.allclose(lengths, 1.0)
    sc2 = build_scene(cube, IllustrtOptions(open_polys=True), I4)
    a2, b2 = _segments(sc2.main)
    assert len(a2) == 24 and len(_edge_set(a2, b2)) == 12


def test_cube_boundaries_are_joined_into_polylines():
    pts, off = polygon_boundaries(box([0, 0, 0], 1, 1, 1))
    # six faces: the first is closed (4 edges), later ones hold only their new edges
    assert off[-1] == len(pts)
    assert np.diff(off).min() >= 2
    assert len(off) - 1 < 12  # edges were chained, not emitted one by one


@pytest.mark.parametrize("n", [8, 12, 20])
def test_sphere_exact_edge_count(n):
    s = sphere([0, 0, 0], 1.0, n)
    sc = build_scene(s, IllustrtOptions(), I4)
    a, b = _segments(sc.main)
    m = n // 2
    assert len(a) == n * (2 * m - 1)
    # Euler: E = V + F - 2 for this closed genus-0 mesh
    v = len(np.unique(np.round(s.verts, 9), axis=0))
    assert len(a) == v + s.n_records - 2
    assert len(_edge_set(a, b)) == len(a)


def test_internal_edges_hidden_unless_asked():
    # two triangles sharing a diagonal marked internal (as a tessellation makes)
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    # corner 2 of the first triangle owns its edge 2->0, the shared diagonal; only
    # this copy is marked, which is enough
    p = PolyObj("polygons", v, [0, 3, 6], [0, 1, 2, 0, 2, 3],
                internal=[False, False, True, False, False, False])
    sc = build_scene(p, IllustrtOptions(), I4)
    assert len(_segments(sc.main)[0]) == 4
    sc = build_scene(p, IllustrtOptions(show_internal=True), I4)
    assert len(_segments(sc.main)[0]) == 5


def _patch() -> Surface:
    g = np.zeros((3, 3, 3))
    for j in range(3):
        for i in range(3):
            g[j, i] = [i / 2.0, j / 2.0, 0.2 * (i - 1) * (j - 1)]
    return Surface((3, 3), "E3", g)


def test_surface_isocurves_count_follows_I_and_attribute():
    srf = _patch()
    sc = build_scene(srf, IllustrtOptions(isolines=(5, 5, 5), samples=16), I4)
    assert sc.main.n_records == 10
    assert np.all(sc.main.counts() == 16)
    srf.set_attr("num_of_isolines", 2.0)
    sc = build_scene(srf, IllustrtOptions(isolines=(5, 5, 5), samples=16), I4)
    assert sc.main.n_records == 20


def test_curve_sampling_uniform_and_mesh():
    crv = Curve(3, "E3", [[0, 0, 0], [1, 1, 0], [2, 0, 0]])
    sc = build_scene(crv, IllustrtOptions(samples=25), I4)
    assert sc.main.n_records == 1 and sc.main.counts()[0] == 25
    r = sc.main.record(0)
    assert np.allclose(r[0], [0, 0, 0]) and np.allclose(r[-1], [2, 0, 0])
    sc = build_scene(crv, IllustrtOptions(samples=25, draw_mesh=True), I4)
    assert sc.main.n_records == 2 and sc.main.counts()[1] == 3


def test_points_objects_and_vertex_points():
    pts = PolyObj("points", np.eye(3), [0, 3], [0, 1, 2])
    sc = build_scene(pts, IllustrtOptions(), I4)
    assert sc.main.n_records == 3 and np.all(sc.main.flags & FLAG_POINT)
    sc = build_scene(box([0, 0, 0], 1, 1, 1), IllustrtOptions(vertex_points=True), I4)
    assert int(np.sum((sc.main.flags & FLAG_POINT) != 0)) == 8


def test_noprocess_objects_go_first_or_last_and_shadebg_fills():
    a = box([0, 0, 0], 1, 1, 1)
    a.set_attr("IllustrtNoProcess", 0.0)
    b = box([2, 0, 0], 1, 1, 1)
    b.set_attr("IllustrtNoProcess", 1.0)
    c = box([4, 0, 0], 1, 1, 1)
    c.set_attr("IllustrtShadeBG", 0.5)
    sc = build_scene(IritList([a, b, c]), IllustrtOptions(), I4)
    assert np.all(sc.pre.flags & FLAG_NOPROCESS) and np.all(sc.post.flags & FLAG_NOPROCESS)
    assert sc.post.points[:, 0].min() >= 2 - 1e-9
    fills = sc.pre.flags & FLAG_FILL
    assert int(np.sum(fills != 0)) == 6  # the shaded copy: the six faces, filled
    assert sc.styles.styles[int(sc.pre.obj[np.flatnonzero(fills)[0]])].gray == 0.5


def test_view_matrix_in_the_list_sets_the_view():
    vm = Matrix(np.diag([2.0, 2.0, 2.0, 1.0]))
    vm.name = "VIEW_MAT"
    from irilike.illustrate.view import scene_matrix
    lst = IritList([vm, box([0, 0, 0], 1, 1, 1)])
    m = scene_matrix(lst)
    assert np.allclose(m, vm.m)
    assert np.allclose(scene_matrix(IritList([box([0, 0, 0], 1, 1, 1)])), ISOMETRIC)
    sc = build_scene(lst, IllustrtOptions(), m)
    assert np.isclose(sc.main.points[:, 0].max(), 2.0)


def test_hidden_attribute_is_checked_and_applied():
    from irilike.illustrate.pipeline import illustrt_stage
    from irilike.illustrate.polylines import FLAG_HIDDEN
    from irilike.lang.errors import IritError
    b = box([0, 0, 0], 1, 1, 1)
    b.set_attr("hidden", "sideways")
    with pytest.raises(IritError, match="hidden"):
        build_scene(b, IllustrtOptions(), I4)
    b.set_attr("hidden", "thin")
    d = illustrt_stage(b, IllustrtOptions(trim=0))
    # the default (isometric) view hides the three edges at the far corner
    assert int(np.sum((d.ps.flags & FLAG_HIDDEN) != 0)) == 3 and d.ps.n_records == 12


def test_perspective_matrix_divides_by_w():
    from irilike.illustrate.view import scene_matrix, to_view
    vm = Matrix(np.eye(4))
    vm.name = "VIEW_MAT"
    pm = Matrix(np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, -0.35], [0, 0, 0, 1.0]]))
    pm.name = "PRSP_MAT"
    m = scene_matrix(IritList([vm, pm]))
    p = to_view(m, np.array([[0.5, 0.5, 1.0], [0.5, 0.5, -1.0]]))
    # w = 1 - 0.35 z: the near point (z = 1) grows, the far one (z = -1) shrinks
    assert np.allclose(p[0, :2], 0.5 / 0.65) and np.allclose(p[1, :2], 0.5 / 1.35)
    assert p[0, 2] > p[1, 2]


def test_vertex_points_follow_the_manual_polygons_and_lines_only():
    """IRIT's manual: -p 'dumps vertices of polygons/lines as points' (input vertices):
    a polyline's vertices give points, sampled curves and surface isocurves give none,
    and the pieces -l makes add none."""
    from irilike.illustrate.pipeline import illustrt_stage
    line = PolyObj("polylines", np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.5]], float),
                   [0, 4], np.arange(4))
    crv = Curve(3, "E3", [[0, 0, 0], [1, 1, 0], [2, 0, 0]])
    opts = IllustrtOptions(vertex_points=True, samples=20)
    for obj, n in ((line, 4), (crv, 0), (box([0, 0, 0], 1, 1, 1), 8)):
        sc = build_scene(obj, opts, I4)
        assert int(np.sum((sc.main.flags & FLAG_POINT) != 0)) == n
    opts = IllustrtOptions(vertex_points=True, split=True, max_len=0.05, sort=True, trim=0.0,
                           unit_matrix=True)
    ps = illustrt_stage(IritList([line]), opts).ps
    pts = ps.points[ps.offsets[:-1][(ps.flags & FLAG_POINT) != 0]]
    assert ps.n_segments() > 40 and len(pts) == 4
    assert np.allclose(np.sort(pts[:, 0]), [0, 0, 1, 1])


def test_an_eye_inside_the_scene_is_an_error_not_a_mirrored_drawing():
    import pytest

    from irilike.illustrate.view import to_view
    from irilike.lang.errors import IritError
    # IRIT's perspective: eye on the z axis at distance 1 / 1.2 (row-vector form)
    m = np.eye(4)
    m[2, 3] = -1.2
    pts = np.array([[0.0, 0, 0], [0, 0, 0.5], [0, 0, 1.0]])
    with pytest.raises(IritError, match="eye is inside or in front of the scene: 1 of"):
        to_view(m, pts)
    assert np.all(np.isfinite(to_view(m, pts[:2])))
