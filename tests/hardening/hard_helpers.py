"""Shared helpers of the hardening tests: a quiet interpreter and a guarded runner."""
from __future__ import annotations

import io
import resource
from contextlib import contextmanager
from typing import Iterator

from irilike.cli import _Timeout
from irilike.lang.errors import ExitRequest, IritError
from irilike.lang.state import State
from irilike.library.setup import new_interpreter


def quiet_interp():
    """A fresh interpreter whose output goes to string buffers."""
    out, err = io.StringIO(), io.StringIO()
    return new_interpreter(State(out=out, err=err)), out, err


@contextmanager
def memory_cap(extra_bytes: int = 3 << 30) -> Iterator[None]:
    """Cap the address space at the current size plus ``extra_bytes``, so a runaway
    allocation raises MemoryError (which the interpreter reports) instead of taking the
    machine down; the old limit is restored afterwards."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    with open("/proc/self/statm") as fh:
        vsize = int(fh.read().split()[0]) * resource.getpagesize()
    cap = vsize + extra_bytes
    if hard != resource.RLIM_INFINITY:
        cap = min(cap, hard)
    resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def run_guarded(interp, src: str, seconds: float = 30.0) -> IritError | None:
    """Run ``src``; return the IritError it raised (None when it ran). Any other
    exception (and a hang past ``seconds``, generous: a loaded machine is slow) propagates
    and fails the test."""
    try:
        with _Timeout(seconds):
            interp.run_text(src, "<hard>")
    except IritError as e:
        assert e.message, "an IritError must carry a message"
        assert "internal error" not in e.message, f"internal error for {src!r}: {e.format()}"
        return e
    except ExitRequest:
        return None
    return None
