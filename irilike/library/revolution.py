"""surfrevaxs: a surface of revolution about any axis through the origin (IRIT's
SURFREVAXS), surfrev's about Z carried over by a rotation."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..lang.builtins import P, builtin
from ..lang.errors import IritError
from ..model import transform as tf
from ..model.geom import Curve, PolyObj
from ..model.values import Vector
from .freeform import _surfrev


def axis_frame(axis: np.ndarray) -> np.ndarray:
    """A 4x4 row-vector rotation taking the unit ``axis`` to +Z."""
    a = axis / np.linalg.norm(axis)
    # a helper direction far from the axis gives a well-conditioned first basis vector
    helper = np.eye(3)[int(np.argmin(np.abs(a)))]
    e1 = np.cross(helper, a)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    m = np.eye(4)
    m[:3, :3] = np.stack([e1, e2, a], axis=1)   # p @ m = (p.e1, p.e2, p.a)
    return m


@builtin("surfrevaxs", P("object", (Curve, PolyObj)), P("axis", Vector), group="freeform",
         help="surfrevaxs(obj, axis): like surfrev, the surface of revolution of the curve (or "
              "polygon / polyline) obj, about the line through the origin along axis instead "
              "of Z (counter-clockwise seen from the axis' tip; the profile itself is the "
              "surface's first row).")
def _surfrevaxs(st: Any, obj: Any, axis: Vector) -> Any:
    a = np.asarray(axis.xyz, dtype=np.float64)
    if not np.all(np.isfinite(a)) or not a.any():
        raise IritError("surfrevaxs: the axis must be a non-zero vector", arg=1)
    m = axis_frame(a)
    back = m.T.copy()
    placed = tf.transform(obj, m)
    out = tf.transform(_surfrev(st, placed), back)
    out.attrs = dict(obj.attrs)
    return out
