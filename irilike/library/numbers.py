"""Built-ins on numbers and strings, and the number/string operator rows."""
from __future__ import annotations

import math
import re
import time as _time

from ..lang import operators as ops
from ..lang.builtins import NUM, P, builtin
from ..lang.errors import IritError
from ..lang.limits import check_string
from .printing import format_number


def _math1(name: str, fn, domain=None, help_text: str = "") -> None:
    def impl(st, x: float) -> float:
        if domain is not None and not domain(x):
            raise IritError(f"{name}({format_number(x)}) is outside the domain of {name}", arg=0)
        try:
            return float(fn(x))
        except (ValueError, OverflowError):
            raise IritError(f"{name}({format_number(x)}) is not a finite real number", arg=0) from None
    builtin(name, P("x", NUM), help=help_text, group="numbers")(impl)


_math1("abs", abs, help_text="abs(x): the absolute value of x.")
_math1("acos", math.acos, lambda x: -1 <= x <= 1, "acos(x): arc cosine of x in radians, x in [-1, 1].")
_math1("asin", math.asin, lambda x: -1 <= x <= 1, "asin(x): arc sine of x in radians, x in [-1, 1].")
_math1("atan", math.atan, help_text="atan(x): arc tangent of x in radians.")
_math1("cos", math.cos, help_text="cos(x): cosine of x, x in radians.")
_math1("sin", math.sin, help_text="sin(x): sine of x, x in radians.")
_math1("tan", math.tan, help_text="tan(x): tangent of x, x in radians.")
_math1("sqrt", math.sqrt, lambda x: x >= 0, "sqrt(x): square root of a non-negative x.")
_math1("exp", math.exp, help_text="exp(x): e raised to the power x.")
_math1("ln", math.log, lambda x: x > 0, "ln(x): natural logarithm of a positive x.")
_math1("log", math.log10, lambda x: x > 0, "log(x): base-10 logarithm of a positive x.")
_math1("floor", math.floor, help_text="floor(x): the largest integer not above x.")


@builtin("atan2", P("y", NUM), P("x", NUM), group="numbers",
         help="atan2(y, x): the angle in radians of the point (x, y), in (-pi, pi].")
def _atan2(st, y: float, x: float) -> float:
    return math.atan2(y, x)


@builtin("fmod", P("x", NUM), P("y", NUM), group="numbers",
         help="fmod(x, y): the remainder of x / y with the sign of x (as C's fmod).")
def _fmod(st, x: float, y: float) -> float:
    if y == 0:
        raise IritError("fmod: division by zero", arg=1)
    return math.fmod(x, y)


@builtin("power", P("x", NUM), P("y", NUM), group="numbers",
         help="power(x, y): x raised to the power y (the same as x ^ y for numbers).")
def _power(st, x: float, y: float) -> float:
    try:
        return math.pow(x, y)
    except ValueError:
        raise IritError(f"power({format_number(x)}, {format_number(y)}) is not a real number") from None
    except OverflowError:
        raise IritError(f"power({format_number(x)}, {format_number(y)}) is too large for a number "
                        "(overflow)") from None


@builtin("random", P("min", NUM), P("max", NUM), group="numbers",
         help="random(min, max): a uniformly distributed random number in [min, max]. "
              "The sequence is reproducible: iritstate(\"RandomInit\", seed) reseeds it.")
def _random(st, lo: float, hi: float) -> float:
    return lo + (hi - lo) * st.rng.random()


_T0 = [_time.perf_counter()]


@builtin("time", P("reset", NUM, 0.0), group="numbers",
         help="time(reset): seconds elapsed since the session started, or since the last "
              "time(true) call, which also resets the clock.")
def _timefn(st, reset: float) -> float:
    now = _time.perf_counter()
    t = now - _T0[0]
    if reset:
        _T0[0] = now
    return t


# -- operator rows for numbers and strings -----------------------------------------
def _int_text(x: float) -> str:
    return str(int(x)) if math.isfinite(x) else repr(x)


def _cat(a: str, b: str) -> str:
    check_string(len(a) + len(b))  # repeated doubling must stop before memory runs out
    return a + b


ops.binary("+", str, str, _cat)
ops.binary("+", str, float, lambda a, b: _cat(a, _int_text(b)))
# IRIT's scripts also start with the number (cube.irt: coord(v, 0) + "," + ...)
ops.binary("+", float, str, lambda a, b: _cat(_int_text(a), b))
# IRIT's default of iritstate("FloatFrmt"): how ^ writes a number into a string
FLOAT_FRMT = "%-16.14lg"
_FLOAT_FRMT_RE = re.compile(r"%([-+ #0]*)(\d{0,3})(?:\.(\d{1,3}))?(?:l|L)?([eEfFgG])")


def _float_text(x: float, st) -> str:
    """x as IRIT's ^ writes it into a string: by the FloatFrmt state (one C %e, %f or %g
    conversion; IRIT's default pads to 16 columns: "x" ^ 3 is "x3" and 15 blanks)."""
    fmt = st.states.get("floatfrmt", FLOAT_FRMT) if st is not None else FLOAT_FRMT
    m = _FLOAT_FRMT_RE.fullmatch(fmt) if isinstance(fmt, str) else None
    if m is None:
        raise IritError(f"iritstate(\"FloatFrmt\") is {fmt!r}: expected one C conversion such as "
                        f"\"%-16.14lg\" (%e, %f or %g with flags, width and precision)")
    flags, width, prec, conv = m.groups()
    return ("%" + flags + width + ("." + prec if prec else "") + conv) % x


ops.binary("^", str, str, _cat)
ops.binary("^", str, float, lambda a, b, st: _cat(a, _float_text(b, st)), state=True)
ops.binary("^", float, str, lambda a, b, st: _cat(_float_text(a, st), b), state=True)
ops.unary("-", str, lambda a: a[::-1])
