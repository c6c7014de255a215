"""Source text -> tokens, each with its 1-based line and column."""
from __future__ import annotations

import re
from dataclasses import dataclass

from .errors import IritError, Source, Span

NUM, STR, IDENT, OP, EOF = "number", "string", "identifier", "operator", "end of input"

OPERATORS = ("==", "!=", "<=", ">=", "&&", "||", "(", ")", ",", ":", ";", "+", "-", "*", "/",
             "^", "=", "<", ">", "!")

_TOKEN_RE = re.compile(r"""
    (?P<ws>[ \t\r\f\v]+)
  | (?P<nl>\n)
  | (?P<comment>\#[^\n]*)
  | (?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)(?P<junk>(?:\.\d*)+)?
  | (?P<ident>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<str>")
  | (?P<op>==|!=|<=|>=|&&|\|\||[(),:;+\-*/^=<>!])
""", re.VERBOSE)

_ESCAPES = {"n": "\n", "t": "\t", "r": "\r", "\\": "\\", '"': '"'}


@dataclass(slots=True)
class Token:
    kind: str
    value: float | str | None  # float for NUM, str for IDENT, OP and STR, None for EOF
    span: Span
    pos: int = 0   # where the token starts and ends in the source text (offsets), so the
    end: int = 0   # parser can hand out a statement's or a function's own text

    @property
    def text(self) -> str:
        """The value of an IDENT, OP or STR token."""
        assert isinstance(self.value, str), self.kind
        return self.value

    @property
    def number(self) -> float:
        """The value of a NUM token."""
        assert isinstance(self.value, float), self.kind
        return self.value

    def describe(self) -> str:
        if self.kind == EOF:
            return "end of input"
        if self.kind == STR:
            return "a string"
        if self.kind == NUM:
            return f"number {self.value}"
        return f"'{self.value}'"


def tokenize(src: Source) -> list[Token]:
    """Split ``src`` into tokens; an unknown character or open string is an IritError."""
    text = src.text
    toks: list[Token] = []
    pos, line, line_start = 0, 1, 0
    n = len(text)
    match = _TOKEN_RE.match
    while pos < n:
        m = match(text, pos)
        if m is None:
            span = Span(src, line, pos - line_start + 1)
            ch = text[pos]
            raise IritError(f"unexpected character {ch!r}", span, kind="syntax error")
        kind = m.lastgroup
        if kind == "junk":
            kind = "num"
        if kind == "nl":
            line += 1
            line_start = m.end()
            pos = m.end()
            continue
        if kind in ("ws", "comment"):
            pos = m.end()
            continue
        span = Span(src, line, pos - line_start + 1)
        if kind == "num":
            # IRIT's reader takes the longest number at the front of a run of digits and
            # dots and drops the rest ("0.2.5" is 0.2, "-1.0.0" is -1): scripts rely on it.
            value = float(m.group("num"))
            if value - value != 0.0:  # 1e999 would smuggle infinity into the session
                raise IritError(f"number {m.group()} is too large", span, kind="syntax error")
            toks.append(Token(NUM, value, span, pos, m.end()))
            pos = m.end()
        elif kind == "ident":
            word = m.group()
            if word.lower() == "comment":
                # IRIT's block comment: COMMENT <delimiter> ... <delimiter>
                j = m.end()
                while j < n and text[j] in " \t\r\n":
                    j += 1
                if j < n and not (text[j].isalnum() or text[j] in "_(;"):
                    close = text.find(text[j], j + 1)
                    if close < 0:
                        raise IritError("unterminated comment block", span, kind="syntax error")
                    skipped = text[m.end():close + 1]
                    line += skipped.count("\n")
                    if "\n" in skipped:
                        line_start = m.end() + skipped.rindex("\n") + 1
                    pos = close + 1
                    continue
            toks.append(Token(IDENT, word, span, pos, m.end()))
            pos = m.end()
        elif kind == "op":
            toks.append(Token(OP, m.group(), span, pos, m.end()))
            pos = m.end()
        else:  # string literal: scan for the closing quote, honouring backslashes
            i = pos + 1
            out: list[str] = []
            while True:
                if i >= n:
                    raise IritError("unterminated string", span, kind="syntax error")
                c = text[i]
                if c == '"':
                    i += 1
                    break
                if c == "\\" and i + 1 < n:
                    nxt = text[i + 1]
                    out.append(_ESCAPES.get(nxt, nxt))
                    if nxt == "\n":
                        line += 1
                        line_start = i + 2
                    i += 2
                    continue
                if c == "\n":
                    line += 1
                    line_start = i + 1
                out.append(c)
                i += 1
            toks.append(Token(STR, "".join(out), span, pos, i))
            pos = i
    toks.append(Token(EOF, None, Span(src, line, pos - line_start + 1), pos, pos))
    return toks
