"""Dashes that hold up: the pattern runs on through splitting and sorting, and wide
lines keep their gaps, in PostScript and in SVG (measured in rasters)."""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from illus_raster import rasterize
from support import need_gs, need_tool, run

DPI = 300
UNIT_PX = 7.0 / 2.0 * DPI          # the [-1, 1] square spans 7 inches


def _runs(img: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lengths of the ink runs and of the gaps between them along the inkiest row."""
    dark = img < 128
    row = int(np.argmax(dark.sum(axis=1)))
    band = dark[max(row - 1, 0):row + 2].any(axis=0)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], band.astype(np.int8), [0]])))
    starts, stops = edges[0::2], edges[1::2]
    return stops - starts, starts[1:] - stops[:-1]


def _draw(tmp_path: Path, fmt: str, src: str, flags: str, pflags: str) -> np.ndarray:
    gs = need_gs()
    out = tmp_path / f"d.{fmt}"
    run(src + f'illustrate(list(view_mat, l, b), "{out}", "{flags}", "{pflags}");')
    if fmt == "svg":
        rsvg = need_tool("rsvg-convert", "librsvg2-bin")
        ps = tmp_path / "d_svg.ps"
        r = subprocess.run([rsvg, "-f", "ps", "-o", str(ps), str(out)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        out = ps
    img, _ = rasterize(gs, out, DPI)
    return img


LINE = ('view_mat = rotx(0);\n'
        'l = poly(list(point(-0.8, 0, 0), point(0.8, 0, 0)), 1);\n')


@pytest.mark.parametrize("fmt", ["ps", "svg"])
@pytest.mark.parametrize("cue", ["", "-d"])
def test_a_split_dashed_line_keeps_its_pattern(tmp_path, fmt, cue):
    # 0.02-long pieces, a 0.04 dash and a 0.03 gap, a line 0.02 wide: before, every piece
    # restarted the pattern (a solid line) and the round caps closed the gaps
    src = LINE + 'attrib(l, "dash", "[0.04 0.03] 0");\nb = point(5, 5, 5);\n'
    dash, gap = _runs(_draw(tmp_path, fmt, src, "-s -l 0.02 -t 0", f"-W 0.02 {cue}"))
    assert len(dash) >= 20                           # 1.6 / 0.07 = 22 periods
    inner_d, inner_g = dash[1:-1] / UNIT_PX, gap / UNIT_PX
    assert np.all(np.abs(inner_d - 0.04) < 0.004), inner_d
    assert np.all(np.abs(inner_g - 0.03) < 0.004), inner_g
    period = (dash[1:-1] + gap[1:]) / UNIT_PX
    assert period.std() < 0.002


@pytest.mark.parametrize("fmt", ["ps", "svg"])
def test_hidden_dashes_scale_with_the_width(tmp_path, fmt):
    # the middle of the line passes behind a box: drawn dashed, in a pattern five times
    # the thin line's (0.1 on, 0.075 off) since the line is five times as wide
    src = (LINE + 'attrib(l, "hidden", "dashed");\n'
           'b = box(point(-0.5, -0.3, 0.2), 1, 0.6, 0.3);\n')
    img = _draw(tmp_path, fmt, src, "-H -s -l 0.02 -t 0", "-W 0.02")
    dash, gap = _runs(img)
    # the visible ends run into the box's outline; between them the hidden dashes
    mid_d = dash[1:-1] / UNIT_PX
    mid_g = gap[1:-1] / UNIT_PX
    assert len(mid_d) >= 5
    assert np.all(np.abs(mid_d[1:-1] - 0.1) < 0.006), mid_d
    assert np.all(np.abs(mid_g[1:-1] - 0.075) < 0.006), mid_g


def test_the_pipe_carries_the_dash_phase(tmp_path):
    # illustrt's data file holds each dashed piece's phase (dashphase): irit2ps draws
    # what the one-process command draws
    from irilike.illustrate import cli
    run(LINE + 'attrib(l, "hidden", "dashed");\nl2 = poly(list(point(-0.8, -0.5, 0), '
        'point(0.8, -0.5, 0)), 1);\nattrib(l2, "dash", "[0.04 0.03] 0");\n'
        f'b = box(point(-0.5, -0.3, 0.2), 1, 0.6, 0.3);\nsave("{tmp_path / "scene"}", list(view_mat, l, l2, b));')
    src = tmp_path / "scene.itd"
    mid = tmp_path / "mid.itd"
    assert cli.main_illustrt(["-H", "-s", "-l", "0.02", "-t", "0", "-o", str(mid), str(src)]) == 0
    assert "dashphase" in mid.read_text()
    pipe, one = tmp_path / "pipe.ps", tmp_path / "one.ps"
    assert cli.main_irit2ps(["-W", "0.02", "-d", "-u", "-o", str(pipe), str(mid)]) == 0
    assert cli.main_illustrate([str(src), "-o", str(one), "--illustrt", "-H -s -l 0.02 -t 0",
                                "--irit2ps", "-W 0.02 -d"]) == 0

    def body(p: Path) -> list[str]:
        return [ln for ln in p.read_text().splitlines() if not ln.startswith("%%")]
    assert body(pipe) == body(one)
    assert sum(" LD" in ln for ln in body(one)) > 40
