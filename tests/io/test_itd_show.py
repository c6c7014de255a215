"""printf's %D layout (irilike/io/itd_show.py).  The expected texts are IRIT 11's output
for the same printf calls (whitespace aside: IRIT indents with tabs too)."""
from __future__ import annotations

from tests.support import run


def _printf(src: str) -> str:
    return run(src)


def _words(text: str) -> list[str]:
    return [" ".join(line.split()) for line in text.splitlines() if line.strip()]


CURVE = "c = cbezier(list(ctlpt(E2, 0, 0), ctlpt(E2, 1.5, 2), ctlpt(E2, 3, 0.25)));\n"


def test_a_variable_s_curve_by_a_fixed_format() -> None:
    out = _printf(CURVE + 'printf("%8.3Df|", list(c));')
    assert out.startswith("\n")
    assert _words(out) == ["C (3) - Curve type", "[OBJECT C", "[CURVE BEZIER 3 E2",
                           "[ 0. 0.]", "[ 1.5 2.]", "[ 3. 0.25]", "]", "]", "|"]
    assert "[   1.5    2.]" in out                     # %8.3f less its trailing zeros


def test_g_and_e_formats_and_an_unnamed_value() -> None:
    out = _printf(CURVE + 'printf("%8.3Dg%De", list(c * tx(0), 3.5));')
    lines = _words(out)
    assert lines[0] == "C (2) - Curve type"            # an expression's value: one less
    assert "[ 1.5 2 0]" in lines
    assert lines[-4:] == ["NONE (2) - Numeric type", "[OBJECT NONE", "[NUMBER 3.500000e+00]", "]"]


def test_knots_go_five_to_a_line_and_lists_show_each_item() -> None:
    out = _printf(CURVE + 'printf("%Df", list(list(circle(vector(0, 0, 0), 1), c)));')
    lines = _words(out)
    assert lines[0] == "NONE (2) - Object List type"
    assert lines[1] == "NONE (2) - Curve type"
    k = lines.index("[KV 0. 0. 0. 1. 1.")
    assert lines[k + 1:k + 3] == ["2. 2. 3. 3. 4.", "4. 4.]"]
    assert "C (3) - Curve type" in lines


def test_the_predefined_axes() -> None:
    lines = _words(_printf('printf("%Df", list(axes));'))
    assert lines[0] == "AXES (3) - Poly type"
    assert lines[2:6] == ["[POLYLINE 3", '[[rgb "255,255,255"] 0. 0. 0.]',
                          '[[rgb "255,64,64"] 1. 0. 0.]', '[[rgb "255,64,64"] 1. 0.1 0.1]']
    assert sum(1 for x in lines if x.startswith("[POLYLINE")) == 4
