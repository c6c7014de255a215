"""illustrt's output as IRIT data objects (and the files irit2ps reads back).

The draw list becomes a unit VIEW_MAT (the data is in view space already)
followed by one object per run of consecutive records of the same source
object and kind, carrying that object's attributes: polylines (a record
attribute ``widenend`` = 1 start, 2 end marks trimmed ends), point lists, and
filled polygons (attribute ``fill``).  irit2ps reads these through the normal
scene path, so the pipe draws what the one-process command draws.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from ..model.geom import POINTS, POLYGONS, POLYLINES, PolyObj
from ..model.values import Matrix
from .pipeline import Drawing
from .polylines import FLAG_FILL, FLAG_POINT, FLAG_TRIM_END, FLAG_TRIM_START

# attributes consumed by illustrt itself: not passed on to irit2ps
_CONSUMED = {"illustrtshadebg", "speedwave", "heatwave", "illustrtnoprocess", "speed", "halo",
             "num_of_isolines", "crv_resolution"}


def drawing_to_objects(d: Drawing) -> list[Any]:
    """The draw list as data objects, in drawing order."""
    ps = d.ps
    view = Matrix(np.eye(4))
    view.name = "VIEW_MAT"
    out: list[Any] = [view]
    m = ps.n_records
    if m == 0:
        return out
    kind = np.where(ps.flags & FLAG_POINT, 1, np.where(ps.flags & FLAG_FILL, 2, 0))
    brk = np.ones(m, dtype=bool)
    brk[1:] = (ps.obj[1:] != ps.obj[:-1]) | (kind[1:] != kind[:-1])
    starts = np.flatnonzero(brk)
    ends = np.append(starts[1:], m)
    for r0, r1 in zip(starts.tolist(), ends.tolist()):  # one step per output object
        style = d.styles.styles[int(ps.obj[r0])]
        p0, p1 = int(ps.offsets[r0]), int(ps.offsets[r1])
        verts = ps.points[p0:p1]
        offs = ps.offsets[r0:r1 + 1] - p0
        k = int(kind[r0])
        if k == 1:
            obj = PolyObj(POINTS, verts, [0, len(verts)], np.arange(len(verts)))
        elif k == 2:
            obj = PolyObj(POLYGONS, verts, offs, np.arange(len(verts)))
        else:
            fl = ps.flags[r0:r1]
            bits = (np.where(fl & FLAG_TRIM_START, 1, 0) | np.where(fl & FLAG_TRIM_END, 2, 0))
            marked = np.flatnonzero(bits)
            rec_attrs = {int(i): {"widenend": ("widenend", float(bits[i]))} for i in marked} or None
            obj = PolyObj(POLYLINES, verts, offs, np.arange(len(verts)), rec_attrs=rec_attrs)
        obj.name = style.name
        for key, (nm, val) in style.attrs.items():
            if key not in _CONSUMED:
                obj.set_attr(nm, val)
        if k == 2:
            obj.set_attr("fill", 1.0)
            obj.set_attr("gray", float(style.gray))
            if style.rgb is not None:
                obj.set_attr("rgb", "%d,%d,%d" % style.rgb)
        out.append(obj)
    return out


def dumps_objects(objs: list[Any]) -> str:
    """Data-file text of the objects (through irilike.io.itd)."""
    try:
        from ..io.itd import dumps_itd
    except ImportError:
        from ..lang.errors import IritError
        raise IritError("writing IRIT data files is not supported yet (irilike.io.itd has no writer)") from None
    return "".join(dumps_itd(o) for o in objs)
