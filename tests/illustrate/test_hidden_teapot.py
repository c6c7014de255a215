"""Hidden isocurves of the Utah teapot, through the whole illustrt stage, against a ray
cast from the true surface (trimesh with Embree, on a much finer tessellation)."""
from __future__ import annotations

import functools
import io

import embreex  # noqa: F401  (trimesh casts the reference rays with it: the test extra)
import numpy as np
import pytest
import trimesh

from irilike.geom import nurbs as nb
from irilike.geom import tessellate as ts
from irilike.illustrate.facing import split_at_contour, view_facing
from irilike.illustrate.occluders import fan_triangles
from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.pipeline import illustrt_stage
from irilike.illustrate.polylines import FLAG_HIDDEN
from irilike.illustrate.view import scene_matrix, to_view
from irilike.model.geom import Surface
from irilike.model.transform import rot_axis
from irilike.model.values import IritList, Matrix, walk


@functools.lru_cache(maxsize=1)
def _teapot_patches() -> tuple[Surface, ...]:
    from irilike.lang.state import State
    from irilike.library.setup import new_interpreter
    interp = new_interpreter(State(out=io.StringIO()))
    interp.run_text('include("teapot.irs");', "<t>")
    return tuple(leaf for leaf, _ in walk(interp.state.get("teapot")) if isinstance(leaf, Surface))


def _scene_records(patches: tuple[Surface, ...], opts: IllustrtOptions, m: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The isocurves as the scene cuts them at contours, with (u, v, patch) per point:
    (object-space points (P, 3), offsets, (P, 3) u, v, patch)."""
    iso, ns = opts.isolines[0], int(opts.samples)
    pts, uvk, offs, base = [], [], [0], 0
    for k, srf in enumerate(patches):
        p, o = ts.surface_isocurves(srf, iso, iso, ns)
        uv = ts.isocurve_params(srf, iso, iso, ns)
        n = ts.surface_normals(srf, uv[:, 0], uv[:, 1]) * ts.surface_orientation(srf)[1]
        x, o, _ = split_at_contour(np.concatenate([p, uv, np.full((len(p), 1), k)], axis=1), o,
                                   view_facing(p, n, m))
        pts.append(x[:, :3])
        uvk.append(x[:, 3:])
        offs.extend((o[1:] + base).tolist())
        base += len(x)
    return np.concatenate(pts), np.asarray(offs, dtype=np.int64), np.concatenate(uvk)


def _arc(points: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Per point, the projected arc length from the first point of the first record,
    records laid end to end."""
    d = np.zeros(len(points))
    d[1:] = np.hypot(*np.diff(points[:, :2], axis=0).T)
    d[offsets[:-1][np.diff(offsets) > 0]] = 0.0
    return np.cumsum(d)


# (view angles about z then x, least agreement, most wrongly hidden); measured: 99.60 %
# and 0.26 % from above at a slant, 99.46 % and 0.75 % exactly from the side, where the
# patches' seams lie on the contour (edge-on isocurves); six more views gave 99.0-99.8 %
VIEWS = [((-35.0, -62.0), 0.995, 0.004), ((0.0, -90.0), 0.993, 0.01)]


@pytest.mark.parametrize("angles,least,most_wrong", VIEWS)
def test_teapot_isocurves_match_a_ray_cast_from_the_true_surface(angles, least, most_wrong):
    patches = _teapot_patches()
    assert len(patches) == 32
    view = Matrix(rot_axis(2, angles[0]) @ rot_axis(0, angles[1]))
    view.name = "VIEW_MAT"
    scene = IritList([view] + list(patches))
    opts = IllustrtOptions(isolines=(4, 4, 4), samples=32, trim=0, hidden="thin")
    m = scene_matrix(scene)
    ps = illustrt_stage(scene, opts).ps
    # the output pieces, in order, lay the scene's records end to end again
    src, src_off, uvk = _scene_records(patches, opts, m)
    src_v = to_view(m, src)
    a_src, a_out = _arc(src_v, src_off), _arc(ps.points, ps.offsets)
    assert abs(a_src[-1] - a_out[-1]) < 1e-4 * a_src[-1]
    st = ps.segment_starts()
    rec = ps.segment_records()
    seglen = a_out[st + 1] - a_out[st]
    t = np.array([0.25, 0.75])
    at = (a_out[st, None] * (1 - t) + a_out[st + 1, None] * t).reshape(-1)
    u = np.interp(at, a_src, uvk[:, 0])
    v = np.interp(at, a_src, uvk[:, 1])
    patch = uvk[np.clip(np.searchsorted(a_src, at), 0, len(a_src) - 1), 2].astype(int)
    ok = np.abs(np.interp(at, a_src, uvk[:, 2]) - patch) < 1e-9    # not across two patches
    # the true surface points and their normals, turned to the viewer
    S, N = np.zeros((len(at), 3)), np.zeros((len(at), 3))
    for k, srf in enumerate(patches):
        sel = patch == k
        if sel.any():
            S[sel] = nb.pad3(nb.surface_eval(srf, u[sel], v[sel]))
            N[sel] = ts.surface_normals(srf, u[sel], v[sel])
    Sv = to_view(m, S)
    Nv = N @ np.linalg.inv(m[:3, :3]).T
    Nv /= np.linalg.norm(Nv, axis=1)[:, None]
    grazing = np.abs(Nv[:, 2]) < 0.005
    Nv *= np.where(Nv[:, 2] >= 0, 1.0, -1.0)[:, None]
    fine = []
    for srf in patches:
        mesh = ts.surface_triangles(srf, 64)
        fine.append(fan_triangles(to_view(m, mesh.verts), mesh.offsets, mesh.index)[0])
    fine = np.concatenate(fine)
    tm = trimesh.Trimesh(fine.reshape(-1, 3), np.arange(3 * len(fine)).reshape(-1, 3),
                         process=False)
    # off the surface a hair, on the viewer's side of it, then straight to the viewer
    origin = Sv + 3e-4 * float(np.ptp(Sv, axis=0).max()) * Nv
    up = np.tile([0.0, 0.0, 1.0], (len(origin), 1))
    ref = tm.ray.intersects_any(origin, up)
    # a point on (or at a degree of) the contour sees the viewer from one side of the
    # surface or the other: hidden only if from neither
    other = Sv - 3e-4 * float(np.ptp(Sv, axis=0).max()) * Nv
    ref &= ~grazing | tm.ray.intersects_any(other, up)
    ours = np.repeat((ps.flags[rec] & FLAG_HIDDEN) != 0, len(t))
    w = np.repeat(seglen, len(t)) * ok
    agree = w[ours == ref].sum() / w.sum()
    wrong = w[ours & ~ref].sum() / w[~ref].sum()
    assert ref.any() and not ref.all()
    assert agree > least, agree
    assert wrong < most_wrong, wrong
