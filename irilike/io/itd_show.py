"""An object as IRIT's printf %D shows it: a header line naming the object, its
reference count and type, then its data-file form with the numbers in the printf
format (a fixed-point format drops its trailing zeros: 0.250000 shows as 0.25 and
1.000000 as 1.) and long knot vectors broken five knots to a line.  A list shows
each of its items so, indented.

The data-file text is irilike's own writer's (io/itd_write.py); this module only
lays it out the way IRIT's display does.
"""
from __future__ import annotations

import re
from typing import Any, Callable

from irilike.io.itd_write import dumps_itd
from irilike.lang.builtins import type_name
from irilike.model.values import IritList

# IRIT's type names in the header line, by irilike's type names
_KINDS = {"number": "Numeric", "string": "String", "point": "Point", "vector": "Vector",
          "plane": "Plane", "ctlpt": "CtlPt", "matrix": "Matrix", "list": "Object List",
          "poly": "Poly", "curve": "Curve", "surface": "Surface", "trimmed surface": "Trimmed Srf",
          "trivariate": "Trivariate"}
_NUM = re.compile(r"(?<![\w.\"])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.\"])")
_VALUE_HEADS = ("[NUMBER", "[POINT", "[VECTOR", "[PLANE", "[CTLPT", "[MATRIX")
_KNOTS_PER_LINE = 5


def _number(fmt: str, conv: str) -> Callable[[re.Match], str]:
    def one(m: re.Match) -> str:
        s = fmt % float(m.group(0))
        if conv in "fF" and "." in s and "e" not in s.lower():
            s = s.rstrip("0")
        return s
    return one


def _attr_prefix(s: str) -> int:
    """Length of the [attr ...] groups that open a vertex line (after its '[')."""
    i, n = 1, len(s)
    while i < n and s[i] == "[":
        depth, quoted = 0, False
        while i < n:
            ch = s[i]
            if ch == '"':
                quoted = not quoted
            elif not quoted and ch == "[":
                depth += 1
            elif not quoted and ch == "]":
                depth -= 1
                if depth == 0:
                    i += 1
                    break
            i += 1
        while i < n and s[i] == " ":
            i += 1
    return i


def _lay_out(body: str, fmt: str, conv: str) -> list[str]:
    num = _number(fmt, conv)
    out: list[str] = []
    for line in body.splitlines():
        rest = line.lstrip(" ")
        ind = line[:len(line) - len(rest)]
        if rest.startswith("[OBJECT"):
            head, _, name = rest.rpartition(" ")
            rest = f"{head} {name.upper()}" if head else rest
        elif rest.startswith(("[KV ", "[KVP ")):
            word, _, knots = rest[:-1].partition(" ")
            ks = _NUM.sub(num, knots).split()
            rows = [" ".join(ks[i:i + _KNOTS_PER_LINE]) for i in range(0, len(ks), _KNOTS_PER_LINE)]
            pad = " " * (len(word) + 2)
            out.append(f"{ind}{word} {rows[0]}" + ("]" if len(rows) == 1 else ""))
            out.extend(f"{ind}{pad}{r}" + ("]" if i == len(rows) - 2 else "")
                       for i, r in enumerate(rows[1:]))
            continue
        elif rest.startswith(_VALUE_HEADS):
            word, _, vals = rest.partition(" ")
            rest = f"{word} {_NUM.sub(num, vals)}"
        elif rest.startswith(("[POLYGON", "[POLYLINE", "[POINTLIST")):
            rest = re.sub(r"\[PLANE [^\]]*\]", lambda m: _NUM.sub(num, m.group(0)), rest)
        elif rest.startswith("[") and len(rest) > 1 and (rest[1] in "[-+.0123456789"):
            k = _attr_prefix(rest)
            rest = rest[:k] + _NUM.sub(num, rest[k:])
        out.append(ind + rest)
    return out


def _tabs(line: str) -> str:
    """IRIT's display indents by tabs for each eight leading spaces."""
    rest = line.lstrip(" ")
    n = len(line) - len(rest)
    return "\t" * (n // 8) + " " * (n % 8) + rest


def show_object(v: Any, fmt: str, conv: str, bound: Callable[[Any], bool]) -> str:
    """``v`` as %D shows it, numbers by ``fmt % x`` (``conv`` its conversion letter);
    ``bound(v)`` tells whether a variable holds ``v`` (its reference count is one more)."""
    lines: list[str] = []

    def one(x: Any, ind: str) -> None:
        name = (getattr(x, "name", None) or "NONE").upper()
        t = type_name(x)
        kind = _KINDS.get(t, t.capitalize())
        lines.append(f"{ind}{name:<10} ({3 if bound(x) else 2}) - {kind:<9} type")
        if isinstance(x, IritList):
            for item in x.items:
                one(item, ind + "    ")
            return
        lines.extend(_tabs(ind + s) for s in _lay_out(dumps_itd(x), fmt, conv))

    one(v, "")
    return "\n" + "\n".join(lines) + "\n"
