"""Shared test helpers: run scripts in-process, locate IRIT's sample data, Ghostscript.

A plain module (tests/ is on pytest's pythonpath), not conftest.py: several
directories have a conftest of their own, and importing one by name picks
whichever pytest loaded first.
"""
from __future__ import annotations

import io
import os
import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED_DATA = REPO.parent / "shared" / "data"
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")


def run(src: str, *, init: bool = True) -> str:
    """Run source text in a fresh interpreter and return what it printed."""
    from irilike.lang.state import State
    from irilike.library.setup import new_interpreter
    out = io.StringIO()
    interp = new_interpreter(State(out=out, err=out), load_init=init)
    interp.run_text(src, "<test>")
    return out.getvalue()


def need_shared_data() -> Path:
    """The directory of IRIT's sample files; skip (or fail under CI) when absent."""
    if not SHARED_DATA.is_dir():
        if IN_CI:
            pytest.fail(f"IRIT sample data missing at {SHARED_DATA} (required under CI)")
        pytest.skip(f"IRIT sample data not found at {SHARED_DATA}")
    return SHARED_DATA


def need_tool(command: str, package: str) -> str:
    """The path of an external program; skip (or fail under CI, which installs it) when absent."""
    path = shutil.which(command)
    if path is None:
        if IN_CI:
            pytest.fail(f"{command} (Debian {package}) is required under CI but was not found")
        pytest.skip(f"{command} (Debian {package}) not installed")
    return path


def need_gs() -> str:
    """The Ghostscript executable; skip (or fail under CI) when absent."""
    return need_tool("gs", "ghostscript")


def as_read_back(p):
    """What a data file's round trip gives back for the polygon object ``p``, whose
    index lists one vertex per corner: the file holds each polygon reversed (IRIT's
    order), and the reader turns back each polygon whose PLANE agrees with its order
    (a polygon is oriented by its PLANE, as IRIT does), so a polygon whose plane
    disagrees with its vertex order comes back reversed; negative zeros of planes and
    normals come back as zeros."""
    import numpy as np

    from irilike.geom import polyops
    if p.kind != "polygons" or p.n_records == 0:
        return p
    w = polyops.to_irit_orientation(p)
    w.verts, w.index = p.verts[w.index], np.arange(len(w.index))
    if w.corner_attrs is not None and not w.corner_attrs:
        w.corner_attrs = None
    return polyops.from_irit_orientation(w)


def same_value(a, b, where: str = "value") -> str | None:
    """None when ``a`` and ``b`` are the same value exactly (type, name, attributes and every
    array, element for element), else where they first differ; functions compare by source."""
    import numpy as np

    from irilike.io.workspace import saved_class
    ta, tb = type(a), type(b)
    if ta is not tb and (saved_class(ta) or ta) is not (saved_class(tb) or tb):
        return f"{where}: {type(a).__name__} vs {type(b).__name__}"
    if isinstance(a, float):
        same = a == b and (a != 0.0 or str(a) == str(b))   # -0.0 is not 0.0
        return None if same else f"{where}: {a!r} vs {b!r}"
    if isinstance(a, (str, int, bool)) or a is None:
        return None if a == b else f"{where}: {a!r} vs {b!r}"
    if isinstance(a, np.ndarray):
        ok = a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b)
        return None if ok else f"{where}: arrays differ ({a.dtype}{a.shape} vs {b.dtype}{b.shape})"
    if isinstance(a, (list, tuple)):
        if len(a) != len(b):
            return f"{where}: {len(a)} vs {len(b)} items"
        for i, (x, y) in enumerate(zip(a, b)):
            d = same_value(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    if isinstance(a, dict):
        if list(a) != list(b):
            return f"{where}: keys {list(a)} vs {list(b)}"
        for k in a:
            d = same_value(a[k], b[k], f"{where}.{k}")
            if d:
                return d
        return None
    if getattr(type(a), "TYPE_NAME", None) == "function":
        return None if a.source == b.source and a.name.lower() == b.name.lower() \
            else f"{where}: function {a.name} {a.source!r} vs {b.name} {b.source!r}"
    slots = [s for c in type(a).__mro__ for s in getattr(c, "__slots__", ()) if not s.startswith("_")]
    if not slots:
        return None if a is b or a == b else f"{where}: {a!r} vs {b!r}"
    for s in slots:
        d = same_value(getattr(a, s, None), getattr(b, s, None), f"{where}.{s}")
        if d:
            return d
    return None
