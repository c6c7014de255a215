"""Builds a ready interpreter: every built-in module loaded, constants and
predefined variables defined, hooks installed, stdlib/init.irs run."""
from __future__ import annotations

import importlib
import importlib.util
import os
import pkgutil
from typing import Any

from ..lang import ast
from ..lang.interp import Interpreter
from ..lang.state import State
from ..model.values import UNDEF
from . import constants

_LOADED = False
# Built-in modules; every module of this package except these helpers registers built-ins.
_NOT_BUILTINS = {"setup", "constants", "compat_names", "suggest"}


def load_builtin_modules() -> None:
    """Import every module of irilike.library once (each registers its built-ins)."""
    global _LOADED
    if _LOADED:
        return
    import irilike.library as pkg
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if info.name not in _NOT_BUILTINS:
            importlib.import_module(f"irilike.library.{info.name}")
    _LOADED = True


def stdlib_dir() -> str:
    spec = importlib.util.find_spec("irilike.stdlib")
    if spec is not None and spec.submodule_search_locations:
        return list(spec.submodule_search_locations)[0]
    return os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(__file__))), "stdlib")


def new_interpreter(state: State | None = None, *, load_init: bool = True) -> Interpreter:
    """An interpreter with the whole library installed."""
    load_builtin_modules()
    interp = Interpreter(state, undefined=UNDEF)
    st = interp.state
    constants.define_all(st)
    st.include_dirs.append(stdlib_dir())
    st.hooks["echo"] = echo
    from . import compat_names
    st.hooks["is_irit_function"] = compat_names.is_irit_function
    st.hooks["is_irit_constant"] = compat_names.is_irit_constant
    from .suggest import suggest
    st.hooks["suggest"] = suggest
    if load_init:
        path = os.path.join(stdlib_dir(), "init.irs")
        if os.path.isfile(path):
            saved = interp.echo
            interp.echo = False
            try:
                interp.run_file(path)
            finally:
                interp.echo = saved
    # what start-up defined: a saved workspace holds only what differs from it
    st.baseline = {k: c.value for k, c in st.cells.items() if c.value is not None}
    return interp


def echo(interp: Interpreter, node: ast.Node, value: Any) -> None:
    """Print a bare expression statement's value (REPL style or IRIT style)."""
    from .printing import format_value, irit_echo
    out = interp.state.out
    if interp.irit_echo:
        out.write(irit_echo(node, value))
    else:
        interp.state.write_long(format_value(value) + "\n")  # a big list: the shell may page it
    out.flush() if hasattr(out, "flush") else None
