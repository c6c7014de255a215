"""PNG output through Ghostscript: by file name, at -r dpi, the ink of the EPS; a clear
error naming what to install when Ghostscript is missing, and nothing written."""
from __future__ import annotations

import struct
from pathlib import Path

import pytest

from illus_raster import ink_agreement, rasterize_cropped, read_png
from irilike.geom.primitives import box, sphere
from irilike.illustrate.options import parse_illustrt, parse_irit2ps
from irilike.illustrate.pipeline import render
from irilike.illustrate.postscript import postscript_text
from irilike.lang.errors import IritError
from irilike.model.values import IritList
from support import need_gs


def _size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    w, h = struct.unpack(">II", data[16:24])
    return w, h


def _render(out: Path, pflags: str) -> None:
    scene = IritList([box([-0.6, -0.6, -0.2], 0.9, 0.9, 0.4), sphere([0.2, 0.2, 0], 0.45, 10)])
    render(scene, str(out), parse_illustrt("-s -l 0.05 -t 0.04".split())[0],
           parse_irit2ps(pflags.split())[0])


def test_png_by_name_at_the_asked_resolution_with_the_eps_ink(tmp_path: Path):
    gs = need_gs()
    _render(tmp_path / "a.png", "-W 0.02 -d -r 40")
    _render(tmp_path / "b.png", "-W 0.02 -d -r 80")
    wa, ha = _size((tmp_path / "a.png").read_bytes())
    wb, hb = _size((tmp_path / "b.png").read_bytes())
    assert abs(wb - 2 * wa) <= 2 and abs(hb - 2 * ha) <= 2 and wa > 50
    # the same ink as Ghostscript draws from our EPS
    from irilike.illustrate.pipeline import illustrt_stage
    from irilike.illustrate.style import style_drawing
    scene = IritList([box([-0.6, -0.6, -0.2], 0.9, 0.9, 0.4), sphere([0.2, 0.2, 0], 0.45, 10)])
    d = illustrt_stage(scene, parse_illustrt("-s -l 0.05 -t 0.04".split())[0])
    st = style_drawing(d.ps, d.styles, parse_irit2ps("-W 0.02 -d".split())[0])
    eps = tmp_path / "c.eps"
    eps.write_text(postscript_text(st))
    ref = rasterize_cropped(gs, eps, 40)
    img = read_png((tmp_path / "a.png").read_bytes())
    # the PNG is antialiased: compare where any ink is
    ratio, iou = ink_agreement(img, ref, level=250)
    assert 0.9 < ratio < 1.15 and iou > 0.9, (ratio, iou)


def test_png_without_ghostscript_names_what_to_install(tmp_path: Path, monkeypatch):
    import shutil
    real = shutil.which
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None if name == "gs" else real(name, *a, **k))
    with pytest.raises(IritError, match="Ghostscript.*apt-get install ghostscript"):
        _render(tmp_path / "a.png", "-d")
    assert list(tmp_path.iterdir()) == []


def test_bad_resolutions_are_usage_errors():
    from irilike.illustrate.options import UsageError
    for bad in ("0", "-3", "nan", "99999", "x"):
        with pytest.raises(UsageError, match="-r"):
            parse_irit2ps(["-r", bad])
    assert parse_irit2ps(["-r", "300"])[0].dpi == 300
