"""Pen-plotter SVG (irit2ps -L): joining keeps every segment and the drawn length, the
ordering shortens the pen-up travel (at least as well as a walk to the nearest end),
a layer per pen that vpype reads with the same length, and the same ink as the EPS."""
from __future__ import annotations

import math
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from illus_raster import crop_to_ink, ink_agreement, rasterize_cropped, read_png
from irilike.geom.primitives import box, sphere
from irilike.illustrate.options import UsageError, parse_illustrt, parse_irit2ps
from irilike.illustrate.pipeline import illustrt_stage, render
from irilike.illustrate.plotter import QUANTUM_MM, join_segments, order_paths, plot_drawing, plotter_svg_text, travel
from irilike.illustrate.postscript import postscript_text
from irilike.illustrate.style import style_drawing
from irilike.lang.errors import IritError
from irilike.model.values import IritList
from support import IN_CI, need_gs, need_tool

SVG = "{http://www.w3.org/2000/svg}"
INK = "{http://www.inkscape.org/namespaces/inkscape}"


def _undirected(a, b) -> set:
    return {tuple(sorted((tuple(x), tuple(y)))) for x, y in zip(a.tolist(), b.tolist()) if x != y}


segs = st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6), st.integers(0, 6), st.integers(0, 6)),
                min_size=1, max_size=60)


@given(segs, st.integers(1, 3))
@settings(max_examples=80, deadline=None)
def test_joining_keeps_every_segment_once_and_the_length(rows, pens):
    s = np.array(rows, dtype=np.int64)
    a, b = s[:, :2], s[:, 2:]
    key = np.arange(len(s)) % pens
    pts, off, pkey = join_segments(a, b, key)
    got = set()
    length = 0.0
    for j in range(len(off) - 1):
        p = pts[off[j]:off[j + 1]]
        assert len(p) >= 2
        assert np.all(np.any(p[1:] != p[:-1], axis=1))          # no zero-length step
        for x, y in zip(p[:-1].tolist(), p[1:].tolist()):
            e = (int(pkey[j]),) + tuple(sorted((tuple(x), tuple(y))))
            assert e not in got                                 # each segment once
            got.add(e)
        length += float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
    want = set()
    for k in range(pens):
        want |= {(k,) + e for e in _undirected(a[key == k], b[key == k])}
    assert got == want
    assert length == pytest.approx(sum(math.dist(e[1], e[2]) for e in want))
    # the fewest open paths there can be: one per two odd-degree points
    deg: dict = {}
    for e in want:
        for v in ((e[0],) + e[1], (e[0],) + e[2]):
            deg[v] = deg.get(v, 0) + 1
    odd = sum(1 for v in deg.values() if v % 2)
    opened = sum(1 for j in range(len(off) - 1) if tuple(pts[off[j]]) != tuple(pts[off[j + 1] - 1]))
    assert 2 * opened == odd


def test_a_grid_joins_into_long_straight_lines():
    # a 10 x 10 grid of unit segments, shuffled and some reversed: 20 straight lines
    rng = np.random.default_rng(2)
    h = [((x, y), (x + 1, y)) for x in range(10) for y in range(11)]
    v = [((x, y), (x, y + 1)) for x in range(11) for y in range(10)]
    s = np.array(h + v)
    s = s[rng.permutation(len(s))]
    flip = rng.random(len(s)) < 0.5
    s[flip] = s[flip][:, ::-1]
    pts, off, _ = join_segments(s[:, 0], s[:, 1])
    assert len(off) - 1 <= 22     # 22 lines; corner and border points pair off
    assert len(pts) - (len(off) - 1) == len(s)


def _nn_reference(s: np.ndarray, e: np.ndarray) -> float:
    """A plain nearest-neighbour walk (either end of a path) from the origin."""
    k = len(s)
    left = set(range(k))
    cur = np.zeros(2)
    total, first = 0.0, True
    while left:
        idx = np.array(sorted(left))
        ds, de = np.hypot(*(s[idx] - cur).T), np.hypot(*(e[idx] - cur).T)
        i = int(np.argmin(np.minimum(ds, de)))
        j = int(idx[i])
        if not first:
            total += min(ds[i], de[i])
        first = False
        cur = e[j] if ds[i] <= de[i] else s[j]
        left.remove(j)
    return total


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ordering_beats_the_nearest_neighbour_walk(seed):
    rng = np.random.default_rng(seed)
    k = 400
    s = rng.uniform(0, 100, (k, 2))
    e = s + rng.normal(0, 2, (k, 2))
    o, r = order_paths(s, e)
    assert sorted(o.tolist()) == list(range(k))
    sp, ep = np.where(r[:, None], e[o], s[o]), np.where(r[:, None], s[o], e[o])
    ours = travel(sp, ep)
    assert ours <= _nn_reference(s, e)
    assert ours < 0.2 * travel(s, e)


def _drawing(pflags: str, iflags: str = "-s -l 0.05 -t 0.04"):
    b = box([-0.6, -0.6, -0.2], 0.9, 0.9, 0.4)
    b.set_attr("rgb", "255,0,0")
    s = sphere([0.25, 0.2, 0.1], 0.45, 10)
    s.set_attr("dash", "[0.04 0.02] 0")
    d = illustrt_stage(IritList([b, s, b]), parse_illustrt(iflags.split())[0])   # b twice: duplicates
    return style_drawing(d.ps, d.styles, parse_irit2ps(pflags.split())[0])


def test_layers_per_pen_with_real_widths_and_the_travel_report():
    pd = plot_drawing(_drawing("-c -W 0.02 -d -L a4 -p h 0.02", "-s -p -l 0.05 -t 0.04"))
    root = ET.fromstring(plotter_svg_text(pd, "t"))
    assert root.get("width") == "210.000mm" and root.get("viewBox") == "0 0 210.000 297.000"
    layers = [g for g in root if g.tag == SVG + "g"]
    assert len(layers) == len(pd.pens) > 1 and all(g.get(INK + "groupmode") == "layer" for g in layers)
    keys = {(g.get("stroke"), g.get("stroke-width")) for g in layers}
    assert len(keys) == len(layers)                        # one layer per distinct pen
    assert {g.get("stroke") for g in layers} >= {"rgb(255,0,0)", "rgb(0,0,0)"}
    assert all(float(g.get("stroke-width")) in (0.13, 0.18, 0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0)
               for g in layers)
    assert all(g.tag == SVG + "path" for lay in layers for g in lay)
    s = pd.stats
    assert s.duplicates > 0 and s.paths < s.pieces / 3
    assert s.travel_after_mm < 0.2 * s.travel_before_mm
    # everything lies on the page
    assert pd.points.min() >= 0 and pd.points[:, 0].max() * QUANTUM_MM <= 210


def test_vpype_sees_the_layers_and_the_drawn_length(tmp_path: Path):
    if IN_CI:
        import vpype  # noqa: F401  (a test dependency: CI must have it)
    else:
        pytest.importorskip("vpype")
    out = tmp_path / "p.svg"
    render(IritList([box([-0.6, -0.6, -0.2], 0.9, 0.9, 0.4), sphere([0.2, 0.2, 0], 0.45, 10)]),
           str(out), parse_illustrt("-s -l 0.05 -t 0.04".split())[0],
           parse_irit2ps("-W 0.02 -d -L a4".split())[0], err=open(tmp_path / "err.txt", "w"))
    note = (tmp_path / "err.txt").read_text()
    m = re.search(r"(\d+) pens?, .* ([\d.]+) mm drawn; pen-up travel ([\d.]+) mm as drawn -> ([\d.]+) mm", note)
    assert m, note
    vpype = Path(sys.executable).with_name("vpype")
    cmd = [str(vpype)] if vpype.exists() else [need_tool("vpype", "vpype (pip)")]
    r = subprocess.run(cmd + ["read", str(out), "stat"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    layers = re.findall(r"^Layer (\d+)", r.stdout, re.M)
    assert len(layers) == int(m.group(1))
    px = float(re.search(r"^  Length: ([\d.e+-]+)", r.stdout.split("Totals")[-1], re.M).group(1)) \
        if "Totals" in r.stdout else sum(float(v) for v in re.findall(r"^  Length: ([\d.e+-]+)", r.stdout, re.M))
    assert px * 25.4 / 96 == pytest.approx(float(m.group(2)), rel=1e-3)
    assert float(m.group(4)) < float(m.group(3))


def test_plotter_svg_draws_the_ink_of_the_eps(tmp_path: Path):
    gs = need_gs()
    rsvg = need_tool("rsvg-convert", "librsvg2-bin")
    # a 0.5 mm pen at the default size: -W 0.5 / 88.9; no depth cue, no dashes
    pflags = f"-W {0.5 / 88.9:.6f} -L tight"
    stl = style_drawing(*(lambda d: (d.ps, d.styles))(illustrt_stage(
        IritList([box([-0.6, -0.6, -0.2], 0.9, 0.9, 0.4), sphere([0.2, 0.2, 0], 0.45, 10)]),
        parse_illustrt("-s -l 0.05 -t 0.04".split())[0])), parse_irit2ps(pflags.split())[0])
    svg = tmp_path / "p.svg"
    svg.write_text(plotter_svg_text(plot_drawing(stl)))
    png = tmp_path / "p.png"
    eps = tmp_path / "p.eps"
    eps.write_text(postscript_text(stl))
    ref = rasterize_cropped(gs, eps, 72)
    r = subprocess.run([rsvg, "-d", "72", "-p", "72", "-b", "white", "-o", str(png), str(svg)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    img = read_png(png.read_bytes())
    assert abs(img.shape[0] - ref.shape[0]) <= 3 and abs(img.shape[1] - ref.shape[1]) <= 3
    ratio, near = ink_agreement(crop_to_ink(img), crop_to_ink(ref), level=250, slack=1)
    assert 0.85 < ratio < 1.15 and near > 0.95, (ratio, near)


def test_plotter_flags_and_names():
    assert parse_irit2ps(["-L", "A3"])[0].plotter == "a3"
    assert parse_irit2ps(["-L", "297x210"])[0].plotter == "297x210"
    for bad in ("a9", "0x10", "axb", ""):
        with pytest.raises(UsageError, match="-L"):
            parse_irit2ps(["-L", bad])
    with pytest.raises(UsageError, match="-L writes plotter SVG"):
        parse_irit2ps(["-L", "a4", "-O", "pdf"])
    with pytest.raises(IritError, match="plotter output"):
        render(box([0, 0, 0], 1, 1, 1), "x.pdf", parse_illustrt([])[0], parse_irit2ps(["-L", "a4"])[0])


def test_a_drawing_larger_than_its_page_is_scaled_to_fit():
    pd = plot_drawing(_drawing("-W 0.01 -s 20 -L a5"))
    assert pd.stats.scale < 1
    xy = pd.points * QUANTUM_MM
    assert xy.min() >= 9.9 and xy[:, 0].max() <= 148 - 9.9 and xy[:, 1].max() <= 210 - 9.9


def test_the_in_memory_renderer_gives_the_plotter_svg_under_L():
    from irilike.illustrate.pipeline import render_bytes
    data = render_bytes(box([0, 0, 0], 1, 1, 1), "svg", parse_illustrt([])[0], parse_irit2ps(["-L", "a4"])[0])
    root = ET.fromstring(data)
    assert root.get("width") == "210.000mm"
    assert [g.get(INK + "groupmode") for g in root if g.tag == SVG + "g"] == ["layer"]
