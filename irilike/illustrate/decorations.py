"""Decorations added to a scene: speed lines (Algorithm 4) and heat waves.

Both are built in object space from an object's vertices (polygonal objects)
or the points of its drawn lines (curves, surfaces), before the view transform, with a
seeded generator so the same seed gives the same drawing.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from ..lang.errors import IritError
from ..model.geom import Curve, PolyObj, Surface
from ..model.values import ptype_dim, ptype_rational


def anchor_points(leaf: Any) -> np.ndarray:
    """Corners of a polygonal object's polygons (a vertex once per polygon) or the
    Euclidean control points of a freeform."""
    if isinstance(leaf, PolyObj):
        return leaf.verts[leaf.index] if len(leaf.index) else np.zeros((0, 3))
    if isinstance(leaf, (Curve, Surface)):
        c = leaf.ctlpts.reshape(-1, leaf.ctlpts.shape[-1])
        dim = min(ptype_dim(leaf.ptype), 3)
        out = np.zeros((len(c), 3))
        if ptype_rational(leaf.ptype):
            w = c[:, :1]
            w = np.where(w == 0, 1.0, w)
            out[:, :dim] = c[:, 1:1 + dim] / w
        else:
            out[:, :dim] = c[:, :dim]
        return out
    return np.zeros((0, 3))


def _floats(text: Any, n: int, what: str, name: str | None) -> list[float]:
    if not isinstance(text, str):
        raise IritError(f"attribute {what} of object '{name}' must be a string of {n} numbers")
    parts = [p for p in text.replace(";", ",").split(",") if p.strip()]
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise IritError(f"attribute {what} of object '{name}' must hold {n} comma separated numbers") from None
    if len(vals) != n or not all(np.isfinite(vals)):
        raise IritError(f"attribute {what} of object '{name}' must hold {n} comma separated numbers")
    return vals


def speed_lines(anchors: np.ndarray, prob: float, direction: np.ndarray, length: float,
                dist: float, len_rand: float, dist_rand: float,
                rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Algorithm 4: for each anchor, with probability ``prob``, a segment along ``direction``.

    Returns (points (2k, 3), offsets (k + 1,)).
    """
    d = np.asarray(direction, dtype=np.float64)
    n = np.linalg.norm(d)
    if n == 0 or len(anchors) == 0:
        return np.zeros((0, 3)), np.zeros(1, np.int64)
    d = d / n
    u = rng.random(len(anchors))
    r1 = rng.uniform(-1.0, 1.0, len(anchors))
    r2 = rng.uniform(-1.0, 1.0, len(anchors))
    keep = u < prob
    p = anchors[keep]
    p1 = p + d * (dist + dist_rand * r1[keep])[:, None]
    p2 = p1 + d * (length + len_rand * r2[keep])[:, None]
    k = len(p)
    pts = np.empty((2 * k, 3))
    pts[0::2] = p1
    pts[1::2] = p2
    return pts, np.arange(0, 2 * k + 1, 2, dtype=np.int64)


# A heat wave: one small open quadratic B-spline (our own shape) that flickers from
# side to side as it rises, about a tenth of its length sideways and six tenths up,
# scaled by the wave's length; all waves are this curve moved and scaled, so it is
# sampled once.
_WAVE_CTL = np.array([[0.0, 0.0, 0.0], [0.08, 0.02, 0.15], [-0.03, 0.05, 0.28], [0.06, 0.0, 0.42],
                      [-0.01, 0.04, 0.52], [0.04, 0.02, 0.60]])
_WAVE_SAMPLES = 40


def _wave_template() -> np.ndarray:
    """(S, 3) points of the unit heat wave."""
    from ..geom import nurbs as nb
    from ..geom.freeform import cbspline
    from ..model.values import CtlPt
    crv = cbspline(3, [CtlPt("E3", list(p)) for p in _WAVE_CTL], nb.KV_OPEN)
    t0, t1 = nb.curve_domain(crv)
    return nb.pad3(nb.curve_eval(crv, np.linspace(t0, t1, _WAVE_SAMPLES)))


def heat_waves(anchors: np.ndarray, prob: float, length: float, dist: float,
               len_rand: float, dist_rand: float,
               rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A flickering curve rising along +Z above each anchor chosen with probability
    ``prob``, starting ``dist`` (give or take ``dist_rand``) above it, ``length`` (give
    or take ``len_rand``) long."""
    if len(anchors) == 0:
        return np.zeros((0, 3)), np.zeros(1, np.int64)
    u = rng.random(len(anchors))
    r1 = rng.uniform(-1.0, 1.0, len(anchors))
    r2 = rng.uniform(-1.0, 1.0, len(anchors))
    keep = u <= prob
    p = anchors[keep]
    ln = (length + len_rand * r1[keep])[:, None, None]
    ds = dist + dist_rand * r2[keep]
    tpl = _wave_template()[None]                          # (1, S, 3)
    base = p.copy()
    base[:, 2] += ds
    pts = (base[:, None, :] + tpl * ln).reshape(-1, 3)
    k = len(p)
    return pts, np.arange(0, k * _WAVE_SAMPLES + 1, _WAVE_SAMPLES, dtype=np.int64)


def object_decorations(leaf: Any, attrs: dict, name: str | None, rng: np.random.Generator,
                       anchors: np.ndarray | None = None) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """Speed and heat waves requested by an object's attributes, rising from ``anchors``
    (object space; default ``anchor_points``).  As IRIT's illustrt does, a freeform's
    waves rise from the points of the lines it is drawn with (its isocurves as sampled),
    a polygonal object's from every polygon's corners.

    Returns a list of (points, offsets, width) in object space.
    """
    out = []

    def get(key: str) -> Any:
        item = attrs.get(key)
        return None if item is None else item[1]

    if (v := get("speedwave")) is not None:
        g, dx, dy, dz, ln, ds, lr, dr, w = _floats(v, 9, "SpeedWave", name)
        anchors = anchor_points(leaf) if anchors is None else anchors
        pts, off = speed_lines(anchors, g, np.array([dx, dy, dz]), ln, ds, lr, dr, rng)
        out.append((pts, off, w))
    if (v := get("speed")) is not None:
        vec = getattr(v, "xyz", None)
        if vec is None:
            raise IritError(f"attribute speed of object '{name}' must be a vector")
        anchors = anchor_points(leaf) if anchors is None else anchors
        if len(anchors):
            size = float(np.linalg.norm(anchors.max(axis=0) - anchors.min(axis=0))) or 1.0
            speed = float(np.linalg.norm(vec)) or 1.0
            ln = 0.3 * size * min(speed, 3.0)
            # lines trail behind the motion
            pts, off = speed_lines(anchors, 0.3, -np.asarray(vec), ln, 0.1 * size, 0.3 * ln,
                                   0.05 * size, rng)
            out.append((pts, off, 0.004))
    if (v := get("heatwave")) is not None:
        g, ln, ds, lr, dr, w = _floats(v, 6, "HeatWave", name)
        anchors = anchor_points(leaf) if anchors is None else anchors
        pts, off = heat_waves(anchors, g, ln, ds, lr, dr, rng)
        out.append((pts, off, w))
    return out
