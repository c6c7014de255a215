"""Every example in the help texts runs: built-ins, keywords, attributes, variables, constants.

Examples are the code in backticks (each must parse and run) and the other calls
written out in a text (run when they are complete statements of known names; the
call a text opens with is its signature, with placeholder names, not an example).
Each text's examples run in order in a fresh session, in a scratch directory.
"""
from __future__ import annotations

import io
import re

import pytest

from irilike.lang import ast
from irilike.lang.builtins import REGISTRY
from irilike.lang.errors import IritError, Source
from irilike.lang.parser import parse
from irilike.library.constants import constant_help
from irilike.library.session import ATTRIBUTE_HELP, KEYWORD_HELP, VARIABLE_HELP
from irilike.library.setup import load_builtin_modules
from irilike.session import Session

load_builtin_modules()

_CONTROL = {"for", "if", "while", "free"}


def _calls(text: str) -> list[tuple[int, int]]:
    """(start, end) of each balanced ``name(...)`` in text, with a ``x = `` before it (a
    space before the bracket only after for, if and while: "silhouette (on/off)" is prose)."""
    out = []
    for m in re.finditer(r"(?:\b(?:for|if|while)\s*|[A-Za-z_][A-Za-z0-9_]*)\(", text):
        i, depth, quoted = m.end(), 1, False
        while i < len(text) and depth:
            c = text[i]
            if quoted:
                if c == "\\":
                    i += 1
                elif c == '"':
                    quoted = False
            elif c == '"':
                quoted = True
            elif c in "(":
                depth += 1
            elif c == ")":
                depth -= 1
            i += 1
        if depth == 0:
            start = m.start()
            lhs = re.search(r"[A-Za-z_][A-Za-z0-9_]*\s*=\s*$", text[:start])
            out.append((lhs.start() if lhs else start, i))
    return out


def examples(text: str) -> list[tuple[str, bool]]:
    """(code, strict) of each example in a help text, in order."""
    found: list[tuple[int, str, bool]] = []
    ticks = [(m.start(), m.end(), m.group(1)) for m in re.finditer(r"`([^`]+)`", text)]
    for a, _, code in ticks:
        found.append((a, code, True))
    for a, b in _calls(text):
        if a == 0 or any(ta <= a < tb for ta, tb, _ in ticks):
            continue  # the signature the text opens with, or inside a backtick example
        found.append((a, text[a:b], False))
    found.sort()
    # a call inside another example is run with it, not on its own
    kept: list[tuple[int, str, bool]] = []
    for a, code, strict in found:
        if kept and a < kept[-1][0] + len(kept[-1][1]) and not strict:
            continue
        kept.append((a, code, strict))
    return [(code, strict) for _, code, strict in kept]


def _names(node: ast.Node, used: set[str], assigned: set[str]) -> None:
    if isinstance(node, ast.Name):
        used.add(node.name.lower())
    elif isinstance(node, ast.Assign):
        assigned.add(node.name.lower())
        _names(node.value, used, assigned)
    elif isinstance(node, ast.Call):
        if node.name.lower() not in _CONTROL:
            used.add(node.name.lower())
        for a in node.args:
            _names(a, used, assigned)
    elif isinstance(node, ast.Binary):
        _names(node.left, used, assigned)
        _names(node.right, used, assigned)
    elif isinstance(node, ast.Unary):
        _names(node.operand, used, assigned)
    elif isinstance(node, ast.Seq):
        for n in node.items:
            _names(n, used, assigned)
    elif isinstance(node, ast.FuncDef):
        assigned.update(p.lower() for p in node.params + node.locals + ["return"])
        for n in node.body:
            _names(n, used, assigned)


def check_examples(text: str, tmp_path, monkeypatch) -> list[str]:
    """Run the examples of one text in a fresh session; the failures, described."""
    monkeypatch.chdir(tmp_path)
    out, err = io.StringIO(), io.StringIO()
    s = Session(load_init=False, out=out, err=err, preview=False)
    failures = []
    for code, strict in examples(text):
        stmt = code.rstrip().rstrip(";") + ";"
        try:
            nodes = parse(Source("<help>", stmt))
        except IritError as e:
            if strict:
                failures.append(f"{code!r}: {e.message}")
            continue
        if not strict:
            used: set[str] = set()
            assigned: set[str] = set()
            for n in nodes:
                _names(n, used, assigned)
            if any(u not in assigned and u not in REGISTRY and not s.state.is_defined(u) for u in used):
                continue  # a template with placeholder names
        errors = io.StringIO()
        outcome = s.run(stmt, "<help>", errors=errors)
        if not outcome.ok and outcome.exit_status != 0:
            failures.append(f"{code!r}: {errors.getvalue().strip() or outcome.error}")
    return failures


def _texts() -> list[tuple[str, str]]:
    out = [(f"built-in {b.name}", b.help) for b in REGISTRY.values()]
    out += [(f"keyword {k}", v) for k, v in KEYWORD_HELP.items()]
    out += [(f"attribute {k}", v) for k, v in ATTRIBUTE_HELP.items()]
    out += [(f"variable {k}", v) for k, v in VARIABLE_HELP.items()]
    s = Session(load_init=False, out=io.StringIO(), err=io.StringIO())
    consts = sorted(c.name for c in s.state.cells.values() if c.const)
    out += [(f"constant {c}", constant_help(c) or "") for c in consts]
    return out


_TEXTS = _texts()


@pytest.mark.parametrize("where,text", _TEXTS, ids=[w for w, _ in _TEXTS])
def test_every_help_example_runs(where, text, tmp_path, monkeypatch):
    assert check_examples(text, tmp_path, monkeypatch) == [], where


def test_every_keyword_has_an_example_that_runs(tmp_path, monkeypatch):
    for key, text in KEYWORD_HELP.items():
        assert any(strict for _, strict in examples(text)), key


def test_the_for_example_separates_its_statements_by_colons():
    text = KEYWORD_HELP["for"]
    assert "separated by ':'" in text and "separated by ';'" not in text
    code = [c for c, strict in examples(text) if strict][0]
    assert ":" in code and ";" not in code


def test_the_check_finds_broken_examples(tmp_path, monkeypatch):
    # the help "for" once gave: statements separated by ';' (a syntax error)
    broken = "for (i, ...): e.g. `for (i = 1, 1, 3, x = i; y = i)`."
    assert check_examples(broken, tmp_path, monkeypatch) != []
    # a call of a known function that fails, outside backticks
    assert check_examples("sqrt(x): e.g. sqrt(-1) fails", tmp_path, monkeypatch) != []
    # templates are not run: placeholder names, the signature the text opens with
    assert check_examples("box(corner, dx, dy, dz): as in attrib(obj, \"w\", 1)", tmp_path,
                          monkeypatch) == []
    assert examples("help(\"name\"): shows; help(\"\") lists") == [('help("")', False)]
