"""Attribute built-ins (LANGUAGE.md section 6): attrib, getattr, rmattr,
cpattr, color, awidth, adwidth, setname, pattrib.

The interpreter passes a variable's own object, so these change it in place
(assignment is what copies).  Numbers and strings are plain Python values and
cannot carry attributes: asking them to is a clear error.
"""
from __future__ import annotations

from typing import Any

from ..lang.builtins import ANY, NUM, STR, P, builtin, type_name
from ..lang.errors import IritError
from ..model.geom import PolyObj
from ..model.values import UNDEF, IObj, IritList, copy_value


def _carrier(obj: Any, fname: str, i: int = 0, st: Any = None) -> IObj:
    """The object that will hold attributes, or a user error; with ``st``, the object is
    about to change in place (undo keeps a copy of it as it is)."""
    if not isinstance(obj, IObj):
        raise IritError(f"{fname}: a {type_name(obj)} cannot carry attributes "
                        "(only objects such as points, polygons, curves and lists can)", arg=i)
    if st is not None:
        st.changing(obj)
    return obj


def _attr_name(name: str, fname: str, i: int = 1) -> str:
    name = name.strip()
    if not name:
        raise IritError(f"{fname}: the attribute name is empty", arg=i)
    return name


@builtin("attrib", P("object", ANY), P("name", STR), P("value", ANY), group="attributes",
         help="attrib(obj, name, value): attach an attribute (any value) to an object; names "
              "ignore case. An attribute on a list reaches every item inside it.")
def _attrib(st, obj, name, value) -> None:
    _carrier(obj, "attrib", st=st).set_attr(_attr_name(name, "attrib"), copy_value(value))


@builtin("getattr", P("object", ANY), P("name", STR), group="attributes",
         help="getattr(obj, name): the object's own attribute of that name, or the undefined "
              "value when it has none (attributes inherited from a list are not seen here).")
def _getattr(st, obj, name) -> Any:
    if not isinstance(obj, IObj):
        return UNDEF
    v = obj.get_attr(_attr_name(name, "getattr"), None)
    return UNDEF if v is None else copy_value(v)


@builtin("rmattr", P("object", ANY), P("name", STR), group="attributes",
         help="rmattr(obj, name): remove the named attribute from the object (nothing happens "
              "when it is not there).")
def _rmattr(st, obj, name) -> None:
    _carrier(obj, "rmattr", st=st).del_attr(_attr_name(name, "rmattr"))


@builtin("cpattr", P("dest", ANY), P("src", ANY), group="attributes",
         help="cpattr(dest, src): replace all attributes of dest by copies of those of src.")
def _cpattr(st, dest, src) -> None:
    d = _carrier(dest, "cpattr", 0, st)
    s = _carrier(src, "cpattr", 1)
    d.attrs = {k: (n, copy_value(v)) for k, (n, v) in s.attrs.items()}


@builtin("color", P("object", ANY), P("color", NUM), group="attributes",
         help="color(obj, c): set the colour attribute, one of BLACK, BLUE, GREEN, CYAN, RED, "
              "MAGENTA, YELLOW, WHITE (0..7) or another IRIT colour number; same as "
              "attrib(obj, \"color\", c).")
def _color(st, obj, c) -> None:
    if c != int(c) or c < 0:
        raise IritError(f"color: the colour must be a non-negative whole number, got {c:g}", arg=1)
    _carrier(obj, "color", st=st).set_attr("color", float(c))


@builtin("awidth", P("object", ANY), P("width", NUM), group="attributes",
         help="awidth(obj, w): set the \"width\" attribute (line width in object units, used "
              "by illustrations).")
def _awidth(st, obj, w) -> None:
    if w < 0:
        raise IritError(f"awidth: the width must not be negative, got {w:g}", arg=1)
    _carrier(obj, "awidth", st=st).set_attr("width", float(w))


@builtin("adwidth", P("object", ANY), P("dwidth", NUM), group="attributes",
         help="adwidth(obj, w): set the \"dwidth\" attribute (display line width in pixels).")
def _adwidth(st, obj, w) -> None:
    if w < 0:
        raise IritError(f"adwidth: the width must not be negative, got {w:g}", arg=1)
    _carrier(obj, "adwidth", st=st).set_attr("dwidth", float(w))


@builtin("setname", P("list", IritList), P("index", NUM), P("name", STR), group="attributes",
         help="setname(list, i, name): give the item at 0-based index i of the list a new name.")
def _setname(st, lst, index, name) -> None:
    i = int(index)
    if i != index or not 0 <= i < len(lst.items):
        raise IritError(f"setname: index {index:g} is out of range 0..{len(lst.items) - 1}", arg=1)
    item = lst.items[i]
    if not isinstance(item, IObj):
        raise IritError(f"setname: item {i} is a {type_name(item)}, which has no name", arg=0)
    st.changing(lst)
    item.name = name


@builtin("pattrib", P("poly", PolyObj), P("index", NUM), P("name", STR), P("value", ANY),
         group="attributes",
         help="pattrib(poly, i, name, value): set the attribute on vertex i (0-based) of the "
              "polygon poly, counting the vertices of its polygons in order (for one polygon, "
              "its own vertices); the value must be a number or a string. poly is changed and "
              "a copy of it is returned. With value nil() nothing is set and the vertex's "
              "attribute of that name is returned (the undefined value when it has none).")
def _pattrib(st, poly, index, name, value) -> Any:
    name = _attr_name(name, "pattrib", 2)
    n = len(poly.index)
    i = int(index) if index == index and abs(index) < 2 ** 62 else -1
    if i != index or not 0 <= i < n:
        where = f"0..{n - 1}" if n else "empty: the object has no vertices"
        raise IritError(f"pattrib: vertex index {index:g} is out of range ({where})", arg=1)
    key = name.lower()
    table = poly.corner_attrs
    if isinstance(value, IritList) and not value.items:      # nil(): a query
        item = (table or {}).get(i, {}).get(key)
        return UNDEF if item is None else copy_value(item[1])
    if type(value) is not float and type(value) is not str:
        raise IritError(f"pattrib: the value must be a number or a string (or nil() to read "
                        f"the attribute), got {type_name(value)}", arg=3)
    # the table may be shared with copies of this object: build new dicts
    new = dict(table) if table else {}
    here = dict(new.get(i, {}))
    old = here.get(key)
    here[key] = (old[0] if old else name, value)
    new[i] = here
    st.changing(poly)
    poly.corner_attrs = new
    return poly.copy()
