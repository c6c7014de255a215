"""Styles in the written PostScript and SVG, rendered with Ghostscript and checked by pixels."""
from __future__ import annotations

import re
import xml.dom.minidom
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from illus_raster import ink, rasterize, to_pixel
from irilike.geom.primitives import box, sphere
from irilike.illustrate.options import parse_illustrt, parse_irit2ps
from irilike.illustrate.pipeline import illustrt_stage, render
from irilike.illustrate.postscript import postscript_text
from irilike.illustrate.style import style_drawing
from irilike.illustrate.styletable import parse_dash
from irilike.illustrate.svg import svg_text
from irilike.lang.errors import IritError
from irilike.model.values import IritList
from support import need_gs, need_tool

I4 = np.eye(4)


def _styled(value, iflags: str, pflags: str, unit: bool = False):
    io, _ = parse_illustrt(iflags.split())
    io.unit_matrix = unit
    po, _ = parse_irit2ps(pflags.split())
    d = illustrt_stage(value, io)
    return style_drawing(d.ps, d.styles, po), d, po


def _ops(text: str, op: str) -> list[list[float]]:
    return [[float(v) for v in ln.split()[:-1]] for ln in text.splitlines()
            if ln.endswith(" " + op) and re.match(r"^-?[\d.]", ln)]


def test_width_grows_with_depth_under_d():
    st, _, _ = _styled(sphere([0, 0, 0], 0.8, 16), "-s -l 0.02 -t 0.03", "-W 0.02 -d")
    text = postscript_text(st)
    rows = _ops(text, "L")
    assert len(rows) == len(st.seg_start) > 500
    w = np.array([r[4] for r in rows])
    z = 0.5 * (st.ps.points[st.seg_start, 2] + st.ps.points[st.seg_start + 1, 2])
    assert np.corrcoef(w, z)[0, 1] > 0.99
    assert w.max() <= 0.02 + 1e-6 and np.all(np.array([r[5] for r in rows]) == 0)


def test_grey_falls_with_depth_under_D_and_constant_without():
    st, _, _ = _styled(sphere([0, 0, 0], 0.8, 16), "-s -l 0.02 -t 0.03", "-W 0.02 -D")
    rows = _ops(postscript_text(st), "L")
    g = np.array([r[5] for r in rows])
    z = 0.5 * (st.ps.points[st.seg_start, 2] + st.ps.points[st.seg_start + 1, 2])
    assert np.corrcoef(g, z)[0, 1] < -0.99          # nearer is darker
    assert np.allclose([r[4] for r in rows], 0.02)
    st, _, _ = _styled(sphere([0, 0, 0], 0.8, 16), "-s -l 0.02 -t 0.03", "-W 0.02")
    text = postscript_text(st)
    assert not _ops(text, "L")                          # no per-piece styling at all
    widths = set(re.findall(r"([\d.]+) setlinewidth \d", text))
    assert widths == {"0.020000"}


def test_widen_marks_trimmed_ends_wider():
    far = np.stack([np.linspace(-1, 1, 200), np.zeros(200), np.zeros(200)], axis=1)
    near = np.array([[0, -1, 1.0], [0, 1, 1.0]])
    value = IritList([_poly(far), _poly(near)])
    st, _, _ = _styled(value, "-t 0.1 -a-", "-W 0.01 -d 0 1 -w 0.2 3", unit=True)
    z0 = st.seg_width[st.ps.obj[st.seg_rec] == 0]
    # far line at z = 0: t = eps, so base width is W * eps; next to the cut it is 3 times that
    assert z0.max() / z0.min() == pytest.approx(3.0, rel=0.05)
    # with the grey cue the same ends are darker instead (far line at z = 0.5 here)
    far[:, 2] = 0.5
    value = IritList([_poly(far), _poly(near)])
    st, _, _ = _styled(value, "-t 0.1 -a-", "-W 0.01 -D 0 1 -w 0.2 1.8", unit=True)
    g = st.seg_color[st.ps.obj[st.seg_rec] == 0, 0]
    assert g.max() == pytest.approx(0.5, abs=0.01)      # (1 - 0)(1 - 0.5) away from the cut
    assert g.min() < 0.15                                 # near the cut: 1 - 0.5 * 1.8 = 0.1
    assert np.allclose(st.seg_width, 0.01)


def _poly(pts):
    from irilike.model.geom import PolyObj
    p = PolyObj("polylines", pts, [0, len(pts)], np.arange(len(pts)))
    p.name = f"L{id(p)}"  # (objects of equal names and attributes share a style)
    return p


def test_dash_is_validated_and_written_from_numbers():
    assert parse_dash("[0.01 0.02] 0") == ((0.01, 0.02), 0.0)
    for bad in ("] 0 setdash (x) show", "[0.01 0.02] 0 (x) show", "[a] 0", "[1 2]", 3.0):
        with pytest.raises(IritError):
            parse_dash(bad)
    b = box([0, 0, 0], 1, 1, 1)
    b.set_attr("dash", "[0.01 0.02] 0")
    st, _, _ = _styled(b, "-t 0", "")
    # drawn from numbers; the dashes shortened by the line width (round caps add it back)
    # and the gaps lengthened, the period kept
    import re
    m = re.search(r"([0-9.]+) setlinewidth [0-9.]+ setgray \[([0-9.]+) ([0-9.]+)\] ([0-9.]+) setdash",
                  postscript_text(st))
    assert m is not None
    w, on, off, _ = (float(x) for x in m.groups())
    assert on == pytest.approx(max(0.01 - w, 0.0)) and on + off == pytest.approx(0.03)
    b.set_attr("dash", "] 0 setdash (x) show")
    with pytest.raises(IritError, match="dash"):
        _styled(b, "-t 0", "")
    b.set_attr("dash", "[0.01] 0")
    b.set_attr("gray", "0.5) show")
    with pytest.raises(IritError, match="gray"):
        _styled(b, "-t 0", "")


def test_eps_header_and_tight_bounding_box():
    st, d, po = _styled(box([0, 0, 0], 1, 1, 1), "-t 0.03", "-W 0.02")
    text = postscript_text(st, "cube")
    assert text.startswith("%!PS-Adobe-3.0 EPSF-3.0\n")
    assert "%%Title: cube" in text and "%%Creator:" in text
    bb = [int(v) for v in re.search(r"%%BoundingBox: (.*)", text).group(1).split()]
    from irilike.illustrate.postscript import page_transform
    cx, cy, k = page_transform(po.size)
    xy = st.ps.points[:, :2]
    lo = np.array([cx, cy]) + k * xy.min(axis=0)
    hi = np.array([cx, cy]) + k * xy.max(axis=0)
    half = k * 0.01
    assert bb[0] <= lo[0] - half + 1e-6 and bb[1] <= lo[1] - half + 1e-6
    assert bb[2] >= hi[0] + half - 1e-6 and bb[3] >= hi[1] + half - 1e-6
    assert bb[0] >= lo[0] - half - 3 and bb[2] <= hi[0] + half + 3   # tight: within 3 pt


def test_crossing_renders_with_a_visible_gap(tmp_path: Path):
    gs = need_gs()
    far = np.array([[-0.5, 0, 0.0], [0.5, 0, 0.0]])
    near = np.array([[0, -0.5, 1.0], [0, 0.5, 1.0]])
    value = IritList([_poly(far), _poly(near)])
    io, _ = parse_illustrt("-t 0.05 -a-".split())
    po, _ = parse_irit2ps("-W 0.01".split())
    out = tmp_path / "cross.ps"
    io.unit_matrix = True
    render(value, str(out), io, po)
    img, msgs = rasterize(gs, out)
    assert "Error" not in msgs
    assert ink(img, *to_pixel(0.0, 0.0)) < 100              # the near line is drawn through
    assert ink(img, *to_pixel(-0.25, 0.0)) < 100            # far line present away from the cut
    assert ink(img, *to_pixel(0.25, 0.0)) < 100
    assert ink(img, *to_pixel(-0.03, 0.0), r=0) > 200       # its gap: 0.05 on each side
    assert ink(img, *to_pixel(0.03, 0.0), r=0) > 200
    assert ink(img, *to_pixel(0.0, 0.3)) < 100


def test_points_background_and_clip_render(tmp_path: Path):
    gs = need_gs()
    io, _ = parse_illustrt("-t 0 -p".split())
    io.unit_matrix = True
    po, _ = parse_irit2ps("-W 0.01 -p f 0.05 -b 255 255 255 -B -0.4 -1 0.4 1".split())
    sq = np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0], [-0.5, -0.5, 0]])
    from irilike.model.geom import PolyObj
    poly = PolyObj("polygons", sq[:4], [0, 4], np.arange(4))
    out = tmp_path / "pts.ps"
    render(poly, str(out), io, po)
    img, msgs = rasterize(gs, out)
    assert "Error" not in msgs
    # corners are outside the clip box: no point drawn there; the clipped edges are inside
    assert ink(img, *to_pixel(-0.5, -0.5)) > 200
    assert ink(img, *to_pixel(0.0, -0.5)) < 100
    po2, _ = parse_irit2ps("-W 0.01 -p f 0.05".split())
    render(poly, str(out), io, po2)
    img, _ = rasterize(gs, out)
    assert ink(img, *to_pixel(-0.5 + 0.035, -0.5 + 0.035), r=0) < 100   # inside the full dot


def test_shaded_figure_renders_under_safer(tmp_path: Path):
    gs = need_gs()
    b = box([-0.3, -0.3, -0.3], 0.6, 0.6, 0.6)
    b.set_attr("IllustrtShadeBG", 0.5)
    b.set_attr("tubular", 0.5)
    b.set_attr("rgb", "255,0,0")
    s = sphere([0.2, 0.1, 0.0], 0.4, 10)
    s.set_attr("dash", "[0.02 0.01] 0")
    for pflags in ("-W 0.02 -d -p h 0.03", "-c -W 0.02 -D -p c 0.03", "-W 0.02 -c -i"):
        io, _ = parse_illustrt("-s -l 0.05 -t 0.03 -p".split())
        po, _ = parse_irit2ps(pflags.split())
        out = tmp_path / "fig.ps"
        render(IritList([b, s]), str(out), io, po)
        img, msgs = rasterize(gs, out)
        assert "Error" not in msgs and "error" not in msgs
        assert (img < 128).sum() > 500
        # the shaded copy: mid grey fills the box's interior
        assert ((img > 60) & (img < 200)).sum() > 1000


def test_svg_has_the_same_pieces_and_widths():
    st, _, _ = _styled(sphere([0, 0, 0], 0.8, 12), "-s -l 0.05 -t 0.03 -p", "-W 0.02 -d -p h 0.03")
    text = svg_text(st, "s<1>")
    doc = xml.dom.minidom.parseString(text)
    lines = doc.getElementsByTagName("line")
    assert len(lines) == len(st.seg_start)
    w = np.array([float(e.getAttribute("stroke-width")) for e in lines])
    assert np.allclose(w, st.seg_width, atol=1e-6)
    assert len(doc.getElementsByTagName("circle")) == int(np.sum(st.pt_radius > 0))
    assert doc.getElementsByTagName("title")[0].firstChild.data == "s<1>"
    rows = _ops(postscript_text(st), "L")
    assert np.allclose([r[4] for r in rows], w, atol=1e-5)


def test_constant_width_paths_are_compact():
    st, d, _ = _styled(sphere([0, 0, 0], 0.8, 16), "-l 0.02 -t 0.03", "-W 0.02")
    text = postscript_text(st)
    strokes = sum(1 for ln in text.splitlines() if ln.endswith(" s"))
    assert strokes == int(np.sum(st.ps.is_line()))       # one path per polyline
    assert strokes < st.ps.n_segments() / 5


def test_svg_renders_like_the_postscript(tmp_path: Path):
    import subprocess
    rsvg = need_tool("rsvg-convert", "librsvg2-bin")
    gs = need_gs()
    st, _, _ = _styled(box([0, 0, 0], 1, 1, 1), "-s -l 0.05 -t 0.05 -p", "-W 0.03 -d -p h 0.04")
    svg = tmp_path / "c.svg"
    svg.write_text(svg_text(st))
    ps = tmp_path / "c_svg.ps"
    r = subprocess.run([rsvg, "-f", "ps", "-o", str(ps), str(svg)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    img, msgs = rasterize(gs, ps)
    eps = tmp_path / "c.ps"
    eps.write_text(postscript_text(st))
    img2, _ = rasterize(gs, eps)
    # the same drawing at the same printed size: similar amounts of ink
    a, b = int((img < 128).sum()), int((img2 < 128).sum())
    assert a > 1000 and 0.8 < a / b < 1.25


def test_fixed_point_text_matches_printf():
    from irilike.illustrate.emit import assemble, fixed_matrix, row_matrix
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.normal(0, 3, 2000), [0.0, -0.0, 12345.6789, -0.00004, 0.99999]])
    got = [r.tobytes().decode().strip() for r in fixed_matrix(x, 4)]
    want = ["%.4f" % v for v in x]
    want = [w[1:] if w == "-0.0000" else w for w in want]
    assert got == want
    text = assemble(3, [(np.array([0, 2]), row_matrix([(x[:2], 4), (x[2:4], 5)], " L"))]).decode()
    assert text == "%.4f %.5f L\n%.4f %.5f L\n" % (x[0], x[2], x[1], x[3])


def test_fixed_point_text_every_precision():
    from irilike.illustrate.emit import fixed_matrix
    rng = np.random.default_rng(9)
    x = np.concatenate([rng.normal(0, 50, 500), rng.uniform(-1, 1, 500), [0.0, 999999.0, -999999.0]])
    for d in range(0, 9):
        got = [r.tobytes().decode().strip() for r in fixed_matrix(x, d)]
        want = ["%.*f" % (d, v) for v in np.rint(x * 10 ** d) / 10 ** d]
        want = [w[1:] if w.startswith("-") and float(w) == 0 else w for w in want]
        assert got == want, d


@given(st.lists(st.tuples(st.integers(0, 40), st.sampled_from(["a", "bb  c", "  d", "e f  "])),
                max_size=30),
       st.lists(st.floats(-50, 50, allow_nan=False), max_size=30))
@settings(max_examples=150, deadline=None)
def test_assemble_paths_agree(texts, nums):
    from irilike.illustrate.emit import _assemble_matrix, _assemble_scatter, row_matrix, text_matrix
    n_lines = 80
    pos_t = np.unique([p for p, _ in texts]).astype(np.int64)
    blocks = []
    if len(pos_t):
        blocks.append((pos_t, text_matrix([dict(texts)[int(p)] for p in pos_t])))
    if nums:
        pos_n = 41 + np.arange(len(nums), dtype=np.int64)
        x = np.asarray(nums)
        blocks.append((pos_n, row_matrix([(x, 4), (-x, 2)], " L")))
    if not blocks:
        return
    W = max(m.shape[1] for _, m in blocks)
    a = _assemble_matrix(n_lines, W, blocks)
    b = _assemble_scatter(n_lines, blocks)
    assert a == b
    want = []
    for p in range(n_lines):
        for pos, m in blocks:
            hit = np.flatnonzero(pos == p)
            if len(hit):
                line = " ".join(m[hit[0]].tobytes().replace(b"\0", b"").decode().split())
                if line:
                    want.append(line + "\n")
    assert a.decode() == "".join(want)


def test_text_made_in_chunks_equals_one_pass_with_tubes(monkeypatch, tmp_path):
    """Tubes add their inner pass after the outer one, so a block's lines are not in
    order: the chunked text must still equal the text made in one pass."""
    import irilike.illustrate.emit as emit
    from irilike.model.geom import POLYLINES, PolyObj
    rng = np.random.default_rng(3)
    objs = []
    for k in range(3):
        v = rng.uniform(-0.9, 0.9, (300, 3))
        p = PolyObj(POLYLINES, v, np.arange(0, 301, 3), np.arange(300))
        if k == 1:
            p.set_attr("tubular", 0.5)
            p.set_attr("dash", "[0.01 0.02] 0")
        objs.append(p)
    scene = IritList(objs)
    for flags in ("-W 0.01", "-W 0.01 -d"):
        def text(flags=flags):
            out = tmp_path / "t.ps"
            render(scene, str(out), parse_illustrt([])[0], parse_irit2ps(flags.split())[0])
            return re.sub(r"%%CreationDate.*", "", out.read_text())
        monkeypatch.setattr(emit, "LINE_CHUNK", 1 << 30)
        whole = text()
        monkeypatch.setattr(emit, "LINE_CHUNK", 37)
        assert text() == whole


def test_a_width_attribute_is_the_points_radius():
    # as IRIT's irit2ps does: vertex points are copies of their object and keep its
    # attributes, so its width is their radius (no depth scaling); without one, -p's
    # size follows the depth cue
    b = box([0, 0, 0], 1, 1, 1)
    st, _, _ = _styled(b, "-p -t 0", "-W 0.01 -d -p h 0.02")
    r = st.pt_radius[st.pt_radius > 0]
    assert len(r) == 8 and r.max() > 1.5 * r.min()
    b.set_attr("width", 0.05)
    st, _, _ = _styled(b, "-p -t 0", "-W 0.01 -d -p h 0.02")
    r = st.pt_radius[st.pt_radius > 0]
    assert len(r) == 8 and np.allclose(r, 0.05)
