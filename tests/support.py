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
