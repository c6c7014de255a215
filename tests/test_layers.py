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


def _kernel_imports(rel: tuple[str, ...], source: str) -> list[tuple[int, bool]]:
    """(line, inside a function) of each import of irilike.kernel in a module outside it."""
    tree = ast.parse(source)
    lazy = {id(n) for f in ast.walk(tree) if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
            for n in ast.walk(f)}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(rel[:-1])[:len(rel) - 1 - (node.level - 1)]
                target = base + (node.module.split(".") if node.module else [node.names[0].name])
            else:
                target = (node.module or "").split(".")[1:] if (node.module or "").startswith("irilike.") else []
        elif isinstance(node, ast.Import):
            target = next((a.name.split(".")[1:] for a in node.names if a.name.startswith("irilike.kernel")), [])
        else:
            continue
        if target[:1] == ["kernel"]:
            found.append((node.lineno, id(node) in lazy))
    return found


def test_nothing_imports_the_kernel_but_the_command_s_subcommand_lazily():
    # the kernel is a front end: the `irilike kernel install` subcommand of cli.py reaches it,
    # inside the function (ipykernel stays out of every other start-up); nothing else does
    bad = []
    for f in sorted(PKG.rglob("*.py")):
        rel = f.relative_to(PKG).parts
        if rel[0] == "kernel":
            continue
        for line, lazy in _kernel_imports(rel, f.read_text()):
            if rel != ("cli.py",) or not lazy:
                bad.append(f"{'/'.join(rel)}:{line}")
    assert not bad, "imports of irilike.kernel:\n" + "\n".join(bad)
    assert _kernel_imports(("cli.py",), "from .kernel.spec import main\n") == [(1, False)]
    assert _kernel_imports(("repl", "x.py"), "def f():\n    import irilike.kernel.kernel\n") == [(2, True)]


def test_only_the_command_imports_the_live_view_and_only_lazily():
    # the view is a front end: cli.py starts it inside main (so the server library loads
    # only when it starts); the language, the session and the other front ends never import it
    bad = []
    for f in sorted(PKG.rglob("*.py")):
        rel = f.relative_to(PKG).parts
        if rel[0] == "view":
            continue
        tree = ast.parse(f.read_text())
        lazy = {id(n) for fn in ast.walk(tree) if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef))
                for n in ast.walk(fn)}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = list(rel[:-1])[:len(rel) - 1 - (node.level - 1)]
                    target = base + (node.module.split(".") if node.module else [node.names[0].name])
                else:
                    target = (node.module or "").split(".")[1:] if (node.module or "").startswith("irilike.") else []
                hit = target[:1] == ["view"]
            elif isinstance(node, ast.Import):
                hit = any(a.name.startswith("irilike.view") for a in node.names)
            else:
                continue
            if hit and (rel != ("cli.py",) or id(node) not in lazy):
                bad.append(f"{'/'.join(rel)}:{node.lineno}")
    assert not bad, "imports of irilike.view:\n" + "\n".join(bad)


def test_the_live_view_s_start_up_module_imports_no_server_library():
    import subprocess
    import sys
    code = "import sys, irilike.view.live; print('aiohttp' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "False", out.stderr
