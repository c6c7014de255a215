"""Syntax highlighting of the language (a Pygments lexer): the shell's, and Pygments'
``irilike`` lexer for every other tool through the plugin entry point in pyproject.toml
(notebooks exported by nbconvert, ``jupyter console``, ``pygmentize -l irilike``).

Importing this module stays light (Pygments' plugin lookup may import it in any
program): the built-in names are read from the library the first time text is
highlighted, not at import.
"""
from __future__ import annotations

import re
from functools import cache
from typing import Any, Iterator

from pygments.lexer import RegexLexer, words
from pygments.token import Comment, Keyword, Name, Number, Operator, Punctuation, String, Text, _TokenType

from ..completion import KEYWORDS


@cache
def _library_builtins() -> frozenset[str]:
    from ..lang.builtins import REGISTRY
    from ..library.setup import load_builtin_modules
    load_builtin_modules()
    return frozenset(REGISTRY)


def _name(lexer: Any, match: re.Match[str]) -> Iterator[tuple[int, _TokenType, str]]:
    """A built-in's name or another name (names are case-insensitive)."""
    word = match.group(0)
    known = lexer.builtin_names if lexer.builtin_names is not None else _library_builtins()
    yield match.start(), Name.Builtin if word.lower() in known else Name, word


class IrilikeLexer(RegexLexer):
    """The irilike (IRIT) language: keywords, built-ins, numbers, strings, comments."""

    name = "irilike"
    aliases = ["irilike", "irit"]
    filenames = ["*.irs", "*.irt"]
    mimetypes = ["text/x-irilike"]
    flags = re.IGNORECASE
    #: lower-case built-in names; None: the library's, read when first needed
    builtin_names: frozenset[str] | None = None
    tokens = {
        "root": [
            (r"\s+", Text),
            (r"#[^\n]*", Comment.Single),
            (words(KEYWORDS, suffix=r"\b"), Keyword),
            (r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", Number),
            (r'"(\\.|[^"\\])*"', String),
            (r"==|!=|<=|>=|&&|\|\||[+\-*/^=<>!]", Operator),
            (r"[(),:;\[\]{}]", Punctuation),
            (r"[A-Za-z_]\w*", _name),
            (r".", Text),
        ]
    }


def make_lexer(builtin_names: list[str]) -> type[RegexLexer]:
    """The lexer class knowing exactly these built-in names."""
    return type("IritLexer", (IrilikeLexer,), {"builtin_names": frozenset(n.lower() for n in builtin_names)})
