"""Syntax highlighting of the language for the REPL (a Pygments lexer)."""
from __future__ import annotations

import re

from pygments.lexer import RegexLexer, words
from pygments.token import Comment, Keyword, Name, Number, Operator, Punctuation, String, Text


def make_lexer(builtin_names: list[str]) -> type[RegexLexer]:
    """A lexer class that knows the current built-in names."""

    class IritLexer(RegexLexer):
        name = "irilike"
        aliases = ["irilike", "irit"]
        flags = re.IGNORECASE
        tokens = {
            "root": [
                (r"\s+", Text),
                (r"#.*?$", Comment.Single),
                (words(("function", "procedure", "for", "if", "while", "return", "include",
                        "free", "exit"), suffix=r"\b"), Keyword),
                (words(tuple(builtin_names), suffix=r"\b"), Name.Builtin),
                (r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", Number),
                (r'"(\\\\.|[^"\\\\])*"', String),
                (r"==|!=|<=|>=|&&|\|\||[+\-*/^=<>!]", Operator),
                (r"[(),:;]", Punctuation),
                (r"[A-Za-z_]\w*", Name),
                (r".", Text),
            ]
        }

    return IritLexer
