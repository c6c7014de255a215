"""Command-line flags of the two filters, with IRIT's letters, meanings and defaults.

``parse_illustrt(argv)`` and ``parse_irit2ps(argv)`` return an options object
and the list of file arguments; a bad flag raises :class:`UsageError` (one
line).  Boolean flags follow IRIT's convention: ``-x`` turns the option on and
``-x-`` turns it off.  illustrt also takes three flags of our own (IRIT has
them in a separate tool, poly3d-h): ``-H`` remove hidden lines, ``-h width``
keep them drawn thin with that width (``-h dashed`` or ``-h gray``: dashed or grey
instead), ``-S`` add silhouette curves, ``-C angle`` draw polygonal objects by their
creases (edges turning by that many degrees or more), boundaries and smooth
outlines only; irit2ps three too: ``-O fmt`` the output format, ``-L page``
pen-plotter SVG on a page, ``-r dpi`` the resolution of PNG output.
"""
from __future__ import annotations

import shlex
from dataclasses import dataclass
from typing import Any

DEFAULT_WIDTH = 0.004      # irit2ps line width in view units when no -W is given
DEFAULT_SIZE = 7.0         # irit2ps printed size (inches) of the [-1, 1] square
DEFAULT_POINT_SIZE = 0.02  # point radius in view units when -p gives none
DEFAULT_DPI = 150.0        # irit2ps -r: PNG resolution
MAX_DPI = 2400.0
#: output formats of irit2ps -O
FORMATS = ("eps", "pdf", "svg", "png")
#: paper sizes of irit2ps -L, in millimetres (portrait; "WxH" gives any other)
PAGES = {"a5": (148.0, 210.0), "a4": (210.0, 297.0), "a3": (297.0, 420.0), "a2": (420.0, 594.0),
         "a1": (594.0, 841.0), "letter": (215.9, 279.4), "legal": (215.9, 355.6),
         "tabloid": (279.4, 431.8)}


class UsageError(Exception):
    """A bad command line: the message is one line, the exit status 2."""


@dataclass
class IllustrtOptions:
    """illustrt's settings (IRIT's defaults, as its -z prints them)."""

    isolines: tuple[int, int, int] = (10, 10, 10)   # -I u[:v[:w]]
    poly_opti: int = 0                              # -f opt n|tol: 0 uniform, else adaptive
    samples: float = 32.0                           # -f samples per curve (or tolerance)
    sort: bool = False                              # -s
    draw_mesh: bool = False                         # -M
    draw_surface: bool = True                       # -P (-P- drops the curves themselves)
    vertex_points: bool = False                     # -p
    open_polys: bool = False                        # -O: keep both copies of shared edges
    split: bool = False                             # -l given
    max_len: float = 0.1                            # -l tau
    angular: bool = True                            # -a (-a- for constant trimming)
    trim: float = 0.03                              # -t delta
    out: str | None = None                          # -o
    same_z: float = 0.03                            # -Z InterSameZ
    verbose: bool = False                           # -m
    print_defaults: bool = False                    # -z
    max_angle_factor: float = 4.0                   # clamp of delta / sin(theta), in delta
    show_internal: bool = False                     # draw internal (Boolean/tessellation) edges
    unit_matrix: bool = False                       # data already in view space
    seed: int | None = None                         # random decorations
    illustrt_attrs: bool = True                     # act on IllustrtShadeBG, waves, NoProcess
    # our own flags (not IRIT's): hidden-line removal and silhouettes
    hidden: str | None = None                       # -H "remove"; -h w "thin"; -h dashed|gray
    hidden_width: float | None = None               # -h width of hidden pieces
    silhouettes: bool = False                       # -S
    crease: float | None = None                     # -C degrees: draw creases, boundaries, outlines only
    occluder_resolution: int | None = None          # occluding surfaces' facets (None: auto)


def occluder_resolution(opts: IllustrtOptions) -> int:
    """Tessellation resolution of occluding surfaces: as asked, else following the curve
    sampling (finer curves need finer occluders to gain accuracy), 20 at the least."""
    if opts.occluder_resolution is not None:
        return max(4, int(opts.occluder_resolution))
    if opts.poly_opti == 0:
        return int(min(max(20, opts.samples // 2), 96))
    return 20


@dataclass
class Irit2psOptions:
    """irit2ps's settings."""

    size: float = DEFAULT_SIZE                      # -s
    isolines: tuple[int, int, int] = (10, 10, 10)   # -I
    poly_opti: int = 0                              # -f opt n|tol
    samples: float = 32.0
    draw_mesh: bool = False                         # -M
    width: float = -1.0                             # -W (negative: a factor of the default)
    widen: tuple[float, float] | None = None        # -w len width
    background: tuple[int, int, int] | None = None  # -b r g b (0..255)
    clip: tuple[float, float, float, float] | None = None  # -B x1 y1 x2 y2
    color: bool = False                             # -c
    show_internal: bool = False                     # -i
    out: str | None = None                          # -o
    depth_width: bool = False                       # -d
    depth_gray: bool = False                        # -D
    depth_range: tuple[float, float] | None = None  # zmin zmax of -d / -D
    point_type: str = "f"                           # -p h|f|c size
    point_size: float = DEFAULT_POINT_SIZE
    unit_matrix: bool = False                       # -u
    print_defaults: bool = False                    # -z
    verbose: bool = False
    # ours, not IRIT's: output format, pen-plotter SVG, PNG resolution
    fmt: str | None = None                          # -O eps|pdf|svg|png (else by file name)
    plotter: str | None = None                      # -L page: plotter-ready SVG on that page
    dpi: float = DEFAULT_DPI                        # -r dpi of PNG output

    @property
    def depth_cue(self) -> bool:
        return self.depth_width or self.depth_gray

    def line_width(self) -> float:
        """The default line width: -W value, or a factor of 0.004 when -W is negative."""
        return self.width if self.width > 0 else -self.width * DEFAULT_WIDTH


# flag tables: letter -> (field, kind, arity); kinds below ----------------------------
_ILLUSTRT = {
    "I": ("isolines", "iso", 1), "f": ("poly_opti", "opti", 2), "s": ("sort", "bool", 0),
    "M": ("draw_mesh", "bool", 0), "P": ("draw_surface", "bool", 0),
    "p": ("vertex_points", "bool", 0), "O": ("open_polys", "bool", 0),
    "l": ("max_len", "split", 1), "a": ("angular", "bool", 0), "t": ("trim", "nonneg", 1),
    "o": ("out", "str", 1), "Z": ("same_z", "nonneg", 1), "m": ("verbose", "bool", 0),
    "z": ("print_defaults", "bool", 0),
    # ours, not IRIT's
    "H": ("hidden", "hremove", 0), "h": ("hidden_width", "hthin", 1),
    "S": ("silhouettes", "bool", 0), "C": ("crease", "nonneg", 1),
}
_IRIT2PS = {
    "s": ("size", "pos", 1), "I": ("isolines", "iso", 1), "f": ("poly_opti", "opti", 2),
    "F": (None, "skip2", 2), "M": ("draw_mesh", "bool", 0), "W": ("width", "num", 1),
    "w": ("widen", "widen", 2), "b": ("background", "rgb", 3), "B": ("clip", "box", 4),
    "c": ("color", "bool", 0), "i": ("show_internal", "bool", 0), "o": ("out", "str", 1),
    "d": ("depth_width", "depth", 0), "D": ("depth_gray", "depth", 0),
    "p": ("point_type", "point", 2), "u": ("unit_matrix", "bool", 0),
    "z": ("print_defaults", "bool", 0), "m": ("verbose", "bool", 0),
    # ours, not IRIT's
    "O": ("fmt", "fmt", 1), "L": ("plotter", "page", 1), "r": ("dpi", "dpi", 1),
}


def page_size(spec: str) -> tuple[float, float] | None:
    """Millimetres (width, height) of an -L page: a paper name or 'WxH'; None for 'tight'
    (the page is the drawing's own box).  ValueError for anything else."""
    s = spec.strip().lower()
    if s == "tight":
        return None
    if s in PAGES:
        return PAGES[s]
    parts = s.split("x")
    if len(parts) == 2:
        try:
            w, h = float(parts[0]), float(parts[1])
        except ValueError:
            w = h = float("nan")
        if 1.0 <= w <= 10000.0 and 1.0 <= h <= 10000.0:
            return (w, h)
    raise ValueError(f"-L expects a page: {', '.join(PAGES)}, WxH in mm (e.g. 297x210) or tight; "
                     f"got {spec!r}")


def _num(prog: str, flag: str, s: str) -> float:
    try:
        v = float(s)
    except ValueError:
        raise UsageError(f"{prog}: -{flag} expects a number, got {s!r}") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise UsageError(f"{prog}: -{flag} expects a finite number, got {s!r}")
    return v


def _is_number(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False


def _parse_iso(prog: str, s: str) -> tuple[int, int, int]:
    parts = s.split(":")
    try:
        vals = [int(p) for p in parts]
    except ValueError:
        raise UsageError(f"{prog}: -I expects u[:v[:w]] isoline counts, got {s!r}") from None
    if not 1 <= len(vals) <= 3 or any(v < 0 for v in vals):
        raise UsageError(f"{prog}: -I expects u[:v[:w]] isoline counts, got {s!r}")
    if len(vals) == 1:
        vals = vals * 3
    elif len(vals) == 2:
        vals = [vals[0], vals[1], vals[0]]
    return (vals[0], vals[1], vals[2])


def _parse(prog: str, argv: list[str], table: dict, opts: Any) -> list[str]:
    files: list[str] = []
    i = 0
    n = len(argv)

    def need(k: int, flag: str) -> list[str]:
        nonlocal i
        if i + k > n:
            raise UsageError(f"{prog}: -{flag} expects {k} argument{'s' if k > 1 else ''}")
        vals = argv[i:i + k]
        i += k
        return vals

    while i < n:
        a = argv[i]
        i += 1
        if a == "-" or not a.startswith("-") or (len(a) > 1 and _is_number(a)):
            files.append(a)
            continue
        letter, rest = a[1:2], a[2:]
        if letter not in table or rest not in ("", "-"):
            raise UsageError(f"{prog}: unknown flag {a!r} (try -z for the list)")
        name, kind, arity = table[letter]
        off = rest == "-"
        if off and kind not in ("bool", "depth", "hremove"):
            raise UsageError(f"{prog}: flag -{letter} cannot be turned off with '-'")
        if kind == "bool":
            setattr(opts, name, not off)
        elif kind == "hremove":
            opts.hidden = None if off else "remove"
        elif kind == "hthin":
            arg = need(1, letter)[0]
            if arg.lower() in ("dashed", "gray", "grey"):
                # the other styles of the hidden attribute, for every object that has none
                opts.hidden, opts.hidden_width = ("dashed" if arg.lower() == "dashed" else "gray"), None
                continue
            v = _num(prog, letter, arg)
            if v <= 0:
                raise UsageError(f"{prog}: -h expects a positive width for hidden lines")
            opts.hidden, opts.hidden_width = "thin", v
        elif kind == "iso":
            opts.isolines = _parse_iso(prog, need(1, letter)[0])
        elif kind == "opti":
            so, sv = need(2, letter)
            opt = _num(prog, letter, so)
            val = _num(prog, letter, sv)
            if opt not in (0, 1, 2) or val <= 0:
                raise UsageError(f"{prog}: -f expects 'opt n|tol' with opt 0..2 and n|tol > 0")
            opts.poly_opti, opts.samples = int(opt), val
        elif kind == "skip2":
            so, sv = need(2, letter)
            _num(prog, letter, so)
            _num(prog, letter, sv)
        elif kind == "split":
            v = _num(prog, letter, need(1, letter)[0])
            if v <= 0:
                raise UsageError(f"{prog}: -l expects a positive length")
            opts.split, opts.max_len = True, v
        elif kind in ("nonneg", "pos", "num"):
            v = _num(prog, letter, need(1, letter)[0])
            if (kind == "nonneg" and v < 0) or (kind == "pos" and v <= 0):
                sign = "positive" if kind == "pos" else "non-negative"
                raise UsageError(f"{prog}: -{letter} expects a {sign} number")
            if kind == "num" and v == 0:
                raise UsageError(f"{prog}: -{letter} expects a non-zero width")
            setattr(opts, name, v)
        elif kind == "str":
            setattr(opts, name, need(1, letter)[0])
        elif kind == "fmt":
            fv = need(1, letter)[0].lower()
            fv = "eps" if fv == "ps" else fv
            if fv not in FORMATS:
                raise UsageError(f"{prog}: -O expects one of {', '.join(FORMATS)}, got {fv!r}")
            opts.fmt = fv
        elif kind == "page":
            pv = need(1, letter)[0]
            try:
                page_size(pv)
            except ValueError as e:
                raise UsageError(f"{prog}: {e}") from None
            opts.plotter = pv.strip().lower()
        elif kind == "dpi":
            v = _num(prog, letter, need(1, letter)[0])
            if not 1.0 <= v <= MAX_DPI:
                raise UsageError(f"{prog}: -r expects a resolution of 1 to {MAX_DPI:g} dpi")
            opts.dpi = v
        elif kind == "widen":
            ln, w = (_num(prog, letter, s) for s in need(2, letter))
            if ln <= 0 or w <= 0:
                raise UsageError(f"{prog}: -w expects a positive length and width factor")
            opts.widen = (ln, w)
        elif kind == "rgb":
            vals = [_num(prog, letter, s) for s in need(3, letter)]
            if any(v < 0 or v > 255 for v in vals):
                raise UsageError(f"{prog}: -b expects three integers 0..255")
            opts.background = tuple(int(v) for v in vals)
        elif kind == "box":
            vals = [_num(prog, letter, s) for s in need(4, letter)]
            if vals[0] >= vals[2] or vals[1] >= vals[3]:
                raise UsageError(f"{prog}: -B expects x1 y1 x2 y2 with x1 < x2 and y1 < y2")
            opts.clip = tuple(vals)
        elif kind == "depth":
            setattr(opts, name, not off)
            # optional zmin zmax: two numbers right after the flag
            if not off and i < n and _is_number(argv[i]):
                if i + 1 >= n or not _is_number(argv[i + 1]):
                    raise UsageError(f"{prog}: -{letter} expects no argument or 'zmin zmax'")
                zmin, zmax = _num(prog, letter, argv[i]), _num(prog, letter, argv[i + 1])
                i += 2
                opts.depth_range = (zmin, zmax) if zmin != zmax else None
        elif kind == "point":
            t, s = need(2, letter)
            if t.lower() not in ("h", "f", "c"):
                raise UsageError(f"{prog}: -p expects h|f|c and a size, got {t!r}")
            v = _num(prog, letter, s)
            opts.point_type, opts.point_size = t.lower(), abs(v)
    return files


def flag_spans(argv: list[str], prog: str) -> list[tuple[str, int, int]]:
    """(letter, first, end) of each flag of a valid ``prog`` ("illustrt" or "irit2ps")
    command line: ``argv[first:end]`` is the flag with its arguments (files are left out).
    An editor of flag strings (a display device's toggles) drops or replaces flags by it."""
    table = _ILLUSTRT if prog == "illustrt" else _IRIT2PS
    spans = []
    i, n = 0, len(argv)
    while i < n:
        a = argv[i]
        if a == "-" or not a.startswith("-") or (len(a) > 1 and _is_number(a)) or a[1:2] not in table:
            i += 1
            continue
        _name, kind, arity = table[a[1:2]]
        end = i + 1 + (0 if a.endswith("-") and len(a) == 3 else arity)
        if kind == "depth" and not a.endswith("-") and end < n and _is_number(argv[end]):
            end += 2   # -d zmin zmax
        spans.append((a[1:2], i, min(end, n)))
        i = end
    return spans


def parse_illustrt(argv: list[str]) -> tuple[IllustrtOptions, list[str]]:
    """illustrt flags and the file arguments."""
    opts = IllustrtOptions()
    files = _parse("illustrt", list(argv), _ILLUSTRT, opts)
    return opts, files


def parse_irit2ps(argv: list[str]) -> tuple[Irit2psOptions, list[str]]:
    """irit2ps flags and the file arguments."""
    opts = Irit2psOptions()
    files = _parse("irit2ps", list(argv), _IRIT2PS, opts)
    if opts.depth_width and opts.depth_gray:
        raise UsageError("irit2ps: only one of -d or -D at once")
    if opts.widen is not None and not opts.depth_cue:
        raise UsageError("irit2ps: -w needs -d or -D as well")
    if opts.plotter is not None and opts.fmt not in (None, "svg"):
        raise UsageError(f"irit2ps: -L writes plotter SVG, not {opts.fmt} (-O {opts.fmt})")
    return opts, files


def split_flags(text: str, prog: str) -> list[str]:
    """A flag string as given to illustrate() or --illustrt / --irit2ps."""
    try:
        return shlex.split(text)
    except ValueError as e:
        raise UsageError(f"{prog}: cannot split flags {text!r}: {e}") from None


def _onoff(v: Any) -> str:
    return "on" if v else "off"


def _iso(o: Any) -> str:
    u, v, w = o.isolines
    return f"{u}:{v}" if w == u else f"{u}:{v}:{w}"


# -z listing: (flag and arguments, meaning, current value of the options); "ours" marks
# the flags IRIT's illustrt does not have
_LIST_ILLUSTRT = [
    ("-I u[:v]", "isocurves per direction of each surface", _iso),
    ("-f opt n|tol", "curve sampling: opt 0 uniform with n samples, 1 or 2 adaptive with a tolerance",
     lambda o: f"{o.poly_opti} {o.samples:g}"),
    ("-s", "sort the pieces by depth, farthest first", lambda o: _onoff(o.sort)),
    ("-M", "draw control meshes and polygons", lambda o: _onoff(o.draw_mesh)),
    ("-P", "draw the curves and surfaces themselves (-P- drops them)", lambda o: _onoff(o.draw_surface)),
    ("-p", "a point at every vertex of polygonal objects", lambda o: _onoff(o.vertex_points)),
    ("-O", "open polygons: keep both copies of shared edges", lambda o: _onoff(o.open_polys)),
    ("-l tau", "split lines into pieces no longer than tau", lambda o: f"{o.max_len:g}" if o.split else "off"),
    ("-a", "trim by delta/sin(angle) at a crossing (-a- for a constant delta)", lambda o: _onoff(o.angular)),
    ("-t delta", "gap cut in the farther line at each crossing (0: no haloing)", lambda o: f"{o.trim:g}"),
    ("-Z samez", "depth difference below which a crossing is not haloed", lambda o: f"{o.same_z:g}"),
    ("-o file", "output file (default stdout)", lambda o: o.out or "stdout"),
    ("-m", "per-stage times and counts on stderr", lambda o: _onoff(o.verbose)),
    ("-z", "print this list", lambda o: ""),
    ("-H", "ours: remove hidden lines", lambda o: _onoff(o.hidden == "remove")),
    ("-h width|dashed|gray", "ours: draw hidden lines thin with this width, or dashed, or grey",
     lambda o: f"{o.hidden_width:g}" if o.hidden == "thin" and o.hidden_width
     else (o.hidden if o.hidden in ("dashed", "gray") else "off")),
    ("-S", "ours: add silhouette curves", lambda o: _onoff(o.silhouettes)),
    ("-C angle", "ours: polygons by creases of angle degrees, boundaries and outlines only",
     lambda o: "off" if o.crease is None else f"{o.crease:g}"),
]
_LIST_IRIT2PS = [
    ("-s size", "printed size of the [-1, 1] square, in inches", lambda o: f"{o.size:g}"),
    ("-I u[:v]", "isocurves per direction of surfaces drawn directly", _iso),
    ("-f opt n", "curve sampling (see illustrt)", lambda o: f"{o.poly_opti} {o.samples:g}"),
    ("-F opt n", "surface polygonization (accepted for IRIT's scripts, not used)", lambda o: ""),
    ("-M", "draw control meshes", lambda o: _onoff(o.draw_mesh)),
    ("-W width", "line width (negative: a factor of the default 0.004)", lambda o: f"{o.width:g}"),
    ("-w len width", "widen trimmed ends over len to width",
     lambda o: " ".join(f"{v:g}" for v in o.widen) if o.widen else "off"),
    ("-b r g b", "background colour (0..255)", lambda o: " ".join(map(str, o.background)) if o.background else "none"),
    ("-B x1 y1 x2 y2", "clip box, in view coordinates",
     lambda o: " ".join(f"{v:g}" for v in o.clip) if o.clip else "none"),
    ("-c", "colour output", lambda o: _onoff(o.color)),
    ("-i", "draw internal edges", lambda o: _onoff(o.show_internal)),
    ("-d [zmin zmax]", "depth cue of the line width", lambda o: _onoff(o.depth_width)),
    ("-D [zmin zmax]", "depth cue of the grey level", lambda o: _onoff(o.depth_gray)),
    ("-p h|f|c size", "points: hollow, full or cross, of this radius", lambda o: f"{o.point_type} {o.point_size:g}"),
    ("-u", "unit matrix: the data is already in view space", lambda o: _onoff(o.unit_matrix)),
    ("-o file", "output file (default stdout); .pdf, .svg, .png by name, else EPS",
     lambda o: o.out or "stdout"),
    ("-m", "per-stage times and counts on stderr", lambda o: _onoff(o.verbose)),
    ("-z", "print this list", lambda o: ""),
    ("-O format", "ours: output format eps, pdf, svg or png (default: by the file name, EPS to stdout)",
     lambda o: o.fmt or "by name"),
    ("-L page", "ours: pen-plotter SVG on a page (a4, a3, letter, WxH mm, tight): a layer per pen, "
     "paths joined and ordered", lambda o: o.plotter or "off"),
    ("-r dpi", "ours: resolution of PNG output (needs Ghostscript)", lambda o: f"{o.dpi:g}"),
]


def describe(opts: Any) -> str:
    """The flags, what each does and its current setting, one per line, for -z."""
    rows = _LIST_ILLUSTRT if isinstance(opts, IllustrtOptions) else _LIST_IRIT2PS
    out = []
    for flag, meaning, value in rows:
        v = value(opts)
        out.append(f"  {flag:16s} {meaning}" + (f"  [{v}]" if v else ""))
    if isinstance(opts, Irit2psOptions) and opts.depth_range:
        out.append(f"  depth range of -d/-D: {opts.depth_range[0]:g} .. {opts.depth_range[1]:g}")
    return "\n".join(out)
