"""The built-in function registry.

A built-in is a Python function ``f(st, *args)`` where ``st`` is the
interpreter's State.  It is registered with a signature that the interpreter
checks before the call, so that a wrong argument is reported with its position
and its expected and actual types::

    @builtin("sphere", P("center", Point), P("radius", NUM),
             help="sphere(center, r): a faceted sphere ...")
    def _sphere(st, center, r): ...

Types are Python classes (or tuples of them); ``NUM`` is the number type,
``STR`` the string type, ``ANY`` accepts anything.  This module knows nothing
about geometry: classes name themselves through a ``TYPE_NAME`` attribute.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from .errors import IritError

NUM = float
STR = str
ANY = object

_MISSING = object()


def type_name(value: Any) -> str:
    """The user-facing name of a value's type."""
    t = type(value)
    if t is float or t is int or t is bool:
        return "number"
    if t is str:
        return "string"
    return getattr(t, "TYPE_NAME", t.__name__)


def _types_name(types: tuple[type, ...]) -> str:
    names = []
    for t in types:
        if t is object:
            return "anything"
        names.append("number" if t is float else "string" if t is str
                     else getattr(t, "TYPE_NAME", t.__name__))
    return " or ".join(names)


@dataclass(slots=True)
class P:
    """One parameter: a name, accepted types, and an optional default."""

    name: str
    types: Any = object
    default: Any = _MISSING

    def __post_init__(self) -> None:
        if not isinstance(self.types, tuple):
            self.types = (self.types,)

    @property
    def optional(self) -> bool:
        return self.default is not _MISSING


@dataclass(slots=True)
class Builtin:
    name: str
    func: Callable[..., Any]
    params: list[P]
    help: str
    varargs: P | None = None  # extra arguments, each of this parameter's types
    group: str = "misc"
    n_required: int = field(init=False)
    # a stub of a built-in whose module is not imported yet: loader() imports it, and
    # the module's registration fills this very object in (see ``stub``)
    loader: Callable[[], None] | None = None

    def __post_init__(self) -> None:
        self.n_required = sum(1 for p in self.params if not p.optional)

    def load(self) -> None:
        """Import the module that defines this built-in, if that has not happened yet."""
        loader = self.loader
        if loader is not None:
            loader()
            if self.loader is not None:
                raise IritError(f"{self.name}: not supported yet (its module does not define it)")

    def signature(self) -> str:
        parts = [p.name if not p.optional else f"[{p.name}]" for p in self.params]
        if self.varargs is not None:
            parts.append(f"{self.varargs.name}...")
        return f"{self.name}({', '.join(parts)})"

    def check(self, args: list[Any]) -> list[Any]:
        """Check count and types; return the argument list with defaults filled."""
        if self.loader is not None:
            self.load()
        n = len(args)
        if n < self.n_required or (self.varargs is None and n > len(self.params)):
            if self.n_required == len(self.params) and self.varargs is None:
                want = f"{self.n_required}"
            elif self.varargs is None:
                want = f"{self.n_required} to {len(self.params)}"
            else:
                want = f"at least {self.n_required}"
            raise IritError(f"{self.name} expects {want} argument{'s' if want != '1' else ''}, "
                            f"got {n}: {self.signature()}")
        for i, a in enumerate(args):
            p = self.params[i] if i < len(self.params) else self.varargs
            assert p is not None  # extra arguments only with varargs (checked above)
            if p.types[0] is not object and not isinstance(a, p.types):
                if (float in p.types and type(a) in (int, bool)) or _accepted(a, p.types):
                    continue
                raise IritError(f"{self.name}: argument {i + 1} ({p.name}) must be "
                                f"{_types_name(p.types)}, got {type_name(a)}", arg=i)
        if n < len(self.params):
            args = list(args) + [p.default for p in self.params[n:]]
        return args


REGISTRY: dict[str, Builtin] = {}
# Types a parameter accepts besides its declared ones (IRIT takes a vector where a
# point is asked for and the other way round): expected type -> accepted types.
_ALSO_ACCEPTED: dict[type, tuple[type, ...]] = {}


def also_accept(expected: type, *others: type) -> None:
    """Let parameters declared as ``expected`` accept values of ``others`` too."""
    _ALSO_ACCEPTED[expected] = _ALSO_ACCEPTED.get(expected, ()) + others


def _accepted(a: Any, types: tuple[type, ...]) -> bool:
    return any(isinstance(a, _ALSO_ACCEPTED.get(t, ())) for t in types)


def builtin(name: str, *params: P, help: str, varargs: P | None = None,
            group: str = "misc") -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Register ``f(st, *args)`` as the built-in ``name`` (case-insensitive)."""

    def deco(f: Callable[..., Any]) -> Callable[..., Any]:
        # a help text written over several source lines reads as one paragraph
        text = " ".join(help.split())
        real = Builtin(name, f, list(params), text, varargs, group)
        old = REGISTRY.get(name.lower())
        if old is not None and old.loader is not None:
            # a stub compiled code may hold already: it becomes the built-in itself
            old.func, old.params, old.help, old.varargs = real.func, real.params, real.help, real.varargs
            old.group, old.n_required, old.loader = real.group, real.n_required, None
        else:
            REGISTRY[name.lower()] = real
        return f

    return deco


def stub(name: str, group: str, loader: Callable[[], None]) -> None:
    """Register ``name`` ahead of its module: the first check of a call, or ``load``,
    runs ``loader`` (which imports the module, whose ``builtin`` fills the stub in)."""
    if name.lower() in REGISTRY:
        return

    def unloaded(st: Any, *args: Any) -> Any:
        b = REGISTRY[name.lower()]
        b.load()
        return b.func(st, *args)
    REGISTRY[name.lower()] = Builtin(name, unloaded, [], "", group=group, loader=loader)


def lookup(name: str) -> Builtin | None:
    return REGISTRY.get(name.lower())
