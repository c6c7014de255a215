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
from .journal import PENDING, Journal
from .limits import check_resolution


class Cell:
    """A global variable: its current value (``_UNSET`` when undefined)."""

    __slots__ = ("name", "value", "const")

    def __init__(self, name: str, value: Any = None, const: bool = False) -> None:
        self.name = name
        self.value = value
        self.const = const

    def peek(self) -> Any:
        """The value without making it (a LazyCell not read yet gives ``PENDING``)."""
        return self.value

    def restore(self, old: Any) -> None:
        """Put back a value ``peek`` gave (undo)."""
        self.value = old

    def at_start(self) -> bool:
        """(For a LazyCell: whether it holds its start-up value; a plain cell cannot say.)"""
        return False


_UNSET = None  # a Cell whose value is None is undefined
_CELL_VALUE = Cell.__dict__["value"]


class LazyCell(Cell):
    """A variable whose first value is made when something first reads it (the
    predefined matrices: a session that draws nothing never builds them)."""

    __slots__ = ("_make", "_pending", "_first")

    def __init__(self, name: str, make: Callable[[], Any]) -> None:
        super().__init__(name)
        self._make: Callable[[], Any] = make
        self._pending = True
        self._first: Any = None

    @property  # type: ignore[override]  # a slot in Cell, computed on first read here
    def value(self) -> Any:
        if self._pending:
            v = self._make()
            self._pending = False
            self._first = v
            _CELL_VALUE.__set__(self, v)
        return _CELL_VALUE.__get__(self, Cell)

    @value.setter
    def value(self, v: Any) -> None:
        self._pending = False
        _CELL_VALUE.__set__(self, v)

    def peek(self) -> Any:
        return PENDING if self._pending else _CELL_VALUE.__get__(self, Cell)

    def restore(self, old: Any) -> None:
        if old is PENDING:  # back to the start-up value, made again when read
            self._pending = True
            _CELL_VALUE.__set__(self, None)
        else:
            self.value = old

    def at_start(self) -> bool:
        """Whether the variable still holds its start-up value (made or not)."""
        return self._pending or _CELL_VALUE.__get__(self, Cell) is self._first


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
                   REPL call it after every script and input);
      ``journal``  the undo steps and session log (irilike.lang.journal), or None;
      ``changing(obj)`` call before changing a value in place (undo keeps it as it was);
      ``write_long(text)`` write text that may be long (a pager may show it);
      ``baseline`` the variables' values at start-up (a saved workspace leaves them out).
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
        self.journal: Journal | None = None
        self.baseline: dict[str, Any] = {}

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

    def at_start(self, key: str) -> bool:
        """Whether the variable ``key`` (lower case) holds what start-up gave it: a saved
        workspace leaves it out, help calls a function so the standard library's."""
        c = self.cells.get(key)
        if c is None:
            return False
        if isinstance(c, LazyCell):
            return c.at_start()
        v = c.value
        return v is not None and self.baseline.get(key) is v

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

    def changing(self, obj: Any) -> None:
        """``obj`` (a variable's own object) is about to be changed in place."""
        j = self.journal
        if j is not None:
            j.changing(obj)

    def write_long(self, text: str) -> None:
        """Write output that may run over many lines (varlist, help, a big value): through
        the front end's pager when it installed one (the shell on a terminal), else plainly."""
        pager = self.hooks.get("pager")
        if pager is not None and pager(text):
            return
        self.out.write(text)

    def warn(self, msg: str, once: bool = False) -> None:
        if once:
            if msg in self._warned:
                return
            self._warned.add(msg)
        print(f"warning: {msg}", file=self.err)
