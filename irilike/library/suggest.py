"""'Did you mean': the nearest names to a misspelt function or variable.

Candidates are the built-ins, the functions defined in the language (the standard
library's and the user's), the variables and constants, and IRIT's own names
(those irilike lacks are said to be so).  Names other systems use for the same
thing count too: ``cylinder`` is ``cylin``, ``union`` the operator ``+``.
Nearness is the edit distance (a swap of two letters is one edit), allowing one
edit in short names and more in long ones, or an irilike name that the typed one
starts with (IRIT shortens: ``triangle`` -> ``triangl``).
"""
from __future__ import annotations

from typing import Any

from ..lang.builtins import REGISTRY, type_name
from .compat_names import IRIT_CONSTANTS, IRIT_FUNCTIONS

# other systems' names (and plain English) for irilike's functions and operators
ALIASES = {
    "cylinder": "cylin", "cyl": "cylin", "cube": "box", "cuboid": "box", "ball": "sphere",
    "truncated_cone": "con2", "frustum": "con2", "donut": "torus", "ring": "torus",
    "union": "the operator a + b", "unite": "the operator a + b", "intersect": "the operator a * b",
    "intersection": "the operator a * b", "difference": "the operator a - b",
    "subtract": "the operator a - b", "minus": "the operator a - b", "merge": "the operator a ^ b",
    "cross": "the operator a ^ b (cross product of vectors)",
    "dot": "the operator a * b (dot product of vectors)",
    "translate": "trans", "move": "trans", "translation": "trans",
    "rotate": "rotx, roty, rotz or rotvec", "rotation": "rotx, roty, rotz or rotvec",
    "print": "printf", "echo": "printf", "println": "printf", "puts": "printf",
    "len": "sizeof", "length": "sizeof", "size": "sizeof", "count": "sizeof",
    "append": "snoc", "push": "snoc", "quit": "exit", "bye": "exit",
    "revolve": "surfrev", "revolution": "surfrev", "sweep": "sweepsrf", "extrusion": "extrude",
    "loft": "sfromcrvs", "write": "save", "export": "save", "read": "load", "open": "load",
    "import": "load", "show": "view", "display": "view", "plot": "view", "draw": "illustrate",
    "render": "illustrate", "bezier": "cbezier", "bspline": "cbspline", "nurbs": "cbspline",
    "polygon": "poly", "triangulate": "triangl", "evaluate": "ceval or seval",
    "undefine": "free", "delete": "free", "del": "free", "clear": "free or viewclear",
    "vec": "vector", "pt": "point", "matrix": "homomat or a transform (rotx, trans, scale)",
}


def _distance(a: str, b: str, limit: int) -> int:
    """Edit distance with swaps of neighbours (optimal string alignment), stopping early
    once every path is past ``limit``."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    prev2: list[int] = []
    prev = list(range(len(b) + 1))
    for i in range(1, len(a) + 1):
        cur = [i] + [0] * len(b)
        for j in range(1, len(b) + 1):
            cost = 0 if a[i - 1] == b[j - 1] else 1
            v = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                v = min(v, prev2[j - 2] + 1)
            cur[j] = v
        if min(cur) > limit:
            return limit + 1
        prev2, prev = prev, cur
    return prev[-1]


def _limit(name: str) -> int:
    return 1 if len(name) <= 5 else 2 if len(name) <= 9 else 3


def candidates(st: Any, kind: str) -> dict[str, str]:
    """The names a misspelt function (or variable) may have meant: lower case -> spelling,
    which ends in '?' for IRIT's names irilike lacks."""
    out: dict[str, str] = {}
    if kind == "function":
        for low in IRIT_FUNCTIONS:
            out[low] = low + "?"                    # '?': an IRIT name irilike lacks (so far)
        for c in st.cells.values():
            if c.value is not None and type_name(c.value) == "function":
                out[c.name.lower()] = c.name
        for b in REGISTRY.values():
            out[b.name.lower()] = b.name
    else:
        for low in IRIT_CONSTANTS:
            out[low] = low + "?"
        for c in st.cells.values():
            if c.value is not None and type_name(c.value) != "function":
                out[c.name.lower()] = c.name
    return out


def suggest(st: Any, name: str, kind: str) -> str | None:
    """'did you mean ...' for an undefined ``name`` used as a function or variable."""
    low = name.lower()
    if kind == "function" and low in ALIASES:
        target = ALIASES[low]
        return f"did you mean {target}?"
    names = candidates(st, kind)
    names.pop(low, None)
    limit = _limit(low)
    scored: list[tuple[int, int, str]] = []
    for cand, spelled in names.items():
        d = _distance(low, cand, limit)
        if d > limit and not (len(cand) >= 4 and low.startswith(cand) and kind == "function"):
            continue
        have = not spelled.endswith("?")
        scored.append((min(d, limit), 0 if have else 1, spelled))
    if not scored:
        return None
    scored.sort()
    best = [s for s in scored if s[:2] == scored[0][:2]][:3]
    words = [s[2].rstrip("?") for s in best]
    lacking = best[0][1] == 1
    what = "IRIT function" if kind == "function" else "IRIT constant"
    shown = " or ".join(words)
    if lacking:
        return f"did you mean {shown}? {'that is an' if len(words) == 1 else 'those are'} " \
               f"{what}{'' if len(words) == 1 else 's'} irilike does not support yet"
    return f"did you mean {shown}?"
