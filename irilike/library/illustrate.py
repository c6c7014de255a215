"""Illustration and display built-ins: illustrate, view, viewobj, interact, viewclear, viewstate.

The display list lives in ``st.display``; ``view`` and friends keep it and
draw a quick preview (SVG, or PNG through Ghostscript) to the ViewFile state
(default preview.svg in the working directory).  Nothing here ever blocks.

The preview is lazy: a change to the display list only marks it dirty (an entry
in ``st.pending``), and the file is drawn once when the session flushes, after
each script or REPL input (irilike.cli, irilike.repl.shell), or at exit.  A
loop calling viewobj 200 times thus draws one preview, not 200.

The display list is drawn with the view flags (``view_flags``: viewstate "Illustrt"
and "Irit2ps", or the toggles viewstate "DepthCue", "Halo", "HiddenLines" and
"Silhouettes", which edit them), by the preview and by a display device (the live
view of irilike.view, through the Session's hooks in ``st.hooks``: "display_call"
at each display call, "view_source" for interact in the shell, "preview_drawn").
"""
from __future__ import annotations

import atexit
import os
import shutil
import sys
import weakref
from dataclasses import dataclass
from typing import Any

from ..lang.builtins import ANY, NUM, STR, P, builtin
from ..lang.errors import IritError
from ..model.values import IObj, IritList, Matrix, copy_value
from .files import report_written, reports_files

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


def parse_flags(iflags: str, pflags: str, flag_args: tuple[int, int] = (2, 3)) -> tuple[Any, Any]:
    """Both flag strings as (IllustrtOptions, Irit2psOptions); an IritError naming the argument."""
    from ..illustrate.options import UsageError, parse_illustrt, parse_irit2ps, split_flags

    def parse(prog: str, parser: Any, flags: str, arg: int) -> Any:
        try:
            opts, files = parser(split_flags(flags, prog))
            if files:
                raise UsageError(f"{prog}: unexpected argument {files[0]!r} in the flags")
        except UsageError as e:
            raise IritError(str(e), arg=arg) from None
        return opts
    return (parse("illustrt", parse_illustrt, iflags, flag_args[0]),
            parse("irit2ps", parse_irit2ps, pflags, flag_args[1]))


def draw_bytes(st, value: Any, fmt: str, iflags: str = "", pflags: str = "",
               view: Any = None, budget: int | None = None, info: dict | None = None,
               title: str = "irilike") -> bytes:
    """``value`` drawn into memory as ``fmt`` ("svg", "eps" or "pdf") with the session's view
    (or ``view``, a 4x4 array) and random seed; with ``budget``, about that many segments of
    the scene at most (``info`` gets "segments" in the scene and "drawn")."""
    from ..illustrate.pipeline import Report, render_bytes
    iopts, popts = parse_flags(iflags, pflags, (0, 1))
    rep = Report()
    data = render_bytes(value, fmt, iopts, popts, _default_view(st) if view is None else view,
                        title=title, rng=_rng(st), budget=budget, report=rep)
    if info is not None:
        info["segments"] = rep.counts.get("scene segments", rep.counts.get("segments", 0))
        info["drawn"] = rep.counts.get("budget segments", info["segments"])
    return data


def wire_arrays(st, value: Any, iflags: str = "") -> tuple[Any, Any]:
    """The lines of ``value`` in its own (world) space, as a display device turns them
    while dragging: (points (N, 3) float64, offsets (M + 1,) int64), curves and surfaces
    sampled as the illustrt flags ``iflags`` say (-I, -f, -M); no view, no haloing."""
    import numpy as np

    from ..illustrate.options import IllustrtOptions
    from ..illustrate.polylines import concat
    from ..illustrate.scene import build_scene
    iopts, _ = parse_flags(iflags, "", (0, 1))
    opts = IllustrtOptions(isolines=iopts.isolines, poly_opti=iopts.poly_opti, samples=iopts.samples,
                           draw_mesh=iopts.draw_mesh, draw_surface=iopts.draw_surface,
                           illustrt_attrs=False)
    sc = build_scene(value, opts, np.eye(4), _rng(st))
    ps = concat([sc.pre, sc.main, sc.post])
    lines = np.flatnonzero(ps.is_line())
    if len(lines) != ps.n_records:
        ps = ps.take(lines)
    return ps.points, ps.offsets


# the view flags ------------------------------------------------------------------------
DEFAULT_VIEW_ILLUSTRT = "-t 0.02"
DEFAULT_VIEW_IRIT2PS = "-d"
_VIEW_FLAG_KEYS = ("viewstate:illustrt", "viewstate:irit2ps")
#: the halo gap the "Halo" toggle turns on, and the width of thin hidden lines
HALO_DELTA = 0.02
THIN_HIDDEN_WIDTH = 0.002
#: the toggles (viewstate names, lower case) and their values
VIEW_TOGGLES = {"depthcue": ("off", "width", "gray"), "halo": ("off", "on"),
                "hiddenlines": ("off", "remove", "thin", "dashed", "gray"), "silhouettes": ("off", "on")}


def view_flags(st) -> tuple[str, str]:
    """The illustrt and irit2ps flags the display list is drawn with (preview, live view)."""
    i = st.states.get(_VIEW_FLAG_KEYS[0])
    p = st.states.get(_VIEW_FLAG_KEYS[1])
    return (i if isinstance(i, str) else DEFAULT_VIEW_ILLUSTRT,
            p if isinstance(p, str) else DEFAULT_VIEW_IRIT2PS)


def view_toggles(st) -> dict[str, str]:
    """The toggles' values as the view flags have them (see VIEW_TOGGLES)."""
    iopts, popts = parse_flags(*view_flags(st), (1, 1))
    return {"depthcue": "width" if popts.depth_width else ("gray" if popts.depth_gray else "off"),
            "halo": "on" if iopts.trim > 0 else "off",
            "hiddenlines": iopts.hidden or "off",
            "silhouettes": "on" if iopts.silhouettes else "off"}


def _toggle_value(name: str, value: Any) -> str:
    """A toggle's value as one of VIEW_TOGGLES[name]: on/off numbers, or the names."""
    allowed = VIEW_TOGGLES[name]
    if type(value) is float:
        if value == 0:
            return "off"
        if value == 1:
            return allowed[1]
    elif isinstance(value, str):
        v = value.strip().lower()
        v = {"grey": "gray", "on": allowed[1], "removed": "remove"}.get(v, v)
        if v in allowed:
            return v
    raise IritError(f"viewstate: \"{name}\" takes {', '.join(repr(a) for a in allowed)} "
                    f"(or 0 / 1); got {value!r}", arg=1)


def _edit(flags: str, prog: str, drop: str, add: list[str]) -> str:
    """``flags`` without the flags whose letters are in ``drop``, then ``add``."""
    import shlex

    from ..illustrate.options import flag_spans, split_flags
    argv = split_flags(flags, prog)
    cut = [(a, b) for letter, a, b in flag_spans(argv, prog) if letter in drop]
    keep = [t for i, t in enumerate(argv) if not any(a <= i < b for a, b in cut)]
    return shlex.join(keep + add)


def set_view_toggle(st, name: str, value: Any) -> str:
    """Set one toggle (a VIEW_TOGGLES name) by editing the view flags; the old value."""
    key = name.lower()
    v = _toggle_value(key, value)
    old = view_toggles(st)[key]
    iflags, pflags = view_flags(st)
    if key == "depthcue":
        pflags = _edit(pflags, "irit2ps", "dD", [] if v == "off" else ["-d" if v == "width" else "-D"])
    elif key == "halo":
        iopts, _ = parse_flags(iflags, pflags, (1, 1))
        if v == "off" or iopts.trim <= 0:
            iflags = _edit(iflags, "illustrt", "t", ["-t", "0" if v == "off" else f"{HALO_DELTA:g}"])
    elif key == "hiddenlines":
        add = {"off": [], "remove": ["-H"], "thin": ["-h", f"{THIN_HIDDEN_WIDTH:g}"],
               "dashed": ["-h", "dashed"], "gray": ["-h", "gray"]}[v]
        iflags = _edit(iflags, "illustrt", "Hh", add)
    else:
        iflags = _edit(iflags, "illustrt", "S", ["-S"] if v == "on" else [])
    set_view_flags(st, iflags, pflags)
    return old


def set_view_flags(st, iflags: str | None = None, pflags: str | None = None) -> None:
    """Set the view flags (None keeps one); an IritError for bad flags, nothing changed."""
    cur = view_flags(st)
    new = (cur[0] if iflags is None else iflags, cur[1] if pflags is None else pflags)
    parse_flags(*new, (1, 1))
    if new == cur:
        return
    mark_preview_dirty(st)   # the picture changes: preview and display devices redraw
    st.states[_VIEW_FLAG_KEYS[0]], st.states[_VIEW_FLAG_KEYS[1]] = new


def run_illustration(st, value: Any, out: str, iflags: str = "", pflags: str = "",
                     flag_args: tuple[int, int] = (2, 3)) -> Any:
    """Parse both flag strings and render ``value`` to ``out`` (EPS, or .pdf .svg .png by
    name); returns the run's Report (stage times and counts)."""
    from ..illustrate.pipeline import render
    iopts, popts = parse_flags(iflags, pflags, flag_args)
    try:
        return render(value, out, iopts, popts, _default_view(st), title=os.path.basename(out),
                      err=st.err, rng=_rng(st))
    except OSError as e:
        raise IritError(f"illustrate: cannot write '{out}': {e.strerror or e}", arg=1) from None


_VIEW_NAMES = ("view_mat", "prsp_mat")


def ignored_matrices(value: Any) -> list[tuple[str | None, str]]:
    """(name, where in the list) of each matrix in a value to draw that does not set the
    view: as in IRIT only an object named VIEW_MAT (or PRSP_MAT) does."""
    found: list[tuple[str | None, str]] = []

    def visit(v: Any, where: str) -> None:
        if isinstance(v, IritList):
            for i, item in enumerate(v.items):
                visit(item, f"{where}, item {i + 1}" if where else f"item {i + 1}")
        elif isinstance(v, Matrix) and (v.name or "").lower() not in _VIEW_NAMES:
            found.append((v.name, where or "the object drawn"))
    visit(value, "")
    return found


def _warn_ignored_matrices(st, value: Any) -> None:
    """One warning per call for matrices that draw nothing and set no view (a view meant
    through list(m, b) or list(view_mat * scale(...), b) would otherwise be lost silently)."""
    ignored = ignored_matrices(value)
    if not ignored:
        return
    what = "; ".join(f"'{n}' ({w})" if n else f"an unnamed one ({w})" for n, w in ignored)
    name = next((n for n, _ in ignored if n), None)
    fix = f"view_mat = {name};" if name and len(ignored) == 1 else "view_mat = <the matrix>;"
    st.warn(f"illustrate: ignored the matri{'x' if len(ignored) == 1 else 'ces'} {what} of the "
            "list: only the variable view_mat (the object named VIEW_MAT, as in IRIT) sets the "
            f"view; to view through a matrix, assign it first ({fix}) and draw "
            "list(view_mat, ...)")


_FORMAT_NAMES = {".svg": "SVG", ".pdf": "PDF", ".png": "PNG"}


@dataclass(frozen=True, slots=True)
class Illustration:
    """What one call of illustrate drew: the file, and how to draw it again (Session.draw)."""

    path: str        # the file written (EPS, or SVG when it ends in .svg)
    objects: Any     # the value drawn
    iflags: str      # illustrt flags
    pflags: str      # irit2ps flags
    view: Any        # the session's view matrix then (4x4 array), or None

    @property
    def is_svg(self) -> bool:
        """The file is SVG (the writer's choice by name), not PostScript."""
        return self.path.lower().endswith(".svg")


@builtin("illustrate", P("objects", ANY, None), P("file", STR, None), P("illustrt_flags", STR, ""),
         P("irit2ps_flags", STR, ""), group="display",
         help="illustrate(objects, \"out.ps\" [, illustrt_flags, irit2ps_flags]): draw objects "
              "as a line illustration after Elber's paper: wireframes, haloed crossings, depth "
              "cues and decorations, written as EPS, or by the name's ending as PDF (.pdf), SVG "
              "(.svg) or PNG (.png: through Ghostscript, which must be installed; irit2ps -r dpi "
              "sets its resolution). irit2ps -L page (a4, a3, letter, WxH in mm, tight) writes a "
              "pen-plotter SVG instead: a layer per pen, pieces joined into long paths ordered "
              "to shorten the pen-up travel (reported). The two "
              "flag strings take IRIT's illustrt and irit2ps flags, e.g. \"-s -l 0.02 -t 0.03\" "
              "and \"-W 0.04 -d\". A view_mat inside the list sets the view (only it: another matrix "
              "there is ignored, with a warning). With no objects, "
              "or a file name first, the display list is drawn. Beyond IRIT, illustrt also takes "
              "our own -H (remove hidden lines), -h width (draw hidden lines thin with that "
              "width), -S (add silhouette curves) and -C angle (draw polygonal objects by their "
              "creases, boundaries and smooth outlines: the clean look for faceted smooth solids); "
              "per object, the attribute hidden "
              "(\"remove\", \"thin\", \"dashed\", \"gray\") and hiddenwidth choose how its hidden "
              "lines are drawn, silhouette (on/off) and silwidth its silhouettes. Hidden lines "
              "are found in object space against polygons and the surfaces' facets (curves "
              "hide nothing); a surface's isocurves are cut at its contours, so a curve just "
              "past a rim is hidden by the rim.")
def _illustrate(st, objects: Any, file: Any, iflags: str, pflags: str) -> None:
    if isinstance(objects, str):
        # illustrate("out.ps" [, flags...]): the display list
        objects, file, iflags, pflags = None, objects, (file or ""), iflags
        flag_args = (1, 2)
    else:
        flag_args = (2, 3)
    from_display = objects is None
    if objects is None:
        objects = _display_value(st)
    out = file if file else DEFAULT_OUT
    _warn_ignored_matrices(st, objects)
    rep = run_illustration(st, objects, out, iflags or "", pflags or "", flag_args)
    if rep is not None and rep.counts.get("pieces", 1) == 0:
        # an empty page is rarely what was meant (an empty Boolean result, a list of
        # matrices, everything hidden or removed): say so, the file is written all the same
        what = "the display list" if from_display else "the scene"
        st.warn(f"illustrate: {out} is empty: {what} has nothing to draw")
    if reports_files(st):
        from .files import file_size
        c = rep.counts if rep is not None else {}
        kind = _FORMAT_NAMES.get(os.path.splitext(out)[1].lower(), "EPS")
        if "-L" in (pflags or "").split():
            kind = "plotter SVG"
        n = c.get("objects", 0)
        report_written(st, f"illustrate: wrote {out} ({kind}, {file_size(out)}): {n} object{'s' if n != 1 else ''}, "
                           f"{c.get('polylines', 0)} polylines, {c.get('crossings', 0)} crossings, "
                           f"{c.get('pieces', 0)} pieces drawn")
    listener = st.hooks.get("illustrated")  # a front end showing drawings (Session.on_illustrate)
    if listener is not None:
        listener(Illustration(out, objects, iflags or "", pflags or "", _default_view(st)))


def preview_path(st) -> str:
    v = st.states.get("viewfile")
    return v if isinstance(v, str) and v else DEFAULT_PREVIEW


def write_preview(st, path: str | None = None, allow_empty: bool = False) -> str | None:
    """Render the display list to the preview file now; returns the path written.

    An empty display list writes nothing (None) unless ``allow_empty``.
    """
    path = path or preview_path(st)
    value = _display_value(st)
    if not st.display and not allow_empty:
        return None
    iflags, pflags = view_flags(st)
    if path.lower().endswith(".png"):
        if shutil.which("gs") is None:
            path = os.path.splitext(path)[0] + ".svg"
        else:
            # the PNG writer: our EPS through Ghostscript, written atomically
            run_illustration(st, value, path, iflags, pflags + " -r 100")
            return path
    if not path.lower().endswith(".svg"):
        run_illustration(st, value, path, iflags, pflags)
        return path
    # SVG drawn in memory first: a display device showing the same picture gets it too
    from ..illustrate.output import write_output
    data = draw_bytes(st, value, "svg", iflags, pflags, title=os.path.basename(path))
    hook = st.hooks.get("preview_drawn")
    if hook is not None:   # (before the file is flushed to disk: a page need not wait for that)
        from ..illustrate.view import ISOMETRIC, find_view_matrices
        own = find_view_matrices(value)[0]   # a view_mat in the list wins, as in the drawing
        view = own if own is not None else _default_view(st)
        hook(PreviewDrawing(data, st.display_version, iflags, pflags, ISOMETRIC if view is None else view))
    try:
        write_output(path, data)
    except OSError as e:
        raise IritError(f"view: cannot write '{path}': {e.strerror or e}") from None
    return path


@dataclass(frozen=True, slots=True)
class PreviewDrawing:
    """The preview just drawn (SVG), for a display device showing the same picture."""

    svg: bytes          # the file's bytes
    version: int        # st.display_version it shows
    iflags: str         # the view flags it was drawn with
    pflags: str
    view: Any           # the view it was drawn at (4x4 array): a view_mat in the list, else the session's


_PREVIEW = "view:preview"          # the key of the deferred preview in st.pending
_OFF = "viewfile:off"              # set: this session never writes the preview (set_preview)
_TARGET = "viewfile:pending"       # (name as given, absolute path) of the preview to draw
_ANNOUNCED = "viewfile:announced"  # the last preview file named to the user
# sessions with an undrawn preview, drawn at exit if nobody flushed them (library use)
_DIRTY: "weakref.WeakSet[Any]" = weakref.WeakSet()


def set_preview(st, on: bool) -> None:
    """Turn the preview file on or off for this session; off drops an undrawn preview.

    A front end that shows the display list itself (the notebook kernel) turns it off,
    so that no preview.svg is left in the notebook's directory.
    """
    if on:
        st.states.pop(_OFF, None)
        return
    st.states[_OFF] = True
    st.pending.pop(_PREVIEW, None)
    st.states.pop(_TARGET, None)
    _DIRTY.discard(st)


def mark_preview_dirty(st) -> None:
    """Note that the display list changed; the preview is drawn at the next flush."""
    st.display_version += 1
    if st.states.get(_OFF):
        return
    named = preview_path(st)
    target = (named, os.path.abspath(named))
    old = st.states.get(_TARGET)
    if old is not None and old[1] != target[1] and _PREVIEW in st.pending:
        # the preview file moved (ViewFile or chdir): finish the old file as it was
        flush_preview(st)
    st.states[_TARGET] = target
    if _PREVIEW not in st.pending:
        ref = weakref.ref(st)

        def job() -> None:
            s = ref()
            if s is not None:
                flush_preview(s)
        st.pending[_PREVIEW] = job
        _DIRTY.add(st)


def flush_preview(st) -> str | None:
    """Draw the pending preview now, if any; returns the path written (None if nothing)."""
    st.pending.pop(_PREVIEW, None)
    _DIRTY.discard(st)
    target = st.states.pop(_TARGET, None)
    if target is None:
        return None
    named, path = target
    # an emptied display list blanks a preview we drew before, never creates one
    written = write_preview(st, path, allow_empty=st.states.get(_ANNOUNCED) is not None)
    if written is None:
        return None
    if written != path:  # PNG asked for without Ghostscript: an SVG next to it
        named = os.path.splitext(named)[0] + ".svg"
    # say where the preview is, once per file (scripts call view many times)
    if st.states.get(_ANNOUNCED) != named:
        st.states[_ANNOUNCED] = named
        print(f"view: preview written to {named}", file=st.err)
    return written


@atexit.register
def _flush_at_exit() -> None:
    for st in list(_DIRTY):
        try:
            flush_preview(st)
        except Exception as e:  # at exit there is no statement to report it against
            print(f"view: the preview was not written: {e}", file=sys.stderr)


def _display_call(st, name: str) -> None:
    """Tell a display device (Session.on_display_call) that a display built-in runs."""
    hook = st.hooks.get("display_call")
    if hook is not None:
        hook(name)


def _show(st, obj: Any, clear: bool, name: str = "view") -> None:
    if type(obj) is float or type(obj) is str:
        raise IritError(f"{name} shows geometry; got a {'number' if type(obj) is float else 'string'}",
                        arg=0)
    _display_call(st, name)
    # first: a preview file that has just changed is finished with what it showed
    mark_preview_dirty(st)
    if clear or (obj is not None and st.states.pop(_DCLEAR, False)):
        st.display.clear()
    if obj is not None:
        # (an object held by a variable carries the variable's name: viewremove finds it)
        from .instances import expand_instances  # (drawn as what their names hold now)
        st.display.append(copy_value(expand_instances(st, obj)))


@builtin("view", P("object", ANY), P("clear", NUM, 1.0), group="display",
         help="view(obj, clear): show obj: it joins the display list (emptied first when clear "
              "is non-zero) and the list is drawn to the preview file (iritstate \"ViewFile\", "
              "default preview.svg) once the statement (script, REPL input) is done, with the "
              "flags of viewstate \"Illustrt\" / \"Irit2ps\". In the irilike shell the first "
              "display call also starts the live view, a local web page (its address is printed; "
              "irilike --open or iritstate(\"ViewOpen\", on) opens a browser) that shows the "
              "list as the illustration, redraws after every statement and turns with the mouse; "
              "irilike --no-view keeps only the file. Never waits for the user.")
def _view(st, obj: Any, clear: float) -> None:
    _show(st, obj, bool(clear))


@builtin("viewobj", P("object", ANY), group="display",
         help="viewobj(obj): add obj to the display list; the preview file (and the live view's "
              "page, see view) is redrawn once the statement (script, REPL input) is done.")
def _viewobj(st, obj: Any) -> None:
    _show(st, obj, False, "viewobj")


@builtin("interact", P("object", ANY), group="display",
         help="interact(obj): like view(obj, 1): the display list becomes obj and the preview "
              "file is written; it never waits. In the interactive shell, with the live view "
              "open in a browser, view_mat first becomes the view the page shows (turned with "
              "the mouse there), so the next illustrate draws that view; in scripts view_mat "
              "stays as it is.")
def _interact(st, obj: Any) -> None:
    if type(obj) is float or type(obj) is str:
        _show(st, obj, True, "interact")   # (the error)
    _display_call(st, "interact")
    source = st.hooks.get("view_source") if st.interactive else None
    if source is not None:
        m = source()
        if m is not None:
            from .constants import named_matrix
            st.set("view_mat", named_matrix("VIEW_MAT", m))
    _show(st, obj, True, "interact")


@builtin("viewclear", group="display",
         help="viewclear(): empty the display list (a preview drawn before is blanked).")
def _viewclear(st) -> None:
    _display_call(st, "viewclear")
    mark_preview_dirty(st)  # before the change (see _show)
    st.display.clear()
    st.states.pop(_DCLEAR, None)


# a delayed clear waits in the states (not a user's state name: it has a space)
_DCLEAR = "view dclear"


@builtin("viewdclear", group="display",
         help="viewdclear(): a delayed clear: the display list is emptied when the next object "
              "is shown, so an animation's frames replace each other without a blank between.")
def _viewdclear(st) -> None:
    _display_call(st, "viewdclear")
    st.states[_DCLEAR] = True


def _named(obj: Any, key: str) -> bool:
    return isinstance(obj, IObj) and obj.name is not None and obj.name.lower() == key


@builtin("viewremove", P("name", STR), group="display",
         help="viewremove(\"name\"): take the objects called name (case does not matter) off "
              "the display list, also from displayed lists. An object is called by the variable "
              "it was last assigned to (as in IRIT), a list item by the name setname gave it "
              "or its variable's. A name not on display gives a warning.")
def _viewremove(st, name: str) -> None:
    key = name.strip().lower()
    if not key:
        raise IritError("viewremove: the name is empty", arg=0)
    removed = 0
    kept: list[Any] = []
    for obj in st.display:
        if _named(obj, key):
            removed += 1
            continue
        if isinstance(obj, IritList) and any(_named(o, key) for o in obj.items):
            # a shown list loses just the named members (the display list holds copies)
            items = [o for o in obj.items if not _named(o, key)]
            removed += len(obj.items) - len(items)
            trimmed = IritList(items)
            trimmed.attrs, trimmed.name = dict(obj.attrs), obj.name
            obj = trimmed
        kept.append(obj)
    if not removed:
        st.warn(f"viewremove: no object called '{name}' is on display")
        return
    _display_call(st, "viewremove")
    mark_preview_dirty(st)  # before the change (see _show)
    st.display[:] = kept


@builtin("viewstate", P("name", STR), P("value", ANY, None), group="display",
         help="viewstate(\"name\", value): set a display option and return its old value. "
              "\"Illustrt\" and \"Irit2ps\" are the flags the display list is drawn with (by "
              "the preview file and the live view; default \"-t 0.02\" and \"-d\"), e.g. "
              "viewstate(\"Illustrt\", \"-t 0.02 -H -S\"). Toggles edit them: \"DepthCue\" "
              "(\"off\", \"width\" -d, \"gray\" -D), \"Halo\" (on/off: -t 0.02 or -t 0), "
              "\"HiddenLines\" (\"off\", \"remove\" -H, \"thin\" -h 0.002, \"dashed\", "
              "\"gray\") and \"Silhouettes\" (on/off: -S); 0 and 1 mean off and on. Other "
              "names (IRIT's) are kept and ignored. iritstate(\"ViewIllustrt\") and "
              "(\"ViewIrit2ps\") are the same flags.")
def _viewstate(st, name: str, value: Any) -> Any:
    return view_state(st, name.lower(), value)


def view_state(st, key: str, value: Any, arg: int = 1) -> Any:
    """viewstate's work (and iritstate's ViewIllustrt / ViewIrit2ps): the old value."""
    if key in ("illustrt", "irit2ps"):
        old = view_flags(st)[key == "irit2ps"]
        if value is not None:
            if not isinstance(value, str):
                raise IritError(f"viewstate: \"{key}\" takes a string of {key} flags", arg=arg)
            try:
                set_view_flags(st, value if key == "illustrt" else None, value if key == "irit2ps" else None)
            except IritError as e:
                raise IritError(e.message, arg=arg) from None
        return old
    if key in VIEW_TOGGLES:
        return view_toggles(st)[key] if value is None else set_view_toggle(st, key, value)
    k = "viewstate:" + key
    old = st.states.get(k)
    if value is not None:
        st.states[k] = value
    return old
