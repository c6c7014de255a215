"""'Did you mean' for undefined functions and variables (library/suggest.py)."""
from __future__ import annotations

import io

import pytest

from irilike.session import Session


@pytest.fixture(scope="module")
def session():
    s = Session(out=io.StringIO(), err=io.StringIO())
    s.run("myvalue = 3; fact = function(n): return = n;")
    return s


@pytest.mark.parametrize("src,hint", [
    ("sphre(point(0, 0, 0), 1);", "undefined function 'sphre' (did you mean sphere?)"),
    ("cylinder(point(0, 0, 0), vector(0, 0, 1), 1);", "(did you mean cylin?)"),
    ("cube(1);", "(did you mean box?)"),
    ("union(1, 2);", "(did you mean the operator a + b?)"),
    ("triangle(1);", "(did you mean triangl?)"),
    ("facts(2);", "(did you mean fact?)"),              # a function of the user's
    ("spheresrff(1);", "(did you mean spheresrf?)"),    # the standard library's
    ("x = myvalu + 1;", "undefined variable 'myvalu' (did you mean myvalue?)"),
    ("x = resolutoin;", "(did you mean resolution?)"),
    ("cmultire(1);", "(did you mean cmultires? that is an IRIT function irilike does not support yet)"),
])
def test_suggestions(session, src, hint):
    out = session.run(src, errors=io.StringIO())
    assert not out.ok and hint in out.error


def test_irit_names_irilike_lacks_and_variables_called_as_functions(session):
    assert "'cmultires' is an IRIT function irilike does not support yet" in session.run("cmultires(1);").error
    assert "'myvalue' is a variable (a number), not a function" in session.run("myvalue(1);").error
    out = session.run("qqqqzzz(1);")
    assert out.error.splitlines()[0].endswith("undefined function 'qqqqzzz'")   # nothing near
