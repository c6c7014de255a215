"""Session built-ins: exit, include, help, iritstate, varlist, thisobj, ..."""
from __future__ import annotations

import os
import sys
import textwrap
import time as _time
from typing import Any

from ..lang import progress
from ..lang.builtins import ANY, NUM, REGISTRY, STR, P, builtin, type_name
from ..lang.errors import ExitRequest, IritError
from ..model.values import UNDEF
from .compat_names import is_irit_constant, is_irit_function
from .constants import TYPE_CONSTANTS, constant_help
from .printing import format_value
from .suggest import suggest


@builtin("exit", P("status", NUM, 0.0), group="misc",
         help="exit([status]): end the session (or the script) with the given exit status.")
def _exit(st, status: float) -> None:
    raise ExitRequest(int(status))


@builtin("include", P("file", STR), group="misc",
         help="include(\"file.irs\"): run a script file. It is searched in the current directory, "
              "the directory of the including file, the directories of IRILIKE_INCLUDE and "
              "IRIT_INCLUDE, then stdlib/. Nesting is limited to 10 levels.")
def _include(st, name: str) -> None:
    st.hooks["interp"].include(name)


@builtin("error", P("message", STR), group="misc",
         help="error(message): stop with an error carrying the message.")
def _error(st, msg: str) -> None:
    raise IritError(msg if msg.strip() else "error() was called (with no message)")


@builtin("help", P("name", STR, ""), group="misc",
         help="help(\"name\"): the help text of a built-in function, a keyword (for, while, if, "
              "function, ...), a function defined in the language or a variable; help(\"\") "
              "lists the built-ins.")
def _help(st, name: str) -> None:
    show_help(st, name)


def show_help(st, name: str) -> None:
    """Write help(name)'s text to the session's output (an IritError for an unknown name);
    a long one (help("")) through the shell's pager."""
    st.write_long(help_text(st, name))


def help_text(st, name: str) -> str:
    """help(name)'s text: what the name is (a built-in, keyword, attribute, constant, a
    function defined in the language, a variable) and what it does; IritError if unknown."""
    if not name.strip():
        return _index(st)
    key = name.strip().lower()
    b = REGISTRY.get(key)
    value = st.get(name)
    if b is not None:
        b.load()  # a built-in registered ahead of its module: its help comes with it
        text = textwrap.fill(b.help, 78, subsequent_indent="  ") + "\n"
        also = f"; '{name}' is also a variable, {_now(value)}" if value is not None else ""
        return text + f"  ({b.name} is a built-in function{also})\n"
    if key in KEYWORD_HELP:
        kind = "" if key == "local" else f"\n  ({key} is a keyword of the language)"
        return textwrap.fill(KEYWORD_HELP[key], 78, subsequent_indent="  ") + kind + "\n"
    if key in ATTRIBUTE_HELP:
        return _wrapped(f"attribute {name}: {ATTRIBUTE_HELP[key]} (set with "
                        f"attrib(obj, \"{name}\", value))")
    cell = st.cells.get(key)
    if cell is not None and cell.const:
        kind = constant_help(key) or "a predefined constant"
        return _wrapped(f"{cell.name}: a constant, {_now(value, 'its value')}: {kind}; a constant "
                        "cannot be assigned (pick another name for a variable)")
    if value is not None and type_name(value) == "function":
        if st.at_start(key):  # defined at start-up: the standard library's
            doc = _stdlib_comment(st, name)
            return f"{name}: {value.summary()}, defined in the language{doc}\n"
        src = getattr(value, "source", "")
        shown = "\n".join(("    " + ln) for ln in src.splitlines()[:12]) if src else ""
        more = "\n    ..." if src.count("\n") >= 12 else ""
        return (f"{name}: a variable holding your {value.summary()}"
                + (f":\n    {name} = {shown.lstrip()}{more}\n" if src else "\n"))
    if value is not None or key in VARIABLE_HELP:
        now = _now(value)
        if key in VARIABLE_HELP:
            return _wrapped(f"{name}: a predefined variable: {VARIABLE_HELP[key]}; {now}")
        return _wrapped(f"{name}: a variable, {now}")
    if is_irit_function(key):
        return f"{name}: an IRIT function irilike does not support yet\n"
    if is_irit_constant(key):
        return f"{name}: an IRIT constant irilike does not support yet\n"
    hint = suggest(st, name, "function") or suggest(st, name, "variable")
    raise IritError(f"help: '{name}' is not a built-in, keyword, function or variable"
                    + (f" ({hint})" if hint else "") + " (help(\"\") lists the built-ins)", arg=0)


def _wrapped(text: str) -> str:
    return textwrap.fill(text, 78, subsequent_indent="  ") + "\n"


def _now(value: Any, what: str = "now") -> str:
    """'now a number (3)': a variable's current value in a few words."""
    if value is None:
        return "not set"
    now = f"{what} a {type_name(value)}" if what == "now" else f"{what} {format_value(value)}"
    if what == "now" and type(value) is float:
        now += f" ({value:g})"
    elif what == "now" and type(value) is str:
        now += f" ({value!r})"
    return now


def _index(st) -> str:
    """help("")'s list: the built-ins by topic and the functions defined in the language."""
    lines: list[str] = []
    groups: dict[str, list[str]] = {}
    for bi in REGISTRY.values():
        groups.setdefault(bi.group, []).append(bi.name)
    for g in sorted(groups):
        names = sorted(groups[g], key=str.lower)
        lines.append(f"{g}:")
        line = "  "
        for n in names:
            if len(line) + len(n) > 78:
                lines.append(line.rstrip())
                line = "  "
            line += n + " "
        lines.append(line.rstrip())
    # the functions defined in the language (stdlib/init.irs, included files, yours)
    funcs = sorted((c.name for c in st.cells.values()
                    if c.value is not None and type_name(c.value) == "function"), key=str.lower)
    if funcs:
        lines.append("defined in the language:")
        lines.append(textwrap.fill(" ".join(funcs), 78, initial_indent="  ", subsequent_indent="  "))
    lines.append('help("name") shows one of them; help("for") and help("HeatWave") explain '
                 'keywords and attributes.')
    return "\n".join(lines) + "\n"


# the language's keywords (LANGUAGE.md), for help("for") and friends
KEYWORD_HELP = {
    "for": "for (i = start, step, end, statements): run the statements with i = start, "
           "start + step, ... while i has not passed end. Statements in the body are "
           "separated by ':' (a ';' would end the whole for), e.g. "
           "`for (i = 1, 1, 3, x = i * i: printf(\"%d\\n\", list(x)))`.",
    "while": "while (condition, statements): run the statements (separated by ':') as long "
             "as the condition is non-zero, e.g. `n = 1: while (n < 100, n = n * 2)`.",
    "if": "if (condition, then-statements [, else-statements]): a zero condition is false, "
          "anything else true; statements in a branch are separated by ':', e.g. "
          "`x = 5: if (x > 3, y = 1: z = 2, y = 0)`.",
    "function": "name = function(a, b): x: y: statements: return = value;: a function of a "
                "and b returning the value last given to 'return'. Bare names leading the "
                "body (x, y) are its local variables, other names are globals; statements "
                "are separated by ':' and the definition ends with ';', e.g. "
                "`sq = function(a): t: t = a * a: return = t;` then `sq(3)`.",
    "procedure": "name = procedure(a, b): statements;: like function, without a value, e.g. "
                 "`hello = procedure(n): printf(\"hello %d\\n\", list(n));` then `hello(2)`.",
    "return": "return = value: inside a function, the value it gives back, e.g. "
              "`twice = function(x): return = 2 * x;`.",
    "local": "a function's local variables are the bare names leading its body (there is no "
             "'local' keyword), e.g. `f = function(a): t: t = a + 1: return = t * t;`; any "
             "other name the body uses is a global.",
    "include": "include(\"file.irs\"): run another script here (searched next to the "
               "including script, in the include directories and in stdlib/), e.g. "
               "`include(\"platonic.irs\")`.",
    "free": "free(name): forget a variable, e.g. `x = 1: free(x)`.",
    "exit": "exit() or exit(status): leave irilike (the REPL or the script), e.g. `exit(0)`.",
    "comment": "COMMENT X ... X: IRIT's block comment: everything up to the next X (any "
               "character); '#' starts a comment to the end of the line, e.g. "
               "`COMMENT ! skipped ! x = 1`.",
}

# attributes the illustrator reads (ILLUSTRATION.md), for help("HeatWave") and friends
ATTRIBUTE_HELP = {
    "width": "line width of the object in view units (the square [-1, 1] is the page)",
    "gray": "grey level of its lines, 0 black to 1 white",
    "rgb": "colour \"r,g,b\" (0..255 each), drawn in colour with irit2ps -c (without it "
           "the object is drawn in its grey level)",
    "color": "IRIT colour number (red, green, ... constants); drawn with irit2ps -c",
    "dash": "dash pattern \"[on off ...] offset\" in view units, e.g. \"[0.01 0.02] 0\"; the pattern "
            "runs on along the whole line however it is cut (-s -l), and the lengths are the ones "
            "seen (the round caps of wide lines allowed for)",
    "tubular": "draw as a tube: the line, then a thinner white line inside (ratio 0..1)",
    "depthcue": "0 turns off depth cueing (-d / -D) for this object",
    "widthcue": "0 turns off the width depth cue (-d) for this object",
    "halo": "the gap (delta) cut where this object passes behind another (instead of -t)",
    "num_of_isolines": "a factor on illustrt's -I for this surface (2: twice as many)",
    "crv_resolution": "samples of this curve (instead of -f)",
    "speedwave": "speed lines: \"Randomness,DirX,DirY,DirZ,Len,Dist,LenRandom,DistRandom,"
                 "Width\" (randomness: the chance of a line at each vertex)",
    "speed": "speed lines along this vector, with default lengths (ours)",
    "heatwave": "heat waves rising along +Z: \"Randomness,Len,Dist,LenRandom,DistRandom,"
                "Width\"",
    "illustrtshadebg": "also draw the object behind everything in this grey level",
    "illustrtnoprocess": "pass the object through untouched (<= 0: drawn first, > 0: last)",
    "hidden": "its hidden lines (with illustrt -H / -h): \"remove\", \"thin\", \"dashed\" "
              "or \"gray\"",
    "hiddenwidth": "width of its hidden lines when drawn thin",
    "silhouette": "1 adds its silhouette curves (like illustrt -S), 0 none",
    "silwidth": "width of its silhouette lines",
    "crease": "draw a polygonal object by the edges that carry its shape: those turning by at "
              "least this many degrees, its boundaries and its smooth outline (like illustrt -C); "
              "a negative value draws every edge (IRIT's look) whatever -C says",
}

# predefined variables (LANGUAGE.md §5)
VARIABLE_HELP = {
    "resolution": "the fineness of primitives and of tessellation (facets around a circle)",
    "view_mat": "the view matrix used by view and illustrate (IRIT's VIEW_MAT); the live view's "
                "Set view_mat button, and interact typed in the shell, make it the page's view",
    "prsp_mat": "the perspective matrix (IRIT's PRSP_MAT)",
    "axes": "the three unit axes with their letters X, Y, Z (coloured polylines), for views",
    "poly_approx_opt": "how surfaces are turned into polygons (0: uniform)",
    "poly_approx_uv": "polygons carry uv values when non-zero",
    "poly_approx_tol": "tolerance of adaptive polygonization",
    "machine": "the machine's name as IRIT scripts test it",
    "flat4ply": "IRIT's flat-four-polygons flag (accepted, not used)",
    "drawctlpt": "IRIT's draw-control-points flag (accepted, not used)",
}


def _stdlib_comment(st, name: str) -> str:
    """The comment lines just above ``name = function`` in a stdlib file, if any."""
    import re
    pat = re.compile(r"((?:^[ \t]*#[^\n]*\n)+)[ \t]*" + re.escape(name)
                     + r"[ \t]*=[ \t]*(?:function|procedure)\b", re.I | re.M)
    for d in st.include_dirs:
        try:
            names = sorted(f for f in os.listdir(d) if f.endswith(".irs"))
        except OSError:
            continue
        for f in names:
            try:
                with open(os.path.join(d, f), encoding="utf-8", errors="replace") as fh:
                    m = pat.search(fh.read())
            except OSError:
                continue
            if m:
                lines = [ln.strip().lstrip("#").strip() for ln in m.group(1).splitlines()]
                return f" in stdlib/{f}:\n  " + "\n  ".join(ln for ln in lines if ln)
    return ""


# IRIT states irilike keeps (iritstate returns them) without acting on them, and why.
# RandomInit, EchoSource, ViewFile, ViewOpen (the live view reads it), ViewIllustrt, ViewIrit2ps,
# InterCrv, PrimRatSrfs and PrimType 0 / 1 are modelled; DumpLevel and PolySort only concern
# IRIT's own display and dumps, so they are kept silently.
_NOT_MODELLED = {
    "primtype": "model objects are not supported: PrimType 2 primitives stay polygonal",
    "boolfreeform": "freeform Boolean operands are faceted at the resolution",
    "coplanar": "coplanar faces are always handled exactly",
    "bspprodmethod": "products of B-splines are exact, in the smallest spline space",
    "triangulate": "polygons keep their shape",
    "gmeps": "geometric tolerances are fixed",
    "cmpobjeps": "points, control points and matrices compare to 1e-10",
}


#: the states iritstate knows, as usually spelled (completion offers them)
IRITSTATES = ("RandomInit", "EchoSource", "ViewFile", "ReportFiles", "ViewOpen", "ViewIllustrt",
              "ViewIrit2ps", "DumpLevel", "InterCrv",
              "BoolFreeform", "PrimType", "PrimRatSrfs", "PolySort", "Coplanar", "BspProdMethod",
              "CmpObjEps", "FloatFrmt", "Triangulate", "GMEps")
_KNOWN_STATES = {n.lower() for n in IRITSTATES}


@builtin("iritstate", P("name", STR), P("value", ANY, None), group="misc",
         help="iritstate(\"name\", value): set an interpreter state and return its old value. "
              "Known states: RandomInit (seed of random), EchoSource, ViewFile (the preview file "
              "of view), ReportFiles (on: save, illustrate, savews ... say what they wrote, "
              "also in scripts; off: never; by default only the shell's own statements do), "
              "ViewOpen (on: the shell's live view opens a browser page when its "
              "server starts, at the first display call), ViewIllustrt and ViewIrit2ps (the "
              "flags the display list is drawn with, as viewstate \"Illustrt\" / \"Irit2ps\"), "
              "PrimType (1: box, cone, con2, cylin, sphere and torus make surfaces; 2, "
              "IRIT's model objects, is not supported), PrimRatSrfs (off: those surfaces are "
              "polynomial approximations, not exact rational ones), "
              "DumpLevel, InterCrv, BoolFreeform, PolySort, "
              "Coplanar, BspProdMethod. Unknown names give a warning, not an error.")
def _iritstate(st, name: str, value: Any) -> Any:
    key = name.lower()
    if key in ("viewillustrt", "viewirit2ps"):
        from .illustrate import view_state
        return view_state(st, key[4:], value)
    if key not in _KNOWN_STATES:
        st.warn(f"iritstate: unknown state '{name}' (accepted, ignored)", once=True)
    elif key in _NOT_MODELLED and value is not None and not (key == "primtype" and value in (0.0, 1.0)):
        st.warn(f"iritstate: '{name}' is accepted but not modelled: {_NOT_MODELLED[key]}", once=True)
    old = st.states.get(key, UNDEF)
    if value is not None:
        st.states[key] = value
        if key == "randominit" and type(value) is float:
            st.rng.seed(int(value))
        if key == "echosource":
            interp = st.hooks.get("interp")
            if interp is not None and type(value) is float:
                interp.echo_source = bool(value)
    return old


@builtin("varlist", group="misc",
         help="varlist(): list the variables of the session with their types.")
def _varlist(st) -> None:
    lines = [f"{c.name:<20} {format_value(c.value).splitlines()[0]}\n"
             for _key, c in sorted(st.cells.items()) if c.value is not None and not c.const]
    st.write_long("".join(lines))


@builtin("thisobj", P("name", STR), group="misc",
         help="thisobj(\"name\"): the type of the variable called name, as one of the constants "
              "NUMERIC_TYPE, POINT_TYPE, VECTOR_TYPE, PLANE_TYPE, CTLPT_TYPE, MATRIX_TYPE, "
              "POLY_TYPE, CURVE_TYPE, SURFACE_TYPE, TRIMSRF_TYPE, TRIVAR_TYPE, STRING_TYPE, "
              "LIST_TYPE or UNDEF_TYPE.")
def _thisobj(st, name: str) -> float:
    v = st.get(name)
    t = "undef" if v is None or v is UNDEF else type_name(v)
    key = {"number": "NUMERIC_TYPE", "poly": "POLY_TYPE", "trimmed surface": "TRIMSRF_TYPE",
           "trivariate": "TRIVAR_TYPE"}.get(t, t.upper() + "_TYPE")
    return TYPE_CONSTANTS.get(key, TYPE_CONSTANTS["UNDEF_TYPE"])


@builtin("pause", P("ignored", ANY, None), group="misc",
         help="pause(): wait for Enter when running in a terminal; does nothing in scripts "
              "run without one.")
def _pause(st, _: Any) -> None:
    if st.interactive and sys.stdin.isatty():
        st.flush()  # the user looks at the preview while we wait: draw it first
        with progress.hold():  # no progress line over the question
            try:
                input("press Enter to continue ")
            except EOFError:
                pass


def _sleep(st, ms: float) -> None:
    if ms > 0:
        _time.sleep(min(ms, 10_000.0) / 1000.0)


builtin("msleep", P("milliseconds", NUM), group="misc",
        help="msleep(ms): sleep for ms milliseconds (at most 10 s).")(_sleep)
builtin("milisleep", P("milliseconds", NUM), group="misc",
        help="milisleep(ms): the same as msleep, IRIT's spelling.")(_sleep)


@builtin("chdir", P("directory", STR), group="misc",
         help="chdir(\"dir\"): change the working directory.")
def _chdir(st, d: str) -> None:
    try:
        os.chdir(d)
    except OSError as e:
        raise IritError(f"chdir: cannot change to '{d}': {e.strerror}", arg=0) from None


@builtin("logfile", P("what", (str, float)), group="misc",
         help="logfile(\"name\") starts copying printf output to that file; logfile(off) stops, "
              "logfile(on) starts with irilike.log.")
def _logfile(st, what: Any) -> None:
    old = st.states.pop("_logfile", None)
    if old is not None:
        old.close()
    if type(what) is float and not what:
        return
    name = what if type(what) is str else "irilike.log"
    try:
        st.states["_logfile"] = open(name, "a", encoding="utf-8")
    except OSError as e:
        raise IritError(f"logfile: cannot open '{name}': {e.strerror}", arg=0) from None


@builtin("beep", group="misc", help="beep(): does nothing (IRIT rang the terminal bell).")
def _beep(st) -> None:
    return None
