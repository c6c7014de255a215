"""The wheel holds every package and the standard library scripts."""
from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_package_is_listed_in_pyproject():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())
    listed = set(cfg["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "irilike").rglob("__init__.py")}
    assert found - listed == set(), "packages missing from pyproject.toml"
    assert "irilike.stdlib" in listed and cfg["tool"]["setuptools"]["package-dir"]["irilike.stdlib"] == "stdlib"


def test_every_module_import_is_declared():
    # third-party modules the package imports must be dependencies (or the standard library)
    import ast
    import sys
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())
    import re
    reqs = list(cfg["project"]["dependencies"])
    for extra in cfg["project"].get("optional-dependencies", {}).values():
        reqs += extra
    declared = {re.split(r"[<>=!\[ ;]", d)[0].lower().replace("-", "_") for d in reqs}
    seen = set()
    for f in (ROOT / "irilike").rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                seen |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                seen.add(node.module.split(".")[0])
    third = {m for m in seen if m not in sys.stdlib_module_names and m != "irilike"}
    assert third - declared == set(), "imported but not declared in pyproject.toml"
