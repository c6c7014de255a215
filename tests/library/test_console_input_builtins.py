"""getline: lines of the standard input as numbers, points, vectors, planes or strings
(the readings of the lines below were checked with IRIT 11)."""
import io
import sys

import pytest

from irilike.model.values import Plane, Point, Vector


@pytest.fixture()
def feed(monkeypatch):
    def go(text):
        monkeypatch.setattr(sys, "stdin", io.StringIO(text))
    return go


def test_getline_reads_each_type(run, feed):
    feed("  x  \n3.5 7\n1,2,3\n1, 2, 3\n1-2-3\n1 2 3 4\n1 2 3 4 5\n1e2x\n")
    st = run("""s = getline(string_type); n = getline(numeric_type);
a1 = getline(point_type); a2 = getline(point_type); a3 = getline(point_type);
v = getline(vector_type); q = getline(plane_type); m = getline(numeric_type);""")
    assert st.get("s") == "  x  " and st.get("n") == 3.5 and st.get("m") == 100.0
    for name, want in (("a1", (1, 2, 3)), ("a2", (1, 2, 3)), ("a3", (1, -2, -3))):
        p = st.get(name)
        assert isinstance(p, Point) and list(p.xyz) == list(want)
    v, q = st.get("v"), st.get("q")
    assert isinstance(v, Vector) and list(v.xyz) == [1, 2, 3]
    assert isinstance(q, Plane) and list(q.xyz) == [1, 2, 3, 4]


def test_getline_keeps_what_does_not_read_as_numbers(run, feed):
    # a mix of commas and blanks, too few numbers, no number: the line itself
    feed("1,2 3\n1 2\nabc\n")
    st = run("a = getline(point_type); b = getline(vector_type); c = getline(numeric_type);")
    assert (st.get("a"), st.get("b"), st.get("c")) == ("1,2 3", "1 2", "abc")


def test_getline_at_the_end_of_the_input_is_empty(run, feed):
    feed("")
    st = run("a = getline(string_type); b = getline(point_type); n = sizeof(a);")
    assert st.get("a") == "" and st.get("b") == "" and st.get("n") == 0.0
