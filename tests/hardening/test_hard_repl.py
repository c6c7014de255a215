"""The REPL under faults: an error never loses variables, internal errors print
"internal error" without a traceback unless --debug, and the flag parsers of
illustrt / irit2ps only raise their usage error."""
from __future__ import annotations

import io
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from prompt_toolkit.input import create_pipe_input
from prompt_toolkit.output import DummyOutput

from irilike.illustrate import options
from irilike.lang.builtins import REGISTRY, P, builtin
from irilike.lang.state import State
from irilike.library.setup import new_interpreter
from irilike.repl.shell import run_repl
from irilike.session import Session


@pytest.fixture
def broken_builtin():
    """A built-in with a genuine internal fault (a Python exception), for the error path."""
    @builtin("hard_broken__", P("x", float), help="hard_broken__(x): fails inside.")
    def _broken(st, x):
        return {}[x]  # KeyError: an internal failure, not a user error
    yield
    del REGISTRY["hard_broken__"]


def drive(lines: str, debug: bool = False):
    out, err = io.StringIO(), io.StringIO()
    interp = new_interpreter(State(out=out, err=err))
    with create_pipe_input() as inp:
        inp.send_text(lines.replace("\n", "\r"))
        status = run_repl(Session(interp=interp, debug=debug), input=inp, output=DummyOutput(), history=False)
    return status, out.getvalue(), err.getvalue(), interp


def test_errors_of_every_kind_keep_the_variables(broken_builtin):
    session = ("a = 41;\nb = box(point(0,0,0), 1, 1, 1);\n"
               "x = hard_broken__(3);\n"                      # internal error
               "y = 1 / 0;\n"                                 # division by zero
               "z = (1 + \n\n"                                # syntax error (empty line submits)
               "f = function(n): return = f(n + 1);\nw = f(0);\n"   # recursion
               's = "ab"; for (i = 1, 1, 60, s = s + s);\n'  # string limit
               "w = 1e308 * 10;\n"                            # overflow
               "a = a + 1;\nexit(0);\n")
    status, out, err, interp = drive(session)
    assert status == 0
    assert interp.state.get("a") == 42.0
    assert interp.state.get("b").n_records == 6
    assert "internal error: KeyError" in err
    assert "Traceback" not in err
    assert "division by zero" in err and "syntax error" in err
    assert "recursion too deep" in err and "number overflow" in err and "limit" in err


def test_debug_shows_the_internal_traceback(broken_builtin):
    _, _, err, _ = drive("x = hard_broken__(3);\nexit();\n", debug=True)
    assert "internal error: KeyError" in err and "Traceback" in err


_CLI_WITH_BROKEN = """
import sys
from irilike.lang.builtins import P, builtin
from irilike import cli
@builtin("hard_broken__", P("x", float), help="hard_broken__(x): fails inside.")
def _broken(st, x):
    return {}[x]
sys.exit(cli.main(sys.argv[1:]))
"""


@pytest.mark.parametrize("debug", [False, True])
def test_script_mode_internal_error_traceback_only_with_debug(debug):
    args = ["--no-init", "-e", "a = 1; x = hard_broken__(3);"] + (["--debug"] if debug else [])
    p = subprocess.run([sys.executable, "-c", _CLI_WITH_BROKEN, *args], capture_output=True,
                       text=True, timeout=30)
    assert p.returncode == 1
    assert "internal error: KeyError" in p.stderr
    assert ("Traceback" in p.stderr) == debug


@settings(max_examples=400, deadline=None)
@given(st.lists(st.one_of(
    st.sampled_from(["-I", "-f", "-l", "-t", "-s", "-W", "-d", "-D", "-w", "-b", "-B", "-p",
                     "-h", "-H", "-o", "-Z", "-z", "-M", "-P", "-a-", "-d-", "-", "--", "-x",
                     "-I-", "-s-"]),
    st.sampled_from(["0", "1", "-1", "1e9", "1e999", "nan", "inf", "-inf", "2:3", "1:2:3",
                     "a:b", "::", "h", "f", "c", "0.5", "", "-0", "1e-320", "x.itd"]),
    st.text(max_size=8)), max_size=10))
def test_flag_parsers_only_raise_usage_errors(argv):
    for parse in (options.parse_illustrt, options.parse_irit2ps):
        try:
            opts, files = parse(argv)
        except options.UsageError as e:
            msg = str(e)
            assert msg and "\n" not in msg
            continue
        assert all(isinstance(f, str) for f in files)
        # Accepted numbers are finite: nothing infinite reaches drawing or a file.
        for v in vars(opts).values():
            vals = v if isinstance(v, tuple) else (v,)
            for x in vals:
                if isinstance(x, float):
                    assert x - x == 0.0, (argv, opts)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=40))
def test_split_flags_only_raises_usage_errors(text):
    try:
        options.split_flags(text, "illustrt")
    except options.UsageError as e:
        assert str(e)
