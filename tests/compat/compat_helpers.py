"""Shared helper of the compatibility tests: run a script, read its variables."""
from __future__ import annotations

import io
from typing import Any

from irilike.lang.state import State
from irilike.library.setup import new_interpreter


def run_vars(src: str, *names: str) -> tuple[str, dict[str, Any]]:
    """Run src in a fresh interpreter; return (printed text, {name: value})."""
    out = io.StringIO()
    interp = new_interpreter(State(out=out, err=out))
    interp.run_text(src, "<compat>")
    return out.getvalue(), {n: interp.state.get(n) for n in names}
