"""Where a process's memory is, for the soaks' --probe: the resident size split by kind of
mapping (/proc/self/smaps), glibc's own count of its heap (mallinfo2), Python's small-object
allocator (its arenas) and the live Python objects by type.  Linux and glibc only; a part
that cannot be read is left out."""
from __future__ import annotations

import collections
import ctypes
import gc
import os
import re
import sys
import tempfile
import threading


class _Mallinfo2(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in
                ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks",
                 "uordblks", "fordblks", "keepcost")]


def smaps() -> dict[str, float]:
    """Resident MB by kind: [heap] (the main arena's sbrk heap), the other arenas (glibc gives
    each a 64 MB-aligned anonymous reservation: 'arenas' counts them), other anonymous
    mappings (large blocks, Python's arenas), files, the rest."""
    maps = []
    with open("/proc/self/smaps") as fh:
        for line in fh:
            m = re.match(r"^([0-9a-f]+)-([0-9a-f]+) \S+ \S+ \S+ \S+\s*(.*)$", line)
            if m:
                maps.append([int(m.group(1), 16), int(m.group(2), 16), m.group(3).strip(), 0])
            elif line.startswith("Rss:"):
                maps[-1][3] = int(line.split()[1])
    step = 64 << 20
    starts = {lo for lo, hi, name, _ in maps if name == "" and lo % step == 0}
    out: collections.Counter = collections.Counter()
    for lo, hi, name, kb in maps:
        if name == "[heap]":
            kind = "heap"
        elif name == "" and lo - lo % step in starts and hi <= lo - lo % step + step:
            kind = "arenas"
        elif name == "":
            kind = "anon"
        elif name.startswith("["):
            kind = "other"
        else:
            kind = "file"
        out[kind] += kb / 1024
    return {**{k: round(v, 1) for k, v in sorted(out.items())}, "narenas": len(starts)}


def mallinfo() -> dict[str, float]:
    """glibc's heap, all arenas: bytes in use, free inside the heap, mmapped blocks (MB)."""
    try:
        fn = ctypes.CDLL("libc.so.6").mallinfo2
    except (OSError, AttributeError):
        return {}
    fn.restype = _Mallinfo2
    mi = fn()
    mb = 2 ** 20
    return {"c_inuse": round(mi.uordblks / mb, 1), "c_free": round(mi.fordblks / mb, 1),
            "c_mmap": round(mi.hblkhd / mb, 1), "c_sbrk+arenas": round(mi.arena / mb, 1)}


def pymalloc() -> dict[str, float]:
    """Python's small-object allocator: arenas held (1 MiB each on 64-bit Python 3.10 and later)
    against the bytes of the blocks in use (sys._debugmallocstats, read back from stderr)."""
    fd = sys.stderr.fileno()
    sys.stderr.flush()
    saved = os.dup(fd)
    with tempfile.TemporaryFile(mode="w+") as tmp:
        os.dup2(tmp.fileno(), fd)
        try:
            sys._debugmallocstats()
        finally:
            os.dup2(saved, fd)
            os.close(saved)
        tmp.seek(0)
        text = tmp.read()
    got = {}
    for key, label in (("arenas_now", r"# arenas allocated current"),
                       ("pyblocks_mb", r"# bytes in allocated blocks")):
        m = re.search(label + r"\s*=\s*([\d,]+)", text)
        if m:
            v = int(m.group(1).replace(",", ""))
            got[key] = v if key == "arenas_now" else round(v / 2 ** 20, 1)
    m = re.search(r"Total\s*=\s*([\d,]+)", text)
    if m:
        got["pymalloc_total_mb"] = round(int(m.group(1).replace(",", "")) / 2 ** 20, 1)
    return got


def objects() -> collections.Counter:
    """Live objects the collector knows, by type name.  gc.get_objects() hands out tuples
    another thread is still building, and that thread's next _PyTuple_Resize fails if the
    list still holds them ("bad argument to internal function": it broke a soak's REPL so);
    a long switch interval keeps the other threads waiting until the list is gone."""
    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        objs = gc.get_objects()
        counts = collections.Counter(type(o).__name__ for o in objs)
        del objs
    finally:
        sys.setswitchinterval(old)
    return counts


def caches() -> dict[str, float]:
    """The bounded caches' fill: the isocurves' points and entries (scene._ISOCURVES), and
    prompt_toolkit's text widths (emptied past repl.shell.WIDTH_CACHE_MAX entries)."""
    got: dict[str, float] = {}
    scene = sys.modules.get("irilike.illustrate.scene")
    iso = getattr(scene, "_ISOCURVES", None)
    if iso is not None:
        got.update(iso_points=iso._points, iso_entries=len(iso._items))
    widths = getattr(sys.modules.get("prompt_toolkit.utils"), "_CHAR_SIZES_CACHE", None)
    if widths is not None:
        got["widths"] = len(widths)
    return got


def line() -> str:
    """One line of all of it."""
    parts = {**smaps(), **mallinfo(), **pymalloc(), **caches(), "threads": threading.active_count(),
             "tasks": len(os.listdir("/proc/self/task")), "blocks": sys.getallocatedblocks()}
    return "  probe: " + " ".join(f"{k}={v}" for k, v in parts.items())


def growth(before: collections.Counter, after: collections.Counter, n: int = 12) -> str:
    """The types whose counts grew most."""
    diff = [(after[k] - before.get(k, 0), k) for k in after]
    diff.sort(reverse=True)
    return "  objects grown: " + ", ".join(f"{k} {d:+d}" for d, k in diff[:n] if d > 0)
