"""Progress lines (lang/progress.py): nothing without a stream, the line's parts, the
erasing of the line before other output."""
from __future__ import annotations

import io
import time

import pytest

from irilike.lang import progress


@pytest.fixture()
def terminal():
    stream = io.StringIO()
    progress.set_stream(stream)
    try:
        yield stream
    finally:
        progress.set_stream(None)


def test_no_stream_no_task():
    assert not progress.enabled()
    assert progress.task("boolean", total=3) is progress.QUIET
    with progress.task("x") as t:
        t.advance()
        t.rename("y")
        assert progress.line() == ""


def test_the_line_names_the_stage_counts_and_time(terminal):
    with progress.task("running") as outer:
        assert progress.line(outer.t0 + 1.0).startswith("running")
        with progress.task("tessellate", total=4) as t:
            t.advance(3)
            line = progress.line(outer.t0 + 3.25)
    assert line.startswith("tessellate [###############.....]  75% (3/4)") and line.endswith("3.2 s")
    with progress.task("running") as outer, progress.task("boolean", probe=lambda: 0.5):
        assert "boolean [##########..........]  50%" in progress.line(outer.t0)


def test_the_drawer_shows_work_past_two_seconds_and_erases_it(terminal, monkeypatch):
    monkeypatch.setattr(progress, "SHOW_AFTER", 0.2)
    monkeypatch.setattr(progress, "INTERVAL", 0.05)
    with progress.task("load: objects", total=10) as t:
        t.advance(5)
        time.sleep(0.6)
        shown = terminal.getvalue()
    assert "\rload: objects [##########..........]  50% (5/10)" in shown
    assert terminal.getvalue().endswith("\r\x1b[K")   # erased when the work ends
    with progress.task("quick"):
        pass
    assert "quick" not in terminal.getvalue()          # short work draws nothing


def test_output_through_clearing_erases_the_line_first(terminal, monkeypatch):
    monkeypatch.setattr(progress, "SHOW_AFTER", 0.0)
    monkeypatch.setattr(progress, "INTERVAL", 0.05)
    out = progress.Clearing(terminal)
    with progress.task("running"):
        time.sleep(0.3)
        out.write("hello\n")
        text = terminal.getvalue()
    assert text.endswith("\r\x1b[Khello\n") and "running" in text
