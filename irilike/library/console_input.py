"""getline: a line of input (IRIT's GETLINE), read as a number, point, vector or plane
when asked and when it reads as one, else kept as a string."""
from __future__ import annotations

import re
import sys
from typing import Any

from ..lang import progress
from ..lang.builtins import NUM, P, builtin
from ..model.values import Plane, Point, Vector
from .constants import TYPE_CONSTANTS

# a number as C's scanf reads it ("%lf"): leading blanks skipped, trailing text ignored
_NUM = r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
_WANT = {TYPE_CONSTANTS["NUMERIC_TYPE"]: 1, TYPE_CONSTANTS["POINT_TYPE"]: 3,
         TYPE_CONSTANTS["VECTOR_TYPE"]: 3, TYPE_CONSTANTS["PLANE_TYPE"]: 4}


def _patterns(n: int) -> tuple[re.Pattern[str], ...]:
    # IRIT takes the numbers separated by commas ("1,2,3", "1, 2, 3") or by blanks
    # ("1 2 3", and as scanf does "1-2-3"), never a mix of the two (checked with IRIT)
    return (re.compile(",".join([_NUM] * n)), re.compile("".join([_NUM] * n)))


_PATTERNS = {n: _patterns(n) for n in (1, 3, 4)}


def parse_line(line: str, requested: float) -> Any:
    """The value of one input line for getline's requested type."""
    n = _WANT.get(requested)
    if n is None:
        return line
    for pat in _PATTERNS[n]:
        m = pat.match(line)
        if m is not None:
            nums = [float(g) for g in m.groups()]
            if n == 1:
                return nums[0]
            if n == 4:
                return Plane(nums)
            return Point(nums) if requested == TYPE_CONSTANTS["POINT_TYPE"] else Vector(nums)
    return line


def _read_line(st: Any) -> str:
    if st.interactive and sys.stdin.isatty():
        st.flush()  # the user may look at the preview before answering: draw it first
        with progress.hold():
            try:
                return input()
            except EOFError:
                return ""
    try:
        line = sys.stdin.readline()
    except (OSError, ValueError, AttributeError):   # no readable input (closed, captured)
        return ""
    return line[:-1] if line.endswith("\n") else line


@builtin("getline", P("type", NUM), group="misc",
         help="getline(type): read one line from the standard input. With type NUMERIC_TYPE, "
              "POINT_TYPE, VECTOR_TYPE or PLANE_TYPE a line holding 1, 3 or 4 numbers "
              "(separated by commas or by blanks; text after them is ignored) gives a "
              "number, point, vector or plane; any other line, and any other type such as "
              "STRING_TYPE, gives the line as a string. At the end of the input (or with no "
              "input to read) the line is empty (\"\").")
def _getline(st: Any, requested: float) -> Any:
    line = _read_line(st)
    return parse_line(line.rstrip("\r"), requested)
