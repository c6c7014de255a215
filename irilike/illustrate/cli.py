"""The three subcommands: illustrt, irit2ps and illustrate (both in one process).

Each returns an exit status: 0 done, 1 a data or file error (one line on
stderr), 2 a bad command line (a one-line usage error).  Output files are
written whole or not at all; output to stdout is written only at the end.
"""
from __future__ import annotations

import os
import sys
from typing import Any, Callable

from ..lang import progress
from ..lang.errors import IritError
from ..model.values import IritList
from .options import UsageError, describe, parse_illustrt, parse_irit2ps, split_flags

USAGE_ILLUSTRT = ("usage: irilike illustrt [-I u[:v]] [-f opt n|tol] [-s] [-M] [-P] [-p] [-O] "
                  "[-l tau] [-a] [-t delta] [-o out] [-Z samez] [-m] [-z] "
                  "[-H] [-h width|dashed|gray] [-S] [-C angle] file.itd ... "
                  "(-H remove hidden lines, -h draw them thin, dashed or grey, -S silhouettes, -C draw "
                  "polygons by their creases: irilike's own, not IRIT's)")
USAGE_IRIT2PS = ("usage: irilike irit2ps [-s size] [-I u[:v]] [-f opt n] [-M] [-W width] "
                 "[-w len width] [-b r g b] [-B x1 y1 x2 y2] [-c] [-i] [-o out] [-d [zmin zmax]] "
                 "[-D [zmin zmax]] [-p h|f|c size] [-u] [-z] [-O eps|pdf|svg|png] [-L page] [-r dpi] "
                 "file.itd|- (-o names .pdf .svg .png write those; -O picks the format for stdout; "
                 "-L page writes pen-plotter SVG; -r is the PNG resolution: irilike's own, not IRIT's)")
USAGE_ILLUSTRATE = ('usage: irilike illustrate file.itd ... -o out.ps|out.eps|out.pdf|out.svg|out.png '
                    '[--illustrt "flags"] [--irit2ps "flags"] [-m]')


def _usage(msg: str, usage: str) -> int:
    print(f"{msg}; {usage}", file=sys.stderr)
    return 2


def _load(files: list[str]) -> IritList:
    from ..io.itd import load_itd, read_bytes_itd
    objs: list[Any] = []
    for f in files:
        if f == "-":
            got = read_bytes_itd(sys.stdin.buffer.read(), "<stdin>")
            if not got:
                # most often the program before us in the pipe failed (see its message)
                raise IritError("standard input holds no objects (did the command before "
                                "the pipe fail?)")
            objs.extend(got)
        else:
            objs.extend(load_itd(f))
    return IritList(objs)


def _write_text(path: str | None, text: str) -> None:
    from .output import write_output
    write_output(path, text.encode("utf-8"))


def _fail(prog: str, e: Exception) -> int:
    if isinstance(e, IritError):
        msg = e.message
    elif isinstance(e, OSError) and e.filename is not None:
        from ..io.atomic import WriteError
        doing = "write" if isinstance(e, WriteError) else "use"
        msg = f"cannot {doing} '{e.filename}': {e.strerror or e}"
    else:
        msg = str(e)
    print(f"{prog}: {msg}", file=sys.stderr)
    return 1


def _filter_main(prog: str, argv: list[str], parse: Callable, usage: str,
                 work: Callable[[Any, list[str], Any], None]) -> int:
    """What both filters share: flags, -z, the file check, errors as one line, -m."""
    from .pipeline import Report
    try:
        opts, files = parse(argv)
    except UsageError as e:
        return _usage(str(e), usage)
    if opts.print_defaults:
        print(f"{prog} settings:\n" + describe(opts), file=sys.stderr)
        return 0
    if not files:
        return _usage(f"{prog}: no data file given", usage)
    rep = Report()
    try:
        with progress.task(prog) as rep.task:
            work(opts, files, rep)
    except (IritError, OSError) as e:
        return _fail(prog, e)
    if opts.verbose:
        print(rep.text(), file=sys.stderr)
    elif rep.notes:
        print("\n".join(rep.notes), file=sys.stderr)
    return 0


def main_illustrt(argv: list[str]) -> int:
    """irilike illustrt: data files in, the processed drawing as IRIT data out."""
    from .itdio import drawing_to_objects, dumps_objects
    from .pipeline import illustrt_stage

    def work(opts: Any, files: list[str], rep: Any) -> None:
        d = illustrt_stage(_load(files), opts, None, rep)
        _write_text(opts.out, dumps_objects(drawing_to_objects(d)))
    return _filter_main("illustrt", argv, parse_illustrt, USAGE_ILLUSTRT, work)


def main_irit2ps(argv: list[str]) -> int:
    """irilike irit2ps: data files (or '-') in, PostScript out (PDF, SVG, PNG or plotter SVG
    by -o name, -O or -L)."""
    from .pipeline import irit2ps_scene, irit2ps_stage

    def work(opts: Any, files: list[str], rep: Any) -> None:
        d = irit2ps_scene(_load(files), opts, None, rep)
        title = "stdin" if files[0] == "-" else os.path.basename(files[0])
        irit2ps_stage(d, opts, opts.out, title, rep)
    return _filter_main("irit2ps", argv, parse_irit2ps, USAGE_IRIT2PS, work)


def main_illustrate(argv: list[str]) -> int:
    """irilike illustrate: illustrt and irit2ps in one process (the same drawing as the pipe)."""
    from .pipeline import render
    files: list[str] = []
    out = None
    iflags = pflags = ""
    verbose = False
    i = 0
    try:
        while i < len(argv):
            a = argv[i]
            if a in ("-o", "--illustrt", "--irit2ps"):
                if i + 1 >= len(argv):
                    raise UsageError(f"illustrate: {a} expects a value")
                v = argv[i + 1]
                i += 2
                if a == "-o":
                    out = v
                elif a == "--illustrt":
                    iflags = v
                else:
                    pflags = v
                continue
            if a.startswith("--illustrt="):
                iflags = a.split("=", 1)[1]
            elif a.startswith("--irit2ps="):
                pflags = a.split("=", 1)[1]
            elif a == "-m":
                verbose = True
            elif a.startswith("-") and a != "-":
                raise UsageError(f"illustrate: unknown option {a!r}")
            else:
                files.append(a)
            i += 1
        iopts, ifiles = parse_illustrt(split_flags(iflags, "illustrt"))
        popts, pfiles = parse_irit2ps(split_flags(pflags, "irit2ps"))
        if ifiles or pfiles:
            raise UsageError(f"illustrate: file name {(ifiles + pfiles)[0]!r} inside the flag strings")
        if not files:
            raise UsageError("illustrate: no data file given")
    except UsageError as e:
        return _usage(str(e), USAGE_ILLUSTRATE)
    out = out or popts.out or iopts.out
    try:
        title = os.path.basename(files[0])
        render(_load(files), out, iopts, popts, None, title=title,
               verbose=verbose or iopts.verbose or popts.verbose)
    except (IritError, OSError) as e:
        return _fail("illustrate", e)
    return 0
