"""Built-ins that save and load objects: IRIT data files and triangle meshes.

``save("name", obj)`` writes name.itd unless the name ends in a known
extension (.itd, .itd.gz, .stl, .obj, .ply); ``load("name")`` reads it back.
Mesh formats go through irilike.io.mesh, imported only when used.
"""
from __future__ import annotations

import os
import re
from typing import Any

import numpy as np

from ..lang.builtins import ANY, STR, P, builtin
from ..lang.errors import IritError
from ..model.values import IObj, IritList, Matrix, copy_value, walk

_ITD_EXT = (".itd", ".itd.gz")
_MESH_EXT = (".stl", ".obj", ".ply")


def _kind(path: str) -> str | None:
    low = path.lower()
    if low.endswith(_ITD_EXT):
        return "itd"
    if low.endswith(_MESH_EXT):
        return "mesh"
    if low.endswith((".ibd", ".ibd.gz")):
        return "itd"  # irilike's binary form of the same (io/ibd.py)
    return None


def save_path(name: str) -> str:
    """The file a save of ``name`` writes: .itd added when there is no known extension."""
    if not name.strip():
        raise IritError("save: the file name is empty", arg=0)
    return name if _kind(name) else name + ".itd"


def load_path(name: str, script_dir: str | None = None) -> str:
    """The file a load of ``name`` reads: as given, then with .itd / .itd.gz, also
    beside the running script for relative names."""
    if not name.strip():
        raise IritError("load: the file name is empty", arg=0)
    kind = _kind(name)
    cands = [name] if kind else [name + ".itd", name + ".itd.gz", name]
    dirs = [""]
    if script_dir and not os.path.isabs(name):
        dirs.append(script_dir)
    for d in dirs:
        for c in cands:
            p = os.path.join(d, c) if d else c
            if os.path.isfile(p):
                return p
    raise IritError(f"load: no such file '{cands[0]}'", arg=0)


_ARRAYS = ("xyz", "coords", "m", "verts", "planes", "normals", "ctlpts", "knots", "knots_u",
           "knots_v")


def nonfinite_leaf(value: Any) -> str | None:
    """The type name of the first leaf holding infinity or NaN, or None when all is finite."""
    for leaf, _ in walk(value):
        if isinstance(leaf, float):
            if leaf - leaf != 0.0:
                return "number"
            continue
        leaf = getattr(leaf, "surface", leaf)  # a trimmed surface: its surface's arrays
        for attr in _ARRAYS:
            a = getattr(leaf, attr, None)
            if isinstance(a, np.ndarray) and a.dtype.kind == "f" and not np.isfinite(a).all():
                return getattr(leaf, "TYPE_NAME", type(leaf).__name__)
    return None


def check_finite(value: Any, what: str, arg: int | None = None) -> None:
    """Refuse a value with infinite or NaN coordinates before it reaches a file."""
    bad = nonfinite_leaf(value)
    if bad is not None:
        raise IritError(f"{what}: a {bad} has coordinates that are not finite numbers "
                        "(an overflow upstream); nothing was written", arg=arg)


def reports_files(st: Any) -> bool:
    """Whether save, illustrate and friends say what they wrote: iritstate("ReportFiles")
    when set, else in the shell's own statements (a script, also one the shell includes,
    stays quiet: IRIT's scripts write hundreds of files)."""
    v = st.states.get("reportfiles")
    if type(v) is float:
        return bool(v)
    return bool(st.interactive) and not st.include_stack


def report_written(st: Any, text: str) -> None:
    """One line about a file written (or read), when reports_files says so."""
    if reports_files(st):
        print(text, file=st.err)


def file_size(path: str) -> str:
    """A file's size for people ("12.3 kB"), '' when it cannot be read."""
    try:
        n = os.path.getsize(path)
    except OSError:
        return ""
    for unit, k in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= k:
            return f"{n / k:.1f} {unit}"
    return f"{n} bytes"


def describe_counts(value: Any) -> str:
    """What a value holds, counted: "1 object: 96 polygons", "3 objects: 2 curves, 1 surface"."""
    from ..lang.builtins import type_name
    from ..model.geom import Curve, PolyObj, Surface
    leaves = [leaf for leaf, _ in walk(value)]
    polys = {"polygons": 0, "polylines": 0, "points": 0}
    kinds: dict[str, int] = {}
    for leaf in leaves:
        if isinstance(leaf, PolyObj):
            polys[leaf.kind] += leaf.n_records
        key = ("curve" if isinstance(leaf, Curve) else "surface" if isinstance(leaf, Surface)
               else None if isinstance(leaf, PolyObj) else type_name(leaf))
        if key is not None:
            kinds[key] = kinds.get(key, 0) + 1
    parts = [f"{n} {k if n == 1 else k + 's'}" for k, n in kinds.items()]
    parts += [f"{n} {k if n != 1 else k[:-1]}" for k, n in polys.items() if n]
    n = len(leaves)
    return f"{n} object{'s' if n != 1 else ''}" + (f": {', '.join(parts)}" if parts else "")


def _set_view(st: Any, value: Any) -> None:
    """A loaded VIEW_MAT / PRSP_MAT sets the session's view matrices."""
    for leaf, _ in walk(value):
        if isinstance(leaf, Matrix) and leaf.name:
            key = leaf.name.lower()
            if key in ("view_mat", "prsp_mat"):
                st.set(key, copy_value(leaf))


@builtin("save", P("name", STR), P("obj", ANY), group="files",
         help="""save(name, obj): writes obj to a file. An IRIT data file name.itd unless the
         name ends in .itd, .itd.gz (compressed), .ibd (irilike's binary form: the same objects,
         exact and compressed; IRIT's own .ibd files are memory images irilike does not read), or
         a mesh format .stl, .obj or .ply (triangles of a polygonal object). The file is replaced
         atomically: readers never see half of it.""")
def _save(st: Any, name: str, obj: Any) -> None:
    path = save_path(name)
    check_finite(obj, "save", arg=1)  # IRIT data files have no spelling for inf or NaN
    if _kind(path) == "mesh":
        from ..io.mesh import save_mesh

        save_mesh(path, obj)
    else:
        from ..io.itd import save_itd

        try:
            save_itd(path, obj)
        except IritError as e:
            raise IritError(f"save: {e.message}", arg=1 if "cannot write a" in e.message else 0) from None
    report_written(st, f"save: wrote {path} ({file_size(path)}): {describe_counts(obj)}")
    return None


@builtin("load", P("name", STR), group="files",
         help="""load(name): reads objects saved with save or by IRIT. The .itd extension is
         tried when the name has none (then .itd.gz). A file holding one object gives that
         object; several objects give a list whose items keep their names. View matrices in
         the file (VIEW_MAT, PRSP_MAT) also set view_mat and prsp_mat. Objects irilike cannot
         represent yet (models, triangular surfaces, multivariates, instances) are skipped with a
         warning.""")
def _load(st: Any, name: str) -> Any:
    path = load_path(name, getattr(st, "script_dir", None))
    if _kind(path) == "mesh":
        from ..io.mesh import load_mesh

        return load_mesh(path)
    from ..io.itd import load_itd

    warnings: list[str] = []
    objs = load_itd(path, warnings)  # raises before anything reaches the session
    for w in warnings:
        st.warn(w)
    if not objs and not warnings:
        raise IritError(f"load: {path} holds no IRIT data objects (a script is run with "
                        "include, not load)", arg=0)
    value: Any = objs[0] if len(objs) == 1 else IritList(objs)
    _set_view(st, value)
    _define_named_items(st, value)
    return value


_NAME_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _define_named_items(st: Any, value: Any) -> None:
    """As IRIT's load does: the named objects of a loaded list become variables of the
    session too (teapot2's Spout2 after load("teapot2")), replacing a variable of that
    name; constants and unnamed items are left alone."""
    if not isinstance(value, IritList):
        return
    for item in value.items:
        name = getattr(item, "name", None)
        if not isinstance(item, IObj) or not name or not _NAME_RE.fullmatch(name):
            continue
        if name.lower() in ("none", "view_mat", "prsp_mat"):
            continue
        cell = st.cells.get(name.lower())
        if cell is not None and getattr(cell, "const", False):
            continue
        st.set(name, copy_value(item))
