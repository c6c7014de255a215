"""attrprop: an attribute set on an object and on every object inside it (IRIT's
ATTRPROP), where attrib on a list leaves the items to inherit it."""
from __future__ import annotations

from typing import Any

from ..lang.builtins import ANY, STR, P, builtin
from ..model.values import IObj, IritList, copy_value
from .attributes import _attr_name, _carrier


def _leaves(lst: IritList) -> list[IObj]:
    """The objects (not lists, not numbers or strings) at any depth of a list."""
    out: list[IObj] = []
    stack = [lst]
    while stack:
        for item in stack.pop().items:
            if isinstance(item, IritList):
                stack.append(item)
            elif isinstance(item, IObj):
                out.append(item)
    return out


@builtin("attrprop", P("object", ANY), P("name", STR), P("value", ANY), group="attributes",
         help="attrprop(obj, name, value): like attrib, and for a list also sets the attribute "
              "on every object inside it, at any depth (nested lists themselves get it only "
              "through their items; numbers and strings are passed over).")
def _attrprop(st: Any, obj: Any, name: str, value: Any) -> None:
    name = _attr_name(name, "attrprop")
    top = _carrier(obj, "attrprop", st=st)
    top.set_attr(name, copy_value(value))
    if isinstance(top, IritList):
        for leaf in _leaves(top):
            # a leaf may also be reached elsewhere (nref): undo restores it in place too
            st.changing(leaf)
            leaf.set_attr(name, copy_value(value))
