"""Undo and the session log: what each top-level statement changed, and its text.

Before a top-level statement runs, the journal notes every variable's value (a
reference: values are never changed in place, so no copy is needed); after it,
the variables now holding another object make one undo step with their old
values.  The few built-ins that do change an object in place (attrib, snoc,
setname, ...) call ``State.changing(obj)`` first, and the journal keeps a copy of
the object as it was (a wrapper copy: the arrays are shared).  ``undo`` puts the
variables, and those objects, back as they were; it touches no file, the display
list or the interpreter states.

The journal costs a pass over the variables per top-level statement (never per
loop iteration or call), and it is only kept where it is wanted: the shell and
the notebook turn it on, and a script only when it calls ``undo`` itself.  With a
log, the text of each statement that succeeded is also kept, so that the
statements replayed in order give the same variables again.
"""
from __future__ import annotations

import itertools
import operator
import re
from collections import deque
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .state import Cell, State

class _Pending:
    """What ``Cell.peek`` gives for a predefined value not made yet (state.LazyCell)."""

    __slots__ = ()

    def __repr__(self) -> str:
        return "PENDING"


PENDING: Any = _Pending()

#: undo steps kept (each holds references to the values its statement replaced)
UNDO_STEPS = 20

# (peek: the predefined matrices are not made by merely noting them)
_value = operator.methodcaller("peek")
# a statement that is just a call of undo (the log may write another for it)
_BARE_UNDO = re.compile(r"\s*undo\s*\(\s*[0-9.]*\s*\)\s*;\s*", re.I)


class Step:
    """One statement's changes: (cell, old value) pairs and objects changed in place."""

    __slots__ = ("text", "where", "cells", "objects", "ok")

    def __init__(self, text: str, where: str, cells: list[tuple["Cell", Any]],
                 objects: list[tuple[Any, Any]], ok: bool = True) -> None:
        self.text = text        # the statement, as typed
        self.where = where      # file:line of the statement
        self.cells = cells
        self.objects = objects  # (object, a copy of it before the change)
        self.ok = ok            # it ran to its end (a failed one may have changed a few)

    def names(self) -> list[str]:
        """The variables this step changes (those changed in place included)."""
        return [c.name for c, _ in self.cells]


class Journal:
    """The undo steps of a session and, when logging, the statements that succeeded."""

    def __init__(self, state: "State", steps: int = UNDO_STEPS) -> None:
        self.state = state
        self.steps: deque[Step] = deque(maxlen=steps)
        self.log: list[str] | None = None       # statements that succeeded, when recording
        self._objects: dict[int, tuple[Any, Any]] | None = None
        self._undone = False                    # this statement undid: it is no step itself
        self.log_override: str | None = None    # what the log says for this undo statement

    # the interpreter calls these around each top-level statement -----------------------
    def begin(self) -> list[Any]:
        """Note the variables before a statement (the list ``end`` compares with)."""
        self._objects = {}
        return list(map(_value, self.state.cells.values()))

    def end(self, before: list[Any], text: str, where: str, ok: bool) -> None:
        """After the statement: record what it changed (also when it failed half-way:
        undo then takes back what it did), and log it when it succeeded."""
        objects, self._objects = self._objects, None
        override, self.log_override = self.log_override, None
        if ok and self.log is not None:
            if override is not None and _BARE_UNDO.fullmatch(text):
                text_logged = override
            else:
                text_logged = text
            if text_logged:
                self.log.append(text_logged)
        if self._undone:
            self._undone = False
            return
        cells = self.state.cells.values()
        changed = [(c, old) for c, old in zip(cells, before) if c.peek() is not old
                   and not (old is PENDING and c.at_start())]  # (made by a first read)
        if len(cells) > len(before):  # variables that came into being (compiled) in it
            changed += [(c, None) for c in itertools.islice(cells, len(before), None)
                        if c.peek() is not None]
        if changed or objects:
            self.steps.append(Step(text, where, changed, list(objects.values()) if objects else [], ok))
            if not ok and self.log is not None:
                # the replay cannot make a failed statement's changes: say so where it was
                names = ", ".join(c.name for c, _ in changed) or "objects in place"
                self.log.append(f"# failed after changing {names} (not replayed):\n"
                                + "".join(f"#   {line}\n" for line in text.splitlines()))

    def changing(self, obj: Any) -> None:
        """``obj`` is about to be changed in place: keep a copy of it as it is now."""
        objects = self._objects
        if objects is not None and id(obj) not in objects:
            copy = getattr(obj, "copy", None)
            if copy is not None:
                objects[id(obj)] = (obj, copy())

    # undo ------------------------------------------------------------------------------
    def undo(self) -> Step | None:
        """Take back the newest step (None when there is none)."""
        if not self.steps:
            return None
        step = self.steps.pop()
        for cell, old in step.cells:
            cell.restore(old)
        for obj, before in reversed(step.objects):
            _restore(obj, before)
        self._undone = True
        return step


def _restore(obj: Any, before: Any) -> None:
    """Put the state of ``before`` (a copy made by ``obj.copy()``) back into ``obj``, in
    place, so every reference to ``obj`` sees it (also an item reached through nref)."""
    for cls in type(obj).__mro__:
        for slot in getattr(cls, "__slots__", ()):
            if hasattr(before, slot):
                object.__setattr__(obj, slot, getattr(before, slot))
