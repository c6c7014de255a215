"""The illustration stages glued together, with per-stage timing and counts.

illustrt:  scene (Algorithm 1) -> view -> halo (Algorithm 3) -> [hidden lines, stage 4]
           -> split (Algorithm 2) -> + decorations -> Z sort -> draw list
irit2ps:   draw list -> styles -> PostScript / PDF / SVG / PNG / pen-plotter SVG

``illustrt_stage`` and ``irit2ps_stage`` are the two filters; ``render`` runs
both in one process on model objects (the `illustrate` built-in and the
`irilike illustrate` command).
"""
from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..lang import progress
from ..lang.errors import IritError
from ..model.values import IritList
from .options import IllustrtOptions, Irit2psOptions, occluder_resolution
from .polylines import FLAG_POINT, PolylineSet, concat
from .scene import build_scene
from .split_sort import sort_by_depth, split_long
from .style import style_drawing
from .styletable import StyleTable
from .view import scene_matrix

if TYPE_CHECKING:
    from .visibility import HiddenStats

OUTPUT_DECIMALS = 7


@dataclass
class Report:
    """Stage times (seconds) and counts, printed by -m; each stage done also moves the run's
    progress task on (irilike.lang.progress: a line on a terminal once a run passes 2 s)."""

    times: list[tuple[str, float]] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)
    task: Any = progress.QUIET  # the progress task of the run
    notes: list[str] = field(default_factory=list)   # lines for the user (plotter travel)

    STAGES = ("scene", "halo", "hidden", "split", "sort", "style", "write")

    def stage(self, name: str, t0: float) -> float:
        t = time.perf_counter()
        self.times.append((name, t - t0))
        self.task.advance()
        self.task.rename(f"illustrate ({name} done)")
        return t

    def text(self) -> str:
        lines = [f"  {name:10s} {sec * 1000:9.1f} ms" for name, sec in self.times]
        total = sum(s for _, s in self.times)
        lines.append(f"  {'total':10s} {total * 1000:9.1f} ms")
        lines.append("  " + ", ".join(f"{k} {v}" for k, v in self.counts.items()))
        lines.extend("  " + n for n in self.notes)
        return "\n".join(lines)


@dataclass
class Drawing:
    """The illustrt result: records in drawing order (view space) and their styles."""

    ps: PolylineSet
    styles: StyleTable


def hidden_lines(ps: PolylineSet, value: Any, matrix: np.ndarray, styles: StyleTable,
                 resolution: int = 20, stats: HiddenStats | None = None) -> PolylineSet:
    """Stage 4: visibility of the (haloed) lines against the scene's opaque faces, each
    object's hidden pieces removed or flagged as its resolved style says."""
    from .visibility import hidden_stage
    return hidden_stage(ps, value, matrix, styles, resolution, stats)


def _faces_of_trivariates(value: Any) -> Any:
    """The scene with each trivariate replaced by a list of its boundary surfaces
    (carrying its name and attributes): drawn, and hiding, as those surfaces."""
    from ..model.geom import Trivar
    if isinstance(value, Trivar):
        from ..geom.trivar import boundary_surfaces
        out = IritList(boundary_surfaces(value))
        out.attrs, out.name = dict(value.attrs), value.name
        return out
    if isinstance(value, IritList) and any(isinstance(v, (Trivar, IritList)) for v in value.items):
        items = [_faces_of_trivariates(v) for v in value.items]
        if any(a is not b for a, b in zip(items, value.items)):
            out = IritList(items)
            out.attrs, out.name = value.attrs, value.name
            return out
    return value


def within_budget(ps: PolylineSet, budget: int) -> PolylineSet:
    """``ps`` with at most about ``budget`` segments: every k-th record, whole, so that a
    huge scene still reads as its shape (a display device's quick picture)."""
    n = ps.n_segments()
    if n <= budget:
        return ps
    k = -(-n // max(int(budget), 1))
    return ps.take(np.arange(0, ps.n_records, k))


def illustrt_stage(value: Any, opts: IllustrtOptions, default_view: np.ndarray | None = None,
                   report: Report | None = None, hidden: str | None = None,
                   rng: np.random.Generator | None = None, budget: int | None = None) -> Drawing:
    """Algorithms 1, 3 and 2 (and stage 4 when asked) on a scene: the processed, ordered
    draw list.  ``hidden`` overrides the -H / -h mode of the options; ``budget`` keeps
    about that many of the scene's segments (``within_budget``; counts "scene segments"
    and "budget segments" in the report)."""
    # (imported here: irit2ps, which draws what illustrt made, needs neither stage)
    from .halo import HaloStats, halo
    from .visibility import HiddenStats, mode_array, resolve_styles
    rep = report if report is not None else Report()
    t = time.perf_counter()
    value = _faces_of_trivariates(value)
    m = scene_matrix(value, default_view, unit=opts.unit_matrix)
    if hidden is not None:
        opts = replace(opts, hidden=hidden)
    sc = build_scene(value, opts, m, rng)
    main = sc.main
    # before haloing and splitting, which size grids and piece counts by the extent
    for part in (sc.pre, main, sc.waves, sc.post):
        check_drawable(part)
    rep.counts["objects"] = sc.counts.get("objects", 0)
    rep.counts["polylines"] = int(np.sum(main.is_line()))
    if budget is not None:
        rep.counts["scene segments"] = main.n_segments()
        main = within_budget(main, budget)
        rep.counts["budget segments"] = main.n_segments()
    t = rep.stage("scene", t)
    stats = HaloStats()
    if opts.trim > 0:
        obj_delta = sc.styles.array("halo", np.nan)
        main = halo(main, opts.trim, opts.angular, opts.same_z, opts.max_angle_factor,
                    obj_delta, stats)
    else:
        stats.segments = main.n_segments()
    rep.counts["segments"] = stats.segments
    rep.counts["crossings"] = stats.crossings
    rep.counts["valid"] = stats.valid
    rep.counts["trimmed"] = stats.trimmed_polylines
    rep.counts["vanished"] = stats.vanished
    t = rep.stage("halo", t)
    # per-object modes: the object's own attribute, else the -H / -h flag (or ``hidden``)
    mode = opts.hidden
    styles = resolve_styles(sc.styles, mode, opts.hidden_width)
    if np.any(mode_array(styles) > 0):
        hs = HiddenStats()
        main = hidden_lines(main, value, m, styles, occluder_resolution(opts), hs)
        rep.counts["occluders"] = hs.triangles
        rep.counts["hidden"] = hs.hidden
        rep.counts["removed"] = hs.removed
        t = rep.stage("hidden", t)
    if opts.split:
        main = split_long(main, opts.max_len)
        t = rep.stage("split", t)
    main = concat([main, sc.waves])
    if opts.sort:
        main = sort_by_depth(main)
        t = rep.stage("sort", t)
    ps = concat([sc.pre, main, sc.post])
    # fix the result's precision (1e-7 of the unit square, far below what a printer
    # resolves): the data file then holds short exact numbers, so the pipe through a
    # file draws exactly what the one-process path draws, and writes fast
    ps = ps.with_points(np.round(ps.points, OUTPUT_DECIMALS))
    rep.counts["pieces"] = ps.n_segments()
    rep.counts["points"] = int(np.sum((ps.flags & FLAG_POINT) != 0))
    return Drawing(ps, styles)


def irit2ps_scene(value: Any, opts: Irit2psOptions, default_view: np.ndarray | None = None,
                  report: Report | None = None) -> Drawing:
    """irit2ps on its own: any data to a draw list (no haloing, splitting or sorting)."""
    rep = report if report is not None else Report()
    t = time.perf_counter()
    io = IllustrtOptions(isolines=opts.isolines, poly_opti=opts.poly_opti, samples=opts.samples,
                         draw_mesh=opts.draw_mesh, open_polys=True,
                         show_internal=opts.show_internal, unit_matrix=opts.unit_matrix,
                         illustrt_attrs=False)
    m = scene_matrix(value, default_view, unit=opts.unit_matrix)
    sc = build_scene(value, io, m)
    ps = concat([sc.pre, sc.main, sc.waves, sc.post])
    rep.counts["polylines"] = int(np.sum(ps.is_line()))
    rep.counts["segments"] = ps.n_segments()
    rep.stage("read", t)
    return Drawing(ps, sc.styles)


# Largest |x|, |y| drawn, in view units (the [-1, 1] square is the page): far past any
# paper, and small enough that page coordinates stay exact in PostScript and SVG.
MAX_DRAW_XY = 1e4
# Largest |z|: depth cues take differences of z, which must stay finite.
MAX_DRAW_Z = 1e100


def check_drawable(ps: PolylineSet) -> None:
    """Raise an IritError when a point of the draw list cannot be written (NaN, inf, or a
    coordinate far outside the page), so no writer ever formats such a number."""
    if ps.n_points == 0:
        return
    p = ps.points
    with np.errstate(invalid="ignore"):
        bad_xy = ~(np.abs(p[:, :2]) <= MAX_DRAW_XY)      # NaN compares False: caught too
        bad_z = ~(np.abs(p[:, 2]) <= MAX_DRAW_Z)
    if np.any(bad_xy) or np.any(bad_z):
        from ..lang.errors import IritError
        worst = p[np.flatnonzero(np.any(bad_xy, axis=1) | bad_z)[0]]
        raise IritError("coordinates too large to draw: a point at (%.6g, %.6g, %.6g) in view "
                        "space (the page spans -1..1; at most %g allowed)"
                        % (worst[0], worst[1], worst[2], MAX_DRAW_XY))


_NOT_WRITTEN = (".jpg", ".jpeg", ".gif", ".tif", ".tiff", ".bmp", ".webp")
_BY_NAME = {".svg": "svg", ".pdf": "pdf", ".png": "png", ".ps": "eps", ".eps": "eps", ".epsf": "eps"}


def check_output_name(out: str | None) -> None:
    """Refuse a file name promising a format we do not write (rather than EPS inside it)."""
    if out is not None and out.lower().endswith(_NOT_WRITTEN):
        ext = os.path.splitext(out)[1]
        raise IritError(f"cannot write {ext} files: the output is PostScript (.ps, .eps), PDF (.pdf), "
                        f"SVG (.svg) or PNG (.png, through Ghostscript)")


def output_format(out: str | None, opts: Irit2psOptions) -> str:
    """What to write: "eps", "pdf", "svg", "png", or "plot" (pen-plotter SVG, -L), from
    irit2ps -O and -L and the file name (EPS when neither says)."""
    check_output_name(out)
    ext = os.path.splitext(out)[1].lower() if out not in (None, "-") else ""
    by_name = _BY_NAME.get(ext)
    if opts.fmt is not None and by_name is not None and opts.fmt != by_name:
        raise IritError(f"-O {opts.fmt} asks for {opts.fmt.upper()}, but the file name "
                        f"'{os.path.basename(out or '')}' says {by_name.upper()}")
    fmt = opts.fmt or by_name or "eps"
    if opts.plotter is not None:
        if fmt != "svg" and (opts.fmt is not None or by_name is not None):
            raise IritError(f"plotter output (-L) is SVG; cannot write it as {fmt.upper()} "
                            f"(name the file .svg)")
        return "plot"
    return fmt


def write_styled(st: Any, fmt: str, out: str | None, title: str, report: Report | None = None) -> int:
    """Write a styled drawing as ``fmt`` (see output_format) to ``out`` (stdout for None)."""
    if fmt == "svg":
        from .svg import write_svg
        return write_svg(st, out, title)
    if fmt == "pdf":
        from .pdf import write_pdf
        return write_pdf(st, out, title)
    if fmt == "png":
        from .raster import write_png
        return write_png(st, out, title)
    if fmt == "plot":
        from .plotter import write_plotter_svg
        return write_plotter_svg(st, out, title, report)
    from .postscript import write_postscript
    return write_postscript(st, out, title)


def irit2ps_stage(d: Drawing, opts: Irit2psOptions, out: str | None, title: str,
                  report: Report | None = None) -> int:
    """Style and write a draw list; the file type follows -O, -L and the name (see output_format)."""
    rep = report if report is not None else Report()
    t = time.perf_counter()
    fmt = output_format(out, opts)
    if fmt == "png":
        from .raster import find_ghostscript
        find_ghostscript()      # before the work: say what to install
    check_drawable(d.ps)
    st = style_drawing(d.ps, d.styles, opts)
    t = rep.stage("style", t)
    size = write_styled(st, fmt, out, title, rep)
    rep.stage("write", t)
    rep.counts["bytes"] = size
    return size


#: formats ``render_bytes`` writes, by name
FORMATS = ("svg", "eps", "pdf")


def render_bytes(value: Any, fmt: str, iopts: IllustrtOptions, popts: Irit2psOptions,
                 default_view: np.ndarray | None = None, title: str = "irilike",
                 rng: np.random.Generator | None = None, budget: int | None = None,
                 report: Report | None = None) -> bytes:
    """Both filters in one process into memory: the file ``render`` would write, as bytes
    ("svg" with irit2ps -L is the plotter SVG); ``budget`` as in ``illustrt_stage``."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown drawing format {fmt!r} (known: {', '.join(FORMATS)})")
    d = illustrt_stage(value, iopts, default_view, report if report is not None else Report(), rng=rng,
                       budget=budget)
    check_drawable(d.ps)
    st = style_drawing(d.ps, d.styles, popts)
    if fmt == "svg" and popts.plotter is not None:
        from .plotter import plot_drawing, plotter_svg_text
        return plotter_svg_text(plot_drawing(st), title).encode("utf-8")
    if fmt == "svg":
        from .svg import svg_text
        return svg_text(st, title).encode("utf-8")
    if fmt == "pdf":
        from .pdf import pdf_bytes
        return pdf_bytes(st, title)
    from .postscript import postscript_text
    return postscript_text(st, title).encode("ascii")


def expected_stages(iopts: IllustrtOptions) -> int:
    """How many stages a run of both filters with these options goes through (hidden
    lines may also come from an object's own attribute: then one more)."""
    return 4 + bool(iopts.hidden) + bool(iopts.split) + bool(iopts.sort)


def render(value: Any, out: str | None, iopts: IllustrtOptions, popts: Irit2psOptions,
           default_view: np.ndarray | None = None, title: str = "irilike",
           verbose: bool = False, err: Any = None, rng: np.random.Generator | None = None
           ) -> Report:
    """Both filters in one process: the same drawing as the pipe, without the text round trip."""
    rep = Report()
    stream = err if err is not None else sys.stderr
    with progress.task("illustrate", total=expected_stages(iopts)) as rep.task:
        d = illustrt_stage(value, iopts, default_view, rep, rng=rng)
        irit2ps_stage(d, popts, out, title, rep)
    if verbose or iopts.verbose or popts.verbose:
        print(rep.text(), file=stream)
    elif rep.notes:
        print("\n".join(rep.notes), file=stream)
    return rep
