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
