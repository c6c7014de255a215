"""Keeping a session: savews/loadws (the whole workspace in one file), savelog (the
statements that succeeded, as a script that replays them) and undo.

A workspace holds every variable that differs from what start-up defined (the
user's own, and predefined ones the user set, such as resolution or view_mat),
functions as their source text, exactly (irilike.io.workspace).  Loading one
sets those variables and defines the functions again from their text; it runs
nothing else.
"""
from __future__ import annotations

import os
import re
from typing import Any

from ..io.workspace import FunctionText, read_workspace, write_workspace
from ..lang import ast
from ..lang.builtins import NUM, STR, P, builtin, type_name
from ..lang.errors import IritError, Source
from ..lang.parser import parse_program
from .files import file_size, report_written

WS_EXT = ".iws"

#: the first lines of a session log
LOG_HEADER = ("# irilike session log: the statements that succeeded, in order.\n"
              "# Replay it with `irilike {name}` (or include(\"{name}\") in a session).\n")


def ws_path(name: str) -> str:
    """The workspace file for ``name`` (.iws added when the name has no extension)."""
    if not name.strip():
        raise IritError("the file name is empty", arg=0)
    return name if os.path.splitext(name)[1] else name + WS_EXT


def workspace_variables(st: Any) -> list[tuple[str, Any]]:
    """(name, value) of each variable that differs from start-up, in definition order."""
    out = []
    for key, c in st.cells.items():
        if c.const or st.at_start(key) or c.value is None:
            continue
        out.append((c.name, c.value))
    return out


@builtin("savews", P("file", STR, "irilike"), group="files",
         help="savews(\"file\"): save the whole workspace to file.iws: every variable you "
              "set (predefined ones such as resolution and view_mat too) with its value "
              "exactly, geometry included, and your functions as their source text; "
              "loadws with the same name gives them back in another session. The file is a "
              "zip of arrays and a JSON description, written atomically, e.g. "
              "`savews(\"ws\")`.")
def _savews(st: Any, name: str) -> None:
    path = ws_path(name)
    variables = workspace_variables(st)
    try:
        size, skipped = write_workspace(path, variables)
    except OSError as e:
        raise IritError(f"savews: cannot write '{path}': {e.strerror or e}", arg=0) from None
    for s in skipped:
        st.warn(f"savews: {s} is not saved: a workspace cannot hold it")
    nf = sum(1 for _, v in variables if type_name(v) == "function")
    nv = len(variables) - len(skipped) - nf
    report_written(st, f"savews: wrote {path} ({file_size(path)}): {nv} variable{'s' if nv != 1 else ''}, "
                       f"{nf} function{'s' if nf != 1 else ''}")


def compile_function(st: Any, name: str, text: FunctionText, where: str) -> Any:
    """The function value of a definition's text; an IritError unless the text is exactly
    one function or procedure literal (nothing else may come in with it)."""
    interp = st.hooks["interp"]
    src = f"{name} = {text.source};"
    stmts, _ = parse_program(Source(where, src))
    node = stmts[0] if len(stmts) == 1 else None
    if not (isinstance(node, ast.Assign) and isinstance(node.value, ast.FuncDef)
            and node.value.source == text.source):
        raise IritError(f"{where}: '{name}' does not hold one function definition")
    program = interp.compile_program(f"{text.source};", where)
    fn = program[0][1]([])
    fn.name = text.name or name
    return fn


@builtin("loadws", P("file", STR, "irilike"), group="files",
         help="loadws(\"file\"): set the variables saved by savews(\"file\") (file.iws) and "
              "define its functions again; other variables stay as they are. undo() takes "
              "the whole load back, e.g. `savews(\"ws\"): loadws(\"ws\")`.")
def _loadws(st: Any, name: str) -> None:
    path = ws_path(name)
    pending: list[tuple[str, FunctionText]] = []

    def function(text: FunctionText) -> Any:
        return text  # compiled below, once the name it belongs to is known

    try:
        pairs = read_workspace(path, function)  # an IritError before anything is set
    except IritError as e:
        raise IritError(f"loadws: {e.message}", arg=0) from None
    values: list[tuple[str, Any]] = []
    for n, v in pairs:
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", n):
            raise IritError(f"{path}: '{n[:40]}' is not a variable name")
        if isinstance(v, FunctionText):
            pending.append((n, v))
        else:
            values.append((n, _functions_inside(st, v, n, path)))
    funcs = [(n, compile_function(st, n, t, path)) for n, t in pending]
    skipped = 0
    for n, v in values + funcs:
        cell = st.cell(n)
        if cell.const:
            st.warn(f"loadws: '{n}' is a constant here: not set")
            skipped += 1
            continue
        cell.value = v
    nf = len(funcs)
    nv = len(values) - skipped
    report_written(st, f"loadws: read {path}: {nv} variable{'s' if nv != 1 else ''}, "
                       f"{nf} function{'s' if nf != 1 else ''}")


def _functions_inside(st: Any, v: Any, name: str, path: str) -> Any:
    """Functions held inside lists come back compiled too."""
    from ..model.values import IritList
    if isinstance(v, IritList):
        v.items = [compile_function(st, name, x, path) if isinstance(x, FunctionText)
                   else _functions_inside(st, x, name, path) for x in v.items]
    return v


def log_text(st: Any, name: str) -> str:
    """The session log as a script: the header and the statements that succeeded."""
    j = st.journal
    body = "".join(s.rstrip() + "\n" for s in (j.log if j is not None and j.log is not None else []))
    return LOG_HEADER.format(name=os.path.basename(name)) + body


@builtin("savelog", P("file", STR), group="files",
         help="savelog(\"file.irs\"): write the statements of this session that succeeded, "
              "in order, as a script: running it in a new session gives the same variables "
              "(irilike --log file.irs keeps such a log up to date as you go).")
def _savelog(st: Any, name: str) -> None:
    from ..io.atomic import atomic_write
    if not name.strip():
        raise IritError("savelog: the file name is empty", arg=0)
    j = st.journal
    if j is None or j.log is None:
        raise IritError("savelog: this session keeps no log (the shell and the notebook do; "
                        "a script can use irilike --log)")
    try:
        atomic_write(name, log_text(st, name))
    except OSError as e:
        raise IritError(f"savelog: cannot write '{name}': {e.strerror or e}", arg=0) from None
    n = len(j.log)
    report_written(st, f"savelog: wrote {name}: {n} statement{'s' if n != 1 else ''}")


@builtin("undo", P("steps", NUM, 1.0), group="misc",
         help="undo([steps]): put the variables back as they were before the last statement "
              "that changed them (steps: that many statements back; 20 are kept). A Boolean, "
              "an assignment, a function definition, attrib or snoc, loadws: each is one step. "
              "Files, the display list and iritstate are not touched, e.g. "
              "`x = 1`, `x = 2`, `undo()` leaves x = 1.")
def _undo(st: Any, steps: float) -> None:
    n = int(steps)
    if n != steps or n < 1:
        raise IritError(f"undo: the number of steps must be a whole number from 1, got {steps:g}", arg=0)
    j = st.journal
    if j is None:  # (compiling a call to undo starts the journal: only a hook-less caller gets here)
        raise IritError("undo: this session keeps no undo steps")
    done = []
    for _ in range(n):
        step = j.undo()
        if step is None:
            break
        done.append(step)
    if not done:
        st.warn("undo: nothing to undo")
        return
    names: list[str] = []
    for step in done:
        for nm in step.names() + [c.name for c in st.cells.values()
                                  for o, _ in step.objects if c.value is o]:
            if nm not in names:
                names.append(nm)
    last = done[-1]
    text = " ".join(last.text.split())
    text = text if len(text) <= 60 else text[:57] + "..."
    more = f" and {len(done) - 1} before it" if len(done) > 1 else ""
    shown = ", ".join(names) if names else "nothing"
    where = last.where.rsplit(":", 1)[0]  # file:line (the column says little here)
    print(f"undo: {shown} restored (undid `{text}` at {where}{more})", file=st.out)
    # the log replays only statements that succeeded: undoing a failed one (whose partial
    # changes the replay never made) is no step there
    failed = sum(1 for s in done if not s.ok)
    if failed and j.log is not None:
        j.log_override = f"undo({len(done) - failed});" if len(done) > failed else ""
