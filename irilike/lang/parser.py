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
        self.toks = tokenize(src)
        self.i = 0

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

    def expect_op(self, op: str, what: str) -> Token:
        t = self.peek()
        if t.kind == OP and t.value == op:
            return self.next()
        raise IritError(f"expected '{op}' {what}, found {t.describe()}", t.span, kind="syntax error")

    # grammar --------------------------------------------------------------
    def program(self) -> list[ast.Node]:
        stmts: list[ast.Node] = []
        while self.peek().kind != EOF:
            if self.at_op(";"):
                self.next()
                continue
            stmts.append(self.sequence())
            t = self.peek()
            if t.kind == EOF:
                raise IritError("expected ';' at the end of the statement", t.span,
                                kind="syntax error")
            self.expect_op(";", "at the end of the statement")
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
                self.next()
                args: list[ast.Node] = []
                if not self.at_op(")"):
                    args.append(self.sequence())
                    while self.at_op(","):
                        self.next()
                        args.append(self.sequence())
                self.expect_op(")", f"to close the arguments of {t.value}")
                return ast.Call(t.span, t.text, args)
            return ast.Name(t.span, t.text)
        if t.kind == OP and t.value == "(":
            inner = self.sequence()
            self.expect_op(")", "to close '('")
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
        return ast.FuncDef(kw.span, is_procedure, params, locals_, items[k:])


def parse(src: Source) -> list[ast.Node]:
    """Parse a whole program into a list of statements."""
    return Parser(src).program()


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
