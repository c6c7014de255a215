"""The illustrt / irit2ps / illustrate subcommands: flags, exit codes, the pipe, IRIT's test data."""
from __future__ import annotations

import io
import re
import sys
from pathlib import Path

import pytest

from illus_raster import rasterize
from irilike.illustrate import cli
from irilike.io.itd import save_itd
from support import need_gs, need_shared_data


def _cube_file(tmp_path: Path) -> Path:
    from irilike.geom.primitives import box, sphere
    from irilike.model.values import IritList
    p = tmp_path / "scene.itd"
    save_itd(str(p), IritList([box([0, 0, 0], 1, 1, 1), sphere([0.5, 0.5, 0.5], 0.7, 12)]))
    return p


@pytest.mark.parametrize("fn,argv", [
    (cli.main_illustrt, ["-q", "X"]), (cli.main_illustrt, ["-l"]), (cli.main_irit2ps, ["-d", "-D", "X"]),
    (cli.main_irit2ps, ["-p", "z", "0.1", "X"]), (cli.main_illustrate, ["X", "--illustrt", "-s -Q"]),
    (cli.main_illustrate, ["X", "--bogus"]), (cli.main_illustrt, []),
])
def test_bad_flags_exit_2_with_one_line_and_no_output(fn, argv, tmp_path, capsys):
    out = tmp_path / "out.ps"
    rc = fn(argv + ["-o", str(out)] if fn is not cli.main_illustrate else argv + ["-o", str(out)])
    assert rc == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()
    assert not list(tmp_path.iterdir())


def test_missing_file_is_exit_1(tmp_path, capsys):
    out = tmp_path / "o.ps"
    assert cli.main_illustrate([str(tmp_path / "nope.itd"), "-o", str(out)]) == 1
    assert not out.exists()
    assert "nope.itd" in capsys.readouterr().err


def test_an_unwritable_output_names_the_file_asked_for(tmp_path, capsys):
    out = tmp_path / "no" / "such" / "o.ps"
    assert cli.main_illustrate([str(_cube_file(tmp_path)), "-o", str(out)]) == 1
    err = capsys.readouterr().err.strip()
    assert err == f"illustrate: cannot write '{out}': No such file or directory"


def test_pipe_draws_what_the_one_process_command_draws(tmp_path, monkeypatch, capsys):
    src = _cube_file(tmp_path)
    mid = tmp_path / "mid.itd"
    assert cli.main_illustrt(["-s", "-p", "-l", "0.05", "-t", "0.04", "-o", str(mid), str(src)]) == 0
    text = mid.read_text()
    assert "VIEW_MAT" in text and "POLYLINE" in text and "POINTLIST" in text
    # irit2ps reading it from stdin ('-')
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(mid.read_bytes())))
    pipe_ps = tmp_path / "pipe.ps"
    assert cli.main_irit2ps(["-W", "0.03", "-d", "-w", "0.05", "2", "-p", "h", "0.03", "-u",
                             "-o", str(pipe_ps), "-"]) == 0
    one_ps = tmp_path / "one.ps"
    assert cli.main_illustrate([str(src), "-o", str(one_ps), "--illustrt", "-s -p -l 0.05 -t 0.04",
                                "--irit2ps", "-W 0.03 -d -w 0.05 2 -p h 0.03 -u"]) == 0
    def strip(t):
        return re.sub(r"%%(Title|CreationDate).*", "", t)
    assert strip(pipe_ps.read_text()) == strip(one_ps.read_text())


def test_svg_by_name_and_verbose_counts(tmp_path, capsys):
    src = _cube_file(tmp_path)
    out = tmp_path / "x.svg"
    assert cli.main_illustrate([str(src), "-o", str(out), "-m", "--illustrt", "-t 0.03",
                                "--irit2ps", "-d"]) == 0
    assert out.read_text().startswith("<?xml")
    err = capsys.readouterr().err
    for word in ("scene", "halo", "style", "write", "segments", "crossings", "valid"):
        assert word in err


IRIT_RUNS = [
    ("il_sold1.itd", "-s -p -l 0.1 -t 0.05", "-W 0.05 -d -0.7 1.6 -p h 0.05 -u"),
    ("il_icsdr.itd", "-s -l 0.02 -t 0.05", "-W 0.05 -d -p f 0.05 -u"),
    ("il_wiggl.itd", "-f 0 50 -s -l 0.1 -t 0.04 -I 7", "-W 0.05 -d -0.484594 0.733363 -p h 0.07 -u"),
    ("il_dish.itd", "-f 0 64 -l 0.1", "-u -d -W 0.01"),
]


@pytest.mark.parametrize("name,iflags,pflags", IRIT_RUNS)
def test_irit_test_script_pipelines_render(name, iflags, pflags, tmp_path):
    data = need_shared_data()
    gs = need_gs()
    mid = tmp_path / "mid.itd"
    assert cli.main_illustrt(iflags.split() + ["-o", str(mid), str(data / name)]) == 0
    out = tmp_path / "out.ps"
    assert cli.main_irit2ps(pflags.split() + ["-o", str(out), str(mid)]) == 0
    img, msgs = rasterize(gs, out)
    assert "rror" not in msgs
    dark = int((img < 128).sum())
    assert dark > 2000          # a real drawing, not an empty page
    widths = [float(m) for m in re.findall(r" ([\d.]+) [\d.]+ L$", out.read_text(), re.M)]
    assert len(widths) > 100 and max(widths) > 3 * min(widths)   # depth cued widths


def test_pipe_keeps_the_colours_of_heat_waves_and_greys_in_colour(tmp_path, monkeypatch):
    """Decorations inherit their object's colour through illustrt's data file too, and an
    object with a grey but no colour stays grey in colour output (-c)."""
    from irilike.geom.primitives import box
    from irilike.model.values import IritList
    b = box([-0.3, -0.3, -0.3], 0.6, 0.6, 0.3)
    b.set_attr("rgb", "0,0,255")
    b.set_attr("HeatWave", "0.45,0.5,0.1,0.2,0.08,0.006")
    g = box([0.4, 0.4, 0.0], 0.3, 0.3, 0.3)
    g.set_attr("gray", 0.5)
    src = tmp_path / "s.itd"
    save_itd(str(src), IritList([b, g]))
    mid = tmp_path / "mid.itd"
    assert cli.main_illustrt(["-s", "-l", "0.1", "-o", str(mid), str(src)]) == 0
    pipe_ps, one_ps = tmp_path / "pipe.ps", tmp_path / "one.ps"
    assert cli.main_irit2ps(["-u", "-d", "-c", "-W", "0.01", "-o", str(pipe_ps), str(mid)]) == 0
    assert cli.main_illustrate([str(src), "-o", str(one_ps), "--illustrt", "-s -l 0.1",
                                "--irit2ps", "-d -c -W 0.01"]) == 0
    def colours(p):
        return sorted(set(re.findall(r"([0-9.]+ [0-9.]+ [0-9.]+) K$", p.read_text(), re.M)))
    assert colours(pipe_ps) == colours(one_ps) == ["0.0000 0.0000 1.0000", "0.5000 0.5000 0.5000"]


def test_irit2ps_on_an_empty_pipe_says_so(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"")))
    out = tmp_path / "o.ps"
    assert cli.main_irit2ps(["-o", str(out), "-"]) == 1
    assert "standard input holds no objects" in capsys.readouterr().err
    assert not out.exists()
