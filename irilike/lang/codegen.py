"""The second compiler: loops and function bodies as Python source, compiled once.

The closures of ``interp.Compiler`` cost a Python call per node; in a loop or a
recursion those calls are most of the time (a fib(20) made some 12 per language
call).  Here the same node becomes Python statements in one function: a number in
a local, each check written out where the closure had a call.  What it generates
does what the closures do, in the same order (IRIT's right operand first), with
the same checks and messages at the same positions (runtime's helpers make the
messages of both).  A node it does not write out (a definition, ``free``,
``undo``) is the closure compiler's code, called from the generated source; a
construct Python cannot compile (nesting beyond its limits) leaves the whole
statement or function to the closures.

Used for: a top-level ``for`` / ``while`` (compiled when its statement is), and a
user function's call, compiled on its first call (``UserFunction._first_call``).
``IRILIKE_CODEGEN=0`` in the environment turns it off (the tests compare).
"""
from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any, Callable

from . import ast
from . import operators as ops
from .errors import Interrupt, IritError, Span
from .runtime import (
    FOR_TOL,
    MAX_DEPTH,
    UNDEF_REF,
    CallCode,
    Code,
    UserFunction,
    binary_other,
    chain_sum,
    chain_terms,
    copy_value,
    equal,
    guarded,
    need_number,
    order_error,
    overflow,
    pow_error,
    stopped,
    truth_error,
)

if TYPE_CHECKING:
    from .interp import Compiler

ENABLED = os.environ.get("IRILIKE_CODEGEN", "1") != "0"

#: what every generated module sees (constants of one compilation are added as k0, k1...)
_BASE: dict[str, Any] = {
    "IritError": IritError, "Interrupt": Interrupt, "UserFunction": UserFunction,
    "_copy": copy_value, "_overflow": overflow, "_binary": binary_other, "_guarded": guarded,
    "_unary": ops.apply_unary, "_equal": equal, "_order_error": order_error,
    "_truth_error": truth_error, "_pow": math.pow, "_pow_error": pow_error, "_num": need_number,
    "_stopped": stopped, "_chain_sum": chain_sum, "_UNDEF": UNDEF_REF, "_FOR_TOL": FOR_TOL,
    "MAX_DEPTH": MAX_DEPTH,
}

_ARITH_OPS = ("+", "-", "*")
_ORDER_OPS = ("<", ">", "<=", ">=")
_CONTROL = ("for", "if", "while")


class _Cannot(Exception):
    """The generator does not write this out (the closures run it)."""


class _Gen:
    """Python source for nodes of one compilation: ``expr`` writes the statements that
    compute a node's value and gives the name (or literal) holding it."""

    def __init__(self, comp: "Compiler") -> None:
        self.comp = comp
        self.ns: dict[str, Any] = dict(_BASE)
        self.names: dict[int, str] = {}
        self.kept: list[Any] = []     # the constants named by id stay alive
        self.lines: list[str] = []
        self.ind = 1
        self.n = 0
        self.ns["st"] = comp.st

    # the source -------------------------------------------------------------
    def k(self, obj: Any) -> str:
        """A name for a constant object (a span, a cell, a closure, a message)."""
        name = self.names.get(id(obj))
        if name is None:
            name = self.names[id(obj)] = f"k{len(self.names)}"
            self.ns[name] = obj
            self.kept.append(obj)
        return name

    def tmp(self) -> str:
        self.n += 1
        return f"t{self.n}"

    def emit(self, line: str) -> None:
        self.lines.append("    " * self.ind + line)

    def block(self, fill: Callable[[], Any]) -> None:
        """An indented block that ``fill`` writes (``pass`` if it writes nothing)."""
        self.ind += 1
        n = len(self.lines)
        fill()
        if len(self.lines) == n:
            self.emit("pass")
        self.ind -= 1

    def fallback(self, node: ast.Node) -> tuple[str, bool]:
        """The closure compiler's code for ``node``, called from the source."""
        t = self.tmp()
        self.emit(f"{t} = {self.k(self.comp.compile(node))}(f)")
        return t, False

    # expressions: (a Python expression holding the value, known to be a float) ----
    def expr(self, node: ast.Node) -> tuple[str, bool]:
        meth = getattr(self, "e_" + type(node).__name__, None)
        if meth is None:
            return self.fallback(node)
        return meth(node)

    def stmt(self, node: ast.Node) -> None:
        self.expr(node)

    def e_Num(self, node: ast.Num) -> tuple[str, bool]:
        v = float(node.value)
        if v - v == 0.0 and not math.copysign(1.0, v) < 0:
            return repr(v), True
        return self.k(v), True

    def e_Str(self, node: ast.Str) -> tuple[str, bool]:
        return self.k(node.value), False

    def e_Name(self, node: ast.Name) -> tuple[str, bool]:
        t = self.tmp()
        slot = self.comp._slot(node.name)
        if slot is not None:
            msg = f"variable '{node.name}' is used before it is set"
            self.emit(f"{t} = f[{slot}]")
            self.emit(f"if {t} is None: raise IritError({self.k(msg)}, {self.k(node.span)})")
        else:
            # the closure's read says what an unset name is (a function, unknown, ...)
            self.emit(f"{t} = {self.k(self.comp.st.cell(node.name))}.value")
            self.emit(f"if {t} is None: {t} = {self.k(self.comp.c_Name(node))}(f)")
        return t, False

    def e_Assign(self, node: ast.Assign) -> tuple[str, bool]:
        if isinstance(node.value, ast.FuncDef):
            return self.fallback(node)
        slot = self.comp._slot(node.name)
        if slot is None:
            cell = self.comp.st.cell(node.name)
            if cell.const:
                return self.fallback(node)  # (its compile-time error)
        v, known = self.expr(node.value)
        t = self.tmp()
        self.emit(f"{t} = {v}")
        if slot is not None:
            if not known:
                self.emit(f"if type({t}) is not float: {t} = _copy({t})")
            self.emit(f"f[{slot}] = {t}")
            return t, known
        if not known:
            # as in IRIT, an object takes the name of the variable it is stored in
            # (a function value is shared, not copied: it keeps its own name)
            self.emit(f"if type({t}) is not float:")
            self.ind += 1
            self.emit(f"{t} = _copy({t})")
            self.emit(f"if type({t}) is not str and type({t}) is not UserFunction "
                      f"and hasattr({t}, 'name'): {t}.name = {self.k(node.name)}")
            self.ind -= 1
        self.emit(f"{self.k(cell)}.value = {t}")
        return t, known

    def e_Seq(self, node: ast.Seq) -> tuple[str, bool]:
        r: tuple[str, bool] = ("None", False)
        for item in node.items:
            r = self.expr(item)
        return r

    def e_Unary(self, node: ast.Unary) -> tuple[str, bool]:
        a, known = self.expr(node.operand)
        sp = self.k(node.span)
        t = self.tmp()
        if node.op == "-":
            if known:
                self.emit(f"{t} = -{a}")
                return t, True
            self.emit(f"{t} = -{a} if type({a}) is float else _guarded(_unary, {sp}, '-', {a})")
            return t, False
        if not known:
            msg = self.k("'!' needs a number, got ")
            self.emit(f"if type({a}) is not float: raise IritError({msg} + "
                      f"{self.k(_type_name)}({a}), {sp})")
        self.emit(f"{t} = 1.0 if {a} == 0.0 else 0.0")
        return t, True

    def e_Binary(self, node: ast.Binary) -> tuple[str, bool]:
        op = node.op
        if op == "+" and isinstance(node.left, ast.Binary) and node.left.op == "+":
            return self._chain(node)
        if op in ("&&", "||"):
            return self._logic(node)
        sp = self.k(node.span)
        b, bk = self.expr(node.right)  # IRIT evaluates the right operand first
        a, ak = self.expr(node.left)
        floats = " and ".join(f"type({x}) is float" for x, k in ((a, ak), (b, bk)) if not k)
        t = self.tmp()
        if op in _ARITH_OPS or op == "/":
            def number() -> None:
                if op == "/":
                    self.emit(f"if {b} == 0.0: raise IritError('division by zero', {sp})")
                self.emit(f"{t} = {a} {op} {b}")
                self.emit(f"if {t} - {t} != 0.0: raise _overflow({a}, '{op}', {b}, {sp})")
            self._typed(floats, number, f"{t} = _binary('{op}', {a}, {b}, {sp}, st)")
            return t, not floats
        if op == "^":
            def power() -> None:
                self.emit(f"try: {t} = _pow({a}, {b})")
                self.emit(f"except (ValueError, OverflowError): raise _pow_error({a}, {b}, {sp}) from None")
            self._typed(floats, power, f"{t} = _binary('^', {a}, {b}, {sp}, st)")
            return t, not floats
        if op in ("==", "!="):
            neg = "" if op == "==" else "not "
            self._typed(floats, lambda: self.emit(f"{t} = 1.0 if {neg}({a} == {b}) else 0.0"),
                        f"{t} = 1.0 if {neg}_equal({a}, {b}) else 0.0")
            return t, True
        if op in _ORDER_OPS:
            if not floats:
                self.emit(f"{t} = 1.0 if {a} {op} {b} else 0.0")
                return t, True
            self.emit(f"if {floats}: {t} = 1.0 if {a} {op} {b} else 0.0")
            if not ak and not bk:  # (a number and a string cannot be compared)
                self.emit(f"elif type({a}) is str and type({b}) is str: {t} = 1.0 if {a} {op} {b} else 0.0")
            self.emit(f"else: raise _order_error('{op}', {a}, {b}, {sp})")
            return t, True
        raise _Cannot(op)  # pragma: no cover - the parser makes no other operator

    def _typed(self, floats: str, number: Callable[[], None], other: str) -> None:
        """``number()``'s code when the operands are numbers (the test ``floats``; none
        when both are known to be), else the line ``other``."""
        if not floats:
            number()
            return
        self.emit(f"if {floats}:")
        self.block(number)
        self.emit("else:")
        self.block(lambda: self.emit(other))

    def _logic(self, node: ast.Binary) -> tuple[str, bool]:
        op, sp = node.op, self.k(node.span)
        a, ak = self.expr(node.left)   # the left first: the right may not run
        if not ak:
            self.emit(f"if type({a}) is not float: raise _truth_error('{op}', {a}, {sp})")
        t = self.tmp()

        def right() -> None:
            b, bk = self.expr(node.right)
            if not bk:
                self.emit(f"if type({b}) is not float: raise _truth_error('{op}', {b}, {sp})")
            self.emit(f"{t} = 1.0 if {b} != 0.0 else 0.0")
        self.emit(f"if {a} {'!=' if op == '&&' else '=='} 0.0:")
        self.block(right)
        self.emit("else:")
        self.block(lambda: self.emit(f"{t} = {'0.0' if op == '&&' else '1.0'}"))
        return t, True

    def _chain(self, node: ast.Binary) -> tuple[str, bool]:
        terms, spans = chain_terms(node)
        # IRIT evaluates a + b + c as (a + b) + c, right operands first: c, b, a
        vals = [self.expr(x) for x in terms[::-1]][::-1]
        floats = " and ".join(f"type({x}) is float" for x, k in vals if not k)
        t = self.tmp()
        names = [x for x, _ in vals]

        def number() -> None:
            self.emit(f"{t} = {' + '.join(names)}")
            msg = self.k("number overflow: the sum is not a finite number")
            self.emit(f"if {t} - {t} != 0.0: raise IritError({msg}, {self.k(spans[0])})")
        self._typed(floats, number, f"{t} = _chain_sum([{', '.join(names)}], {self.k(spans)}, st)")
        return t, not floats

    # calls and control forms -------------------------------------------------------
    def e_Call(self, node: ast.Call) -> tuple[str, bool]:
        low = node.name.lower()
        if low in _CONTROL:
            getattr(self, "c_" + low)(node)
            return "None", False
        if low in ("free", "undo"):
            return self.fallback(node)
        cell, lookup, call_builtin = self.comp.call_parts(node)
        fn, b, t = self.tmp(), self.tmp(), self.tmp()
        self.emit(f"{fn} = {self.k(cell)}.value")
        # (an unknown function is an error before its arguments run)
        self.emit(f"if type({fn}) is not UserFunction: {b} = {self.k(lookup)}()")
        args = ", ".join(self.expr(a)[0] for a in node.args)
        self.emit(f"if type({fn}) is UserFunction: {t} = {fn}.call([{args}], {self.k(node.span)})")
        self.emit(f"else: {t} = {self.k(call_builtin)}({b}, [{args}])")
        return t, False

    def _condition(self, node: ast.Node, what: str) -> str:
        c, known = self.expr(node)
        if not known:
            self.emit(f"if type({c}) is not float: _num({c}, {self.k(what)}, {self.k(node.span)})")
        return c

    def c_if(self, node: ast.Call) -> None:
        if len(node.args) not in (2, 3):
            raise _Cannot("if")   # (the closure compiler's error)
        c = self._condition(node.args[0], "the condition of if")
        self.emit(f"if {c} != 0.0:")
        self.block(lambda: self.stmt(node.args[1]))
        if len(node.args) == 3:
            self.emit("else:")
            self.block(lambda: self.stmt(node.args[2]))

    def _stoppable(self, node: ast.Call, loop: Callable[[], None]) -> None:
        """``loop``'s code, a Ctrl-C or a timeout inside it located at the loop."""
        self.emit("try:")
        self.block(loop)
        x = self.tmp()
        self.emit(f"except (Interrupt, KeyboardInterrupt) as {x}:")
        self.block(lambda: self.emit(f"raise _stopped({x}, {self.k(node.span)}) from None"))

    def c_while(self, node: ast.Call) -> None:
        if len(node.args) != 2:
            raise _Cannot("while")

        def loop() -> None:
            self.emit("while True:")

            def body() -> None:
                c = self._condition(node.args[0], "the condition of while")
                self.emit(f"if {c} == 0.0: break")
                self.stmt(node.args[1])
            self.block(body)
        self._stoppable(node, loop)

    def c_for(self, node: ast.Call) -> None:
        if len(node.args) != 4:
            raise _Cannot("for")
        first, step_n, end_n, body_n = node.args
        var: str | None = None   # how the loop variable is written (f[k] or a cell's value)
        if isinstance(first, ast.Assign):
            slot = self.comp._slot(first.name)
            if slot is not None:
                var = f"f[{slot}]"
            else:
                cell = self.comp.st.cell(first.name)
                if cell.const:
                    raise _Cannot("for")
                var = f"{self.k(cell)}.value"
            start_n: ast.Node = first.value
        else:
            start_n = first
        v, s, e = self.tmp(), self.tmp(), self.tmp()
        # the step's sign, when it is written as a number (for (i = 1, 1, n, ...))
        sign = 0
        if isinstance(step_n, ast.Num):
            sign = (float(step_n.value) > 0) - (float(step_n.value) < 0)
        elif isinstance(step_n, ast.Unary) and step_n.op == "-" and isinstance(step_n.operand, ast.Num):
            sign = (float(step_n.operand.value) < 0) - (float(step_n.operand.value) > 0)

        def loop() -> None:
            self.emit(f"{v} = {self._number(start_n, 'the start of for', first.span)}")
            self.emit(f"{s} = {self._number(step_n, 'the step of for', step_n.span)}")
            self.emit(f"{e} = {self._number(end_n, 'the end of for', end_n.span)}")
            self.emit(f"if {s} == 0.0: raise IritError('the step of for is zero', {self.k(step_n.span)})")
            # As IRIT, the end is reached within a small tolerance (between 1e-6 and 1e-5
            # there: for (a = 0, 0.1, 0.3, ...) runs 4 times although 0.1 + 0.1 + 0.1 > 0.3)
            self.emit(f"{e} = {e} + min(_FOR_TOL, abs({s}) * 1e-3) * (1.0 if {s} > 0 else -1.0)")
            if sign > 0:
                test = f"{v} <= {e}"
            elif sign < 0:
                test = f"{v} >= {e}"
            else:
                up = self.tmp()
                self.emit(f"{up} = {s} > 0")
                test = f"({v} <= {e}) if {up} else ({v} >= {e})"
            self.emit(f"while {test}:")

            def body() -> None:
                if var is not None:
                    self.emit(f"{var} = {v}")
                self.stmt(body_n)
                if var is not None:
                    assert isinstance(first, ast.Assign)
                    self.emit(f"{v} = {var}")
                    msg = self.k(f"the loop variable '{first.name}' was set to ")
                    self.emit(f"if type({v}) is not float: raise IritError({msg} + "
                              f"{self.k(_type_name)}({v}), {self.k(node.span)})")
                self.emit(f"{v} += {s}")
            self.block(body)
        self._stoppable(node, loop)

    def _number(self, node: ast.Node, what: str, span: Span) -> str:
        x, known = self.expr(node)
        if not known:
            self.emit(f"if type({x}) is not float: _num({x}, {self.k(what)}, {self.k(span)})")
        return x

    # the compiled function -----------------------------------------------------------
    def build(self, name: str) -> Callable[..., Any]:
        src = "\n".join(self.lines) + "\n"
        exec(compile(src, f"<irilike {name}>", "exec"), self.ns)
        return self.ns[name]


#: CPython 3.11 specializes a function's bytecode (the adaptive interpreter) only from
#: its 8th call: a loop in a function called once ran at half speed.  Each generated
#: function returns at once when called with None for its frame, and is so called this
#: many times before it runs (later versions specialize from the first call: no harm).
_WARM_CALLS = 8
_WARM = "if f is None: return None  # (the warm-up calls)"


def _type_name(v: Any) -> str:
    from .builtins import type_name
    return type_name(v)


def compile_statement(comp: "Compiler", node: ast.Node) -> Code | None:
    """``node`` (a loop) as one Python function ``code(frame)``; None when the closures
    must run it."""
    if not ENABLED:
        return None
    g = _Gen(comp)
    try:
        g.lines.append("def code(f):")
        g.emit(_WARM)
        g.stmt(node)
        g.emit("return None")
        code = g.build("code")
        for _ in range(_WARM_CALLS):
            code(None)
        return code
    except (_Cannot, SyntaxError, RecursionError, MemoryError, ValueError, OverflowError):
        return None


def function_binder(sub: "Compiler", node: ast.FuncDef, nslots: int, ret_slot: int
                    ) -> Callable[[UserFunction], CallCode | None] | None:
    """What makes a value of the definition ``node`` its compiled ``call(vals, span)``
    (the source is written and compiled once, on the first call of any of its values);
    None when codegen is off."""
    if not ENABLED:
        return None
    made: list[Callable[[UserFunction], CallCode] | None] = []

    def bind(u: UserFunction) -> CallCode | None:
        if not made:
            made.append(_function_factory(sub, node, nslots, ret_slot))
        factory = made[0]
        return factory(u) if factory is not None else None
    return bind


def _function_factory(sub: "Compiler", node: ast.FuncDef, nslots: int, ret_slot: int
                      ) -> Callable[[UserFunction], CallCode] | None:
    """``bind(u)`` giving ``u``'s call: UserFunction.invoke_closures written out, the
    body inline (u is the value called: its name is the one errors give)."""
    g = _Gen(sub)
    g.ns["interp"] = sub.interp
    nparams = len(node.params)
    extra = nslots - nparams
    g.lines += ["def bind(u):", "    def call(f, span):"]
    g.ind = 2
    try:
        g.emit(_WARM)
        g.emit(f"if len(f) != {nparams}: raise u.arity_error(f, span)")
        for i in range(nparams):
            g.emit(f"if type(f[{i}]) is not float: f[{i}] = _copy(f[{i}])")
        if extra:
            g.emit(f"f.extend({(None,) * extra!r})")
        g.emit("interp.depth += 1")
        g.emit("try:")
        g.ind += 1
        msg = g.k(f"recursion too deep (more than {MAX_DEPTH} nested calls)")
        g.emit(f"if interp.depth > MAX_DEPTH: raise IritError({msg}, span)")
        for item in node.body:
            g.stmt(item)
        g.emit(f"r = f[{ret_slot}]")
        g.ind -= 1
        x = g.tmp()
        g.emit(f"except IritError as {x}:")
        # every call is kept (the format shows the innermost and outermost ones)
        g.emit(f"    {x}.chain.append(u.called_at(span))")
        g.emit("    raise")
        g.emit("except RecursionError:")
        g.emit("    raise IritError('recursion too deep', span) from None")
        g.emit("finally:")
        g.emit("    interp.depth -= 1")
        if node.is_procedure:
            g.emit("return None")
        else:
            g.emit("return _UNDEF[0] if r is None else r")
        g.ind = 1
        g.emit("return call")
        bind = g.build("bind")
        warm = bind(None)
        for _ in range(_WARM_CALLS):
            warm(None, None)
        return bind
    except (_Cannot, SyntaxError, RecursionError, MemoryError, ValueError, OverflowError):
        return None
