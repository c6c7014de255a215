"""Hidden lines on curved shapes: a faceted sphere and the isocurves of a torus."""
from __future__ import annotations

import numpy as np

from hidden_helpers import IRIT_VIEW, brute_hidden, piece_lengths
from irilike.geom import freeform as ff
from irilike.geom import tessellate as ts
from irilike.geom.primitives import sphere
from irilike.illustrate.hidden import classify_visibility, default_tolerance
from irilike.illustrate.occluders import fan_triangles, mesh_edge_owner
from irilike.model.transform import rot_axis, transform, translate


def _unique_edges(poly) -> np.ndarray:
    nxt = np.arange(len(poly.index)) + 1
    nxt[poly.offsets[1:] - 1] = poly.offsets[:-1]
    e = np.sort(np.stack([poly.index, poly.index[nxt]], axis=1), axis=1)
    return np.unique(e, axis=0)


def test_sphere_half_of_the_edges_visible():
    s = sphere([0.0, 0.0, 0.0], 1.0, 32)
    w = s.verts @ IRIT_VIEW[:3, :3]
    tris, _ = fan_triangles(w, s.offsets, s.index)
    e = _unique_edges(s)
    pts = w[e.reshape(-1)]
    off = np.arange(0, 2 * len(e) + 1, 2)
    vis = classify_visibility(pts, off, tris, edge_owner=mesh_edge_owner(pts, off, tris))
    ln = piece_lengths(vis.points, vis.offsets)
    total = ln.sum()
    assert abs(total - piece_lengths(pts, off).sum()) < 1e-9 * total   # nothing lost or added
    frac = ln[~vis.hidden].sum() / total
    # exact answer for this convex polyhedron: an edge is visible iff one of its faces
    # faces the viewer (0.5259 at resolution 32: the silhouette zigzag adds to a half)
    sw = s.verts @ IRIT_VIEW[:3, :3]
    nxt = np.arange(len(s.index)) + 1
    nxt[s.offsets[1:] - 1] = s.offsets[:-1]
    rec = np.repeat(np.arange(s.n_records), s.counts())
    a, b = sw[s.index], sw[s.index[nxt]]
    nz = np.add.reduceat(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], s.offsets[:-1])
    key = np.sort(np.stack([s.index, s.index[nxt]], axis=1), axis=1)
    _, inv = np.unique(key, axis=0, return_inverse=True)
    front = np.zeros(len(e), dtype=bool)
    np.logical_or.at(front, inv.reshape(-1), nz[rec] > 0)
    el = np.linalg.norm(w[e[:, 0]] - w[e[:, 1]], axis=1)
    exact = el[front].sum() / el.sum()
    assert abs(frac - exact) < 1e-9
    assert abs(frac - 0.5) < 0.03                                    # about a half
    # every visible sample faces the viewer or lies near the silhouette band
    mid = 0.5 * (vis.points[vis.offsets[:-1]] + vis.points[vis.offsets[1:] - 1])
    assert np.all(mid[~vis.hidden, 2] > -0.25)
    assert np.all(mid[vis.hidden, 2] < 0.25)


def _torus_surface():
    prof = transform(ff.circle(np.zeros(3), 0.35), rot_axis(0, 90.0) @ translate([1.0, 0.0, 0.0]))
    return ff.surfrev(prof)


def test_torus_isocurves_match_a_ray_cast_reference():
    srf = _torus_surface()
    m = rot_axis(0, -55.0) @ rot_axis(2, 20.0)     # tilted: the near tube hides part of the far
    mesh = ts.surface_triangles(srf, 32)
    w = mesh.verts @ m[:3, :3]
    tris, _ = fan_triangles(w, mesh.offsets, mesh.index)
    pts, off = ts.surface_isocurves(srf, 12, 12, 97)
    pts = pts @ m[:3, :3]
    tol = default_tolerance(pts, tris)
    vis = classify_visibility(pts, off, tris, tol=tol)
    assert vis.hidden.any() and not vis.hidden.all()
    # sample every piece at interior parameters by arc length and cast rays
    seg_a = np.concatenate([vis.points[vis.offsets[i]:vis.offsets[i + 1] - 1] for i in range(vis.n_pieces)])
    seg_b = np.concatenate([vis.points[vis.offsets[i] + 1:vis.offsets[i + 1]] for i in range(vis.n_pieces)])
    seg_h = np.repeat(vis.hidden, np.diff(vis.offsets) - 1)
    t = np.array([0.2, 0.5, 0.8])
    samp = (seg_a[:, None, :] * (1 - t)[None, :, None] + seg_b[:, None, :] * t[None, :, None]).reshape(-1, 3)
    weight = np.repeat(np.linalg.norm(seg_b - seg_a, axis=1), len(t))
    ours = np.repeat(seg_h, len(t))
    ref = brute_hidden(samp, tris, tol)
    agree = weight[ours == ref].sum() / weight.sum()
    assert agree > 0.995
    # near side: what the reference sees is almost never hidden by us
    wrongly_hidden = weight[ours & ~ref].sum() / weight[~ref].sum()
    assert wrongly_hidden < 0.005
    # against the exact torus (samples pushed onto the tube, rays cast analytically) the
    # faceting of the occluder costs a little more, measured 98.9 % at resolution 32
    obj = samp @ np.linalg.inv(m[:3, :3])
    assert weight[ours == _exact_torus_hidden(obj, m)].sum() / weight.sum() > 0.985


def _exact_torus_hidden(q: np.ndarray, m: np.ndarray, big: float = 1.0, small: float = 0.35,
                        skip: float = 0.0) -> np.ndarray:
    """Points moved onto the torus tube, then a ray toward the viewer marched through
    the implicit torus: hidden when it passes inside."""
    rho = np.hypot(q[:, 0], q[:, 1])
    c = np.stack([big * q[:, 0] / rho, big * q[:, 1] / rho, np.zeros(len(q))], axis=1)
    d = q - c
    p = c + small * d / np.linalg.norm(d, axis=1)[:, None]
    view = np.linalg.inv(m[:3, :3])[2]
    view = view / np.linalg.norm(view)
    s = np.concatenate([np.geomspace(1e-7, 0.05, 80), np.linspace(0.05, 3.0, 400)])
    r = p[:, None, :] + s[None, :, None] * view
    r2 = (r ** 2).sum(-1)
    f = (r2 + big ** 2 - small ** 2) ** 2 - 4 * big ** 2 * (r[..., 0] ** 2 + r[..., 1] ** 2)
    if skip > 0:
        return ((f < -1e-6) & (s > skip)[None, :]).any(axis=1)
    return (f < 0).any(axis=1)


def test_torus_silhouette_visibility_matches_the_exact_torus():
    from irilike.illustrate.silhouette import surface_silhouette, view_direction
    srf = _torus_surface()
    m = rot_axis(0, -55.0) @ rot_axis(2, 20.0)
    mesh = ts.surface_triangles(srf, 32)
    tris, _ = fan_triangles(mesh.verts @ m[:3, :3], mesh.offsets, mesh.index)
    sp, so = surface_silhouette(srf, view_direction(m), samples=64)
    vis = classify_visibility(sp @ m[:3, :3], so, tris, contour=np.ones(len(so) - 1, bool))
    a = np.concatenate([vis.points[vis.offsets[i]:vis.offsets[i + 1] - 1] for i in range(vis.n_pieces)])
    b = np.concatenate([vis.points[vis.offsets[i] + 1:vis.offsets[i + 1]] for i in range(vis.n_pieces)])
    h = np.repeat(vis.hidden, np.diff(vis.offsets) - 1)
    wgt = np.linalg.norm(b - a, axis=1)
    mid = 0.5 * (a + b) @ np.linalg.inv(m[:3, :3])
    # the ray from a contour point grazes its own surface: march from a little way out
    ref = _exact_torus_hidden(mid, m, skip=0.02)
    assert 0.02 < wgt[ref].sum() / wgt.sum() < 0.2       # some of the inner contour is hidden
    assert wgt[h == ref].sum() / wgt.sum() > 0.985        # measured 99.1 %
