"""Resource limits of a session: sizes a script may build before it is refused.

Every limit is checked before the allocation it guards, so a runaway script gets
an IritError that says how to stay within the limit, and the session (with its
variables) survives.  The numbers are generous for modeling work (IRIT scripts
use resolutions of 10 to 100 and lists of a few thousand items) and small enough
that one statement cannot exhaust a desktop's memory.
"""
from __future__ import annotations

from .errors import IritError

MAX_STRING_CHARS = 1 << 24      # 16 M characters per string
MAX_LIST_ITEMS = 1 << 22        # 4 M items per list
MAX_RESOLUTION = 2000           # a sphere at 2000 has about 4 M facets
MEMORY_BUDGET = 1 << 31         # bytes one geometry result may need (2 GiB)


def check_string(n: int, what: str = "the string") -> None:
    """Refuse a string of ``n`` characters over the limit."""
    if n > MAX_STRING_CHARS:
        raise IritError(f"{what} would have {n} characters, more than the limit of "
                        f"{MAX_STRING_CHARS}")


def check_list(n: int, what: str = "the list") -> None:
    """Refuse a list of ``n`` items over the limit."""
    if n > MAX_LIST_ITEMS:
        raise IritError(f"{what} would have {n} items, more than the limit of {MAX_LIST_ITEMS}")


def check_resolution(r: float) -> int:
    """The ``resolution`` variable as a facet count, refused when a primitive at that
    resolution would need more than the memory budget."""
    if r > MAX_RESOLUTION:
        raise IritError(f"resolution = {r:g} would need about {r:.3g}^2 facets per primitive "
                        f"(more than the memory budget of {MEMORY_BUDGET >> 30} GiB); set "
                        f"resolution to at most {MAX_RESOLUTION}")
    return max(4, int(r))


def check_budget(nbytes: float, what: str, lower: str) -> None:
    """Refuse an allocation estimated at ``nbytes``; ``lower`` says what to reduce."""
    if nbytes > MEMORY_BUDGET:
        raise IritError(f"{what} would need about {nbytes / (1 << 30):.3g} GiB, more than the "
                        f"memory budget of {MEMORY_BUDGET >> 30} GiB; {lower}")
