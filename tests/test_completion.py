"""Completion by context: names outside strings, attributes and files inside them."""
from __future__ import annotations

import io

import pytest

from irilike.completion import complete
from irilike.session import Session


@pytest.fixture(scope="module")
def session():
    s = Session(load_init=True, out=io.StringIO(), err=io.StringIO())
    s.run('mybox = box(point(0, 0, 0), 1, 1, 1); attrib(mybox, "wiggle", 1);')
    return s


def _words(session, text, cursor=None):
    start, words = complete(session.state, text, len(text) if cursor is None else cursor)
    return start, words


def test_identifiers_builtins_stdlib_and_user_names(session):
    start, words = _words(session, "a = sph")
    assert start == 4 and "sphere" in words and "spheresrf" in words
    assert _words(session, "x = myb")[1] == ["mybox"]
    assert "for" in _words(session, "fo")[1]


def test_no_identifiers_inside_a_plain_string(session):
    start, words = _words(session, 'printf("wi')
    assert words == [] and start == len('printf("')


def test_attribute_names_in_attrib(session):
    start, words = _words(session, 'attrib(mybox, "wi')
    assert start == len('attrib(mybox, "')
    # the drawing attributes first, then those the object carries; case does not matter
    assert words == ["width", "WidthCue", "wiggle"]
    assert "HeatWave" in _words(session, 'attrib(mybox, "HEAT')[1]
    # the object argument itself is a name, not an attribute
    assert _words(session, 'attrib("wi')[1] == []


def test_file_names_in_load_and_illustrate(session, tmp_path, monkeypatch):
    (tmp_path / "part.itd").write_text("")
    (tmp_path / "parts").mkdir()
    (tmp_path / "other.ps").write_text("")
    monkeypatch.chdir(tmp_path)
    assert _words(session, 'load("pa')[1] == ["part.itd", "parts/"]
    assert _words(session, 'illustrate(list(mybox), "ot')[1] == ["other.ps"]
    # illustrate("out.ps", ...) draws the display list: a file name first
    assert _words(session, 'illustrate("ot')[1] == ["other.ps"]
    (tmp_path / "parts" / "a.itd").write_text("")
    assert _words(session, 'save("parts/')[1] == ["parts/a.itd"]


def test_completion_after_a_finished_string_and_statement(session):
    # the quote before is closed: back to names
    assert "sphere" in _words(session, 'a = "x"; sph')[1]
    # a comment is not code
    assert _words(session, '# attrib(b, "wi')[1] == []


def test_attribute_and_file_names_in_the_other_builtins_that_take_them(session, tmp_path, monkeypatch):
    assert "width" in _words(session, 'x = getattr(mybox, "wi')[1]
    assert "HeatWave" in _words(session, 'rmattr(mybox, "he')[1]
    (tmp_path / "steps.irs").write_text("")
    (tmp_path / "keep.iws").write_text("")
    monkeypatch.chdir(tmp_path)
    assert _words(session, 'include("st')[1] == ["steps.irs"]
    assert _words(session, 'loadws("ke')[1] == ["keep.iws"]
    assert _words(session, 'x = getattr(mybox, "st')[1] == []     # attributes, not files
