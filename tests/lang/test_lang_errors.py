"""Errors: located, named, never a Python traceback."""
from __future__ import annotations

import subprocess
import sys

import pytest
from tests.conftest import run

from irilike.lang.errors import IritError


def irilike(*args: str, cwd=None, input: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "irilike", *args], capture_output=True,
                          text=True, cwd=cwd, input=input, timeout=60)


def test_syntax_error_in_included_file_is_located(tmp_path):
    (tmp_path / "inc.irs").write_text("a = 1;\nb = (2 + ;\n")
    (tmp_path / "main.irs").write_text('x = 1;\ninclude("inc.irs");\n')
    r = irilike("main.irs", cwd=tmp_path)
    assert r.returncode == 1
    assert "inc.irs:2:10: syntax error" in r.stderr
    assert "^" in r.stderr and "Traceback" not in r.stderr


def test_runtime_error_in_included_file_is_located_with_call_chain(tmp_path):
    (tmp_path / "inc.irs").write_text("f = function(x):\n    return = x + \"s\" * 2;\n")
    (tmp_path / "main.irs").write_text('include("inc.irs");\n\ny = f(3);\n')
    r = irilike("main.irs", cwd=tmp_path)
    assert r.returncode == 1
    assert "inc.irs:2:" in r.stderr
    assert "'*' is not defined for string * number" in r.stderr
    assert "in function f, called at main.irs:3:" in r.stderr


def test_wrong_argument_type_names_the_argument():
    with pytest.raises(IritError) as e:
        run('x = sqrt("four");')
    assert "sqrt: argument 1 (x) must be number, got string" in e.value.message
    assert e.value.span.col == 10


def test_wrong_argument_count():
    with pytest.raises(IritError) as e:
        run("x = atan2(1);")
    assert "atan2 expects 2 arguments, got 1" in e.value.message


def test_user_function_wrong_count():
    with pytest.raises(IritError, match="f expects 2 arguments, got 1"):
        run("f = function(a, b): return = a + b; x = f(1);")


def test_deep_recursion_is_an_error():
    with pytest.raises(IritError, match="recursion too deep") as ei:
        run("r = function(n): return = r(n + 1); x = r(0);")
    lines = ei.value.format().splitlines()
    calls = [ln for ln in lines if ln.strip().startswith("in function r")]
    skipped = [ln for ln in lines if "more calls" in ln]
    # the innermost and the outermost calls, and how many were left out between them
    assert len(calls) == 16 and len(skipped) == 1
    assert int(skipped[0].split()[1]) + 16 == len(ei.value.chain) > 100


def test_division_by_zero_and_domain_errors():
    with pytest.raises(IritError, match="division by zero"):
        run("x = 1 / 0;")
    with pytest.raises(IritError, match="outside the domain"):
        run("x = sqrt(-1);")
    with pytest.raises(IritError, match="not a real number"):
        run("x = (-8) ^ 0.5;")


def test_undefined_variable_and_function():
    with pytest.raises(IritError, match="undefined variable 'nope'"):
        run("x = nope + 1;")
    with pytest.raises(IritError, match="undefined function 'nofunc'"):
        run("x = nofunc(1);")


def test_known_irit_function_we_lack_is_reported_as_such():
    with pytest.raises(IritError, match="'mrchcube' is an IRIT function irilike does not support yet"):
        run("x = mrchcube(1);")


def test_constant_assignment_is_an_error():
    with pytest.raises(IritError, match="constant"):
        run("pi = 3;")


def test_for_zero_step_and_bad_condition():
    with pytest.raises(IritError, match="step of for is zero"):
        run("for (i = 1, 0, 3, x = i);")
    with pytest.raises(IritError, match="condition of if must be a number"):
        run('if ("s", x = 1);')


def test_include_depth_and_cycles(tmp_path):
    (tmp_path / "self.irs").write_text('include("self.irs");\n')
    r = irilike("-e", 'include("self.irs");', cwd=tmp_path)
    assert r.returncode == 1 and "include cycle" in r.stderr
    for i in range(12):
        (tmp_path / f"d{i}.irs").write_text(f'include("d{i + 1}.irs");\n')
    (tmp_path / "d12.irs").write_text("x = 1;\n")
    r = irilike("-e", 'include("d0.irs");', cwd=tmp_path)
    assert r.returncode == 1 and "nested too deeply" in r.stderr


def test_script_stops_at_first_error_with_status_1(tmp_path):
    (tmp_path / "s.irs").write_text('printf("one\\n", nil());\nx = y;\nprintf("two\\n", nil());\n')
    r = irilike("s.irs", cwd=tmp_path)
    assert r.returncode == 1
    assert r.stdout == "one\n"
    assert "s.irs:2:5: error: undefined variable 'y'" in r.stderr


def test_syntax_error_reported_before_running(tmp_path):
    (tmp_path / "s.irs").write_text('printf("one\\n", nil());\nx = = 2;\n')
    r = irilike("s.irs", cwd=tmp_path)
    assert r.returncode == 1 and r.stdout == ""
    assert "s.irs:2:5: syntax error: expected an expression" in r.stderr


def test_unterminated_string_and_bad_character():
    with pytest.raises(IritError, match="unterminated string"):
        run('x = "abc;')
    with pytest.raises(IritError, match="unexpected character"):
        run("x = 1 $ 2;")


def test_plus_chain_of_numbers_then_error_is_located():
    with pytest.raises(IritError) as e:
        run("y = 1 + 2 + vector(1, 1, 1);")
    assert "'+' is not defined for number + vector" in e.value.message


def test_plus_chain_of_solids_equals_pairwise_union():
    out = run("a = box(point(0, 0, 0), 1, 1, 1); b = box(point(0.5, 0, 0), 1, 1, 1);"
              "c = box(point(1, 0, 0), 1, 1, 1); u = a + b + c; v = (a + b) + c;"
              "w = a + (b + c); printf(\"%.9f %.9f %.9f\\n\", list(volume(u), volume(v), volume(w)));")
    assert out == "2.000000000 2.000000000 2.000000000\n"


def test_a_function_keeps_its_name_when_assigned_to_another_variable():
    with pytest.raises(IritError) as ei:
        run("f = function(x): return = x + qqq; g = f; y = g(1);")
    assert "in function f, called at" in ei.value.format()


def test_strings_join_with_numbers_on_either_side():
    assert run('printf("%s|", list(3 + "," + 4.7 + "," + 5)); printf("%s", list("v" + 2));') \
        == "3,4,5|v2"


@pytest.mark.parametrize("src,where,opened", [
    ("a = sphere(point(0, 0, 0), 1\nb = 3;\n", "2:1", "(the '(' is at 1:11)"),
    ("x = (1 + 2;\n", "1:11", "(the '(' is at 1:5)"),
])
def test_an_unclosed_bracket_is_named_where_it_opened(src, where, opened):
    with pytest.raises(IritError) as e:
        run(src)
    line, col = (int(x) for x in where.split(":"))
    assert (e.value.span.line, e.value.span.col) == (line, col)
    assert e.value.message.startswith("expected ')'") and e.value.message.endswith(opened)
