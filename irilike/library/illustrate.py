"""Illustration and display built-ins: illustrate, view, viewobj, interact, viewclear, viewstate.

The display list lives in ``st.display``; ``view`` and friends keep it and
write a quick preview (SVG, or PNG through Ghostscript) to the ViewFile state
(default preview.svg in the working directory).  Nothing here ever blocks.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from typing import Any

from ..lang.builtins import ANY, NUM, STR, P, builtin
from ..lang.errors import IritError
from ..model.values import IritList, Matrix, copy_value

DEFAULT_OUT = "illustrate.ps"
DEFAULT_PREVIEW = "preview.svg"


def _default_view(st) -> Any:
    vm = st.get("view_mat")
    return vm.m if isinstance(vm, Matrix) else None


def _rng(st):
    import numpy as np
    seed = st.states.get("randominit")
    return np.random.default_rng(int(seed) if isinstance(seed, float) else 0)


def _display_value(st) -> IritList:
    return IritList([copy_value(v) for v in st.display])


def run_illustration(st, value: Any, out: str, iflags: str = "", pflags: str = "",
                     flag_args: tuple[int, int] = (2, 3)) -> None:
    """Parse both flag strings and render ``value`` to ``out`` (PostScript or .svg)."""
    from ..illustrate.options import UsageError, parse_illustrt, parse_irit2ps, split_flags
    from ..illustrate.pipeline import render
    try:
        iopts, ifiles = parse_illustrt(split_flags(iflags, "illustrt"))
        if ifiles:
            raise UsageError(f"illustrt: unexpected argument {ifiles[0]!r} in the flags")
    except UsageError as e:
        raise IritError(str(e), arg=flag_args[0]) from None
    try:
        popts, pfiles = parse_irit2ps(split_flags(pflags, "irit2ps"))
        if pfiles:
            raise UsageError(f"irit2ps: unexpected argument {pfiles[0]!r} in the flags")
    except UsageError as e:
        raise IritError(str(e), arg=flag_args[1]) from None
    try:
        render(value, out, iopts, popts, _default_view(st), title=os.path.basename(out),
               err=st.err, rng=_rng(st))
    except OSError as e:
        raise IritError(f"illustrate: cannot write '{out}': {e.strerror or e}", arg=1) from None


@builtin("illustrate", P("objects", ANY, None), P("file", STR, None), P("illustrt_flags", STR, ""),
         P("irit2ps_flags", STR, ""), group="display",
         help="illustrate(objects, \"out.ps\" [, illustrt_flags, irit2ps_flags]): draw objects "
              "as a line illustration after Elber's paper: wireframes, haloed crossings, depth "
              "cues and decorations, written as EPS (or SVG when the name ends in .svg). The two "
              "flag strings take IRIT's illustrt and irit2ps flags, e.g. \"-s -l 0.02 -t 0.03\" "
              "and \"-W 0.04 -d\". A view_mat inside the list sets the view. With no objects, "
              "or a file name first, the display list is drawn. Beyond IRIT, illustrt also takes "
              "our own -H (remove hidden lines), -h width (draw hidden lines thin with that "
              "width) and -S (add silhouette curves); per object, the attribute hidden "
              "(\"remove\", \"thin\", \"dashed\", \"gray\") and hiddenwidth choose how its hidden "
              "lines are drawn, silhouette (on/off) and silwidth its silhouettes.")
def _illustrate(st, objects: Any, file: Any, iflags: str, pflags: str) -> None:
    if isinstance(objects, str):
        # illustrate("out.ps" [, flags...]): the display list
        objects, file, iflags, pflags = None, objects, (file or ""), iflags
        flag_args = (1, 2)
    else:
        flag_args = (2, 3)
    if objects is None:
        objects = _display_value(st)
    out = file if file else DEFAULT_OUT
    run_illustration(st, objects, out, iflags or "", pflags or "", flag_args)


def preview_path(st) -> str:
    v = st.states.get("viewfile")
    return v if isinstance(v, str) and v else DEFAULT_PREVIEW


def write_preview(st) -> str | None:
    """Render the display list to the preview file; returns its path (None if empty)."""
    path = preview_path(st)
    value = _display_value(st)
    if not st.display:
        return None
    if path.lower().endswith(".png"):
        gs = shutil.which("gs")
        if gs is None:
            path = os.path.splitext(path)[0] + ".svg"
        else:
            fd, tmp = tempfile.mkstemp(suffix=".ps")
            os.close(fd)
            try:
                run_illustration(st, value, tmp, "-t 0.02", "-d")
                subprocess.run([gs, "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-dEPSCrop",
                                "-sDEVICE=pnggray", "-r100", f"-sOutputFile={path}", tmp],
                               check=True, capture_output=True, timeout=60)
            except (subprocess.SubprocessError, OSError) as e:
                raise IritError(f"view: cannot write the preview '{path}': {e}") from None
            finally:
                os.unlink(tmp)
            return path
    run_illustration(st, value, path, "-t 0.02", "-d")
    return path


def _show(st, obj: Any, clear: bool) -> None:
    if type(obj) is float or type(obj) is str:
        raise IritError(f"view shows geometry; got a {'number' if type(obj) is float else 'string'}",
                        arg=0)
    if clear:
        st.display.clear()
    if obj is not None:
        st.display.append(copy_value(obj))
    path = write_preview(st)
    # say where the preview is, once per file (scripts call view many times)
    if path is not None and st.states.get("viewfile:announced") != path:
        st.states["viewfile:announced"] = path
        print(f"view: preview written to {path}", file=st.err)


@builtin("view", P("object", ANY), P("clear", NUM, 1.0), group="display",
         help="view(obj, clear): show obj: it joins the display list (emptied first when clear "
              "is non-zero) and the list is drawn to the preview file (iritstate \"ViewFile\", "
              "default preview.svg). Never waits for the user.")
def _view(st, obj: Any, clear: float) -> None:
    _show(st, obj, bool(clear))


@builtin("viewobj", P("object", ANY), group="display",
         help="viewobj(obj): add obj to the display list and redraw the preview file.")
def _viewobj(st, obj: Any) -> None:
    _show(st, obj, False)


@builtin("interact", P("object", ANY), group="display",
         help="interact(obj): like view(obj, 1): the display list becomes obj and the preview "
              "file is written; in scripts it returns at once.")
def _interact(st, obj: Any) -> None:
    _show(st, obj, True)


@builtin("viewclear", group="display",
         help="viewclear(): empty the display list.")
def _viewclear(st) -> None:
    st.display.clear()


@builtin("viewstate", P("name", STR), P("value", ANY, None), group="display",
         help="viewstate(\"name\", value): set a display option (kept for IRIT scripts; the "
              "preview ignores options it does not know) and return its old value.")
def _viewstate(st, name: str, value: Any) -> Any:
    key = "viewstate:" + name.lower()
    old = st.states.get(key)
    if value is not None:
        st.states[key] = value
    return old
