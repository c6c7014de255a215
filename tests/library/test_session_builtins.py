"""Session built-ins: help for everything, iritstate, thisobj, printf corner cases."""
from __future__ import annotations

import subprocess
import sys

import pytest
from tests.conftest import run

from irilike.lang.builtins import REGISTRY
from irilike.lang.errors import IritError
from irilike.library.setup import load_builtin_modules


def test_every_builtin_has_help_naming_it():
    load_builtin_modules()
    assert len(REGISTRY) > 50
    bad = [b.name for b in REGISTRY.values() if not b.help or b.name.lower() not in b.help.lower()]
    assert bad == []


def test_help_lists_and_shows():
    out = run('help("");')
    assert "printf" in out and "rotx" in out
    assert run('help("atan2");').startswith("atan2(y, x)")
    with pytest.raises(IritError, match="'nosuchthing' is not a built-in, keyword"):
        run('help("nosuchthing");')


def test_help_knows_keywords_and_variables():
    assert run('help("WHILE");').startswith("while (condition, statements)")
    assert "now a number (20)" in run('help("resolution");')
    assert run('b = "x"; help("b");') == "b: a variable, now a string ('x')\n"
    assert "view matrix" in run('help("view_mat");')
    assert "LenRandom,DistRandom,Width" in run('help("heatwave");')
    assert "irit2ps -c" in run('help("RGB");')


def test_iritstate_returns_old_value_and_seeds_random():
    out = run('r = iritstate("RandomInit", 7); a = random(0, 1); r = iritstate("RandomInit", 7);'
              'b = random(0, 1); printf("%d\\n", list(a == b));')
    assert out == "1\n"
    assert run('o = iritstate("DumpLevel", 3); n = iritstate("DumpLevel", 4);'
               'printf("%d\\n", list(n));') == "3\n"


def test_unknown_iritstate_is_a_warning_not_an_error():
    out = run('r = iritstate("SomethingNew", 1); printf("ok\\n", nil());')
    assert "warning: iritstate: unknown state 'SomethingNew'" in out
    assert out.endswith("ok\n")


def test_thisobj_types():
    out = run('a = 1; s = "x"; p = point(1,2,3); l = list(1);'
              'printf("%d %d %d %d %d\\n", list(thisobj("a") == numeric_type, '
              'thisobj("s") == string_type, thisobj("p") == point_type, '
              'thisobj("l") == list_type, thisobj("zz") == undef_type));')
    assert out == "1 1 1 1 1\n"


@pytest.mark.parametrize("fmt,items,expected", [
    ("%d", "7.6", "7"), ("%g", "3628800", "3.6288e+06"), ("%5.2pf", "point(4, 5, 6)", " 4.00,  5.00,  6.00"),
    ("%vf", "vector(1, 2, 3)", "1.000000, 2.000000, 3.000000"), ("%x", "-1", "ffffffff"),
    ("%04d", "42", "0042"), ("%lf", "0.25", "0.250000"), ("%s", "3", "3"), ("%Pf", "plane(1, 0, 0, 2)",
                                                                          "1.000000, 0.000000, 0.000000, 2.000000"),
])
def test_printf_specifiers(fmt, items, expected):
    assert run(f'printf("{fmt}", list({items}));') == expected


def test_printf_too_few_items_is_an_error():
    with pytest.raises(IritError, match="more % specifiers"):
        run('printf("%d %d", list(1));')


def test_irit_style_escaped_newline_in_printf():
    # IRIT scripts write "\\n"; printf expands the backslash-n it then sees.
    assert run('printf("a\\\\nb", nil());') == "a\nb"


def test_comment_block_is_skipped():
    assert run('comment $ this is ignored; x = nope; $ printf("ok", nil());') == "ok"


def test_compat_report(tmp_path):
    script = tmp_path / "s.irt"
    script.write_text("x = sqrt(2);\ny = mrchcube(x);\n")
    r = subprocess.run([sys.executable, "-m", "irilike", "--compat-report", str(script)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    assert "missing IRIT functions: mrchcube (first at line 2)" in r.stdout
    assert "available: sqrt" in r.stdout


def test_coord_of_ctlpt_counts_weight_slot_first():
    assert run('c = point(1, 2, 3); printf("%g %g\\n", list(coord(c, 0), coord(c, 2)));') == "1 3\n"


def test_vector_accepted_where_a_point_is_asked_and_back():
    # IRIT scripts write circle(vector(0, 0, 0), 1) and trans(point(...)).
    out = run('c = circle(vector(0, 0, 0), 1); printf("%5.3pf\\n", list(ceval(c, 0.5)));'
              'p = point(1, 2, 3) * trans(point(1, 1, 1)); printf("%pf\\n", list(p));')
    assert out == "0.707, 0.707, 0.000\n2.000000, 3.000000, 4.000000\n"


def test_help_of_a_stdlib_function_shows_its_comment():
    out = run('help("spheresrf");')
    assert out.startswith("spheresrf: function spheresrf (1 parameter), defined in the language")
    assert "stdlib/init.irs" in out and "sphere" in out.lower()


def test_sums_and_differences_of_points_and_vectors_are_vectors():
    # As in IRIT: point + vector, point - point, point + point are all vectors, and
    # printf's %pf and %vf print either.
    out = run('a = point(1, 2, 3) + vector(1, 1, 1); b = point(1, 2, 3) - point(1, 1, 1);'
              'printf("%d %d %pf %vf\\n", list(thisobj("a") == vector_type, thisobj("b") == vector_type,'
              'b, point(1, 0, 0)));')
    assert out == "1 1 0.000000, 1.000000, 2.000000 1.000000, 0.000000, 0.000000\n"


def test_coord_of_a_list_counts_from_one_as_nth():
    out = run('l = list(11, 12.5, 13); printf("%g %g\\n", list(coord(l, 1), coord(l, 3)));')
    assert out == "11 13\n"
    with pytest.raises(IritError, match="coord"):
        run("x = coord(list(1, 2), 0);")
