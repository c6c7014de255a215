"""help says what a name is: built-in, keyword, constant, variable, function, IRIT name."""
from __future__ import annotations

import io

import pytest

from irilike.session import Session


@pytest.fixture(scope="module")
def s():
    s = Session(out=io.StringIO(), err=io.StringIO())
    s.run("x = 1; box = 3; fact = function(n): if (n <= 1, return = 1, return = n * fact(n - 1));")
    return s


@pytest.mark.parametrize("name,says", [
    ("sphere", "(sphere is a built-in function)"),
    ("box", "'box' is also a variable, now a number (3)"),
    ("for", "(for is a keyword of the language)"),
    ("p2", "P2: a constant, its value 1103: a control-point type"),
    ("red", "a colour number"),
    ("x", "x: a variable, now a number (1)"),
    ("resolution", "resolution: a predefined variable: the fineness"),
    ("fact", "fact: a variable holding your function fact (1 parameter):\n    fact = function(n): if"),
    ("spheresrf", "defined in the language in stdlib/init.irs"),
    ("cmultires", "an IRIT function irilike does not support yet"),
    ("HeatWave", "attribute HeatWave:"),
])
def test_help_names_the_kind(s, name, says):
    assert says in s.help_text(name)


def test_a_constant_cannot_be_assigned_and_help_says_why(s):
    out = s.run("p2 = 1;")
    assert "'p2' is a constant and cannot be assigned" in out.error and 'help("p2")' in out.error
    assert "a constant cannot be assigned" in " ".join(s.help_text("p2").split())
    assert "did you mean sphere?" in s.help_text("sphre")
