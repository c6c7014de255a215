"""Every registered built-in, called with random argument types and counts, raises
only IritError (with a message) and never hangs."""
from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hard_helpers import memory_cap, quiet_interp, run_guarded
from irilike.lang.builtins import REGISTRY
from irilike.library.setup import load_builtin_modules

load_builtin_modules()

# Built-ins that wait on purpose, take over the terminal, or change the process-wide
# working directory are left out; the ones that write files run inside a temp dir.
SKIP = {"pause", "msleep", "milisleep", "interact", "chdir", "exit"}
NAMES = sorted(n for n in REGISTRY if n not in SKIP)

# Argument pool: script expressions assigned to variables a0..aN once per interpreter.
POOL = [
    "0", "1", "-1", "2.5", "-7", "1e9", "-1e9", "1e308", "-1e308", "1e308 * 10",
    "-(1e308 * 10)", "1e-300", "1e-320", "3", "4", "100", "0.5",
    '""', '"x"', '"%s%d%f%n%D"', '"a.itd"', '"sub/../b"', '"\\n)(%"',
    "point(0, 0, 0)", "point(1, 2, 3)", "point(1e308, 0, 0)", "vector(0, 0, 0)",
    "vector(1, 0, 0)", "plane(0, 0, 1, 0)", "rotx(30)", "scale(vector(0, 0, 0))",
    "list()", "list(1, 2, 3)", "list(point(0,0,0), point(1,0,0))", 'list("a", list())',
    "ctlpt(E3, 0, 0, 0)", "ctlpt(P2, 0, 1, 1)", "ctlpt(E1, 5)",
    "box(point(0,0,0), 1, 1, 1)", "poly(list(point(0,0,0), point(1,0,0), point(0,1,0)), 0)",
    "poly(list(point(0,0,0), point(1,0,0), point(2,0,0)), 1)",
    "cbezier(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 1, 0), ctlpt(E3, 2, 0, 0)))",
    "sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0)),"
    " list(ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 1, 1))))",
    "e3", "p3", "kv_open", "off",
]


def _setup(interp) -> list[str]:
    names = []
    for i, expr in enumerate(POOL):
        name = f"a{i}"
        err = run_guarded(interp, f"{name} = {expr};")
        if err is None:
            names.append(name)
    return names


@pytest.fixture(scope="module")
def fuzz_env(tmp_path_factory):
    d = tmp_path_factory.mktemp("fuzz")
    old = os.getcwd()
    os.chdir(d)  # save/logfile/illustrate write here, never into the checkout
    try:
        interp, out, err = quiet_interp()
        vars_ = _setup(interp)
        assert len(vars_) >= len(POOL) - 3, "the argument pool itself must mostly evaluate"
        yield interp, vars_, out, err
    finally:
        os.chdir(old)


# Built-ins with a known internal error on some inputs (each reproduced by a strict
# xfail test below); the random tests accept an internal error from these only.
KNOWN_BUGS: set[str] = set()


def _check_call(interp, name: str, args: list[str], out, err) -> None:
    src = f"r__ = {name}({', '.join(args)});"
    with memory_cap():
        try:
            run_guarded(interp, src, seconds=5.0)
        except AssertionError as e:
            if name not in KNOWN_BUGS or "internal error" not in str(e):
                raise
    # Keep the buffers from growing without bound across examples.
    out.seek(0), out.truncate()
    err.seek(0), err.truncate()


@settings(max_examples=600, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_random_builtin_calls(fuzz_env, data):
    interp, vars_, out, err = fuzz_env
    name = data.draw(st.sampled_from(NAMES), label="builtin")
    b = REGISTRY[name]
    n = data.draw(st.integers(0, max(5, len(b.params) + 1)), label="count")
    args = []
    for i in range(n):
        p = b.params[i] if i < len(b.params) else b.varargs
        fitting = [v for v in vars_ if p is not None and isinstance(interp.state.get(v), p.types)]
        # Mostly arguments of the declared type, so calls get past the signature check.
        if fitting and data.draw(st.integers(0, 4), label="fit") > 0:
            args.append(data.draw(st.sampled_from(fitting)))
        else:
            args.append(data.draw(st.sampled_from(vars_)))
    old = os.getcwd()
    _check_call(interp, name, args, out, err)
    assert os.getcwd() == old


def test_every_builtin_with_its_declared_arity(fuzz_env):
    """Each built-in once with the right argument count of mismatched and matched types."""
    interp, vars_, out, err = fuzz_env
    import random
    rnd = random.Random(7)
    for name in NAMES:
        b = REGISTRY[name]
        for n in {b.n_required, len(b.params)}:
            for _ in range(3):
                args = [rnd.choice(vars_) for _ in range(n)]
                _check_call(interp, name, args, out, err)


def _bug(src: str) -> None:
    interp, _, _ = quiet_interp()
    run_guarded(interp, src)


def test_bug_arc_with_huge_point():
    _bug("arc(point(0,0,0), point(1,2,3), point(1e308,0,0));")


def test_bug_sweepsrf_point_frame():
    _bug("c = cbezier(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 1, 0), ctlpt(E3, 2, 0, 0)));"
         "s = sweepsrf(c, c, point(1, 0, 0));")


def test_illustrate_huge_point_is_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    interp, _, _ = quiet_interp()
    e = run_guarded(interp, "illustrate(point(1e308, 0, 0));")
    assert e is not None and "too large to draw" in e.message
    assert list(tmp_path.iterdir()) == []
