"""printf with IRIT's specifiers, and how values are shown in the REPL."""
from __future__ import annotations

import re
from typing import Any, Callable

from ..lang import ast
from ..lang.builtins import STR, P, builtin, type_name
from ..lang.errors import IritError
from ..lang.limits import check_string
from ..model.values import CtlPt, IritList, Plane, Point, Vector

_SPEC = re.compile(r"%(?P<flags>[-+ #0]*)(?P<width>\d+)?(?:\.(?P<prec>\d+))?"
                   r"(?P<len>hh|h|ll|l|L)?(?P<conv>[pvPD][eEfFgG]|[diuoxXeEfFgGsc%])")
_ESC = re.compile(r"\\(.)", re.S)
_ESC_MAP = {"n": "\n", "t": "\t", "r": "\r", "\\": "\\", "a": "\a", '"': '"'}


def format_number(x: float) -> str:
    """A number as the REPL shows it: integers without a fraction."""
    if x != x or x in (float("inf"), float("-inf")):
        return repr(x)
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    return f"{x:.12g}"


def format_value(v: Any, indent: str = "") -> str:
    """The REPL's friendly rendering of any value."""
    if type(v) is float:
        return format_number(v)
    if type(v) is str:
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, IritList):
        head = v.summary() + (f" '{v.name}'" if v.name else "")
        lines = [head]
        for i, item in enumerate(v.items[:12]):
            lines.append(f"{indent}  [{i + 1}] " + format_value(item, indent + "    ").lstrip())
        if len(v.items) > 12:
            lines.append(f"{indent}  ... {len(v.items) - 12} more")
        return "\n".join(lines)
    s = getattr(v, "summary", None)
    text = s() if s is not None else repr(v)
    name = getattr(v, "name", None)
    return f"{text} '{name}'" if name else text


def irit_echo(node: ast.Node, value: Any) -> str:
    """IRIT's echo of a bare expression: a header line, then the data-file form."""
    label = node.name if isinstance(node, ast.Name) else "NONE"
    kinds = {"number": "Numeric", "string": "String", "point": "Point", "vector": "Vector",
             "plane": "Plane", "ctlpt": "Control point", "matrix": "Matrix", "list": "List",
             "poly": "Poly", "curve": "Curve", "surface": "Surface", "instance": "Instance"}
    head = f"{label} - {kinds.get(type_name(value), type_name(value).capitalize())} type\n"
    try:
        from ..io import itd
        body = itd.dumps_itd(value)
    except (ImportError, AttributeError):
        body = format_value(value) + "\n"
    return head + body + ("" if body.endswith("\n") else "\n")


def expand_escapes(s: str) -> str:
    return _ESC.sub(lambda m: _ESC_MAP.get(m.group(1), m.group(1)), s)


MAX_FIELD = 1000  # widest printf field and longest precision


def _c_int(x: float, unsigned: bool) -> int:
    i = int(x)
    return i & 0xFFFFFFFF if unsigned and i < 0 else i


def _one(spec: re.Match, v: Any, pos: int, bound: Callable[[Any], bool], name: str = "printf") -> str:
    flags, width, prec = spec["flags"], spec["width"] or "", spec["prec"]
    conv = spec["conv"]
    # A width of 10^9 would build a gigabyte of padding before anything could check it.
    if len(width) > 4 or int(width or 0) > MAX_FIELD or (prec is not None and
                                                        (len(prec) > 4 or int(prec) > MAX_FIELD)):
        raise IritError(f"{name}: the width and precision of %{conv} (item {pos}) must be at "
                        f"most {MAX_FIELD}")
    pfx = "%" + flags + width + ("." + prec if prec is not None else "")
    if len(conv) == 2 and conv[0] in "pvP":
        # IRIT's %p and %v print a point or a vector alike (a point plus a vector is a vector)
        if isinstance(v, CtlPt):
            coords = v.euclidean()
        elif isinstance(v, Plane) if conv[0] == "P" else isinstance(v, (Point, Vector)):
            coords = v.xyz
        else:
            what = "plane" if conv[0] == "P" else "point or vector"
            raise IritError(f"{name}: %{conv} (item {pos}) needs a {what}, got {type_name(v)}")
        return ", ".join((pfx + conv[1]) % float(c) for c in coords)
    if len(conv) == 2 and conv[0] == "D":
        from ..io.itd_show import show_object
        return show_object(v, pfx + conv[1], conv[1], bound)
    if conv in "diuoxXc":
        if type(v) is not float:
            raise IritError(f"{name}: %{conv} (item {pos}) needs a number, got {type_name(v)}")
        if conv == "c":
            return (pfx + "c") % chr(int(v) % 0x110000)
        i = _c_int(v, conv in "uoxX")
        return (pfx + ("d" if conv in "iu" else conv)) % i
    if conv in "eEfFgG":
        if type(v) is not float:
            raise IritError(f"{name}: %{conv} (item {pos}) needs a number, got {type_name(v)}")
        return (pfx + conv) % v
    # %s: strings as they are, anything else as the REPL shows it
    text = v if type(v) is str else format_value(v)
    return (pfx + "s") % text


def _unbound(v: Any) -> bool:
    return False


def bound_in(st: Any) -> Callable[[Any], bool]:
    """Whether a variable of ``st`` named as the object holds it (list() holds copies,
    so the same data-file form counts as the same object)."""
    def bound(v: Any) -> bool:
        name = getattr(v, "name", None)
        cell = st.cells.get(name.lower()) if isinstance(name, str) else None
        if cell is None:
            return False
        held = cell.peek()
        if held is v:
            return True
        if type(held) is not type(v):
            return False
        from ..io.itd import dumps_itd
        try:
            return bool(dumps_itd(held) == dumps_itd(v))
        except IritError:
            return False
    return bound


def sprintf(fmt: str, items: list[Any], bound: Callable[[Any], bool] = _unbound,
            name: str = "printf") -> str:
    """Format ``items`` by the C-like ``fmt`` (see printf's help); ``bound`` tells %D
    which objects a variable holds (IRIT counts that reference in its header)."""
    fmt = expand_escapes(fmt)
    out: list[str] = []
    k = 0
    last = 0
    for m in _SPEC.finditer(fmt):
        out.append(fmt[last:m.start()])
        last = m.end()
        if m["conv"] == "%":
            out.append("%")
            continue
        if k >= len(items):
            raise IritError(f"{name}: the format has more % specifiers than the {len(items)} "
                            f"item{'s' if len(items) != 1 else ''} given")
        out.append(_one(m, items[k], k + 1, bound, name))
        k += 1
    out.append(fmt[last:])
    check_string(sum(map(len, out)), "the printf result")
    return "".join(out)


@builtin("printf", P("format", STR), P("items", (IritList,), None),
         help="""printf(format, list(items...)): print the items by a C-like format.
Specifiers: %d %i %u %o %x %X %c (numbers as integers), %e %f %g %E %F %G (reals),
%s (strings; other values as the REPL shows them), 'l'/'h' length modifiers accepted,
%pf %vf %Pf (each coordinate of a point, vector or plane, comma separated, e.g. %5.2pf),
%Df %Dg %De (the object as IRIT shows it: a header line of its name, reference count and
type, then its data-file form, each number by the format, a fixed one without trailing
zeros; a list shows each item so). Width, precision and flags as in C.
\\n, \\t and \\\\ in the format are expanded.""", group="misc")
def _printf(st, fmt: str, items: IritList | None) -> None:
    text = sprintf(fmt, items.items if items is not None else [], bound_in(st))
    st.out.write(text)
    if hasattr(st.out, "flush"):
        st.out.flush()
    log = st.states.get("_logfile")
    if log is not None:
        log.write(text)


@builtin("sprintf", P("format", STR), P("items", (IritList,), None),
         help="""sprintf(format, list(items...)): like printf but returns the text as a string.""",
         group="misc")
def _sprintf(st, fmt: str, items: IritList | None) -> str:
    return sprintf(fmt, items.items if items is not None else [], bound_in(st), "sprintf")
