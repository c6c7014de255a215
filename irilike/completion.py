"""Completion of what is being typed, for the shell and the notebook kernel.

Outside strings: built-ins, keywords and the session's names (variables and
the functions of the standard library and of the user).  Inside a string:
attribute names in the name argument of ``attrib``/``getattr``/``rmattr``
(the drawing attributes, and those the object already carries), file names in
the file argument of ``load``/``save``/``include``/``illustrate``/``savews`` and
friends, what help knows in ``help("``, the states in ``iritstate("``, and
nothing elsewhere (a string is text, not a name).
"""
from __future__ import annotations

import os
from typing import Any

KEYWORDS = ("function", "procedure", "for", "if", "while", "return", "include", "free", "exit")

#: (function, argument position) whose string argument names an attribute
_ATTR_ARGS = {"attrib": 1, "getattr": 1, "rmattr": 1, "attrprop": 1}
#: ... and names a file (illustrate's is the first when it draws the display list)
_FILE_ARGS: dict[str, tuple[int, ...]] = {
    "load": (0,), "save": (0,), "include": (0,), "illustrate": (0, 1), "loadlist": (0,),
    "chdir": (0,), "logfile": (0,), "savews": (0,), "loadws": (0,), "savelog": (0,)}

#: how the drawing attributes are usually spelled (they are case-insensitive)
_ATTR_SPELLING = {"depthcue": "DepthCue", "widthcue": "WidthCue", "speedwave": "SpeedWave",
                  "heatwave": "HeatWave", "illustrtshadebg": "IllustrtShadeBG",
                  "illustrtnoprocess": "IllustrtNoProcess", "num_of_isolines": "num_of_isolines"}


def identifier_words(state: Any) -> list[str]:
    """Built-ins, keywords and the session's defined names, sorted case-insensitively."""
    from .lang.builtins import REGISTRY
    names = {b.name for b in REGISTRY.values()} | set(KEYWORDS)
    names |= {c.name for c in state.cells.values() if c.value is not None}
    return sorted(names, key=str.lower)


def attribute_words(state: Any, obj_name: str | None) -> list[str]:
    """The drawing attributes, then those the named object carries."""
    from .library.session import ATTRIBUTE_HELP
    words = [_ATTR_SPELLING.get(k, k) for k in ATTRIBUTE_HELP]
    if obj_name:
        obj = state.get(obj_name)
        items = getattr(obj, "attr_items", None)
        if callable(items):
            words += [k for k, _ in items()]
    seen: set[str] = set()
    out = []
    for w in words:
        if w.lower() not in seen:
            seen.add(w.lower())
            out.append(w)
    return out


def file_words(prefix: str, cwd: str | None = None) -> list[str]:
    """Entries of the directory ``prefix`` points into that start with its last part;
    directories end with '/'."""
    head, tail = os.path.split(prefix)
    base = os.path.join(cwd or os.getcwd(), os.path.expanduser(head)) if head else (cwd or os.getcwd())
    try:
        entries = sorted(os.listdir(base))
    except OSError:
        return []
    out = []
    for e in entries:
        if e.startswith(tail) and (tail.startswith(".") or not e.startswith(".")):
            full = os.path.join(head, e) if head else e
            out.append(full + "/" if os.path.isdir(os.path.join(base, e)) else full)
    return out


_IN_COMMENT = -2


def _scan(text: str) -> tuple[int | None, list[tuple[int, int]]]:
    """Walk ``text``: the start of an unclosed string at its end (None if the end is
    in code, ``_IN_COMMENT`` in a comment) and the stack of open brackets as
    (position, commas so far)."""
    stack: list[tuple[int, int]] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "#":
            j = text.find("\n", i)
            if j < 0:
                return _IN_COMMENT, stack
            i = j + 1
            continue
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"' and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            if j >= n:
                return i, stack
            i = j + 1
            continue
        if c in "([{":
            stack.append((i, 0))
        elif c in ")]}" and stack:
            stack.pop()
        elif c == "," and stack:
            pos, k = stack[-1]
            stack[-1] = (pos, k + 1)
        elif c == ";":
            stack.clear()
        i += 1
    return None, stack


def _callee(text: str, paren: int) -> str:
    """The identifier just before the bracket at ``paren`` ('' if none)."""
    j = paren
    while j > 0 and text[j - 1] in " \t":
        j -= 1
    k = j
    while k > 0 and (text[k - 1].isalnum() or text[k - 1] == "_"):
        k -= 1
    return text[k:j]


def _first_arg_name(text: str, paren: int) -> str | None:
    """The first argument after ``paren`` when it is a plain name."""
    j = paren + 1
    k = j
    while k < len(text) and text[k] not in ",)":
        k += 1
    arg = text[j:k].strip()
    return arg if arg.replace("_", "a").isalnum() and not arg[:1].isdigit() else None


def _starting(words: list[str], typed: str) -> list[str]:
    """The words that start with what was typed (case-insensitively), each once."""
    low = typed.lower()
    seen: set[str] = set()
    out = []
    for w in words:
        if w.lower().startswith(low) and w.lower() not in seen:
            seen.add(w.lower())
            out.append(w)
    return out


def complete(state: Any, text: str, cursor: int) -> tuple[int, list[str]]:
    """(start of the text to replace, candidates) for the input ``text`` at ``cursor``."""
    before = text[:cursor]
    quote, stack = _scan(before)
    if quote == _IN_COMMENT:
        return cursor, []
    if quote is not None:
        start = quote + 1
        typed = before[start:]
        if not stack or stack[-1][0] > quote:
            return start, []
        paren, argno = stack[-1]
        fn = _callee(before, paren).lower()
        if _ATTR_ARGS.get(fn) == argno:
            words = attribute_words(state, _first_arg_name(before, paren))
            low = typed.lower()
            return start, [w for w in words if w.lower().startswith(low)]
        if argno in _FILE_ARGS.get(fn, ()):
            return start, file_words(typed)
        if fn == "help" and argno == 0:  # what help knows: names, keywords, attributes
            words = identifier_words(state) + attribute_words(state, None)
            return start, _starting(words, typed)
        if fn == "iritstate" and argno == 0:
            from .library.session import IRITSTATES
            return start, _starting(list(IRITSTATES), typed)
        return start, []
    k = cursor
    while k > 0 and (before[k - 1].isalnum() or before[k - 1] == "_"):
        k -= 1
    word = before[k:]
    if not word or not (word[0].isalpha() or word[0] == "_"):
        return cursor, []
    low = word.lower()
    return k, [w for w in identifier_words(state) if w.lower().startswith(low)]
