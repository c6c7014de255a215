"""Built-ins of IRIT's compatibility set that have no other home: planeclip,
silhouette, swpsclsrf and viewanim (LANGUAGE.md section 10)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..geom import freeform as ff
from ..geom import nurbs as nb
from ..geom import planeclip as pc
from ..geom import polyops
from ..lang.builtins import ANY, NUM, P, builtin, type_name
from ..lang.errors import IritError
from ..model.geom import POLYGONS, POLYLINES, Curve, PolyObj, Surface
from ..model.values import IritList, Plane, Vector
from .freeform import sweep_frame


@builtin("planeclip", P("object", PolyObj), P("plane", Plane), group="polygons",
         help="planeclip(obj, plane): sorts the polygons of obj by the plane: returns a list of "
              "three objects, the polygons wholly on the positive side, those crossing (or lying "
              "in) the plane, and those on the negative side, with 0 in place of an empty group. "
              "Polygons are not split.")
def _planeclip(st: Any, obj: PolyObj, plane: Plane) -> IritList:
    try:
        parts = pc.plane_clip(obj, plane.xyz)
    except polyops.GeometryError as e:
        raise IritError(f"planeclip: {e}", arg=1 if "plane" in str(e) else 0) from None
    return IritList([0.0 if p is None else p for p in parts])


def _view_dir(v: Any) -> np.ndarray:
    d = np.asarray(v.xyz, dtype=np.float64)
    if not np.all(np.isfinite(d)) or float(np.linalg.norm(d)) == 0.0:
        raise IritError("silhouette: the view direction must be a non-zero vector", arg=1)
    return d / np.linalg.norm(d)


def _polylines(pts: np.ndarray, offs: np.ndarray) -> PolyObj:
    """Chained contour points as one polyline object, pieces joined, points dropped.

    The contour kernel may end pieces where the surface has a knot or seam and
    report a loop shrunk to a point where the normal vanishes (the poles of a
    surface of revolution); IRIT gives whole curves, so pieces that meet are
    joined again and curves of no length are dropped.
    """
    from ..geom.chains import chain_edges

    offs = np.asarray(offs, dtype=np.int64)
    if len(pts) == 0:
        return PolyObj(POLYLINES, np.zeros((0, 3)), np.zeros(1, np.int64), np.zeros(0, np.int64))
    size = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))) or 1.0
    # weld points that agree to a millionth of the size, then re-chain the edges
    _, vid = np.unique(np.round(pts / (1e-6 * size)), axis=0, return_inverse=True)
    vid = vid.reshape(-1)
    counts = np.diff(offs)
    last = np.zeros(len(pts), bool)
    last[offs[1:][counts > 0] - 1] = True
    a, b = vid[:-1][~last[:-1]], vid[1:][~last[:-1]]
    keep = a != b
    coords = np.zeros((int(vid.max()) + 1, 3))
    coords[vid] = pts
    if not keep.any():
        return PolyObj(POLYLINES, np.zeros((0, 3)), np.zeros(1, np.int64), np.zeros(0, np.int64))
    p2, o2 = chain_edges(a[keep], b[keep], coords)
    # a loop around a pole: all its points within a ten-thousandth of the size
    c2 = np.diff(o2)
    hi = np.maximum.reduceat(p2, o2[:-1], axis=0)
    lo = np.minimum.reduceat(p2, o2[:-1], axis=0)
    real = np.linalg.norm(hi - lo, axis=1) > 1e-4 * size
    r2 = np.repeat(np.arange(len(c2)), c2)
    p2 = p2[real[r2]]
    o2 = np.concatenate([[0], np.cumsum(c2[real])])
    return PolyObj(POLYLINES, p2, o2, np.arange(len(p2), dtype=np.int64))


@builtin("silhouette", P("object", ANY), P("view", Vector), P("eps", NUM, 0.01), group="freeform",
         help="silhouette(obj, viewdir, eps): the silhouette curves of a surface or polygonal "
              "object seen along the view direction (where its normal is perpendicular to the "
              "view), as polylines in object space; surfaces are faceted finely enough for the "
              "tolerance eps (smaller gives finer polylines). A list gives a list of results.")
def _silhouette(st: Any, obj: Any, view: Vector, eps: float) -> Any:
    from ..illustrate import silhouette as sil  # lazy: the illustrator's kernels

    d = _view_dir(view)
    if not eps > 0:
        raise IritError("silhouette: the tolerance must be positive", arg=2)
    # tessellation density from the tolerance: the chord error ~ (step)^2, so step ~ sqrt(eps)
    samples = int(np.clip(np.ceil(2.0 / np.sqrt(eps)), 16, 256))

    def one(o: Any) -> Any:
        if isinstance(o, IritList):
            return IritList([one(x) for x in o.items])
        if isinstance(o, Surface):
            # On a tessellation fine for eps: the mesh kernel classifies every facet
            # strictly, which stays robust where the contour runs along a knot line
            # or the normal vanishes (poles), cases the sampled-grid kernel splits up.
            from ..geom import tessellate as ts

            mesh = ts.surface_triangles(o, samples)
            out = _polylines(*sil.polygon_silhouette(mesh, view_dir=d))
        elif isinstance(o, PolyObj) and o.kind == POLYGONS:
            out = _polylines(*sil.polygon_silhouette(o, view_dir=d))
        else:
            raise IritError(f"silhouette: expected a surface or polygons, got a {type_name(o)}", arg=0)
        out.copy_attrs_from(o)
        return out

    return one(obj)


@builtin("swpsclsrf", P("cross", Curve), P("axis", Curve), P("scale", (float, Curve)),
         P("frame", (float, Vector, Curve), 0.0), P("refine", NUM, 0.0), group="freeform",
         help="swpsclsrf(cross, axis, scale, frame, refine): sweeps the cross-section along the "
              "axis like sweepsrf, scaling it by scale, a number or a curve whose domain follows "
              "the axis (a scalar curve gives the scale, an E2 curve its Y coordinate). frame is OFF, "
              "a vector or a curve as in sweepsrf; refine n cuts each knot span of the "
              "axis into n equal parts first so a varying scale is followed closely.")
def _swpsclsrf(st: Any, cross: Curve, axis: Curve, scale: Any, frame: Any, refine: float) -> Surface:
    frame = sweep_frame(frame, "swpsclsrf", 3)
    if not (0 <= refine <= 1000) or refine != int(refine):
        raise IritError("swpsclsrf: refine must be a whole number from 0 to 1000", arg=4)
    try:
        out = ff.swpsclsrf(cross, axis, scale, frame, int(refine))
    except ff.FreeformError as e:
        raise IritError(f"swpsclsrf: {e}", arg=e.arg) from None
    except nb.NurbsError as e:
        raise IritError(f"swpsclsrf: {e}") from None
    out.copy_attrs_from(cross)
    return out


@builtin("viewanim", P("tmin", NUM, 0.0), P("tmax", NUM, 1.0), P("dt", NUM, 0.1), group="display",
         help="viewanim(tmin, tmax, dt): IRIT played the animation of the display list; irilike "
              "has no animated display, so this does nothing and returns at once.")
def _viewanim(st: Any, tmin: float, tmax: float, dt: float) -> None:
    return None
