"""The primitives as freeform surfaces (IRIT's iritstate("PrimType", 1)).

Each is built along the Z axis from circles (exact rational ones, or with
``rational`` False the cubic polynomial approximation of :func:`pcircle`) and
then placed: the local Z axis along the primitive's direction, its origin at
the centre.  A cap is one more row of the surface, the circle shrunk to its
centre, so a capped cylinder or cone is still one surface, as in IRIT.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from ...model.geom import Curve, Surface
from ...model.transform import rot_axis, scale, transform, translate
from .. import nurbs as nb
from .base import FreeformError
from .construct import circle, pcircle, sfromcrvs, surfprev, surfrev
from .ops import cregion


def _circle(r: float, z: float, rational: bool) -> Curve:
    c = circle((0.0, 0.0, 0.0), r) if rational else pcircle((0.0, 0.0, 0.0), r, joints=True)
    return transform(c, translate((0.0, 0.0, z))) if z else c


def _centre(r: float, z: float, rational: bool) -> Curve:
    """The circle shrunk to its centre (a cap's inner row), the same curve type."""
    return transform(_circle(r, 0.0, rational), scale((0.0, 0.0, 0.0)) @ translate((0.0, 0.0, z)))


def _placement(center: Any, direction: Any) -> np.ndarray:
    """The matrix taking local Z to ``direction``'s unit vector and the origin to ``center``."""
    z = np.asarray(direction, dtype=np.float64)
    ln = float(np.linalg.norm(z))
    if ln == 0.0:
        raise FreeformError("the direction is the zero vector", 1)
    z = z / ln
    helper = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = x, y, z       # row vectors: p' = p M
    m[3, :3] = np.asarray(center, dtype=np.float64)
    return m


def _rows(rows: list[Curve], center: Any, direction: Any) -> Surface:
    s = sfromcrvs(rows, 2, nb.KV_OPEN)
    return transform(s, _placement(center, direction))


def cylinder(center: Any, direction: Any, r: float, caps: int, rational: bool) -> Surface:
    """The side of a cylinder, with a bottom (caps 1), top (2) or both (3) cap rows."""
    h = float(np.linalg.norm(np.asarray(direction, dtype=np.float64)))
    return con2(center, direction, r, r, caps, rational, h)


def con2(center: Any, direction: Any, r1: float, r2: float, caps: int, rational: bool,
         h: float | None = None) -> Surface:
    """A truncated cone from radius r1 at the centre to r2 at centre + direction."""
    if h is None:
        h = float(np.linalg.norm(np.asarray(direction, dtype=np.float64)))
    rows = [_circle(r1, 0.0, rational), _circle(r2, h, rational)]
    if caps & 1 and r1 > 0:
        rows.insert(0, _centre(r1, 0.0, rational))
    if caps & 2 and r2 > 0:
        rows.append(_centre(r2, h, rational))
    return _rows(rows, center, direction)


def cone(center: Any, direction: Any, r: float, caps: int, rational: bool) -> Surface:
    """A cone of base radius r at the centre and apex at centre + direction."""
    h = float(np.linalg.norm(np.asarray(direction, dtype=np.float64)))
    rows = [_circle(r, 0.0, rational), _centre(r, h, rational)]
    if caps:
        rows.insert(0, _centre(r, 0.0, rational))
    return _rows(rows, center, direction)


def sphere(center: Any, r: float, rational: bool) -> Surface:
    """The sphere: a half circle (south pole to north pole, x >= 0) revolved about Z."""
    half = cregion(_circle(r, 0.0, rational), 0.0, 2.0)           # 0..180 degrees in XY
    prof = transform(half, rot_axis(2, -90.0) @ rot_axis(0, 90.0))  # x >= 0, z from -r to r
    s = surfrev(prof) if rational else surfprev(prof)
    return transform(s, translate(center))


def torus(center: Any, normal: Any, rmajor: float, rminor: float, rational: bool) -> Surface:
    """The torus about ``normal`` through ``center``: the tube circle revolved about Z."""
    tube = transform(_circle(rminor, 0.0, rational), rot_axis(0, 90.0) @ translate((rmajor, 0.0, 0.0)))
    s = surfrev(tube) if rational else surfprev(tube)
    return transform(s, _placement(center, normal))


def box(corner: Any, dx: float, dy: float, dz: float) -> list[Surface]:
    """The six faces of an axis-parallel box as bilinear Bezier patches."""
    x0, y0, z0 = (float(c) for c in np.asarray(corner, dtype=np.float64)[:3])
    x1, y1, z1 = x0 + dx, y0 + dy, z0 + dz

    def quad(a: tuple, b: tuple, c: tuple, d: tuple) -> Surface:
        return Surface((2, 2), "E3", np.array([[a, b], [d, c]], dtype=np.float64))

    return [quad((x1, y0, z0), (x0, y0, z0), (x0, y1, z0), (x1, y1, z0)),   # bottom
            quad((x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)),   # top
            quad((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)),   # front
            quad((x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1)),   # back
            quad((x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1)),   # left
            quad((x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1))]   # right
