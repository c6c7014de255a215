"""The simple values a script holds: points, vectors, planes, control points,
matrices, lists and the undefined value.

Numbers are Python floats and strings are Python strs.  Every other value is
an :class:`IObj`, which carries a name and attributes.  Arrays inside objects
are never modified in place: algorithms build new arrays, so copying an object
(as assignment does) only copies the wrapper and the attribute table.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable, Iterator, Self, overload

if TYPE_CHECKING:
    import numpy as np
else:
    class _LazyNumpy:
        """numpy, imported on first use: the interpreter starts without it (a session
        that makes no geometry never needs it)."""

        def __getattr__(self, name: str) -> Any:
            import numpy
            globals()["np"] = numpy
            return getattr(numpy, name)

    np = _LazyNumpy()

# Point types of control points: "E1".."E9" (Euclidean) and "P1".."P9"
# (projective: the weight first, then the weighted coordinates).
PTYPES = tuple(f"E{i}" for i in range(1, 10)) + tuple(f"P{i}" for i in range(1, 10))


def ptype_dim(ptype: str) -> int:
    """Number of spatial coordinates of a point type ('P3' -> 3)."""
    return int(ptype[1])


def ptype_rational(ptype: str) -> bool:
    return ptype[0] == "P"


def ptype_width(ptype: str) -> int:
    """Number of stored numbers per control point ('P3' -> 4)."""
    return int(ptype[1]) + (ptype[0] == "P")


def make_ptype(dim: int, rational: bool) -> str:
    return f"{'P' if rational else 'E'}{dim}"


class IObj:
    """Base of every non-number, non-string value: a name and attributes.

    Attribute names are case-insensitive; the spelling first given is kept for
    display and saving.  ``attrs`` maps the lower-case name to (name, value).
    """

    TYPE_NAME = "object"
    __slots__ = ("attrs", "name")

    def __init__(self) -> None:
        self.attrs: dict[str, tuple[str, Any]] = {}
        self.name: str | None = None

    # attributes -----------------------------------------------------------
    def set_attr(self, name: str, value: Any) -> None:
        key = name.lower()
        old = self.attrs.get(key)
        self.attrs[key] = (old[0] if old else name, value)

    def get_attr(self, name: str, default: Any = None) -> Any:
        item = self.attrs.get(name.lower())
        return default if item is None else item[1]

    def del_attr(self, name: str) -> None:
        self.attrs.pop(name.lower(), None)

    def attr_items(self) -> Iterator[tuple[str, Any]]:
        """(display name, value) pairs in insertion order."""
        return iter(self.attrs.values())

    def copy_attrs_from(self, other: "IObj") -> None:
        self.attrs = dict(other.attrs)
        self.name = other.name

    # copying --------------------------------------------------------------
    def copy(self) -> Self:
        """A copy sharing the (immutable) arrays, with its own attribute table."""
        new = object.__new__(type(self))
        for cls in type(self).__mro__:
            for s in getattr(cls, "__slots__", ()):
                if hasattr(self, s):
                    object.__setattr__(new, s, getattr(self, s))
        new.attrs = dict(self.attrs)
        return new

    def summary(self) -> str:
        """A one-line description for the REPL."""
        return self.TYPE_NAME

    def __repr__(self) -> str:
        return self.summary()


def _fmt(x: float) -> str:
    return f"{x:.6g}"


class _Tuple(IObj):
    """A fixed-size vector of floats (point, vector, plane)."""

    __slots__ = ("xyz",)
    SIZE = 3

    @overload
    def __init__(self, coords: Iterable[float], /) -> None: ...
    @overload
    def __init__(self, *coords: float) -> None: ...

    def __init__(self, *coords: Any) -> None:
        super().__init__()
        if len(coords) == 1:
            coords = tuple(coords[0])
        a = np.array(coords, dtype=np.float64)
        if a.shape != (self.SIZE,):
            raise ValueError(f"{self.TYPE_NAME} needs {self.SIZE} coordinates")
        self.xyz = a

    def summary(self) -> str:
        return f"{self.TYPE_NAME}({', '.join(_fmt(v) for v in self.xyz)})"

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and bool(np.allclose(self.xyz, other.xyz, atol=1e-10, rtol=0))

    __hash__ = None  # type: ignore[assignment]


class Point(_Tuple):
    TYPE_NAME = "point"
    __slots__ = ()


class Vector(_Tuple):
    TYPE_NAME = "vector"
    __slots__ = ()


class Plane(_Tuple):
    """The plane a*x + b*y + c*z + d = 0, stored as (a, b, c, d)."""

    TYPE_NAME = "plane"
    SIZE = 4
    __slots__ = ()


class CtlPt(IObj):
    """A control point: point type and its stored numbers (weight first if P)."""

    TYPE_NAME = "ctlpt"
    __slots__ = ("ptype", "coords")

    def __init__(self, ptype: str, coords: Any) -> None:
        super().__init__()
        self.ptype = ptype
        self.coords = np.asarray(coords, dtype=np.float64).reshape(-1)
        if self.coords.shape[0] != ptype_width(ptype):
            raise ValueError(f"ctlpt of type {ptype} needs {ptype_width(ptype)} numbers")

    def summary(self) -> str:
        return f"ctlpt({self.ptype}, {', '.join(_fmt(v) for v in self.coords)})"

    def euclidean(self) -> np.ndarray:
        """The spatial coordinates (divided by the weight for P types)."""
        if ptype_rational(self.ptype):
            w = self.coords[0]
            return self.coords[1:] / w
        return self.coords.copy()

    def __eq__(self, other: object) -> bool:
        return (type(other) is CtlPt and other.ptype == self.ptype
                and bool(np.allclose(self.coords, other.coords, atol=1e-10, rtol=0)))

    __hash__ = None  # type: ignore[assignment]


class Matrix(IObj):
    """A 4x4 transformation for row vectors: p' = p * M."""

    TYPE_NAME = "matrix"
    __slots__ = ("m",)

    def __init__(self, m: Any = None) -> None:
        super().__init__()
        self.m = np.eye(4) if m is None else np.asarray(m, dtype=np.float64).reshape(4, 4)

    def summary(self) -> str:
        rows = "; ".join(" ".join(_fmt(v) for v in r) for r in self.m)
        return f"matrix[{rows}]"

    def __eq__(self, other: object) -> bool:
        return type(other) is Matrix and bool(np.allclose(self.m, other.m, atol=1e-10, rtol=0))

    __hash__ = None  # type: ignore[assignment]


class IritList(IObj):
    """A list of values (nested lists allowed). Attributes reach every item."""

    TYPE_NAME = "list"
    __slots__ = ("items",)

    def __init__(self, items: Any = ()) -> None:
        super().__init__()
        self.items: list[Any] = list(items)

    def copy(self) -> "IritList":
        new = IritList(copy_value(v) for v in self.items)
        new.attrs = dict(self.attrs)
        new.name = self.name
        return new

    def summary(self) -> str:
        n = len(self.items)
        return f"list of {n} item{'s' if n != 1 else ''}"


class Undefined:
    """The undefined value (missing attribute, uninitialized result)."""

    TYPE_NAME = "undefined"
    __slots__ = ()

    def summary(self) -> str:
        return "undefined"

    def __repr__(self) -> str:
        return "undefined"

    def copy(self) -> "Undefined":
        return self


UNDEF = Undefined()


def copy_value(v: Any) -> Any:
    """Copy for assignment: numbers and strings are immutable, objects copied."""
    if type(v) is float or type(v) is str:
        return v
    c = getattr(v, "copy", None)
    return c() if c is not None else v


def effective_attr(obj: IObj, name: str, inherited: dict[str, tuple[str, Any]] | None = None,
                   default: Any = None) -> Any:
    """An attribute of ``obj``, falling back to one inherited from enclosing lists."""
    v = obj.get_attr(name, None) if isinstance(obj, IObj) else None
    if v is not None:
        return v
    if inherited:
        item = inherited.get(name.lower())
        if item is not None:
            return item[1]
    return default


def walk(value: Any, inherited: dict[str, tuple[str, Any]] | None = None
         ) -> Iterator[tuple[Any, dict[str, tuple[str, Any]]]]:
    """Depth-first leaves of a value tree with the attributes they inherit.

    Yields (leaf, attrs) where attrs merges the lists' attributes (outer first)
    with the leaf's own (the leaf's own win).
    """
    inherited = inherited or {}
    if isinstance(value, IritList):
        merged = {**inherited, **value.attrs}
        for item in value.items:
            yield from walk(item, merged)
    else:
        own = value.attrs if isinstance(value, IObj) else {}
        yield value, {**inherited, **own}
