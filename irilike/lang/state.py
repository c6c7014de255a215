"""The interpreter's State: every piece of mutable session state lives here.

Built-ins receive it as their first argument.  Variables are cells, one per
case-folded global name, so compiled code can hold on to the cell and read it
without a dictionary lookup.
"""
from __future__ import annotations

import random
import sys
from typing import Any, Callable, TextIO

from .errors import IritError
from .limits import check_resolution


class Cell:
    """A global variable: its current value (``_UNSET`` when undefined)."""

    __slots__ = ("name", "value", "const")

    def __init__(self, name: str, value: Any = None, const: bool = False) -> None:
        self.name = name
        self.value = value
        self.const = const


_UNSET = None  # a Cell whose value is None is undefined
_CELL_VALUE = Cell.__dict__["value"]


class LazyCell(Cell):
    """A variable whose first value is made when something first reads it (the
    predefined matrices: a session that draws nothing never builds them)."""

    __slots__ = ("_make",)

    def __init__(self, name: str, make: Callable[[], Any]) -> None:
        super().__init__(name)
        self._make: Callable[[], Any] | None = make

    @property  # type: ignore[override]  # a slot in Cell, computed on first read here
    def value(self) -> Any:
        make = self._make
        if make is not None:
            self._make = None
            _CELL_VALUE.__set__(self, make())
        return _CELL_VALUE.__get__(self, Cell)

    @value.setter
    def value(self, v: Any) -> None:
        self._make = None
        _CELL_VALUE.__set__(self, v)


class State:
    """Globals, options and services shared by the interpreter and built-ins.

    Attributes a built-in may use:
      ``out``      where printf and echo write (a text stream);
      ``err``      where warnings go;
      ``rng``      the seeded random generator (``iritstate("RandomInit", n)``);
      ``states``   iritstate values, keyed by lower-case name;
      ``display``  the display list (objects shown by ``view``), ``display_version``
                   a counter its changes increase;
      ``include_dirs`` extra include directories;
      ``warn(msg)`` print a one-line warning;
      ``pending``  deferred work by key, done by ``flush()`` (the command line and the
                   REPL call it after every script and input).
    Variables: ``get(name)``, ``set(name, value)``, ``cell(name)``.
    """

    def __init__(self, out: TextIO | None = None, err: TextIO | None = None) -> None:
        self.cells: dict[str, Cell] = {}
        self.out: TextIO = out if out is not None else sys.stdout
        self.err: TextIO = err if err is not None else sys.stderr
        self.rng = random.Random(0)
        self.states: dict[str, Any] = {}
        self.display: list[Any] = []
        self.display_version = 0   # changes with every change of the display list
        self.include_dirs: list[str] = []
        self.include_stack: list[str] = []
        self.script_dir: str | None = None
        self.interactive = False
        self.hooks: dict[str, Any] = {}  # callbacks, and the running Interpreter as "interp"
        # deferred work (e.g. the view preview), done by flush() after each script or REPL input
        self.pending: dict[str, Callable[[], None]] = {}
        self._warned: set[str] = set()

    # variables ------------------------------------------------------------
    def cell(self, name: str) -> Cell:
        key = name.lower()
        c = self.cells.get(key)
        if c is None:
            c = self.cells[key] = Cell(name)
        return c

    def get(self, name: str, default: Any = None) -> Any:
        c = self.cells.get(name.lower())
        return default if c is None or c.value is None else c.value

    def set(self, name: str, value: Any) -> None:
        self.cell(name).value = value

    def define_lazy(self, name: str, make: Callable[[], Any]) -> None:
        """A variable whose value ``make()`` gives the first time it is read."""
        self.cells[name.lower()] = LazyCell(name, make)

    def define_constant(self, name: str, value: Any) -> None:
        c = self.cell(name)
        c.value = value
        c.const = True

    def is_defined(self, name: str) -> bool:
        c = self.cells.get(name.lower())
        return c is not None and c.value is not None

    # common option readers -----------------------------------------------
    @property
    def resolution(self) -> int:
        """The ``resolution`` variable as a usable facet count (at least 4)."""
        r = self.get("resolution", 20.0)
        if not isinstance(r, float):
            raise IritError("the variable 'resolution' must be a number")
        return check_resolution(r)

    def flush(self) -> None:
        """Run the deferred work registered in ``pending`` (each item once, in order)."""
        while self.pending:
            key = next(iter(self.pending))
            self.pending.pop(key)()

    def warn(self, msg: str, once: bool = False) -> None:
        if once:
            if msg in self._warned:
                return
            self._warned.add(msg)
        print(f"warning: {msg}", file=self.err)
