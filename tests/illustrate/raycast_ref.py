"""Test helper: how right the hidden-line stage is on a scene, by a ray cast.

The stage runs with hidden lines kept ("thin"), so every piece of every line is
in its output, marked hidden or not.  Two points of each output segment are
tested against a much finer tessellation of the same scene in view space (the
true surfaces at 512 x 512 samples a patch, the polygons as they are), with
Embree through trimesh: a point is visible when no sheet of the scene lies in
front of its own sheet along the view direction (z in view space, perspective
included: the view map is projective); see ``truly_visible``.

``errors`` returns the share of the drawn visible length that is hidden in
truth and the share of the truly visible length drawn hidden.
"""
from __future__ import annotations

from dataclasses import dataclass

import embreex  # noqa: F401  (trimesh casts the rays with it: the test extra)
import numpy as np
import trimesh

from irilike.geom import nurbs as nb
from irilike.geom import tessellate as ts
from irilike.illustrate.occluders import fan_triangles
from irilike.illustrate.options import IllustrtOptions
from irilike.illustrate.pipeline import illustrt_stage
from irilike.illustrate.polylines import FLAG_HIDDEN, FLAG_OFFSURFACE, FLAG_SILHOUETTE
from irilike.illustrate.view import scene_matrix, to_view
from irilike.model.geom import POLYGONS, PolyObj, Surface, TrimSurface
from irilike.model.values import IritList, walk

DELTA = 2e-3
OWN = 1e-2
REF_SAMPLES = 64


@dataclass
class Errors:
    wrong_visible: float       # of the drawn visible length, hidden in truth
    missing_visible: float     # of the truly visible length, drawn hidden
    visible_length: float      # drawn visible length (view units)
    hidden_length: float       # drawn hidden length
    wrong_silhouette: float    # the same two for silhouette pieces alone
    missing_silhouette: float

    def __str__(self) -> str:
        return (f"wrong visible {100 * self.wrong_visible:.2f} %, missing visible "
                f"{100 * self.missing_visible:.2f} % (silhouettes {100 * self.wrong_silhouette:.2f} / "
                f"{100 * self.missing_silhouette:.2f} %), drawn {self.visible_length:.2f} visible, "
                f"{self.hidden_length:.2f} hidden")


def reference_mesh(scene: IritList, m: np.ndarray, samples: int = REF_SAMPLES) -> trimesh.Trimesh:
    """The scene's opaque faces, finely, in view space."""
    tris = []
    for leaf, _ in walk(scene):
        if isinstance(leaf, TrimSurface):
            t = trimmed_reference(leaf, 4 * samples)
        elif isinstance(leaf, Surface):
            mesh = ts.surface_triangles(leaf, samples)
            t, _ = fan_triangles(mesh.verts, mesh.offsets, mesh.index)
        elif isinstance(leaf, PolyObj) and leaf.kind == POLYGONS and leaf.n_records:
            t, _ = fan_triangles(leaf.verts, leaf.offsets, leaf.index)
        else:
            continue
        tris.append(to_view(m, t.reshape(-1, 3)).reshape(-1, 3, 3))
    all_t = np.concatenate(tris)
    return trimesh.Trimesh(all_t.reshape(-1, 3), np.arange(3 * len(all_t)).reshape(-1, 3), process=False)


def _winding(pts: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Winding numbers of points about a closed polygon, by summed angles (a way of
    its own, not the even-odd crossing count the drawing uses)."""
    out = np.zeros(len(pts), dtype=int)
    for s in range(0, len(pts), 4096):
        d = ring[None, :, :] - pts[s:s + 4096, None, :]
        ang = np.arctan2(d[..., 1], d[..., 0])
        step = (np.diff(ang, axis=1) + np.pi) % (2 * np.pi) - np.pi
        out[s:s + 4096] = np.rint(step.sum(axis=1) / (2 * np.pi)).astype(int)
    return out


def trimmed_reference(leaf: TrimSurface, n: int) -> np.ndarray:
    """(T, 3, 3) triangles of a trimmed surface: an n x n grid of its parameter domain,
    the cells whose centres the loops wind around an odd number of times."""
    from irilike.geom.trim import loop_polygons
    srf = leaf.surface
    u0, u1, v0, v1 = nb.surface_domain(srf)
    u, v = np.linspace(u0, u1, n + 1), np.linspace(v0, v1, n + 1)
    grid = nb.pad3(nb.surface_grid(srf, u, v))            # (n+1, n+1, 3): [v, u]
    cu, cv = np.meshgrid((u[:-1] + u[1:]) / 2, (v[:-1] + v[1:]) / 2)
    centre = np.stack([cu.reshape(-1), cv.reshape(-1)], axis=1)
    wind = np.zeros(len(centre), dtype=int)
    for ring in loop_polygons(leaf):
        wind += np.abs(_winding(centre, ring))
    keep = (wind % 2 == 1).reshape(n, n)
    j, i = np.nonzero(keep)
    a, b, c, d = grid[j, i], grid[j, i + 1], grid[j + 1, i + 1], grid[j + 1, i]
    return np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])


def truly_visible(mesh: trimesh.Trimesh, pts: np.ndarray, size: float,
                  contour: np.ndarray | None = None) -> np.ndarray:
    """Per view-space point: nothing lies in front of its own sheet at its (x, y).

    A ray comes down from above the scene through each point and meets every sheet
    there; the sheet the point lies on is the hit nearest to it in depth (within
    OWN of the scene's size; none near: the point is just off its sheet's outline, and
    its own depth counts), and the point is hidden when another hit lies more than
    DELTA of the scene's size in front of that.  A point on a contour (``contour``)
    lies where its sheet folds over, with a layer of it just in front wherever the
    traced contour's chords cut inside the outline: it is visible when a ray toward
    the viewer from just above it or just beside it (DELTA away, in eight
    directions) meets nothing."""
    # the two hits nearest the viewer settle it: the first when it is not in front of the
    # point, or when it is farther in front than its own sheet can be; else the next one
    # down tells whether the first is the point's own sheet (the nearest to it)
    n = len(pts)
    top = float(mesh.vertices[:, 2].max()) + 1.0
    z1 = _first_hit_z(mesh, pts[:, :2], np.full(n, top))
    dz1 = z1 - pts[:, 2]
    hidden = dz1 > OWN * size
    check = np.flatnonzero((dz1 > DELTA * size) & ~hidden)
    if len(check):
        z2 = _first_hit_z(mesh, pts[check, :2], z1[check] - 1e-9 * size)
        hidden[check] = np.abs(z2 - pts[check, 2]) < dz1[check]
    if contour is not None and contour.any():
        c = np.flatnonzero(contour)
        hidden[c] = ~_seen_from_beside(mesh, pts[c], DELTA * size)
    return ~hidden


def _first_hit_z(mesh: trimesh.Trimesh, xy: np.ndarray, z0: np.ndarray) -> np.ndarray:
    """z of the first sheet met going down from (x, y, z0); -inf for none."""
    origins = np.column_stack([xy, z0])
    down = np.tile([0.0, 0.0, -1.0], (len(xy), 1))
    out = np.full(len(xy), -np.inf)
    loc, ray, _ = mesh.ray.intersects_location(origins, down, multiple_hits=False)
    out[ray] = loc[:, 2]
    return out


def _seen_from_beside(mesh: trimesh.Trimesh, pts: np.ndarray, d: float) -> np.ndarray:
    """Per point: a ray toward the viewer from just above it or from just beside it meets
    nothing."""
    ang = np.arange(8) * (np.pi / 4)
    offs = np.concatenate([[[0.0, 0.0, d]], np.stack([np.cos(ang) * d, np.sin(ang) * d,
                                                      np.full(8, 0.25 * d)], axis=1)])
    up = np.tile([0.0, 0.0, 1.0], (len(pts), 1))
    seen = np.zeros(len(pts), dtype=bool)
    for o in offs:                       # nine rays a point, each batch one Embree call
        todo = np.flatnonzero(~seen)
        if not len(todo):
            break
        hit = mesh.ray.intersects_any(pts[todo] + o, up[todo])
        seen[todo[~hit]] = True
    return seen


def errors(scene: IritList, opts: IllustrtOptions, samples: int = REF_SAMPLES) -> Errors:
    """Run the stage (hidden lines kept) and compare every piece with the ray cast."""
    from dataclasses import replace
    m = scene_matrix(scene)
    d = illustrt_stage(scene, replace(opts, hidden="thin"))
    ps = d.ps
    line = ps.is_line() & ((ps.flags & FLAG_OFFSURFACE) == 0)
    st = ps.segment_starts(line)
    rec = ps.segment_records(line)
    a, b = ps.points[st], ps.points[st + 1]
    seglen = np.hypot(*(b[:, :2] - a[:, :2]).T)
    t = np.array([0.5])
    p = (a[:, None] * (1 - t)[None, :, None] + b[:, None] * t[None, :, None]).reshape(-1, 3)
    w = np.repeat(seglen / len(t), len(t))
    hid = np.repeat((ps.flags[rec] & FLAG_HIDDEN) != 0, len(t))
    sil = np.repeat((ps.flags[rec] & FLAG_SILHOUETTE) != 0, len(t))
    mesh = reference_mesh(scene, m, samples)
    size = float(np.ptp(mesh.vertices[:, :2], axis=0).max())
    vis = truly_visible(mesh, p, size, sil)

    def shares(sel: np.ndarray) -> tuple[float, float]:
        dv = w[sel & ~hid].sum()
        tv = w[sel & vis].sum()
        return (float(w[sel & ~hid & ~vis].sum() / dv) if dv else 0.0,
                float(w[sel & hid & vis].sum() / tv) if tv else 0.0)

    wv, mv = shares(np.ones(len(p), dtype=bool))
    ws, ms = shares(sil)
    return Errors(wv, mv, float(w[~hid].sum()), float(w[hid].sum()), ws, ms)
