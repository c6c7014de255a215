"""Mistakes a new user makes get a clear error and leave no wrong file behind."""
from __future__ import annotations

import subprocess
import sys

import pytest
from tests.conftest import run

from irilike.lang.errors import IritError


def test_jpeg_output_name_is_refused_and_nothing_written(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(IritError, match=r"cannot write \.jpg files.*PDF.*PNG"):
        run('illustrate(box(point(0, 0, 0), 1, 1, 1), "out.jpg");')
    assert list(tmp_path.iterdir()) == []


def test_pdf_output_name_from_the_command_line_writes_pdf(tmp_path):
    run(f'save("{tmp_path / "c"}", box(point(0, 0, 0), 1, 1, 1));')
    r = subprocess.run([sys.executable, "-m", "irilike", "illustrate", str(tmp_path / "c.itd"),
                        "-o", str(tmp_path / "c.pdf")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "Traceback" not in r.stderr
    assert (tmp_path / "c.pdf").read_bytes().startswith(b"%PDF-1.4")
    r = subprocess.run([sys.executable, "-m", "irilike", "illustrate", str(tmp_path / "c.itd"),
                        "-o", str(tmp_path / "c.gif")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "cannot write .gif" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "c.gif").exists()


def test_load_of_a_script_is_an_error(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.irs").write_text("x = 1;\n")
    with pytest.raises(IritError, match="no IRIT data objects"):
        run('l = load("s.irs");')


def test_view_of_a_number_is_an_error(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(IritError, match="view shows geometry"):
        run("view(19, 1);")
    assert not (tmp_path / "preview.svg").exists()
