"""Tokens -> AST, by recursive descent over LANGUAGE.md §2's precedence table.

Lowest first: ``,`` (argument separator), ``:`` (sequence), ``&& ||``,
``= == != < > <= >=`` (assignment right-associative), ``+ -``, ``* /``,
``^`` (left-associative), unary ``- !``.
"""
from __future__ import annotations

from . import ast
from .errors import IritError, Source
from .lexer import EOF, IDENT, NUM, OP, STR, Token, tokenize

_COMPARE = ("==", "!=", "<", ">", "<=", ">=")


class Parser:
    def __init__(self, src: Source):
        self.text = src.text
        self.toks = tokenize(src)
        self.i = 0
        # (start, end) offsets of each statement's text, ';' included (undo and the log show it)
        self.bounds: list[tuple[int, int]] = []

    # helpers --------------------------------------------------------------
    def peek(self) -> Token:
        return self.toks[self.i]

    def next(self) -> Token:
        t = self.toks[self.i]
        self.i += 1
        return t

    def at_op(self, *ops: str) -> bool:
        t = self.toks[self.i]
        return t.kind == OP and t.value in ops

    def expect_op(self, op: str, what: str, opened: Token | None = None) -> Token:
        t = self.peek()
        if t.kind == OP and t.value == op:
            return self.next()
        # a bracket left open is found only where the next thing cannot go: say where it began
        where = ""
        if opened is not None:
            o = opened.span
            where = f" (the '{opened.value}' is at {o.line + o.source.first_line - 1}:{o.col})"
        raise IritError(f"expected '{op}' {what}, found {t.describe()}{where}", t.span,
                        kind="syntax error")

    # grammar --------------------------------------------------------------
    def program(self) -> list[ast.Node]:
        stmts: list[ast.Node] = []
        while self.peek().kind != EOF:
            if self.at_op(";"):
                self.next()
                continue
            first = self.peek()
            stmts.append(self.sequence())
            t = self.peek()
            if t.kind == EOF:
                raise IritError("expected ';' at the end of the statement", t.span,
                                kind="syntax error")
            end = self.expect_op(";", "at the end of the statement")
            self.bounds.append((first.pos, end.end))
        return stmts

    def sequence(self) -> ast.Node:
        first = self.logic()
        if not self.at_op(":"):
            return first
        items = [first]
        while self.at_op(":"):
            self.next()
            items.append(self.logic())
        return ast.Seq(first.span, items)

    def logic(self) -> ast.Node:
        left = self.relation()
        while self.at_op("&&", "||"):
            t = self.next()
            left = ast.Binary(t.span, t.text, left, self.relation())
        return left

    def relation(self) -> ast.Node:
        left = self.additive()
        if self.at_op("="):
            t = self.next()
            if not isinstance(left, ast.Name):
                raise IritError("only a variable name can be assigned to", t.span,
                                kind="syntax error")
            return ast.Assign(left.span, left.name, self.relation())
        while self.at_op(*_COMPARE):
            t = self.next()
            left = ast.Binary(t.span, t.text, left, self.additive())
        return left

    def additive(self) -> ast.Node:
        left = self.term()
        while self.at_op("+", "-"):
            t = self.next()
            left = ast.Binary(t.span, t.text, left, self.term())
        return left

    def term(self) -> ast.Node:
        left = self.power()
        while self.at_op("*", "/"):
            t = self.next()
            left = ast.Binary(t.span, t.text, left, self.power())
        return left

    def power(self) -> ast.Node:
        left = self.unary()
        while self.at_op("^"):
            t = self.next()
            left = ast.Binary(t.span, t.text, left, self.unary())
        return left

    def unary(self) -> ast.Node:
        if self.at_op("-", "!"):
            t = self.next()
            operand = self.unary()
            if t.value == "-" and isinstance(operand, ast.Num):
                return ast.Num(t.span, -operand.value)
            return ast.Unary(t.span, t.text, operand)
        if self.at_op("+"):  # a harmless unary plus
            self.next()
            return self.unary()
        return self.primary()

    def primary(self) -> ast.Node:
        t = self.next()
        if t.kind == NUM:
            return ast.Num(t.span, t.number)
        if t.kind == STR:
            return ast.Str(t.span, t.text)
        if t.kind == IDENT:
            low = t.text.lower()
            if low in ("function", "procedure") and self.at_op("("):
                return self.funcdef(t, low == "procedure")
            if self.at_op("("):
                paren = self.next()
                args: list[ast.Node] = []
                if not self.at_op(")"):
                    args.append(self.sequence())
                    while self.at_op(","):
                        self.next()
                        args.append(self.sequence())
                self.expect_op(")", f"to close the arguments of {t.value}", paren)
                return ast.Call(t.span, t.text, args)
            return ast.Name(t.span, t.text)
        if t.kind == OP and t.value == "(":
            inner = self.sequence()
            self.expect_op(")", "to close '('", t)
            return inner
        what = t.describe()
        raise IritError(f"expected an expression, found {what}", t.span, kind="syntax error")

    def funcdef(self, kw: Token, is_procedure: bool) -> ast.FuncDef:
        self.expect_op("(", "after 'function'")
        params: list[str] = []
        if not self.at_op(")"):
            while True:
                p = self.next()
                if p.kind != IDENT:
                    raise IritError(f"expected a parameter name, found {p.describe()}", p.span,
                                    kind="syntax error")
                params.append(p.text)
                if not self.at_op(","):
                    break
                self.next()
        self.expect_op(")", "to close the parameter list")
        items: list[ast.Node] = []
        while self.at_op(":"):
            self.next()
            items.append(self.logic())
        # Leading bare names followed by ':' are local variable declarations.
        locals_: list[str] = []
        k = 0
        while k < len(items) - 1 and isinstance(item := items[k], ast.Name):
            locals_.append(item.name)
            k += 1
        # its own text, kept with the function (a saved workspace writes it back)
        source = self.text[kw.pos:self.toks[self.i - 1].end]
        return ast.FuncDef(kw.span, is_procedure, params, locals_, items[k:], source)


def parse(src: Source) -> list[ast.Node]:
    """Parse a whole program into a list of statements."""
    return Parser(src).program()


def parse_program(src: Source) -> tuple[list[ast.Node], list[str]]:
    """The statements of a program and the text of each (from its first token to its ';')."""
    p = Parser(src)
    stmts = p.program()
    return stmts, [src.text[a:b] for a, b in p.bounds]


def needs_more(text: str) -> bool:
    """Whether more lines could still make ``text`` a program: the parser ran into the end
    of the text (``a = (1 +``, ``f = function(x):``, an open string or COMMENT block).
    False when it parses, and when it fails before its end (``a = (1 + * 2;``, ``b = (2 +
    ;``): no line after that can mend it, so it should run now and have its error
    reported rather than wait."""
    src = Source("<input>", text)
    try:
        p = Parser(src)
    except IritError as e:
        return e.message.startswith("unterminated")
    eof = p.toks[-1]
    try:
        stmts = p.program()
    except IritError as e:
        return e.span is eof.span
    except RecursionError:  # nested too deeply to parse: it never will
        return False
    return not stmts


def ready_to_run(text: str) -> bool:
    """Whether Enter (or the end of a line from a pipe) should run ``text`` now: it ends a
    statement, or it can never become valid (its error is then reported at once)."""
    return is_complete(text) or (bool(text.strip()) and not needs_more(text))


def is_complete(text: str) -> bool:
    """True when ``text`` ends a statement: a ';' outside parentheses and strings.

    Used by the REPL to decide whether Enter submits or continues the input.
    """
    depth = 0
    in_str = False
    esc = False
    last_semicolon = False
    comment = False
    for ch in text:
        if comment:
            if ch == "\n":
                comment = False
            continue
        if in_str:
            if esc:
                esc = False
            elif ch == "\\":
                esc = True
            elif ch == '"':
                in_str = False
            continue
        if ch == "#":
            comment = True
        elif ch == '"':
            in_str = True
            last_semicolon = False
        elif ch == "(":
            depth += 1
            last_semicolon = False
        elif ch == ")":
            depth -= 1
            last_semicolon = False
        elif ch == ";":
            last_semicolon = depth <= 0
        elif not ch.isspace():
            last_semicolon = False
    return last_semicolon and not in_str
