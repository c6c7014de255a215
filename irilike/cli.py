"""The `irilike` command: scripts, -e statements, the REPL, the
illustrt / irit2ps / illustrate subcommands and `irilike kernel install`."""
from __future__ import annotations

import argparse
import os
import signal
import sys
import traceback
from typing import TYPE_CHECKING, Sequence

from . import __version__

if TYPE_CHECKING:
    from .session import Session

SUBCOMMANDS = ("illustrt", "irit2ps", "illustrate")

USAGE = """irilike [options] [script.irs ...]   run scripts (no script: the interactive shell)
       irilike illustrt [flags] file.itd ...   IRIT's illustrt filter
       irilike irit2ps [flags] file.itd|-      IRIT's irit2ps PostScript writer
       irilike illustrate file.itd -o out.ps --illustrt "..." --irit2ps "..."
       irilike kernel install [--user | --sys-prefix | --prefix DIR]   the Jupyter kernel"""


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="irilike", usage=USAGE,
                                description="An IRIT-style solid modeling shell with a "
                                            "line-illustration backend.")
    p.add_argument("scripts", nargs="*", help="script files to run in order ('-' reads stdin)")
    p.add_argument("-e", dest="exprs", action="append", default=[], metavar="STATEMENTS",
                   help="run these statements (may be repeated)")
    p.add_argument("-i", dest="interactive", action="store_true",
                   help="stay in the interactive shell after running the scripts")
    p.add_argument("--no-init", action="store_true", help="do not run stdlib/init.irs")
    p.add_argument("--no-history", action="store_true",
                   help="keep the shell's history in memory only (default file: ~/.irilike_history, "
                        "or $IRILIKE_HISTORY; IRILIKE_HISTORY= turns it off too)")
    p.add_argument("--timeout", type=float, metavar="S",
                   help="stop a script that runs longer than S seconds")
    p.add_argument("--debug", action="store_true", help="show internal tracebacks")
    p.add_argument("--irit-echo", action="store_true",
                   help="echo bare expressions as IRIT does (header + data-file form)")
    p.add_argument("--no-echo", action="store_true", help="do not echo bare expression values")
    p.add_argument("--view", action="store_true",
                   help="start the live view at once: a local web page showing the display list as "
                        "the illustration, turned by the mouse (it otherwise starts at the first "
                        "view, viewobj or interact call); its address is printed")
    p.add_argument("--open", action="store_true",
                   help="open the live view in a browser when it starts (also iritstate(\"ViewOpen\", on))")
    p.add_argument("--no-view", action="store_true",
                   help="no live view: display calls only write the preview file")
    p.add_argument("--compat-report", action="store_true",
                   help="list the IRIT functions the scripts use and which are missing; run nothing")
    p.add_argument("--log", metavar="FILE",
                   help="keep FILE up to date with the statements that succeeded (scripts, -e and "
                        "the shell's), as a script that replays the session")
    p.add_argument("--report-files", action="store_true",
                   help="say what save, illustrate, savews ... wrote also in scripts (the shell "
                        "always does; iritstate(\"ReportFiles\", on) is the same)")
    p.add_argument("--version", action="version", version=f"irilike {__version__}")
    return p


class _Timeout:
    """Arms SIGALRM to raise an Interrupt after ``seconds``."""

    def __init__(self, seconds: float | None):
        self.seconds = seconds

    def __enter__(self) -> "_Timeout":
        if self.seconds and hasattr(signal, "setitimer"):
            from .lang.errors import Interrupt
            secs = self.seconds

            def on_alarm(signum, frame):  # noqa: ARG001
                raise Interrupt(f"the script ran longer than the --timeout of {secs:g} s")
            self._old = signal.signal(signal.SIGALRM, on_alarm)
            signal.setitimer(signal.ITIMER_REAL, self.seconds)
        return self

    def __exit__(self, *exc: object) -> None:
        if self.seconds and hasattr(signal, "setitimer"):
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self._old)


def run_source(session: Session, text: str, name: str, timeout: float | None = None) -> int:
    """Run one script text and its deferred work; 0 on success, 1 after a reported error.

    exit() raises ExitRequest for the caller, which ends the command.
    """
    from .lang.errors import ExitRequest
    with _Timeout(timeout):
        outcome = session.run(text, name)
    if outcome.exit_status is not None:
        raise ExitRequest(outcome.exit_status)
    return 0 if outcome.ok else 1


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "kernel":
        # imported here only: the kernel's modules stay out of every other start-up
        from .kernel.spec import main as kernel_main
        return kernel_main(argv[1:])
    if argv and argv[0] in SUBCOMMANDS:
        return _subcommand(argv[0], argv[1:])
    args = _parser().parse_args(argv)
    if not args.debug:
        # numpy's overflow/invalid RuntimeWarnings name library lines, not the user's;
        # the interpreter reports non-finite results as errors itself.
        import warnings
        warnings.filterwarnings("ignore", category=RuntimeWarning)
    from .lang.interp import set_recursion_limit
    set_recursion_limit()
    # (imported here: the filter subcommands, illustrt and irit2ps, run no session)
    from .session import Session, report_error
    if args.compat_report:
        return _compat_report(args.scripts, args.debug)
    try:
        session = Session(load_init=not args.no_init, debug=args.debug)
    except Exception as e:
        report_error(e, args.debug)
        return 1
    interp = session.interp
    interp.irit_echo = args.irit_echo
    interp.echo = not args.no_echo
    if args.report_files:
        interp.state.states["reportfiles"] = 1.0
    if sys.stderr.isatty():
        session.show_progress(sys.stderr)  # a sign of life for long work, on a terminal only
    if args.log:
        try:
            session.start_log(args.log)
        except OSError as e:
            print(f"irilike: cannot write the log {args.log}: {e.strerror or e}", file=sys.stderr)
            return 1
    if not args.scripts and not args.exprs and not args.interactive and not sys.stdin.isatty():
        args.scripts = ["-"]  # `irilike < script.irs` runs the script (use -i for the shell)
    if args.no_view and (args.view or args.open):
        print("irilike: --no-view cannot go with --view or --open", file=sys.stderr)
        return 2
    live = None
    if not args.no_view:
        # (imported here: the server library loads only when the view starts)
        from .view.live import LiveView
        live = LiveView(session, open_browser=args.open)
        live.attach()
        if args.view:
            live.start()
    try:
        return _run(session, args)
    except BrokenPipeError:
        # `irilike x.irs | head`: the reader has what it wanted; end quietly, as Unix
        # tools do (stdout pointed at /dev/null so the final flush cannot fail again)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    finally:
        if live is not None:
            live.stop()   # the server ends with the shell


def _run(session: Session, args: argparse.Namespace) -> int:
    """The scripts, -e statements and the shell of ``main``."""
    from .lang.errors import ExitRequest
    interp = session.interp
    try:
        for code in args.exprs:
            status = run_source(session, code, "<-e>", args.timeout)
            if status:
                return status
        for path in args.scripts:
            if path == "-":
                text, name = sys.stdin.read(), "<stdin>"
            else:
                try:
                    with open(path, encoding="utf-8", errors="replace") as fh:
                        text = fh.read()
                except OSError as e:
                    print(f"irilike: cannot read {path}: {e.strerror}", file=sys.stderr)
                    return 1
                name = path
            interp.state.include_stack.append(os.path.abspath(path) if path != "-" else os.getcwd())
            try:
                status = run_source(session, text, name, args.timeout)
            finally:
                interp.state.include_stack.pop()
            if status:
                return status
        if args.interactive or (not args.scripts and not args.exprs):
            from .repl.shell import run_repl
            return run_repl(session, history=not args.no_history)
    except ExitRequest as e:
        return e.status
    return 0


def _compat_report(paths: list[str], debug: bool) -> int:
    """Print, per script, what it calls that irilike has and lacks (exit 1 if any lack)."""
    from .lang.errors import IritError
    from .library import compat_names
    from .library.setup import load_builtin_modules
    from .session import report_error
    load_builtin_modules()
    worst = 0
    for path in paths:
        try:
            with open(path, encoding="utf-8", errors="replace") as fh:
                text = fh.read()
            report, missing = compat_names.compat_report(text, path)
        except OSError as e:
            print(f"irilike: cannot read {path}: {e.strerror}", file=sys.stderr)
            return 1
        except IritError as e:
            report_error(e, debug)
            return 1
        sys.stdout.write(report)
        worst = max(worst, 1 if missing else 0)
    return worst


def _subcommand(name: str, argv: list[str]) -> int:
    try:
        from .illustrate import cli as icli
    except ImportError:
        print(f"irilike {name}: not supported yet in this build", file=sys.stderr)
        return 2
    fn = getattr(icli, f"main_{name}", None)
    if fn is None:
        print(f"irilike {name}: not supported yet in this build", file=sys.stderr)
        return 2
    from .lang import progress
    from .lang.errors import IritError
    if sys.stderr.isatty():
        progress.set_stream(sys.stderr)
    try:
        return int(fn(argv) or 0)
    except IritError as e:
        print(f"irilike {name}: {e.format(caret=False)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # the shell's words for it
        print(f"irilike {name}: stopped: interrupted", file=sys.stderr)
        return 1
    except Exception as e:  # an internal failure: one line, no traceback unless IRILIKE_DEBUG
        print(f"irilike {name}: internal error: {type(e).__name__}: {e}", file=sys.stderr)
        if os.environ.get("IRILIKE_DEBUG"):
            traceback.print_exc()
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
