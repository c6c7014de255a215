"""Stage 4 wired into the illustration pipeline: -H / -h / -S, per-object modes, the pipe."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from irilike.geom import freeform as ff
from irilike.geom.primitives import box, sphere
from irilike.illustrate import cli
from irilike.illustrate.options import IllustrtOptions, Irit2psOptions, UsageError, parse_illustrt
from irilike.illustrate.pipeline import Report, illustrt_stage, render
from irilike.illustrate.polylines import FLAG_HIDDEN, FLAG_POINT, FLAG_SILHOUETTE, FLAG_TRIM_END, FLAG_TRIM_START
from irilike.io.itd import load_itd, save_itd
from irilike.model.geom import POLYLINES, PolyObj
from irilike.model.transform import rot_axis, scale, transform, translate
from irilike.model.values import IritList, Matrix

# a general direction: no face of an axis-aligned box is seen edge-on
GENERAL = rot_axis(2, 27.0) @ rot_axis(0, -62.0) @ scale([0.5, 0.5, 0.5])


def _named(m: np.ndarray, name: str = "VIEW_MAT") -> Matrix:
    mat = Matrix(np.asarray(m, dtype=np.float64))
    mat.name = name
    return mat


def _cube_file(tmp_path: Path, view: np.ndarray = GENERAL) -> Path:
    p = tmp_path / "cube.itd"
    save_itd(str(p), IritList([_named(view), box([-0.5, -0.5, -0.5], 1, 1, 1)]))
    return p


def _polylines(path: Path) -> list[PolyObj]:
    return [o for o in load_itd(str(path)) if isinstance(o, PolyObj) and o.kind == POLYLINES]


def _records(objs: list[PolyObj]) -> list[tuple[np.ndarray, dict]]:
    out = []
    for o in objs:
        for i in range(o.n_records):
            ra = (o.rec_attrs or {}).get(i, {})
            out.append((o.verts[o.index[o.offsets[i]:o.offsets[i + 1]]], ra))
    return out


def _far_corner_2d(view: np.ndarray) -> np.ndarray:
    """View-space xy of the cube corner farthest from the viewer."""
    c = np.array([[x, y, z] for x in (-.5, .5) for y in (-.5, .5) for z in (-.5, .5)])
    v = c @ view[:3, :3] + view[3, :3]
    return v[np.argmin(v[:, 2]), :2]


# --------------------------------------------------------------------------- the cube
def test_cube_illustrt_H_writes_the_nine_visible_edges(tmp_path):
    src = _cube_file(tmp_path)
    out = tmp_path / "h.itd"
    assert cli.main_illustrt(["-H", "-t", "0", "-o", str(out), str(src)]) == 0
    recs = _records(_polylines(out))
    assert len(recs) == 9
    far = _far_corner_2d(GENERAL)
    for pts, ra in recs:
        assert len(pts) == 2 and "hidden" not in ra
        # no visible edge ends at the far (hidden) corner
        assert np.min(np.linalg.norm(pts[:, :2] - far, axis=1)) > 0.1
    # each visible edge is a whole cube edge: length 0.5 before projection; total of
    # projected lengths equals that of the nine non-far edges
    assert sum(float(np.linalg.norm(p[1, :2] - p[0, :2])) for p, _ in recs) > 0


def test_cube_illustrt_h_keeps_three_hidden_edges_marked(tmp_path):
    src = _cube_file(tmp_path)
    out = tmp_path / "t.itd"
    assert cli.main_illustrt(["-h", "0.002", "-t", "0", "-o", str(out), str(src)]) == 0
    objs = _polylines(out)
    recs = _records(objs)
    hidden = [p for p, ra in recs if "hidden" in ra]
    assert len(recs) == 12 and len(hidden) == 3
    far = _far_corner_2d(GENERAL)
    for p in hidden:   # the three edges at the far corner
        assert np.min(np.linalg.norm(p[:, :2] - far, axis=1)) < 1e-6
    assert all(abs(float(o.get_attr("hiddenwidth")) - 0.002) < 1e-12 for o in objs)


def test_pipe_and_one_process_agree_with_hidden_thin(tmp_path):
    src = _cube_file(tmp_path)
    mid = tmp_path / "mid.itd"
    assert cli.main_illustrt(["-h", "0.002", "-t", "0.05", "-s", "-o", str(mid), str(src)]) == 0
    pipe = tmp_path / "pipe.ps"
    assert cli.main_irit2ps(["-W", "0.01", "-d", "-u", "-o", str(pipe), str(mid)]) == 0
    one = tmp_path / "one.ps"
    assert cli.main_illustrate([str(src), "-o", str(one), "--illustrt", "-h 0.002 -t 0.05 -s",
                                "--irit2ps", "-W 0.01 -d"]) == 0

    def body(p: Path) -> list[str]:
        return [ln for ln in p.read_text().splitlines() if not ln.startswith("%%")]
    assert body(pipe) == body(one)
    widths = [float(w) for w in re.findall(r"^([\d.]+) setlinewidth", one.read_text(), re.M)]
    assert 0.002 in widths


def test_perspective_cube_hides_three_edges():
    prsp = np.eye(4)
    prsp[2, 3] = -0.4                       # IRIT-style perspective: w = 1 - 0.4 z
    scene = IritList([_named(GENERAL), _named(prsp, "PRSP_MAT"), box([-0.5, -0.5, -0.5], 1, 1, 1)])
    d = illustrt_stage(scene, IllustrtOptions(trim=0, hidden="thin"))
    assert d.ps.n_records == 12
    assert int(np.count_nonzero(d.ps.flags & FLAG_HIDDEN)) == 3


# --------------------------------------------------------------------------- sphere, square
def _seg_len(ps, mask) -> float:
    st = ps.segment_starts(mask)
    return float(np.sum(np.linalg.norm(ps.points[st + 1] - ps.points[st], axis=1)))


def _front_edge_length(poly: PolyObj, view: np.ndarray) -> float:
    """View-space length of the edges of a convex solid with a front-facing face: exactly
    what is visible of it (computed from face normals, independently of the stage)."""
    from irilike.illustrate.silhouette import polygon_normals, view_direction
    front = polygon_normals(poly) @ view_direction(view) > 0
    counts = poly.counts()
    rec = np.repeat(np.arange(len(counts)), counts)
    nxt = np.arange(len(poly.index)) + 1
    nxt[poly.offsets[1:] - 1] = poly.offsets[:-1]
    _, wid = np.unique(poly.verts, axis=0, return_inverse=True)
    wid = wid.reshape(-1)
    a, b = wid[poly.index], wid[poly.index[nxt]]
    key = np.minimum(a, b) * (wid.max() + 1) + np.maximum(a, b)
    vis_keys = np.unique(key[front[rec] & (a != b)])
    first = np.unique(key, return_index=True)[1]
    sel = first[np.isin(key[first], vis_keys)]
    p = poly.verts @ view[:3, :3]
    return float(np.sum(np.linalg.norm(p[poly.index[nxt[sel]]] - p[poly.index[sel]], axis=1)))


@pytest.mark.parametrize("view", [GENERAL, np.diag([0.5, 0.5, 0.5, 1.0])])
def test_sphere_polygons_visible_edges_are_the_front_faces_edges(view):
    s = sphere([0.0, 0.0, 0.0], 1.0, 32)
    scene = IritList([_named(view), s])
    full = illustrt_stage(scene, IllustrtOptions(trim=0)).ps
    vis = illustrt_stage(scene, IllustrtOptions(trim=0, hidden="remove")).ps
    got = _seg_len(vis, vis.is_line())
    assert abs(got - _front_edge_length(s, view)) < 1e-6 * got
    # about half of all edges: the excess is the band of front faces at the rim (~1/n)
    ratio = got / _seg_len(full, full.is_line())
    assert 0.5 < ratio < 0.53


def test_square_behind_cube_is_cut_at_the_cube_outline():
    # face-on view: the cube [-0.5, 0.5]^3 in front of a 3 x 3 square at z = -2
    sq = PolyObj("polygons", np.array([[-1.5, -0.3, -2], [1.5, -0.3, -2], [1.5, 2.7, -2],
                                       [-1.5, 2.7, -2.0]]), [0, 4], [0, 1, 2, 3])
    scene = IritList([_named(np.eye(4)), box([-0.5, -0.5, -0.5], 1, 1, 1), sq])
    d = illustrt_stage(scene, IllustrtOptions(trim=0, hidden="thin"))
    ps = d.ps
    hid = ((ps.flags & FLAG_HIDDEN) != 0) & (ps.obj == 1)
    # only the bottom edge (y = -0.3) of the square passes behind the cube: x in [-0.5, 0.5]
    # (the cube's own back edges, behind its front face in this face-on view, are object 0)
    h = [ps.record(i) for i in np.flatnonzero(hid)]
    assert len(h) == 1
    xs = sorted(h[0][:, 0])
    assert abs(xs[0] + 0.5) < 1e-9 and abs(xs[-1] - 0.5) < 1e-9
    assert np.allclose(h[0][:, 1], -0.3)


# --------------------------------------------------------------------------- silhouettes
def _sphere_srf(r: float):
    # the half circle from (0, 0, -r) through (r, 0, 0) to (0, 0, r) (arc() refuses the
    # collinear start / center / end): the XY arc360 turned into the XZ plane
    from irilike.model.transform import rot_axis, transform
    return ff.surfrev(transform(ff.arc360(np.zeros(3), r, -90.0, 90.0), rot_axis(0, 90.0)))


def test_sphere_surface_silhouette_is_a_visible_circle():
    r = 0.8
    scene = IritList([_named(GENERAL), _sphere_srf(r)])
    d = illustrt_stage(scene, IllustrtOptions(trim=0, hidden="thin", silhouettes=True))
    ps = d.ps
    sil = (ps.flags & FLAG_SILHOUETTE) != 0
    assert sil.any()
    # not hidden by its own tessellation, and on the circle of radius r * 0.5 (view scale)
    assert not np.any(sil & ((ps.flags & FLAG_HIDDEN) != 0))
    pts = np.concatenate([ps.record(i) for i in np.flatnonzero(sil)])
    rad = np.hypot(pts[:, 0], pts[:, 1])
    assert np.max(np.abs(rad - 0.5 * r)) < 1e-5
    # the whole circle is there
    assert abs(_seg_len(ps, sil & ps.is_line()) - 2 * np.pi * 0.5 * r) < 0.01
    # without -S: none
    d0 = illustrt_stage(scene, IllustrtOptions(trim=0))
    assert not np.any(d0.ps.flags & FLAG_SILHOUETTE)


def test_silhouette_attribute_and_width_in_postscript(tmp_path):
    s = _sphere_srf(0.8)
    s.set_attr("silhouette", "on")
    s.set_attr("silwidth", 0.03)
    out = tmp_path / "s.ps"
    render(IritList([_named(GENERAL), s]), str(out), IllustrtOptions(), Irit2psOptions(width=0.01))
    widths = [float(w) for w in re.findall(r"^([\d.]+) setlinewidth", out.read_text(), re.M)]
    assert 0.03 in widths and 0.01 in widths


def test_polygon_silhouette_replaces_the_boundary_copy():
    b = box([-0.5, -0.5, -0.5], 1, 1, 1)
    scene = IritList([_named(GENERAL), b])
    d = illustrt_stage(scene, IllustrtOptions(trim=0, silhouettes=True))
    ps = d.ps
    sil = (ps.flags & FLAG_SILHOUETTE) != 0
    # the hexagon outline once, as silhouette; the other six edges as plain lines
    assert ps.segment_starts(sil & ps.is_line()).size == 6
    assert ps.segment_starts(~sil & ps.is_line()).size == 6


# --------------------------------------------------------------------------- per object
def test_per_object_modes_and_untouched_objects():
    near = box([-0.5, -0.5, 0.5], 1, 1, 1)
    far = box([-0.25, -0.25, -1.5], 0.5, 0.5, 0.5)
    far.set_attr("hidden", "dashed")
    scene = IritList([_named(np.eye(4)), near, far])
    d = illustrt_stage(scene, IllustrtOptions(trim=0))
    ps = d.ps
    hid = (ps.flags & FLAG_HIDDEN) != 0
    # the far box lies wholly behind the near one: all its 12 edges hidden, dashed
    assert int(hid.sum()) == 12 and np.all(ps.obj[hid] == 1)
    assert d.styles.styles[1].hidden == "dashed"
    # the near box has no mode: its boundary polylines (its 12 edges chained, 4 to 6 of
    # them) pass untouched, not split into edges
    assert 4 <= int(np.sum(ps.obj == 0)) <= 6
    out_ps = render(scene, None, IllustrtOptions(trim=0), Irit2psOptions())
    assert out_ps.counts["hidden"] == 12


def test_global_remove_with_object_override(tmp_path):
    near = box([-0.5, -0.5, 0.5], 1, 1, 1)
    far = box([-0.25, -0.25, -1.5], 0.5, 0.5, 0.5)
    far.set_attr("hidden", "gray")
    scene = IritList([_named(np.eye(4)), near, far])
    out = tmp_path / "g.ps"
    render(scene, str(out), IllustrtOptions(trim=0, hidden="remove"), Irit2psOptions())
    text = out.read_text()
    assert "0.6000 setgray" in text
    d = illustrt_stage(scene, IllustrtOptions(trim=0, hidden="remove"))
    assert int(np.count_nonzero(d.ps.flags & FLAG_HIDDEN)) == 12


def test_halo_first_then_hidden_keeps_trims():
    # a torus surface seen obliquely: haloing trims, then visibility cuts
    prof = transform(ff.circle(np.zeros(3), 0.4), rot_axis(0, 90.0) @ translate([1.0, 0.0, 0.0]))
    tor = ff.surfrev(prof)
    view = rot_axis(2, 20.0) @ rot_axis(0, -60.0) @ scale([0.65, 0.65, 0.65])
    scene = IritList([_named(view), tor])
    rep = Report()
    d = illustrt_stage(scene, IllustrtOptions(isolines=(12, 12, 12), hidden="thin"), report=rep)
    ps = d.ps
    hid = (ps.flags & FLAG_HIDDEN) != 0
    assert rep.counts["valid"] > 0 and hid.any()
    trimmed = (ps.flags & (FLAG_TRIM_START | FLAG_TRIM_END)) != 0
    assert np.any(trimmed & hid)            # hidden pieces trimmed at crossings (Fig. 11b)
    assert "hidden" in dict(rep.times)


def test_hidden_vertex_points_are_dropped():
    scene = IritList([_named(GENERAL), box([-0.5, -0.5, -0.5], 1, 1, 1)])
    for mode in ("thin", "remove"):
        ps = illustrt_stage(scene, IllustrtOptions(trim=0, hidden=mode, vertex_points=True)).ps
        pt = (ps.flags & FLAG_POINT) != 0
        assert int(pt.sum()) == 7              # the far corner's point is gone
        far = _far_corner_2d(GENERAL)
        assert np.min(np.linalg.norm(ps.points[ps.offsets[:-1][pt], :2] - far, axis=1)) > 0.1


def _torus_scene(n_iso: int):
    prof = transform(ff.circle(np.zeros(3), 0.4), rot_axis(0, 90.0) @ translate([1.0, 0.0, 0.0]))
    view = rot_axis(2, 20.0) @ rot_axis(0, -60.0) @ scale([0.65, 0.65, 0.65])
    return IritList([_named(view), ff.surfrev(prof)]), view


def _torus_ray_hidden(q: np.ndarray, d: np.ndarray, big_r: float, r: float) -> np.ndarray:
    """Reference: points q on the torus (object space) are hidden when the ray from q
    toward the viewer (direction d) enters the solid (sampled densely along the ray)."""
    t = np.linspace(1e-3, 3.0, 1500)
    out = np.zeros(len(q), dtype=bool)
    for s in range(0, len(q), 500):                      # chunks bound the memory
        p = q[s:s + 500, None, :] + t[None, :, None] * d
        f = (np.hypot(p[..., 0], p[..., 1]) - big_r) ** 2 + p[..., 2] ** 2 - r * r
        out[s:s + 500] = np.any(f < -1e-9, axis=1)
    return out


def _torus_agreement(opts: IllustrtOptions) -> tuple[float, float]:
    """(share of sampled length where the stage agrees with the ray cast, share wrongly
    hidden) for the torus scene."""
    scene, view = _torus_scene(12)
    ps = illustrt_stage(scene, opts).ps
    st = ps.segment_starts()
    rec = ps.segment_records()
    t = np.array([0.25, 0.5, 0.75])
    p = ps.points[st, None, :] * (1 - t[:, None]) + ps.points[st + 1, None, :] * t[:, None]
    seglen = np.linalg.norm(ps.points[st + 1, :2] - ps.points[st, :2], axis=1)
    hid = (ps.flags[rec] & FLAG_HIDDEN) != 0
    # back to object space, snapped onto the torus (the chords run just inside it)
    obj = (p.reshape(-1, 3) - view[3, :3]) @ np.linalg.inv(view[:3, :3])
    rho = np.hypot(obj[:, 0], obj[:, 1])
    ring = np.stack([obj[:, 0] / rho, obj[:, 1] / rho, np.zeros(len(obj))], axis=1)
    q = ring + 0.4 * (obj - ring) / np.linalg.norm(obj - ring, axis=1)[:, None]
    from irilike.illustrate.silhouette import view_direction
    ref = _torus_ray_hidden(q, view_direction(view), 1.0, 0.4).reshape(-1, 3)
    total = float(np.sum(seglen))
    agree = float(np.sum((ref == hid[:, None]).mean(axis=1) * seglen)) / total
    wrong = float(np.sum(((~ref) & hid[:, None]).mean(axis=1) * seglen)) / total
    return agree, wrong


def test_torus_visibility_agrees_with_a_ray_cast_on_the_true_surface():
    # default settings: the isocurves are cut at their contours and know their side, the
    # far side of the closed torus is hidden outright, the near side is hidden only by
    # facets in front by more than the line's and the facet's own faceting error
    # (measured: 99.99 % agreement, 0.01 % wrongly hidden)
    agree, wrong = _torus_agreement(IllustrtOptions(isolines=(12, 12, 12), trim=0,
                                                    hidden="thin"))
    assert agree > 0.999 and wrong < 0.001
    # coarse occluders lose little (measured 99.98 %); coarse curves more: 16 samples
    # around the ring put the cuts at the contour off by a chord's bulge (measured 98.5 %)
    agree, wrong = _torus_agreement(IllustrtOptions(isolines=(12, 12, 12), trim=0,
                                                    hidden="thin", occluder_resolution=8))
    assert agree > 0.999 and wrong < 0.001
    agree, wrong = _torus_agreement(IllustrtOptions(isolines=(12, 12, 12), samples=16, trim=0,
                                                    hidden="thin"))
    assert agree > 0.98 and wrong < 0.015


# --------------------------------------------------------------------------- flags
def test_flags_parse_and_usage():
    o, f = parse_illustrt(["-H", "x.itd"])
    assert o.hidden == "remove" and f == ["x.itd"]
    o, _ = parse_illustrt(["-h", "0.003", "-S"])
    assert o.hidden == "thin" and o.hidden_width == 0.003 and o.silhouettes
    o, _ = parse_illustrt(["-H", "-H-"])
    assert o.hidden is None
    for bad in (["-h"], ["-h", "-1"], ["-h", "x"], ["-h-"]):
        with pytest.raises(UsageError):
            parse_illustrt(bad)


def test_usage_text_documents_our_flags(capsys):
    assert cli.main_illustrt(["-Q"]) == 2
    err = capsys.readouterr().err
    assert "-H" in err and "-h width" in err and "-S" in err and "not IRIT" in err


# --------------------------------------------------------------------------- more paths
def test_perspective_sphere_silhouette_is_the_tangent_circle():
    r, dist = 0.8, 4.0
    prsp = np.eye(4)
    prsp[2, 3] = -1.0 / dist                # the eye at z = dist in view space
    view = np.eye(4)
    scene = IritList([_named(view), _named(prsp, "PRSP_MAT"), _sphere_srf(r)])
    d = illustrt_stage(scene, IllustrtOptions(trim=0, hidden="thin", silhouettes=True))
    ps = d.ps
    sil = (ps.flags & FLAG_SILHOUETTE) != 0
    assert sil.any() and not np.any(sil & ((ps.flags & FLAG_HIDDEN) != 0))
    v = np.concatenate([ps.record(i) for i in np.flatnonzero(sil)])
    # back to object space through the inverse projective map
    h = np.concatenate([v, np.ones((len(v), 1))], axis=1) @ np.linalg.inv(view @ prsp)
    p = h[:, :3] / h[:, 3:]
    eye = np.array([0.0, 0.0, dist])
    assert np.max(np.abs(np.linalg.norm(p, axis=1) - r)) < 1e-6
    assert np.max(np.abs(np.einsum("ij,ij->i", p - eye, p))) < 1e-6   # tangent from the eye


def test_split_and_sort_keep_hidden_and_silhouette_flags():
    scene = IritList([_named(GENERAL), _sphere_srf(0.8)])
    d = illustrt_stage(scene, IllustrtOptions(hidden="thin", silhouettes=True, split=True,
                                              max_len=0.01, sort=True))
    ps = d.ps
    hid = (ps.flags & FLAG_HIDDEN) != 0
    sil = (ps.flags & FLAG_SILHOUETTE) != 0
    assert hid.any() and sil.any()
    # sorted farthest first: hidden pieces are behind, so on average earlier
    pos = np.arange(ps.n_records)
    assert pos[hid].mean() < pos[~hid].mean()


def test_svg_draws_hidden_pieces_thin(tmp_path):
    out = tmp_path / "c.svg"
    render(IritList([_named(GENERAL), box([-0.5, -0.5, -0.5], 1, 1, 1)]), str(out),
           IllustrtOptions(trim=0, hidden="thin", hidden_width=0.002), Irit2psOptions(width=0.01))
    text = out.read_text()
    assert 'stroke-width="0.002' in text and 'stroke-width="0.01' in text


def test_real_pipe_of_the_two_commands(tmp_path):
    import subprocess
    import sys
    src = _cube_file(tmp_path)
    one = tmp_path / "one.ps"
    cmd = [sys.executable, "-m", "irilike"]
    p1 = subprocess.run(cmd + ["illustrt", "-H", "-t", "0", str(src)], capture_output=True,
                        timeout=60)
    assert p1.returncode == 0, p1.stderr
    assert p1.stdout.count(b"POLYLINE") == 9
    p2 = subprocess.run(cmd + ["irit2ps", "-u", "-"], input=p1.stdout, capture_output=True,
                        timeout=60)
    assert p2.returncode == 0, p2.stderr
    assert cli.main_illustrate([str(src), "-o", str(one), "--illustrt", "-H -t 0"]) == 0

    def body(t: str) -> list[str]:
        return [ln for ln in t.splitlines() if not ln.startswith("%%")]
    assert body(p2.stdout.decode()) == body(one.read_text())


def test_square_behind_a_general_cube_is_cut_on_the_projected_outline():
    from hidden_helpers import convex_hull_2d
    cube = transform(box([-0.5, -0.5, -0.5], 1, 1, 1), GENERAL)
    sq = PolyObj("polygons", np.array([[-1.5, -0.07, -2], [1.5, -0.07, -2], [1.5, 2.7, -2],
                                       [-1.5, 2.7, -2.0]]), [0, 4], [0, 1, 2, 3])
    ps = illustrt_stage(IritList([_named(np.eye(4)), cube, sq]),
                        IllustrtOptions(trim=0, hidden="thin")).ps
    h = [ps.record(i) for i in np.flatnonzero(((ps.flags & FLAG_HIDDEN) != 0) & (ps.obj == 1))]
    assert len(h) == 1
    ends = h[0][[0, -1], :2]
    # the analytic outline: the convex hull of the cube's projected corners
    xy = cube.verts[:, :2]
    hull = convex_hull_2d(xy)
    a, b = hull, np.roll(hull, -1, axis=0)
    for p in ends:
        t = np.clip(np.einsum("ij,ij->i", p - a, b - a) / np.einsum("ij,ij->i", b - a, b - a), 0, 1)
        dist = np.linalg.norm(a + t[:, None] * (b - a) - p, axis=1)
        assert dist.min() < 1e-7          # the stage's output is rounded to 7 decimals
    assert abs(ends[0, 1] + 0.07) < 1e-12 and abs(ends[1, 1] + 0.07) < 1e-12


def test_a_mirrored_view_hides_the_mirror_image():
    # the far side of the closed torus is hidden outright: in a mirror too
    scene, view = _torus_scene(12)
    opts = IllustrtOptions(isolines=(12, 12, 12), trim=0, hidden="remove")
    plain = illustrt_stage(scene, opts).ps
    mirror = view @ scale([-1.0, 1.0, 1.0])
    mirrored = illustrt_stage(IritList([_named(mirror), scene.items[1]]), opts).ps

    def length_by_x(ps, flip):
        st = ps.segment_starts()
        mid = 0.5 * (ps.points[st, 0] + ps.points[st + 1, 0]) * flip
        ln = np.linalg.norm(ps.points[st + 1, :2] - ps.points[st, :2], axis=1)
        return np.histogram(mid, np.linspace(-1, 1, 21), weights=ln)[0]

    # the same visible drawing, flipped in x (the mirror keeps its back faces as
    # occluders, so pieces may end a hair apart)
    a, b = length_by_x(plain, 1.0), length_by_x(mirrored, -1.0)
    assert a.sum() > 1.0 and np.abs(a - b).max() < 2e-3 * a.sum()


def test_the_control_mesh_is_not_taken_for_the_surface():
    # -M lines do not lie on the surface: no side rules for them, in a mirror neither
    scene, view = _torus_scene(12)
    opts = IllustrtOptions(isolines=(12, 12, 12), trim=0, hidden="thin", draw_mesh=True,
                           draw_surface=False)

    def hidden_share(v):
        ps = illustrt_stage(IritList([_named(v), scene.items[1]]), opts).ps
        st, rec = ps.segment_starts(), ps.segment_records()
        ln = np.linalg.norm(ps.points[st + 1, :2] - ps.points[st, :2], axis=1)
        return ln[(ps.flags[rec] & FLAG_HIDDEN) != 0].sum() / ln.sum()

    plain, mirrored = hidden_share(view), hidden_share(view @ scale([-1.0, 1.0, 1.0]))
    assert 0.2 < plain < 0.8 and mirrored == pytest.approx(plain, abs=0.02)


def test_a_torus_seen_from_straight_above_keeps_its_outlines_whole():
    # the view is symmetric: the contours run along grid lines (silhouette tracing sees
    # values of rounding size there) and the outer and inner equators are isocurves
    # lying on the outline, their chords just inside it, under the facets rising there
    scene, _ = _torus_scene(12)
    view = scale([0.6, 0.6, 0.6])
    ps = illustrt_stage(IritList([_named(view), scene.items[1]]),
                        IllustrtOptions(isolines=(12, 12, 12), trim=0, hidden="thin",
                                        silhouettes=True)).ps
    st, rec = ps.segment_starts(), ps.segment_records()
    ln = np.linalg.norm(ps.points[st + 1, :2] - ps.points[st, :2], axis=1)
    sil = (ps.flags[rec] & FLAG_SILHOUETTE) != 0
    hid = (ps.flags[rec] & FLAG_HIDDEN) != 0
    # both outlines, whole and visible: 2 pi (1.4 + 0.6) x 0.6
    assert ln[sil].sum() == pytest.approx(2 * np.pi * 2.0 * 0.6, rel=0.01)
    assert not np.any(sil & hid)
    r = np.hypot(*(0.5 * (ps.points[st, :2] + ps.points[st + 1, :2])).T)
    on_outer = r > 1.4 * 0.6 - 0.01
    assert ln[on_outer & ~sil & ~hid].sum() > 0.95 * 2 * np.pi * 1.4 * 0.6   # the equator


def test_rejoin_joins_abutting_pieces_in_one_state():
    from irilike.illustrate.polylines import FLAG_BACKFACE, PolylineSet
    from irilike.illustrate.visibility import rejoin
    recs = [[(0, 0, 0), (1, 0, 0)], [(1, 0, 0), (2, 0, 0)], [(2, 0, 0), (3, 0, 0)],
            [(3, 0, 0), (4, 0, 0)], [(4, 0, 0), (5, 0, 0)], [(9, 0, 0), (10, 0, 0)]]
    flags = [FLAG_TRIM_START, FLAG_BACKFACE, FLAG_HIDDEN, FLAG_HIDDEN | FLAG_TRIM_END,
             FLAG_HIDDEN, 0]
    ps = PolylineSet.from_records(recs, obj=0, flags=flags)
    out, src = rejoin(ps, np.arange(6) * 10, np.ones(6, bool))
    # 0+1 join (side mark dropped, trim start kept); 2+3 join; 3 ends at a halo cut so 4
    # stays; 5 does not touch 4
    assert out.n_records == 4 and src.tolist() == [0, 20, 40, 50]
    assert out.counts().tolist() == [3, 3, 2, 2]
    assert out.flags.tolist() == [FLAG_TRIM_START, FLAG_HIDDEN | FLAG_TRIM_END, FLAG_HIDDEN, 0]
    # records outside the mask stay apart
    out, _ = rejoin(ps, np.arange(6), np.array([True, False, True, True, True, True]))
    assert out.n_records == 5


def test_isocurves_cut_at_contours_come_out_whole_where_their_state_holds():
    from irilike.model.geom import Surface
    ctl = np.zeros((2, 3, 3))
    ctl[:, :, 0] = [-1, 0, 1]
    ctl[:, :, 2] = [2.0, -2.0, 2.0]
    ctl[0, :, 1], ctl[1, :, 1] = -1, 1
    trough = Surface((3, 2), "E3", ctl)                 # a deep U: its arms hide each other
    view = rot_axis(1, 40.0) @ rot_axis(0, -30.0)
    sc = IritList([_named(view), trough])
    opts = IllustrtOptions(isolines=(6, 6, 6), trim=0, hidden="thin")
    from irilike.illustrate.scene import build_scene
    from irilike.illustrate.view import scene_matrix
    cut = build_scene(sc, opts, scene_matrix(sc)).main
    ps = illustrt_stage(sc, opts).ps
    assert cut.n_records > 12                     # some isocurves were cut at the contour
    hid = (ps.flags & FLAG_HIDDEN) != 0
    abut = np.all(ps.points[ps.offsets[1:-1] - 1] == ps.points[ps.offsets[1:-1]], axis=1)
    # wherever two output pieces meet end to end, their state differs
    assert hid.any() and not np.any(abut & (hid[:-1] == hid[1:]))


def test_a_solids_silhouette_behind_its_own_faces_is_hidden():
    # polygon silhouettes are exact edges: none of the chord rules for curved surfaces
    from irilike.geom.primitives import extrude_polygon
    u = extrude_polygon([(0, 0, 0), (3, 0, 0), (3, 3, 0), (2, 3, 0), (2, 1, 0), (1, 1, 0),
                         (1, 3, 0), (0, 3, 0)], (0, 0, 1), 3)
    view = rot_axis(1, 80.0) @ rot_axis(0, 10.0) @ scale([0.3, 0.3, 0.3])
    ps = illustrt_stage(IritList([_named(view), u]),
                        IllustrtOptions(trim=0, hidden="thin", silhouettes=True)).ps
    st, rec = ps.segment_starts(), ps.segment_records()
    ln = np.linalg.norm(ps.points[st + 1, :2] - ps.points[st, :2], axis=1)
    sil = (ps.flags[rec] & FLAG_SILHOUETTE) != 0
    hid = (ps.flags[rec] & FLAG_HIDDEN) != 0
    # measured: 0.907 of 4.575 hidden (the arm behind the other arm)
    assert ln[sil & hid].sum() > 0.15 * ln[sil].sum()


def test_hidden_dashed_and_gray_as_flags_for_objects_without_the_attribute():
    for arg, mode in (("dashed", "dashed"), ("gray", "gray"), ("grey", "gray"), ("0.003", "thin")):
        o, _ = parse_illustrt(["-h", arg])
        assert o.hidden == mode and (o.hidden_width is None) == (mode != "thin")
    with pytest.raises(UsageError):
        parse_illustrt(["-h", "dotted"])


def test_flag_spans_give_each_flag_with_its_arguments():
    from irilike.illustrate.options import flag_spans
    argv = ["-I", "4", "-t", "0.02", "-H-", "-S", "-h", "dashed", "x.itd"]
    assert flag_spans(argv, "illustrt") == [("I", 0, 2), ("t", 2, 4), ("H", 4, 5), ("S", 5, 6), ("h", 6, 8)]
    argv = ["-d", "0", "1", "-W", "-2", "-D-", "-d"]
    assert flag_spans(argv, "irit2ps") == [("d", 0, 3), ("W", 3, 5), ("D", 5, 6), ("d", 6, 7)]
