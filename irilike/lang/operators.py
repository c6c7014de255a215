"""The operator overload table: (operator, left type, right type) -> function.

Adding an overload is one line::

    binary("+", Point, Vector, lambda a, b: Point(a.xyz + b.xyz))
    unary("-", Vector, lambda a: Vector(-a.xyz))

Lookup walks the MRO of both operand types, so a row registered for a base
class serves its subclasses.  Numbers are Python floats and take a fast path in
the interpreter before this table is consulted.  A row registered with
``state=True`` is called as ``fn(a, b, st)`` with the interpreter's State (for
rows that depend on settings such as ``resolution``).  ``nary`` registers a
function for a whole chain ``a op b op c ...`` whose operands are all of one
kind (n-ary Boolean union is much faster than a fold of binary unions).
"""
from __future__ import annotations

from typing import Any, Callable

from .builtins import type_name
from .errors import IritError

_BINARY: dict[tuple[str, type, type], Callable[..., Any]] = {}
_UNARY: dict[tuple[str, type], Callable[[Any], Any]] = {}
_CACHE: dict[tuple[str, type, type], Callable[..., Any] | None] = {}
_WITH_STATE: set[Callable[..., Any]] = set()
_NARY: dict[str, list[tuple[tuple[type, ...], Callable[[list, Any], Any]]]] = {}


def binary(op: str, left: type | tuple[type, ...], right: type | tuple[type, ...],
           fn: Callable[..., Any], state: bool = False) -> None:
    """Register ``fn(a, b)`` (or ``fn(a, b, st)`` with state=True) for ``a op b``."""
    for lt in (left if isinstance(left, tuple) else (left,)):
        for rt in (right if isinstance(right, tuple) else (right,)):
            _BINARY[(op, lt, rt)] = fn
    if state:
        _WITH_STATE.add(fn)
    _CACHE.clear()


def nary(op: str, kinds: tuple[type, ...], fn: Callable[[list, Any], Any]) -> None:
    """Register ``fn(operands, st)`` for a chain of ``op`` over operands all of ``kinds``."""
    _NARY.setdefault(op, []).append((kinds, fn))


def apply_chain(op: str, operands: list, st: Any) -> Any:
    """``a op b op c ...`` left to right, through an n-ary row when one fits."""
    for kinds, fn in _NARY.get(op, ()):
        if all(isinstance(v, kinds) for v in operands):
            return fn(operands, st)
    acc = operands[0]
    for v in operands[1:]:
        acc = apply_binary(op, acc, v, st)
    return acc


def unary(op: str, operand: type | tuple[type, ...], fn: Callable[[Any], Any]) -> None:
    """Register ``fn(a)`` for the prefix operator ``op a``."""
    for t in (operand if isinstance(operand, tuple) else (operand,)):
        _UNARY[(op, t)] = fn


_MISS_HOOK: list[Callable[[], None]] = []


def set_miss_hook(fn: Callable[[], None]) -> None:
    """Call ``fn`` (once) the first time no row fits: the rows of types whose modules are
    imported lazily then get their chance."""
    _MISS_HOOK[:] = [fn]


def _missed() -> bool:
    """Run the miss hook if there is one; True when it ran (look again)."""
    if not _MISS_HOOK:
        return False
    hook = _MISS_HOOK.pop()
    hook()
    _CACHE.clear()
    return True


def _find_binary(op: str, lt: type, rt: type) -> Callable[..., Any] | None:
    key = (op, lt, rt)
    try:
        return _CACHE[key]
    except KeyError:
        pass
    fn = _lookup_binary(op, lt, rt)
    if fn is None and _missed():
        fn = _lookup_binary(op, lt, rt)
    _CACHE[key] = fn
    return fn


def _lookup_binary(op: str, lt: type, rt: type) -> Callable[..., Any] | None:
    fn = None
    for a in lt.__mro__:
        for b in rt.__mro__:
            fn = _BINARY.get((op, a, b))
            if fn is not None:
                break
        if fn is not None:
            break
    return fn


def apply_binary(op: str, a: Any, b: Any, st: Any = None) -> Any:
    fn = _find_binary(op, type(a), type(b))
    if fn is None:
        raise IritError(f"'{op}' is not defined for {type_name(a)} {op} {type_name(b)}")
    if fn in _WITH_STATE:
        return fn(a, b, st)
    return fn(a, b)


def apply_unary(op: str, a: Any) -> Any:
    for _ in range(2):
        for t in type(a).__mro__:
            fn = _UNARY.get((op, t))
            if fn is not None:
                return fn(a)
        if not _missed():
            break
    raise IritError(f"unary '{op}' is not defined for {type_name(a)}")


def has_binary(op: str, lt: type, rt: type) -> bool:
    return _find_binary(op, lt, rt) is not None
