"""Session built-ins: exit, include, help, iritstate, varlist, thisobj, ..."""
from __future__ import annotations

import os
import sys
import textwrap
import time as _time
from typing import Any

from ..lang.builtins import ANY, NUM, REGISTRY, STR, P, builtin, type_name
from ..lang.errors import ExitRequest, IritError
from ..model.values import UNDEF
from .constants import TYPE_CONSTANTS
from .printing import format_value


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
    """Write help(name)'s text to the session's output (an IritError for an unknown name)."""
    out = st.out
    if not name.strip():
        groups: dict[str, list[str]] = {}
        for bi in REGISTRY.values():
            groups.setdefault(bi.group, []).append(bi.name)
        for g in sorted(groups):
            names = sorted(groups[g], key=str.lower)
            out.write(f"{g}:\n")
            line = "  "
            for n in names:
                if len(line) + len(n) > 78:
                    out.write(line.rstrip() + "\n")
                    line = "  "
                line += n + " "
            out.write(line.rstrip() + "\n")
        # the functions defined in the language (stdlib/init.irs, included files, yours)
        funcs = sorted((c.name for c in st.cells.values()
                        if c.value is not None and type_name(c.value) == "function"), key=str.lower)
        if funcs:
            out.write("defined in the language:\n")
            out.write(textwrap.fill(" ".join(funcs), 78, initial_indent="  ",
                                    subsequent_indent="  ") + "\n")
        out.write('help("name") shows one of them; help("for") and help("HeatWave") explain '
                  'keywords and attributes.\n')
        return
    b = REGISTRY.get(name.lower())
    if b is not None:
        b.load()
    if b is None:
        key = name.strip().lower()
        if key in KEYWORD_HELP:
            out.write(KEYWORD_HELP[key] + "\n")
            return
        if key in ATTRIBUTE_HELP:
            out.write(f"attribute {name}: {ATTRIBUTE_HELP[key]} (set with "
                      f"attrib(obj, \"{name}\", value))\n")
            return
        fn = st.get(name)
        if fn is not None and type_name(fn) == "function":
            doc = _stdlib_comment(st, name)
            out.write(f"{name}: {fn.summary()}, defined in the language"
                      + (f"{doc}\n" if doc else "\n"))
            return
        if fn is not None or key in VARIABLE_HELP:
            what = VARIABLE_HELP.get(key)
            now = f"now a {type_name(fn)}" if fn is not None else "not set"
            if type(fn) is float:
                now += f" ({fn:g})"
            elif type(fn) is str:
                now += f" ({fn!r})"
            out.write(f"{name}: {what + '; ' if what else 'a variable, '}{now}\n")
            return
        raise IritError(f"help: '{name}' is not a built-in, keyword, function or variable "
                        "(help(\"\") lists the built-ins)", arg=0)
    out.write(textwrap.fill(b.help, 78, subsequent_indent="  ") + "\n")


# the language's keywords (LANGUAGE.md), for help("for") and friends
KEYWORD_HELP = {
    "for": "for (i = start, step, end, statements): run the statements with i = start, "
           "start + step, ... while i has not passed end (the body may hold several "
           "statements separated by ';').",
    "while": "while (condition, statements): run the statements as long as the condition "
             "is non-zero.",
    "if": "if (condition, then-statements [, else-statements]): a zero condition is false, "
          "anything else true.",
    "function": "name = function(a, b): local x, y: statements; return = value;: a function "
                "returning the value last given to 'return'; 'local' names its own "
                "variables (the others are globals).",
    "procedure": "name = procedure(a, b): statements;: like function, without a value.",
    "return": "return = value: inside a function, the value it gives back.",
    "local": "local x, y: inside a function or procedure, variables of its own.",
    "include": "include(\"file.irs\"): run another script here (searched next to the "
               "including script, in the include directories and in stdlib/).",
    "free": "free(name): forget a variable.",
    "exit": "exit() or exit(status): leave irilike (the REPL or the script).",
    "comment": "COMMENT X ... X: IRIT's block comment: everything up to the next X (any "
               "character); '#' starts a comment to the end of the line.",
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
    "view_mat": "the view matrix used by view and illustrate (IRIT's VIEW_MAT)",
    "prsp_mat": "the perspective matrix (IRIT's PRSP_MAT)",
    "axes": "a polyline object of the three axes, for views",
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
# RandomInit, EchoSource, ViewFile and InterCrv are modelled; DumpLevel and PolySort
# only concern IRIT's own display and dumps, so they are kept silently.
_NOT_MODELLED = {
    "primtype": "primitives stay polygonal",
    "primratsrfs": "primitives stay polygonal",
    "boolfreeform": "freeform Boolean operands are faceted at the resolution",
    "coplanar": "coplanar faces are always handled exactly",
    "bspprodmethod": "products of B-splines are not supported",
    "triangulate": "polygons keep their shape",
    "gmeps": "geometric tolerances are fixed",
    "cmpobjeps": "objects compare exactly",
}


@builtin("iritstate", P("name", STR), P("value", ANY, None), group="misc",
         help="iritstate(\"name\", value): set an interpreter state and return its old value. "
              "Known states: RandomInit (seed of random), EchoSource, ViewFile (the preview file "
              "of view), DumpLevel, InterCrv, BoolFreeform, PrimType, PrimRatSrfs, PolySort, "
              "Coplanar, BspProdMethod. Unknown names give a warning, not an error.")
def _iritstate(st, name: str, value: Any) -> Any:
    key = name.lower()
    known = {"randominit", "echosource", "viewfile", "dumplevel", "intercrv", "boolfreeform",
             "primtype", "primratsrfs", "polysort", "coplanar", "bspprodmethod", "cmpobjeps",
             "floatfrmt", "triangulate", "gmeps"}
    if key not in known:
        st.warn(f"iritstate: unknown state '{name}' (accepted, ignored)", once=True)
    elif key in _NOT_MODELLED and value is not None:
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
    for _key, c in sorted(st.cells.items()):
        if c.value is None or c.const:
            continue
        st.out.write(f"{c.name:<20} {format_value(c.value).splitlines()[0]}\n")


@builtin("thisobj", P("name", STR), group="misc",
         help="thisobj(\"name\"): the type of the variable called name, as one of the constants "
              "NUMERIC_TYPE, POINT_TYPE, VECTOR_TYPE, PLANE_TYPE, CTLPT_TYPE, MATRIX_TYPE, "
              "POLY_TYPE, CURVE_TYPE, SURFACE_TYPE, STRING_TYPE, LIST_TYPE or UNDEF_TYPE.")
def _thisobj(st, name: str) -> float:
    v = st.get(name)
    t = "undef" if v is None or v is UNDEF else type_name(v)
    key = {"number": "NUMERIC_TYPE", "poly": "POLY_TYPE"}.get(t, t.upper() + "_TYPE")
    return TYPE_CONSTANTS.get(key, TYPE_CONSTANTS["UNDEF_TYPE"])


@builtin("pause", P("ignored", ANY, None), group="misc",
         help="pause(): wait for Enter when running in a terminal; does nothing in scripts "
              "run without one.")
def _pause(st, _: Any) -> None:
    if st.interactive and sys.stdin.isatty():
        st.flush()  # the user looks at the preview while we wait: draw it first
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
