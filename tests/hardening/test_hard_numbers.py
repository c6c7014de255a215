"""Numbers: infinity and NaN are errors where they arise and never reach a file;
degenerate geometry is handled or refused with a message."""
from __future__ import annotations

import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hard_helpers import quiet_interp, run_guarded


@pytest.fixture(scope="module")
def interp():
    it, _, _ = quiet_interp()
    return it


@pytest.mark.parametrize("src, words", [
    ("x = 1 / 0;", "division by zero"),
    ("x = 1e308 * 10;", "number overflow"),
    ("x = -1e308 - 1e308;", "number overflow"),
    ("x = 1e308 + 1e308 + 1;", "not a finite number"),
    ("x = 1e999;", "too large"),
    ("x = 10 ^ 400;", "too large for a number"),
    ("x = (-8) ^ 0.5;", "not a real number"),
    ("x = sqrt(-1);", "domain"),
    ("x = ln(0);", "domain"),
    ("x = acos(2);", "domain"),
    ("x = exp(1000);", "not a finite"),
    ("x = fmod(1, 0);", "division by zero"),
    ("x = vector(1, 2, 3) / 0;", "division by zero"),
    ("x = vector(1e308, 0, 0) * 10;", "not a finite"),
    ("x = vector(1e308, 1e308, 0) * vector(1e308, 1, 0);", "not a finite"),
    ("x = point(1e308, 0, 0) * scale(vector(10, 1, 1));", "not finite"),
    ("x = rotx(1e308) * scale(vector(1e308, 1e308, 1e308)) * 1e308;", "not a finite"),
])
def test_non_finite_numbers_are_errors(interp, src, words):
    run_guarded(interp, "x = 5;")
    e = run_guarded(interp, src)
    assert e is not None and words in e.message, (src, e and e.message)
    assert interp.state.get("x") == 5.0  # the failed assignment left x alone


_ARITH: list = []  # one interpreter for all examples


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(["1e308", "-1e308", "1e-308", "0", "3", "1e200", "-1e200"]),
                min_size=2, max_size=6),
       st.lists(st.sampled_from(["+", "-", "*", "/", "^"]), min_size=5, max_size=5))
def test_arithmetic_results_are_finite_or_errors(nums, ops):
    it = _ARITH[0] if _ARITH else _ARITH.append(quiet_interp()[0]) or _ARITH[0]
    expr = nums[0] + "".join(f" {o} {n}" for o, n in zip(ops, nums[1:]))
    e = run_guarded(it, f"r = {expr};")
    if e is None:
        assert math.isfinite(it.state.get("r")), expr


def _no_nonfinite_text(data: bytes) -> None:
    assert not re.search(rb"\b(nan|inf|infinity)\b", data, re.IGNORECASE)


@pytest.mark.parametrize("obj", [
    "sphere(point(0, 0, 0), 1e308)",
    "box(point(0, 0, 0), 1, 1, 1) * scale(vector(1e200, 1e200, 1e200)) * scale(vector(1e200, 1, 1))",
    "list(point(0, 0, 0), sphere(point(0, 0, 0), 1e308))",
])
@pytest.mark.parametrize("ext", ["", ".itd", ".itd.gz", ".stl", ".obj", ".eps", ".svg", ".pdf", ".png",
                                 ".plot.svg"])
def test_non_finite_coordinates_never_reach_a_file(tmp_path, monkeypatch, interp, obj, ext):
    monkeypatch.chdir(tmp_path)
    name = "out" + ext
    pflags = "-L a4" if ext == ".plot.svg" else ""
    call = (f'illustrate({obj}, "{name}", "", "{pflags}");' if ext in (".eps", ".svg", ".pdf", ".png", ".plot.svg")
            else f'save("{name}", {obj});')
    e = run_guarded(interp, call)
    files = list(tmp_path.iterdir())
    if e is None:
        for f in files:
            data = f.read_bytes()
            if f.suffix == ".pdf":
                import zlib
                data = b"".join(zlib.decompress(m) for m in re.findall(rb"stream\n(.*?)\nendstream", data, re.S))
            if f.suffix not in (".gz", ".png"):
                _no_nonfinite_text(data)
    else:
        assert files == [], "a refused save or drawing leaves no file"


def test_huge_but_finite_point_is_drawn_or_refused(tmp_path, monkeypatch, interp):
    monkeypatch.chdir(tmp_path)
    e = run_guarded(interp, 'p = poly(list(point(1e308, 0, 0), point(-1e308, 0, 0), '
                            'point(0, 1e308, 0)), 0); illustrate(p, "h.eps", "", "");')
    assert e is not None and "too large to draw" in e.message
    assert not (tmp_path / "h.eps").exists()


@pytest.mark.parametrize("src", [
    'p = poly(list(point(0,0,0), point(1,0,0), point(2,0,0)), 0); a = area(p);',
    'p = poly(list(point(0,0,0), point(0,0,0), point(0,0,0)), 0); a = area(p);',
    'c = arc(point(1,0,0), point(0,0,0), point(1,0,0));',
    'p = poly(list(point(0,0,0), point(0,0,0)), 1);',
])
def test_degenerate_geometry_is_handled_or_refused(interp, src):
    e = run_guarded(interp, src)
    if e is None and interp.state.is_defined("a"):
        assert interp.state.get("a") == pytest.approx(0.0, abs=1e-12)


def test_collinear_arc_points_are_refused(interp):
    e = run_guarded(interp, "c = arc(point(0,0,0), point(1,0,0), point(2,0,0));")
    assert e is not None and ("collinear" in e.message or "plane" in e.message)


@pytest.mark.parametrize("src,msg", [
    ("x = nth(list(1, 2, 3), 2.5);", "nth: the index must be a whole number, got 2.5"),
    ('x = sprintf("%d", list("x"));', "sprintf: %d (item 1) needs a number"),
    ("x = power(10, 400);", "too large for a number"),
    ("x = (-8) ^ 0.5;", "is not a real number"),
])
def test_messages_say_what_is_wrong(src, msg):
    from irilike.lang.errors import IritError
    from irilike.lang.state import State
    from irilike.library.setup import new_interpreter
    it = new_interpreter(State(), load_init=False)
    with pytest.raises(IritError, match=msg.replace("(", r"\(").replace(")", r"\)")):
        it.run_text(src, "<t>")
