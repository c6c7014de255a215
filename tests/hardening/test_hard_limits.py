"""Resource limits: each runaway is refused with a clear error and the session survives."""
from __future__ import annotations

import subprocess
import sys
import time

import pytest

from hard_helpers import memory_cap, quiet_interp, run_guarded
from irilike.lang import limits
from irilike.lang.interp import MAX_DEPTH, MAX_INCLUDE_DEPTH


def _alive(interp) -> None:
    """The session still runs and keeps its variables."""
    assert run_guarded(interp, "keep__ = keep__ + 1;") is None
    assert interp.state.get("keep__") == 2.0


@pytest.fixture
def interp():
    it, _, _ = quiet_interp()
    assert run_guarded(it, "keep__ = 1;") is None
    return it


def test_recursion_depth_is_an_error(interp):
    e = run_guarded(interp, "f = function(n): return = f(n + 1); r = f(0);")
    assert e is not None and "recursion too deep" in e.message
    _alive(interp)


def test_recursion_depth_in_the_command():
    p = subprocess.run([sys.executable, "-m", "irilike", "--no-init", "-e",
                        "f = function(n): return = f(n + 1); r = f(0);"],
                       capture_output=True, text=True, timeout=30)
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert f"recursion too deep (more than {MAX_DEPTH} nested calls)" in p.stderr


@pytest.mark.parametrize("src", [
    "x = " + "(" * 30000 + "1" + ")" * 30000 + ";",
    "x = " + "-" * 30000 + "1;",
    "x = " + "list(" * 30000 + ")" * 30000 + ";",
    "x = 2" + "^1" * 30000 + ";",
], ids=["parentheses", "unary-minus", "calls", "power"])
def test_deeply_nested_source_is_an_error(interp, src):
    e = run_guarded(interp, src)
    assert e is not None and "nested too deeply" in e.message
    _alive(interp)


def test_deeply_nested_list_value_is_an_error(interp):
    e = run_guarded(interp, "x = list(1); for (i = 1, 1, 40000, x = list(x));")
    assert e is not None and "recursion too deep" in e.message
    _alive(interp)


def test_include_cycle(tmp_path, interp, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a.irs").write_text('a_ran = 1; include("b.irs");\n')
    (tmp_path / "b.irs").write_text('include("a.irs");\n')
    e = run_guarded(interp, 'include("a.irs");')
    assert e is not None and "include cycle" in e.message and "a.irs" in e.message
    assert interp.state.include_stack == []  # unwound
    _alive(interp)


def test_include_depth(tmp_path, interp, monkeypatch):
    monkeypatch.chdir(tmp_path)
    n = MAX_INCLUDE_DEPTH + 5
    for i in range(n):
        (tmp_path / f"f{i}.irs").write_text(f'lvl = {i}; include("f{i + 1}.irs");\n')
    (tmp_path / f"f{n}.irs").write_text("lvl = 999;\n")
    e = run_guarded(interp, 'include("f0.irs");')
    assert e is not None and "nested too deeply" in e.message
    assert interp.state.get("lvl") == float(MAX_INCLUDE_DEPTH)
    assert interp.state.include_stack == []
    # Within the limit it works.
    (tmp_path / "g0.irs").write_text('include("g1.irs");\n')
    (tmp_path / "g1.irs").write_text("gdone = 7;\n")
    assert run_guarded(interp, 'include("g0.irs");') is None
    assert interp.state.get("gdone") == 7.0
    _alive(interp)


def test_string_doubling_is_refused_before_memory_runs_out(interp):
    t = time.perf_counter()
    e = run_guarded(interp, 's = "ab"; for (i = 1, 1, 60, s = s + s);')
    assert e is not None and "characters" in e.message and "limit" in e.message
    assert time.perf_counter() - t < 5
    assert len(interp.state.get("s")) <= limits.MAX_STRING_CHARS
    _alive(interp)


def test_list_doubling_and_snoc_are_refused(interp):
    e = run_guarded(interp, "l = list(1); for (i = 1, 1, 60, l = l + l);")
    assert e is not None and "items" in e.message and "limit" in e.message
    assert len(interp.state.get("l").items) <= limits.MAX_LIST_ITEMS
    _alive(interp)


def test_resolution_over_budget_is_refused_with_advice(interp):
    for r in ("1e6", "1e300", "45000"):
        e = run_guarded(interp, f"resolution = {r}; b = sphere(point(0, 0, 0), 1);")
        assert e is not None and "set resolution to at most" in e.message, r
    # The default and a large but sane resolution still work.
    assert run_guarded(interp, "resolution = 64; b = sphere(point(0, 0, 0), 1);") is None
    assert interp.state.get("b").n_records > 64 * 16
    _alive(interp)


SURF = ("s = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0)),"
        " list(ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 1, 1))));")


def test_illustrt_isolines_over_budget(tmp_path, monkeypatch, interp):
    monkeypatch.chdir(tmp_path)
    with memory_cap(2 << 30):
        e = run_guarded(interp, SURF + 'illustrate(s, "a.ps", "-I 1000000000", "");', 30)
    assert e is not None and "-I" in e.message and "out of memory" not in e.message


def test_illustrt_samples_over_budget(tmp_path, monkeypatch, interp):
    monkeypatch.chdir(tmp_path)
    with memory_cap(2 << 30):
        e = run_guarded(interp, SURF + 'illustrate(s, "a.ps", "-f 0 1e9", "");', 30)
    assert e is not None and "-f" in e.message and "out of memory" not in e.message


def test_out_of_memory_is_reported_not_fatal(interp):
    # Under an address-space cap a huge numpy allocation fails; the built-in reports it.
    with memory_cap(1 << 30):
        e = run_guarded(interp, "resolution = 2000; b = list(sphere(point(0,0,0), 1), "
                        "sphere(point(0,0,0), 1), sphere(point(0,0,0), 1));", 60)
    if e is not None:
        assert "out of memory" in e.message or "resolution" in e.message
    _alive(interp)


def test_infinite_while_stopped_by_timeout():
    t = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "irilike", "--no-init", "--timeout", "1", "-e",
                        "x = 0; while (1, x = x + 1);"], capture_output=True, text=True,
                       timeout=30)
    assert time.perf_counter() - t < 15
    assert p.returncode == 1
    assert "--timeout of 1 s" in p.stderr and "Traceback" not in p.stderr


def test_timeout_inside_a_builtin_heavy_loop():
    p = subprocess.run([sys.executable, "-m", "irilike", "--no-init", "--timeout", "1", "-e",
                        "l = list(); while (1, b = box(point(0,0,0), 1, 1, 1));"],
                       capture_output=True, text=True, timeout=30)
    assert p.returncode == 1 and "timeout" in p.stderr and "Traceback" not in p.stderr


@pytest.mark.parametrize("fmt", ["%1000000000d", "%.1000000000f", "%99999999999999999999s",
                                 "%1001pf"])
def test_printf_huge_field_widths_are_refused(interp, fmt):
    t = time.perf_counter()
    e = run_guarded(interp, f's = sprintf("{fmt}", list(point(1, 2, 3)));')
    assert e is not None and "at most" in e.message
    assert time.perf_counter() - t < 2
    assert run_guarded(interp, 's = sprintf("%1000d", list(1));') is None
    assert len(interp.state.get("s")) == 1000
    _alive(interp)
