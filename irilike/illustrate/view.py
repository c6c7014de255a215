"""The view: which matrices a scene carries and how points go to view space.

View space: x, y in about [-1, 1] map to the page; larger z is nearer the viewer.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from ..lang.errors import IritError
from ..model.values import IritList, Matrix

# IRIT's default isometric view (LANGUAGE.md section 5), row-vector form.
ISOMETRIC = np.array([[-0.707107, -0.408248, 0.577350, 0.0],
                      [0.707107, -0.408248, 0.577350, 0.0],
                      [0.0, 0.816496, 0.577350, 0.0],
                      [0.0, 0.0, 0.0, 1.0]])


def find_view_matrices(value: Any) -> tuple[np.ndarray | None, np.ndarray | None]:
    """VIEW_MAT and PRSP_MAT matrices found (by name) anywhere in a value tree."""
    view = prsp = None
    stack = [value]
    while stack:
        v = stack.pop()
        if isinstance(v, IritList):
            stack.extend(reversed(v.items))
        elif isinstance(v, Matrix) and v.name:
            key = v.name.lower()
            if key == "view_mat" and view is None:
                view = v.m
            elif key == "prsp_mat" and prsp is None:
                prsp = v.m
    return view, prsp


def scene_matrix(value: Any, default_view: np.ndarray | None = None,
                 unit: bool = False) -> np.ndarray:
    """The 4x4 matrix taking the scene to view space: view, then perspective if given."""
    if unit:
        return np.eye(4)
    view, prsp = find_view_matrices(value)
    if view is None:
        view = ISOMETRIC if default_view is None else default_view
    return view @ prsp if prsp is not None else view


def to_view(m: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """(N, 3) points through a row-vector 4x4 matrix, divided by w when projective."""
    if len(pts) == 0:
        return np.zeros((0, 3))
    # explicit multiply-adds: a BLAS call on (N, 3) x (3, 4) is slower than this
    # (inf * 0 of a huge input gives NaN quietly: the drawing check reports it)
    with np.errstate(invalid="ignore", over="ignore"):
        h = pts[:, 0:1] * m[0] + pts[:, 1:2] * m[1] + pts[:, 2:3] * m[2] + m[3]
    w = h[:, 3:4]
    if np.all(m[:, 3] == [0.0, 0.0, 0.0, 1.0]):
        return np.ascontiguousarray(h[:, :3])
    # a point at or behind the eye has no image (it would come out mirrored, far off the
    # page): the perspective puts the eye inside or in front of the scene
    bad = ~(w[:, 0] > 1e-9)
    if np.any(bad & np.isfinite(w[:, 0])):
        raise IritError(f"the perspective's eye is inside or in front of the scene: {int(bad.sum())} "
                        "of its points lie at or behind the eye; move the eye farther away "
                        "(prsp_mat) or the scene (view_mat)")
    return np.ascontiguousarray(h[:, :3] / w)


def mirrors(m: np.ndarray) -> bool:
    """Whether a row-vector 4x4 view matrix turns space over (what is counter-clockwise
    seen from the viewer comes out clockwise): the sign of its determinant, which for
    a projective matrix is that of its map's Jacobian (det / w^4) wherever w != 0."""
    return bool(np.linalg.det(np.asarray(m, dtype=np.float64)) < 0)
