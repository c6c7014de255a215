"""Shared test helpers: run scripts in-process, locate IRIT's sample data, Ghostscript."""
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


@pytest.fixture
def irun():
    return run


def need_shared_data() -> Path:
    """The directory of IRIT's sample files; skip (or fail under CI) when absent."""
    if not SHARED_DATA.is_dir():
        if IN_CI:
            pytest.fail(f"IRIT sample data missing at {SHARED_DATA} (required under CI)")
        pytest.skip(f"IRIT sample data not found at {SHARED_DATA}")
    return SHARED_DATA


def need_gs() -> str:
    """The Ghostscript executable; skip (or fail under CI) when absent."""
    gs = shutil.which("gs")
    if gs is None:
        if IN_CI:
            pytest.fail("Ghostscript (gs) is required under CI but was not found")
        pytest.skip("Ghostscript (gs) not installed")
    return gs
