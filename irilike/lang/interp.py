"""Evaluation: the AST is compiled once into nested Python closures.

Names are resolved at compile time: a function's parameters and locals become
slots of a frame list, every other name becomes a global :class:`Cell`, and
built-ins are looked up once.  Number arithmetic takes a fast path before the
overload table.  This makes the interpreter several times faster than a plain
tree walker (see benchmarks/interp.py).  Loops of a session's statements and the
bodies of user functions go one step further: ``codegen`` writes them out as Python
source (it falls back on these closures for what it does not write out).
"""
from __future__ import annotations

import math
import os
import sys
from typing import Any, Callable

from . import ast, codegen, progress
from . import operators as ops
from .builtins import REGISTRY, Builtin, type_name
from .errors import ExitRequest, Interrupt, IritError, Source, Span
from .journal import Journal
from .parser import parse_program
from .runtime import ARITH as _ARITH
from .runtime import FOR_TOL as _FOR_TOL
from .runtime import MAX_DEPTH, Code, UserFunction, chain_sum, chain_terms, pow_error
from .runtime import ORDER as _ORDER
from .runtime import UNDEF_REF as _UNDEF_REF
from .runtime import copy_value as _copy
from .runtime import equal as _equal
from .runtime import guarded as _guarded
from .runtime import internal as _internal
from .runtime import overflow as _overflow
from .runtime import stopped as _stopped
from .state import Cell, State

MAX_INCLUDE_DEPTH = 10    # as IRIT

_CONTROL = ("for", "if", "while")

__all__ = ["MAX_DEPTH", "MAX_INCLUDE_DEPTH", "Compiler", "Interpreter", "UserFunction"]

class Compiler:
    """Turns AST nodes into closures ``code(frame) -> value``."""

    def __init__(self, interp: "Interpreter", scope: dict[str, int] | None = None,
                 loops: bool = False):
        self.interp = interp
        self.st = interp.state
        self.scope = scope  # None at top level: every name is global
        # loops compiled to Python (codegen) as they are compiled: a session's statements
        # (a function's body is compiled to Python as a whole, on its first call)
        self.loops = loops

    # names ----------------------------------------------------------------
    def _slot(self, name: str) -> int | None:
        if self.scope is None:
            return None
        return self.scope.get(name.lower())

    def compile(self, node: ast.Node) -> Code:
        meth = getattr(self, "c_" + type(node).__name__)
        return meth(node)

    def c_Num(self, node: ast.Num) -> Code:
        v = float(node.value)
        return lambda f: v

    def c_Str(self, node: ast.Str) -> Code:
        v = node.value
        return lambda f: v

    def c_Name(self, node: ast.Name) -> Code:
        name, span = node.name, node.span
        slot = self._slot(name)
        if slot is not None:
            def local(f: list) -> Any:
                v = f[slot]
                if v is None:
                    raise IritError(f"variable '{name}' is used before it is set", span)
                return v
            return local
        cell = self.st.cell(name)
        interp = self.interp

        def glob(f: list) -> Any:
            v = cell.value
            if v is None:
                if name.lower() in REGISTRY:
                    raise IritError(f"'{name}' is a function: call it as {name}(...)", span)
                raise IritError(interp.unknown_variable_message(name), span)
            return v
        return glob

    def c_Assign(self, node: ast.Assign) -> Code:
        name, span = node.name, node.span
        rhs = self.compile(node.value)
        slot = self._slot(name)
        if isinstance(node.value, ast.FuncDef):
            fname = name
            inner = rhs

            def rhs(f: list) -> Any:
                fn = inner(f)
                fn.name = fname
                return fn
        if slot is not None:
            def set_local(f: list) -> Any:
                v = rhs(f)
                if type(v) is not float:
                    v = _copy(v)
                f[slot] = v
                return v
            return set_local
        cell = self.st.cell(name)
        if cell.const:
            raise IritError(f"'{name}' is a constant and cannot be assigned: pick another name "
                            f"(help(\"{name}\") says what it is)", span)

        def set_global(f: list) -> Any:
            v = rhs(f)
            if type(v) is not float:
                v = _copy(v)
                # as in IRIT, an object takes the name of the variable it is stored in
                # (saved files and illustrt's output carry it; view_mat stays VIEW_MAT)
                # (a function value is shared, not copied: it keeps its own name)
                if type(v) is not str and type(v) is not UserFunction and hasattr(v, "name"):
                    v.name = name
            cell.value = v
            return v
        return set_global

    # operators ------------------------------------------------------------
    def c_Binary(self, node: ast.Binary) -> Code:
        op, span = node.op, node.span
        if op == "+" and isinstance(node.left, ast.Binary) and node.left.op == "+":
            return self._chain(node)
        left, right = self.compile(node.left), self.compile(node.right)
        st = self.st

        def generic(a: Any, b: Any) -> Any:
            return _guarded(ops.apply_binary, span, op, a, b, st)

        shaped = self._shaped_binary(node, left, right, generic)
        if shaped is not None:
            return shaped

        # One closure per operator on purpose: the float fast path must not pay for a
        # dispatch on the operator (it is the interpreter's hottest code).
        if op == "+":
            def code(f: list) -> Any:
                b = right(f)  # IRIT evaluates the right operand first
                a = left(f)
                if type(a) is float and type(b) is float:
                    r = a + b
                    if r - r == 0.0:  # finite (inf - inf and nan - nan are nan)
                        return r
                    raise _overflow(a, "+", b, span)
                return generic(a, b)
        elif op == "-":
            def code(f: list) -> Any:
                b = right(f)  # IRIT evaluates the right operand first
                a = left(f)
                if type(a) is float and type(b) is float:
                    r = a - b
                    if r - r == 0.0:  # finite (inf - inf and nan - nan are nan)
                        return r
                    raise _overflow(a, "-", b, span)
                return generic(a, b)
        elif op == "*":
            def code(f: list) -> Any:
                b = right(f)  # IRIT evaluates the right operand first
                a = left(f)
                if type(a) is float and type(b) is float:
                    r = a * b
                    if r - r == 0.0:  # finite (inf - inf and nan - nan are nan)
                        return r
                    raise _overflow(a, "*", b, span)
                return generic(a, b)
        elif op == "/":
            def code(f: list) -> Any:
                b = right(f)  # IRIT evaluates the right operand first
                a = left(f)
                if type(a) is float and type(b) is float:
                    if b == 0.0:
                        raise IritError("division by zero", span)
                    r = a / b
                    if r - r == 0.0:
                        return r
                    raise _overflow(a, "/", b, span)
                return generic(a, b)
        elif op == "^":
            def code(f: list) -> Any:
                b = right(f)  # IRIT evaluates the right operand first
                a = left(f)
                if type(a) is float and type(b) is float:
                    try:
                        r = math.pow(a, b)
                    except (ValueError, OverflowError):
                        raise pow_error(a, b, span) from None
                    return r
                return generic(a, b)
        elif op in ("==", "!="):
            want = op == "=="

            def code(f: list) -> Any:
                b = right(f)  # IRIT evaluates the right operand first
                a = left(f)
                if type(a) is float and type(b) is float:
                    return 1.0 if (a == b) == want else 0.0
                return 1.0 if _equal(a, b) == want else 0.0
        elif op in ("<", ">", "<=", ">="):
            cmp = {"<": lambda a, b: a < b, ">": lambda a, b: a > b,
                   "<=": lambda a, b: a <= b, ">=": lambda a, b: a >= b}[op]

            def code(f: list) -> Any:
                b = right(f)  # IRIT evaluates the right operand first
                a = left(f)
                if (type(a) is float and type(b) is float) or (type(a) is str and type(b) is str):
                    return 1.0 if cmp(a, b) else 0.0
                raise IritError(f"'{op}' is not defined for {type_name(a)} {op} {type_name(b)}", span)
        elif op in ("&&", "||"):
            is_and = op == "&&"

            def truth(v: Any) -> bool:
                if type(v) is not float:
                    raise IritError(f"'{op}' needs numbers, got {type_name(v)}", span)
                return v != 0.0

            def code(f: list) -> Any:
                a = truth(left(f))
                if is_and:
                    return 1.0 if a and truth(right(f)) else 0.0
                return 1.0 if a or truth(right(f)) else 0.0
        else:  # pragma: no cover - the parser makes no other operator
            raise IritError(f"unknown operator {op}", span)
        return code

    def _shaped_binary(self, node: ast.Binary, left: Code, right: Code,
                       generic: Callable[[Any, Any], Any]) -> Code | None:
        """``+ - *`` and the order comparisons in the two shapes that loops and recursions
        spend their time in, one call fewer than the general closures: a number constant
        on the right (``i * 2``, ``n - 1``, ``n < 2``), and a variable on the left (``s +
        ...``), read in place.  Other values take the general path (``generic``, or the
        comparison's error), so the results are the same."""
        op, span = node.op, node.span
        arith = _ARITH.get(op)
        order = _ORDER.get(op)
        if arith is None and order is None:
            return None

        def compare_values(a: Any, b: Any) -> float:
            if type(a) is str and type(b) is str:
                return 1.0 if order(a, b) else 0.0  # type: ignore[misc]
            raise IritError(f"'{op}' is not defined for {type_name(a)} {op} {type_name(b)}", span)

        if isinstance(node.right, ast.Num):
            c = float(node.right.value)
            if arith is not None:
                def const_right(f: list) -> Any:
                    a = left(f)
                    if type(a) is float:
                        r = arith(a, c)
                        if r - r == 0.0:  # finite
                            return r
                        raise _overflow(a, op, c, span)
                    return generic(a, c)
                return const_right
            assert order is not None

            def compare_const(f: list) -> Any:
                a = left(f)
                if type(a) is float:
                    return 1.0 if order(a, c) else 0.0
                return compare_values(a, c)
            return compare_const
        if arith is None or not isinstance(node.left, ast.Name) or self._slot(node.left.name) is not None:
            return None
        cell = self.st.cell(node.left.name)

        def var_left(f: list) -> Any:
            b = right(f)  # first, as IRIT (it may set the variable on the left)
            a = cell.value
            if a is None:
                a = left(f)  # (its message: used before it is set, or a function)
            if type(a) is float and type(b) is float:
                r = arith(a, b)
                if r - r == 0.0:  # finite
                    return r
                raise _overflow(a, op, b, span)
            return generic(a, b)
        return var_left

    def _chain(self, node: ast.Binary) -> Code:
        """``a + b + c ...``: numbers summed fast; geometry through an n-ary row."""
        terms, spans = chain_terms(node)
        rcodes = [self.compile(t) for t in terms][::-1]
        st = self.st

        def code(f: list) -> Any:
            # IRIT evaluates a + b + c as (a + b) + c, right operands first: c, b, a
            return chain_sum([c(f) for c in rcodes][::-1], spans, st)
        return code

    def c_Unary(self, node: ast.Unary) -> Code:
        op, span = node.op, node.span
        operand = self.compile(node.operand)
        if op == "-":
            def neg(f: list) -> Any:
                a = operand(f)
                if type(a) is float:
                    return -a
                return _guarded(ops.apply_unary, span, "-", a)
            return neg

        def not_(f: list) -> Any:
            a = operand(f)
            if type(a) is not float:
                raise IritError(f"'!' needs a number, got {type_name(a)}", span)
            return 1.0 if a == 0.0 else 0.0
        return not_

    def c_Seq(self, node: ast.Seq) -> Code:
        items = [self.compile(n) for n in node.items]
        if len(items) == 1:
            return items[0]

        def seq(f: list) -> Any:
            r = None
            for c in items:
                r = c(f)
            return r
        return seq

    # definitions ------------------------------------------------------------
    def c_FuncDef(self, node: ast.FuncDef) -> Code:
        scope: dict[str, int] = {}
        for n in node.params + node.locals + ["return"]:
            scope.setdefault(n.lower(), len(scope))
        sub = Compiler(self.interp, scope)
        body_items = [sub.compile(n) for n in node.body]
        ret_slot = scope["return"]
        nslots = len(scope)
        interp = self.interp
        bind = codegen.function_binder(sub, node, nslots, ret_slot)
        nparams = len(node.params)
        is_proc = node.is_procedure
        span = node.span
        source = node.source

        def body(f: list) -> Any:
            for c in body_items:
                c(f)
            return f[ret_slot]

        def make(f: list) -> UserFunction:
            return UserFunction("<anonymous>", nparams, nslots, body, ret_slot, is_proc, span, source,
                                interp, bind)
        return make

    # calls ------------------------------------------------------------------
    def c_Call(self, node: ast.Call) -> Code:
        low = node.name.lower()
        if low in _CONTROL or low == "free":
            return getattr(self, "control_" + low)(node)
        args = [self.compile(a) for a in node.args]
        cell, lookup, call_builtin = self.call_parts(node)
        span = node.span

        def call(f: list) -> Any:
            fn = cell.value
            if type(fn) is UserFunction:
                return fn.call([a(f) for a in args], span)
            # (an unknown function is an error before its arguments run)
            return call_builtin(lookup(), [a(f) for a in args])
        return call

    def call_parts(self, node: ast.Call) -> tuple[Cell, Callable[[], Builtin], Callable[[Builtin, list], Any]]:
        """What a call of a name needs besides its arguments: the name's cell (a user
        function is called through it), ``lookup()`` giving the built-in of that name
        (or the error that there is none), and ``call_builtin(b, vals)``."""
        low = node.name.lower()
        if low == "undo":  # code that undoes needs the journal (a script has none by default)
            self.interp.enable_journal()
        name, span = node.name, node.span
        arg_spans = [a.span for a in node.args]
        nargs = len(arg_spans)
        cell = self.st.cell(name)
        st = self.st
        interp = self.interp
        builtin_ref: list[Builtin | None] = [REGISTRY.get(low)]

        def lookup() -> Builtin:
            b = builtin_ref[0]
            if b is None:
                b = builtin_ref[0] = REGISTRY.get(low)
                if b is None:
                    raise IritError(interp.unknown_function_message(name), span)
            return b

        def call_builtin(b: Builtin, vals: list) -> Any:
            try:
                vals = b.check(vals)
                r = b.func(st, *vals)
            except IritError as e:
                if e.span is None:
                    e.span = arg_spans[e.arg] if e.arg is not None and e.arg < nargs else span
                raise
            except ExitRequest:
                raise
            except (Interrupt, KeyboardInterrupt) as e:
                raise _stopped(e, span) from None
            except RecursionError:
                raise IritError("recursion too deep", span) from None
            except MemoryError:
                raise IritError(f"{name}: out of memory", span) from None
            except Exception as e:
                raise _internal(e, span) from e
            t = type(r)
            if t is float:
                if r - r == 0.0:
                    return r
                raise IritError(f"{name}: the result is not a finite number", span)
            if t is str:
                return r
            if r is None:
                return _UNDEF_REF[0]
            if t is int or t is bool:
                return float(r)
            if hasattr(r, "dtype") and getattr(r, "shape", None) == ():
                return float(r)
            return r
        return cell, lookup, call_builtin

    # control forms ------------------------------------------------------------
    def _number(self, v: Any, what: str, span: Span) -> float:
        if type(v) is not float:
            raise IritError(f"{what} must be a number, got {type_name(v)}", span)
        return v

    def control_free(self, node: ast.Call) -> Code:
        if len(node.args) != 1 or not isinstance(node.args[0], ast.Name):
            raise IritError("free expects one variable name, e.g. free(x)", node.span)
        name = node.args[0].name
        slot = self._slot(name)
        if slot is not None:
            def free_local(f: list) -> Any:
                f[slot] = None
            return free_local
        cell = self.st.cell(name)
        if cell.const:
            raise IritError(f"'{name}' is a constant and cannot be freed", node.span)

        def free_global(f: list) -> Any:
            cell.value = None
        return free_global

    def control_if(self, node: ast.Call) -> Code:
        if len(node.args) not in (2, 3):
            raise IritError("if expects (condition, then) or (condition, then, else)", node.span)
        cond = self.compile(node.args[0])
        then = self.compile(node.args[1])
        other = self.compile(node.args[2]) if len(node.args) == 3 else None
        cspan = node.args[0].span
        num = self._number

        def code(f: list) -> Any:
            c = cond(f)
            if type(c) is not float:
                c = num(c, "the condition of if", cspan)
            if c != 0.0:
                then(f)
            elif other is not None:
                other(f)
            return None
        return code

    def control_while(self, node: ast.Call) -> Code:
        return self._loop(node, self._closure_while)

    def control_for(self, node: ast.Call) -> Code:
        return self._loop(node, self._closure_for)

    def _loop(self, node: ast.Call, closures: Callable[[ast.Call], Code]) -> Code:
        """A loop's code: Python compiled from it (codegen) where the compiler compiles
        loops so, else (or when codegen cannot) the closures.  The closures are made
        first in any case: they give the compile-time errors (and serve codegen as the
        code of the nodes it does not write out)."""
        if not self.loops:
            return closures(node)
        self.loops = False   # (a loop inside is written out with this one)
        try:
            code = closures(node)
        finally:
            self.loops = True
        return codegen.compile_statement(self, node) or code

    def _closure_while(self, node: ast.Call) -> Code:
        if len(node.args) != 2:
            raise IritError("while expects (condition, body)", node.span)
        cond = self.compile(node.args[0])
        body = self.compile(node.args[1])
        cspan = node.args[0].span
        num = self._number

        span = node.span

        def code(f: list) -> Any:
            try:
                while True:
                    c = cond(f)
                    if type(c) is not float:
                        c = num(c, "the condition of while", cspan)
                    if c == 0.0:
                        return None
                    body(f)
            except (Interrupt, KeyboardInterrupt) as e:
                raise _stopped(e, span) from None
        return code

    def _closure_for(self, node: ast.Call) -> Code:
        if len(node.args) != 4:
            raise IritError("for expects (start, step, end, body), e.g. for (i = 1, 1, 10, body)",
                            node.span)
        first, step_n, end_n, body_n = node.args
        span = node.span
        step = self.compile(step_n)
        end = self.compile(end_n)
        body = self.compile(body_n)
        num = self._number
        setv: Callable[[list, float], None] | None
        getv: Callable[[list], Any] | None
        gcell = None
        if isinstance(first, ast.Assign):
            start = self.compile(first.value)
            slot = self._slot(first.name)
            if slot is None:
                cell = gcell = self.st.cell(first.name)
                if cell.const:
                    raise IritError(f"'{first.name}' is a constant and cannot be a loop variable",
                                    first.span)

                def setv(f: list, v: float) -> None:
                    cell.value = v

                def getv(f: list) -> Any:
                    return cell.value
            else:
                def setv(f: list, v: float) -> None:
                    f[slot] = v

                def getv(f: list) -> Any:
                    return f[slot]
            vname = first.name
        else:
            start = self.compile(first)
            setv = getv = None
            vname = None

        def code(f: list) -> Any:
            try:
                return loop(f)
            except (Interrupt, KeyboardInterrupt) as e:
                raise _stopped(e, span) from None

        def loop(f: list) -> Any:
            v = num(start(f), "the start of for", first.span)
            s = num(step(f), "the step of for", step_n.span)
            e = num(end(f), "the end of for", end_n.span)
            if s == 0.0:
                raise IritError("the step of for is zero", step_n.span)
            # As IRIT, the end is reached within a small tolerance (between 1e-6 and 1e-5
            # there: for (a = 0, 0.1, 0.3, ...) runs 4 times although 0.1 + 0.1 + 0.1 > 0.3)
            e = e + min(_FOR_TOL, abs(s) * 1e-3) * (1.0 if s > 0 else -1.0)
            if setv is None or getv is None:  # (both or neither)
                while (v <= e) if s > 0 else (v >= e):
                    body(f)
                    v += s
                return None
            if gcell is not None:  # a global loop variable, set and read in place
                while (v <= e) if s > 0 else (v >= e):
                    gcell.value = v
                    body(f)
                    v = gcell.value
                    if type(v) is not float:
                        raise IritError(f"the loop variable '{vname}' was set to {type_name(v)}", span)
                    v += s
                return None
            while (v <= e) if s > 0 else (v >= e):
                setv(f, v)
                body(f)
                v = getv(f)
                if type(v) is not float:
                    raise IritError(f"the loop variable '{vname}' was set to {type_name(v)}", span)
                v += s
            return None
        return code



class Interpreter:
    """Runs source text against a :class:`State`."""

    def __init__(self, state: State | None = None, undefined: Any = None):
        # The library (irilike.library.setup.new_interpreter) installs built-ins,
        # constants and hooks; the language itself knows none of them.
        self.state = state if state is not None else State()
        self.state.hooks["interp"] = self
        self.depth = 0
        self.running = 0   # run_text calls in progress (an include runs inside a statement)
        self.echo = True
        self.irit_echo = False
        if undefined is not None:
            _UNDEF_REF[0] = undefined

    # calling ------------------------------------------------------------------
    def invoke(self, fn: UserFunction, vals: list, span: Span) -> Any:
        """Call a user function with the argument values ``vals`` (the list becomes its frame)."""
        return fn.call(vals, span)

    def unknown_function_message(self, name: str) -> str:
        hooks = self.state.hooks
        known = hooks.get("is_irit_function")
        if known is not None and known(name):
            return f"'{name}' is an IRIT function irilike does not support yet"
        value = self.state.get(name)
        if value is not None:
            return f"'{name}' is a variable (a {type_name(value)}), not a function"
        return self._suggested(f"undefined function '{name}'", name, "function")

    def unknown_variable_message(self, name: str) -> str:
        known = self.state.hooks.get("is_irit_constant")
        if known is not None and known(name):
            return f"'{name}' is an IRIT constant irilike does not support yet"
        return self._suggested(f"undefined variable '{name}'", name, "variable")

    def _suggested(self, message: str, name: str, kind: str) -> str:
        """The message with the library's 'did you mean' (hook "suggest"), if it has one."""
        hint = self.state.hooks.get("suggest")
        extra = hint(self.state, name, kind) if hint is not None else None
        return f"{message} ({extra})" if extra else message

    # running ------------------------------------------------------------------
    def compile_program(self, text: str, name: str, first_line: int = 1
                        ) -> list[tuple[ast.Node, Code, str]]:
        """Each statement of ``text``: its node, its compiled code and its own text."""
        src = Source(name, text, first_line)
        try:
            stmts, texts = parse_program(src)
            comp = Compiler(self, loops=True)
            # a top-level 'a : b : c' echoes each of its bare expressions, as IRIT does:
            # its items are compiled apart (one statement still, for undo and the log)
            return [(s, _Items([comp.compile(i) for i in s.items]) if isinstance(s, ast.Seq)
                     else comp.compile(s), t) for s, t in zip(stmts, texts)]
        except RecursionError:
            # The parser and compiler recurse once per nesting level of the source.
            raise IritError("the source is nested too deeply (too many parentheses, operators "
                            "or calls inside each other)", Span(src, 1, 1)) from None

    def run_text(self, text: str, name: str = "<string>", echo: bool | None = None,
                 first_line: int = 1) -> Any:
        """Parse and run ``text`` (whose first line is line ``first_line`` of ``name``);
        raises IritError on the first error."""
        echo = self.echo if echo is None else echo
        result = None
        program = self.compile_program(text, name, first_line)
        # the journal (undo, the log) sees the session's own statements: an included
        # file or a loaded workspace is part of the statement that ran it
        journal = self.state.journal if not self.running else None
        # the whole input is one task: long work inside it shows as a progress line
        busy = progress.task("running") if not self.running else progress.QUIET
        self.running += 1
        try:
            busy.__enter__()
            for node, code, stmt in program:
                before = journal.begin() if journal is not None else None
                ok = False
                try:
                    if isinstance(code, _Items):
                        assert isinstance(node, ast.Seq)
                        for item, item_code in zip(node.items, code.codes):
                            result = item_code([])
                            if echo and self._echoes(item, result) and item is not node.items[-1]:
                                self.echo_value(item, result)
                        node_echo = node.items[-1]
                    else:
                        result = code([])
                        node_echo = node
                    ok = True
                except RecursionError:
                    raise IritError("recursion too deep", node.span) from None
                except (Interrupt, KeyboardInterrupt) as e:
                    raise _stopped(e, node.span) from None
                finally:
                    if journal is not None:
                        journal.end(before or [], stmt, node.span.where(), ok)
                if echo and self._echoes(node_echo, result):
                    self.echo_value(node_echo, result)
        finally:
            self.running -= 1
            busy.__exit__(None, None, None)
        return result

    @staticmethod
    def _echoes(node: ast.Node, result: Any) -> bool:
        """A statement's value is shown: a bare expression with a value (assignments,
        control forms, definitions and procedures show nothing)."""
        return (not isinstance(node, ast.Assign) and result is not None
                and result is not _UNDEF_REF[0] and not _is_silent(node))

    def enable_journal(self) -> Journal:
        """Keep undo steps from now on (the shell, the notebook, a script calling undo)."""
        st = self.state
        if st.journal is None:
            st.journal = Journal(st)
        return st.journal

    def echo_value(self, node: ast.Node, value: Any) -> None:
        hook = self.state.hooks.get("echo")
        if hook is not None:
            hook(self, node, value)
        else:
            print(repr(value), file=self.state.out)

    def run_file(self, path: str) -> Any:
        try:
            with open(path, encoding="utf-8", errors="replace") as fh:
                text = fh.read()
        except OSError as e:
            raise IritError(f"cannot read {path}: {e.strerror}") from None
        st = self.state
        st.include_stack.append(os.path.abspath(path))
        try:
            return self.run_text(text, path)
        finally:
            st.include_stack.pop()

    def include(self, name: str, span: Span | None = None) -> None:
        st = self.state
        if len(st.include_stack) >= MAX_INCLUDE_DEPTH + 1:
            raise IritError(f"include nested too deeply (more than {MAX_INCLUDE_DEPTH} levels)", span)
        path = self.find_include(name)
        if path is None:
            raise IritError(f"include: cannot find '{name}' (searched the current directory, the "
                            "including file's directory, IRILIKE_INCLUDE, IRIT_INCLUDE and stdlib)",
                            span)
        if os.path.abspath(path) in st.include_stack:
            raise IritError(f"include cycle: '{name}' is already being included", span)
        self.run_file(path)

    def find_include(self, name: str) -> str | None:
        st = self.state
        dirs = [os.getcwd()]
        if st.include_stack:
            dirs.append(os.path.dirname(st.include_stack[-1]))
        for var in ("IRILIKE_INCLUDE", "IRIT_INCLUDE"):
            dirs.extend(d for d in os.environ.get(var, "").split(os.pathsep) if d)
        dirs.extend(st.include_dirs)  # the library appends stdlib/ last
        for d in dirs:
            p = os.path.join(d, name)
            if os.path.isfile(p):
                return p
            if not os.path.splitext(name)[1]:
                for ext in (".irs", ".irt"):
                    if os.path.isfile(p + ext):
                        return p + ext
        return None


class _Items:
    """The compiled items of a top-level ``a : b : c``: run as one statement, the value
    the last item's (``run_text`` runs them one by one to echo each)."""

    __slots__ = ("codes",)

    def __init__(self, codes: list[Code]) -> None:
        self.codes = codes

    def __call__(self, f: list) -> Any:
        r = None
        for c in self.codes:
            r = c(f)
        return r


#: calls that show no value when they set something: IRIT's procedures that irilike gives
#: a value (viewstate returns the old setting; asked with its name alone, it shows it)
_QUIET_SETTERS = {"viewstate"}


def _is_silent(node: ast.Node) -> bool:
    """Control forms, definitions and IRIT's setting procedures do not echo their value."""
    if not isinstance(node, ast.Call):
        return False
    low = node.name.lower()
    return low in _CONTROL or (low in _QUIET_SETTERS and len(node.args) >= 2)


def format_error(e: IritError) -> str:
    return e.format()


def set_recursion_limit() -> None:
    # Each language call level uses a handful of Python frames.
    if sys.getrecursionlimit() < 20000:
        sys.setrecursionlimit(20000)
