"""The package's layers import downwards only (ARCHITECTURE: lang and model at the
bottom, then geom, io, illustrate, library, the session, and the front ends)."""
from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "irilike"

RANK = {"lang": 0, "model": 0, "geom": 1, "io": 2, "illustrate": 3, "library": 4,
        "session": 5, "completion": 5, "repl": 6, "cli": 6, "view": 6, "kernel": 6,
        "__main__": 7}


def upward_imports(rel: tuple[str, ...], source: str) -> list[str]:
    """Imports in the module at ``rel`` (path parts under irilike/) of a higher layer."""
    own = rel[0][:-3] if rel[0].endswith(".py") else rel[0]
    if own not in RANK:
        return []
    pkg_parts = list(rel[:-1])
    bad = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.ImportFrom):
            continue
        if node.level:
            base = pkg_parts[:len(pkg_parts) - (node.level - 1)]
            target = base + (node.module.split(".") if node.module else [node.names[0].name])
        elif (node.module or "").startswith("irilike."):
            target = (node.module or "").split(".")[1:]
        else:
            continue
        layer = target[0] if target else ""
        if layer in RANK and RANK[layer] > RANK[own]:
            bad.append(f"{'/'.join(rel)}:{node.lineno} imports {'.'.join(target)}")
    return bad


def test_no_module_imports_a_layer_above_its_own():
    bad = []
    for f in sorted(PKG.rglob("*.py")):
        bad += upward_imports(f.relative_to(PKG).parts, f.read_text())
    assert not bad, "upward imports:\n" + "\n".join(bad)


def test_the_check_resolves_relative_imports():
    up = "def f():\n    from ..illustrate.silhouette import chain_edges\n"
    assert upward_imports(("geom", "polyops.py"), up) == ["geom/polyops.py:2 imports illustrate.silhouette"]
    down = "from ..geom import polyops\nfrom . import view\nfrom ..session import Session\n"
    assert upward_imports(("illustrate", "x.py"), down) == ["illustrate/x.py:3 imports session"]
    assert upward_imports(("repl", "shell.py"), down) == []
    assert upward_imports(("cli.py",), "from .repl.shell import run_repl\n") == []
    assert upward_imports(("session.py",), "from .cli import main\n") == ["session.py:1 imports cli"]
