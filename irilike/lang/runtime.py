"""What running code of the language needs, whichever way it was compiled: the
function value, value copies, the errors' wording and the shared numeric rules.

Both compilers use these (``interp``: nested closures; ``codegen``: Python source),
so that a value, a message or a position is the same whichever of them ran.
"""
from __future__ import annotations

import operator
from typing import TYPE_CHECKING, Any, Callable

from . import ast
from . import operators as ops
from .builtins import type_name
from .errors import ExitRequest, Interrupt, IritError, Span

if TYPE_CHECKING:
    from .interp import Interpreter

Code = Callable[[list], Any]
#: how a user function is called: (arguments' list, which becomes its frame; call span)
CallCode = Callable[[list, Span], Any]

MAX_DEPTH = 1000          # user-function call depth before "recursion too deep"
FOR_TOL = 5e-6  # how far past its end a for loop still runs (IRIT's is in [1e-6, 1e-5))

#: the "undefined" value a function that sets no return gives (the library's, set by
#: the Interpreter; a list so compiled code reads it at run time)
UNDEF_REF: list[Any] = [None]

# the operators with a float fast path of one C call
# (operator's functions are C calls: cheaper than a closure of our own)
ARITH: dict[str, Callable[[float, float], float]] = {"+": operator.add, "-": operator.sub,
                                                     "*": operator.mul}
ORDER: dict[str, Callable[[Any, Any], bool]] = {"<": operator.lt, ">": operator.gt,
                                                "<=": operator.le, ">=": operator.ge}


class UserFunction:
    """A function or procedure defined in the language.

    ``call(vals, span)`` runs it (``vals`` becomes its frame).  It starts as
    ``_first_call``, which asks ``bind`` (codegen's, shared by the values of one
    definition) for the function compiled to Python; when there is none, the
    closures in ``body`` run it (``invoke_closures``)."""

    TYPE_NAME = "function"
    __slots__ = ("name", "nparams", "nslots", "body", "ret_slot", "is_procedure", "span", "source",
                 "interp", "call", "_bind")

    def __init__(self, name: str, nparams: int, nslots: int, body: Code, ret_slot: int,
                 is_procedure: bool, span: Span, source: str = "",
                 interp: "Interpreter | None" = None,
                 bind: "Callable[[UserFunction], CallCode | None] | None" = None):
        self.name = name
        self.nparams = nparams
        self.nslots = nslots
        self.body = body
        self.ret_slot = ret_slot
        self.is_procedure = is_procedure
        self.span = span
        self.source = source  # its definition's text ("function(n): ..."), as written
        self.interp = interp
        self._bind = bind
        self.call: CallCode = self._first_call if bind is not None else self.invoke_closures

    def summary(self) -> str:
        kind = "procedure" if self.is_procedure else "function"
        return f"{kind} {self.name} ({self.nparams} parameter{'s' if self.nparams != 1 else ''})"

    def copy(self) -> "UserFunction":
        return self

    def _first_call(self, vals: list, span: Span) -> Any:
        # compiled on its first call, not when defined: start-up defines dozens of
        # functions (stdlib/init.irs) that most sessions never call
        bind, self._bind = self._bind, None
        call = bind(self) if bind is not None else None
        self.call = call if call is not None else self.invoke_closures
        return self.call(vals, span)

    def arity_error(self, vals: list, span: Span) -> IritError:
        return IritError(f"{self.name} expects {self.nparams} argument"
                         f"{'s' if self.nparams != 1 else ''}, got {len(vals)}", span)

    def called_at(self, span: Span) -> str:
        """The line of an error's call chain this call adds."""
        return f"in {'procedure' if self.is_procedure else 'function'} {self.name}, called at {span.where()}"

    def invoke_closures(self, vals: list, span: Span) -> Any:
        """Run the body's closures (codegen's compiled ``call`` does the same inline)."""
        if len(vals) != self.nparams:
            raise self.arity_error(vals, span)
        # the arguments' list becomes the frame (call sites make a new one each call)
        frame: list[Any] = vals
        for i, v in enumerate(vals):
            if type(v) is not float:
                frame[i] = copy_value(v)
        extra = self.nslots - len(vals)
        if extra:
            frame.extend([None] * extra)
        interp = self.interp
        assert interp is not None
        interp.depth += 1
        try:
            if interp.depth > MAX_DEPTH:
                raise IritError(f"recursion too deep (more than {MAX_DEPTH} nested calls)", span)
            r = self.body(frame)
        except IritError as e:
            # every call is kept (the format shows the innermost and outermost ones)
            e.chain.append(self.called_at(span))
            raise
        except RecursionError:
            raise IritError("recursion too deep", span) from None
        finally:
            interp.depth -= 1
        if self.is_procedure:
            return None
        if r is None:
            return UNDEF_REF[0]
        return r


def copy_value(v: Any) -> Any:
    """What an assignment or a call's argument stores: numbers, strings and functions
    themselves, any other value its own copy (IRIT's values are copied)."""
    t = type(v)
    if t is float or t is str or t is UserFunction:
        return v
    c = getattr(v, "copy", None)
    return c() if c is not None else v


def internal(e: BaseException, span: Span | None) -> IritError:
    if isinstance(e, BrokenPipeError):
        # the reader of our output has gone (`irilike x.irs | head`): no error of the
        # script's; the command ends quietly (see cli.main)
        raise e
    err = IritError(f"internal error: {type(e).__name__}: {e}", span)
    err.__cause__ = e
    return err


def overflow(a: float, op: str, b: float, span: Span) -> IritError:
    """Numbers stay finite: an overflowing operation is an error, so infinity and
    NaN never reach geometry or a file."""
    return IritError(f"number overflow: {a:g} {op} {b:g} is not a finite number", span)


def stopped(e: BaseException, span: Span) -> IritError:
    """Ctrl-C or a --timeout, located at the loop or call it stopped."""
    why = e.why if isinstance(e, Interrupt) else "interrupted"
    return IritError(why, span, kind="stopped")


def located(e: IritError, span: Span | None) -> IritError:
    if e.span is None:
        e.span = span
    return e


def guarded(fn: Callable[..., Any], span: Span, *args: Any) -> Any:
    """Run an overload-table row; errors leave it located at ``span``."""
    try:
        r = fn(*args)
    except IritError as e:
        raise located(e, span) from None
    except (Interrupt, KeyboardInterrupt) as e:  # Ctrl-C in a Boolean: located like any other
        raise stopped(e, span) from None
    except (ExitRequest, RecursionError):
        raise
    except Exception as e:
        raise internal(e, span) from e
    if type(r) is float and r - r != 0.0:
        raise IritError("number overflow: the result is not a finite number", span)
    return r


def binary_other(op: str, a: Any, b: Any, span: Span, st: Any) -> Any:
    """``a op b`` for operands that are not both numbers: the overload table."""
    return guarded(ops.apply_binary, span, op, a, b, st)


def equal(a: Any, b: Any) -> bool:
    if type(a) is not type(b):
        return False
    try:
        return bool(a == b)
    except Exception:
        return a is b


def order_error(op: str, a: Any, b: Any, span: Span) -> IritError:
    return IritError(f"'{op}' is not defined for {type_name(a)} {op} {type_name(b)}", span)


def truth_error(op: str, v: Any, span: Span) -> IritError:
    return IritError(f"'{op}' needs numbers, got {type_name(v)}", span)


def pow_error(a: float, b: float, span: Span | None) -> IritError:
    """The error of a number power math.pow refused: no real value, or too large."""
    if (a < 0 and b != int(b)) or (a == 0 and b < 0):
        return IritError(f"{a:g} ^ {b:g} is not a real number", span)
    return IritError(f"{a:g} ^ {b:g} is too large for a number (overflow)", span)


def need_number(v: Any, what: str, span: Span) -> float:
    """``v`` when it is a number; else the error naming ``what`` needed one."""
    if type(v) is not float:
        raise IritError(f"{what} must be a number, got {type_name(v)}", span)
    return v


def chain_sum(vals: list, spans: list[Span], st: Any) -> Any:
    """``a + b + c ...`` of evaluated operands: numbers summed left to right, then the
    rest (geometry) through the n-ary row where one fits (``spans[k]`` is the k-th +)."""
    first_span = spans[0]
    acc = vals[0]
    if type(acc) is float:
        k = 1
        while k < len(vals) and type(vals[k]) is float:
            acc += vals[k]
            k += 1
        if k == len(vals):
            if acc - acc == 0.0:
                return acc
            raise IritError("number overflow: the sum is not a finite number", first_span)
        if k > 1:  # numbers then something else: continue pairwise
            vals = [acc] + vals[k:]
            sp = spans[k - 1:]
        else:
            sp = spans
    else:
        sp = spans
    return guarded(ops.apply_chain, sp[0] if sp else first_span, "+", vals, st)


def chain_terms(node: ast.Binary) -> tuple[list[ast.Node], list[Span]]:
    """The operands of ``a + b + c ...`` (parsed as ``(a + b) + c``) in order, and the
    span of each ``+`` (the k-th joins operand k to what is before it)."""
    terms: list[ast.Node] = []
    spans: list[Span] = []
    n: ast.Node = node
    while isinstance(n, ast.Binary) and n.op == "+":
        terms.append(n.right)
        spans.append(n.span)
        n = n.left
    terms.append(n)
    terms.reverse()
    spans.reverse()
    return terms, spans
