"""The kernel's output pieces: batched cell streams, drawings as MIME bundles, help lookups."""
from __future__ import annotations

import base64
import shutil
import threading
import time

import pytest

from irilike.kernel.output import SVG_MAX, CellStream, drawing_bundle, help_query, name_at, png_from_eps
from irilike.session import Session


def test_a_burst_of_writes_goes_out_as_few_messages_in_order():
    sent: list[str] = []
    s = CellStream(sent.append, delay=10.0)   # the timer never fires here: drain sends
    for i in range(1000):
        s.write(f"{i}\n")
        s.flush()
    assert sent == []
    s.drain()
    assert sent == ["".join(f"{i}\n" for i in range(1000))]
    s.drain()
    assert len(sent) == 1       # nothing buffered: nothing sent
    with pytest.raises(TypeError):
        s.write(b"bytes")  # type: ignore[arg-type]


def test_output_is_sent_within_the_delay_without_drain():
    sent: list[str] = []
    got = threading.Event()
    s = CellStream(lambda t: (sent.append(t), got.set()), delay=0.02)
    s.write("step 1\n")
    assert got.wait(2.0) and sent == ["step 1\n"]
    s.write("step 2\n")
    time.sleep(0.2)
    assert sent == ["step 1\n", "step 2\n"]


def _box_eps() -> bytes:
    s = Session(load_init=False, preview=False)
    s.run("view(box(point(-0.5, -0.5, -0.5), 1, 1, 1), 1);")
    return s.draw("eps")


@pytest.mark.skipif(shutil.which("gs") is None, reason="needs Ghostscript (Debian ghostscript)")
def test_png_from_eps_through_ghostscript():
    png = png_from_eps(_box_eps())
    assert png is not None and png.startswith(b"\x89PNG")
    assert png_from_eps(b"%!PS-Adobe-3.0 EPSF-3.0\nthis is not postscript\n") is None


def test_png_from_eps_without_ghostscript(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert png_from_eps(_box_eps()) is None


def test_drawing_bundles():
    data, meta = drawing_bundle(b"<svg/>", b"\x89PNG...", "<drawing of a.ps>")
    assert data["image/svg+xml"] == "<svg/>" and base64.b64decode(data["image/png"]) == b"\x89PNG..."
    assert data["text/plain"] == "<drawing of a.ps>" and meta == {}
    data, _ = drawing_bundle(b"<svg/>", None, "t")
    assert set(data) == {"text/plain", "image/svg+xml"}
    # an SVG too large for a notebook server is left out when a PNG stands in for it
    big = b"<svg>" + b" " * SVG_MAX + b"</svg>"
    assert set(drawing_bundle(big, b"\x89PNG", "t")[0]) == {"text/plain", "image/png"}
    assert "image/svg+xml" in drawing_bundle(big, None, "t")[0]


def test_help_queries():
    assert help_query("?sphere") == "sphere" and help_query("sphere?") == "sphere"
    assert help_query("  ??con2 ;\n") == "con2" and help_query("for?") == "for"
    assert help_query("a = sphere?;") is None and help_query("x = 1;") is None and help_query("?") is None


def test_name_at_the_cursor():
    code = "b = sphere(point(0, 0, 0), 1);"
    assert name_at(code, 7) == "sphere" and name_at(code, 10) == "sphere"     # in, just after
    assert name_at(code, 11) == "sphere"                        # right after '(': the call
    assert name_at(code, 13) == "point" and name_at(code, 24) == "point"     # on it, in its call
    assert name_at(code, 27) == "sphere"                       # back in sphere's brackets
    assert name_at(code, 4) == "sphere" and name_at(code, 0) == "b"          # a word starting here
    assert name_at("x = 1 + ", 8) is None and name_at("", 0) is None and name_at("f(1); ", 6) is None
    assert name_at("3.5", 1) is None and name_at("con2 (", 6) == "con2" and name_at("(1, ", 4) is None
