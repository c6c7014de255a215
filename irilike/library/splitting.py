"""splitlst: an object of several polygons, polylines or points as a list of
one-record objects (IRIT's name and result)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ..lang.builtins import ANY, P, builtin
from ..model.geom import PolyObj
from ..model.values import IObj, IritList, copy_value


def split_records(obj: PolyObj) -> list[PolyObj]:
    """One object per record of ``obj``, each with its own compact vertices, its plane,
    normals and the attributes of its record and corners; the object's attributes
    go to every piece."""
    out = []
    offsets = obj.offsets
    for r in range(obj.n_records):     # one object per record: the result's own size
        a, b = int(offsets[r]), int(offsets[r + 1])
        idx = obj.index[a:b]
        piece = PolyObj.from_arrays(
            obj.kind, obj.verts[idx].copy(), np.array([0, b - a], dtype=np.int64),
            np.arange(b - a, dtype=np.int64),
            planes=None if obj.planes is None else obj.planes[r:r + 1].copy(),
            normals=None if obj.normals is None else obj.normals[a:b].copy(),
            internal=None if obj.internal is None else obj.internal[a:b].copy(),
            rec_attrs={0: dict(obj.rec_attrs[r])} if obj.rec_attrs and r in obj.rec_attrs else None,
            corner_attrs={c - a: dict(v) for c, v in obj.corner_attrs.items() if a <= c < b}
            if obj.corner_attrs else None)
        piece.attrs = {k: (n, copy_value(v)) for k, (n, v) in obj.attrs.items()}
        out.append(piece)
    return out


@builtin("splitlst", P("object", ANY), group="lists",
         help="splitlst(obj): the polygons, polylines or points of obj as a list of objects "
              "of one each (splitlst(axes): its polylines); a curve, surface or other single "
              "geometry gives a list of itself; a number, string or list an empty list.")
def _splitlst(st: Any, obj: Any) -> IritList:
    if isinstance(obj, PolyObj):
        return IritList(split_records(obj))
    if isinstance(obj, IObj) and not isinstance(obj, IritList):
        return IritList([copy_value(obj)])
    return IritList([])
