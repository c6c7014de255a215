"""The PDF writer: structure (qpdf), the same look as the EPS (Ghostscript and poppler
draw the same ink), widths and colours as numbers, and the ways to ask for PDF."""
from __future__ import annotations

import re
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

from illus_raster import ink_agreement, rasterize_cropped, read_pnm
from irilike.geom.primitives import box, sphere
from irilike.illustrate import cli
from irilike.illustrate.options import parse_illustrt, parse_irit2ps
from irilike.illustrate.pdf import UNIT, page_box, pdf_bytes
from irilike.illustrate.pipeline import illustrt_stage, render_bytes
from irilike.illustrate.postscript import postscript_text
from irilike.illustrate.style import style_drawing
from irilike.model.values import IritList
from support import need_gs, need_tool


def _styled(value, iflags: str, pflags: str):
    io, _ = parse_illustrt(iflags.split())
    po, _ = parse_irit2ps(pflags.split())
    d = illustrt_stage(value, io)
    return style_drawing(d.ps, d.styles, po)


def _scene():
    b = box([-0.7, -0.7, -0.3], 0.9, 0.9, 0.6)
    b.set_attr("rgb", "255,0,0")
    s = sphere([0.25, 0.2, 0.1], 0.5, 12)
    s.set_attr("dash", "[0.03 0.02] 0")
    return IritList([b, s])


def streams(data: bytes) -> list[bytes]:
    """Every stream of a PDF, decompressed where it says FlateDecode."""
    out = []
    for m in re.finditer(rb"<<([^>]*)>>\nstream\n", data):
        n = int(re.search(rb"/Length (\d+)", m.group(1)).group(1))
        body = data[m.end():m.end() + n]
        out.append(zlib.decompress(body) if b"/FlateDecode" in m.group(1) else body)
    return out


def test_pdf_is_valid_compressed_and_as_tight_as_the_eps(tmp_path: Path):
    qpdf = need_tool("qpdf", "qpdf")
    st = _styled(_scene(), "-s -p -l 0.05 -t 0.04", "-c -W 0.02 -d -p h 0.03")
    data = pdf_bytes(st, "scene (1)")
    path = tmp_path / "s.pdf"
    path.write_bytes(data)
    r = subprocess.run([qpdf, "--check", str(path)], capture_output=True, text=True)
    assert r.returncode == 0 and "No syntax or stream encoding errors" in r.stdout, r.stdout + r.stderr
    bb = [int(v) for v in re.search(r"%%BoundingBox: (.*)", postscript_text(st)).group(1).split()]
    box_ = [float(v) for v in re.search(rb"/MediaBox \[([^\]]*)\]", data).group(1).split()]
    assert box_ == [0, 0, bb[2] - bb[0], bb[3] - bb[1]]
    assert page_box(st)[0] == tuple(bb)
    content = streams(data)[0]
    assert b"/FlateDecode" in data and len(content) > 3 * len(data) / 2
    # the title is inert hex text
    assert b"/Title <FEFF" in data and b"scene (1)" not in data


def test_pdf_widths_and_colours_are_the_styles():
    st = _styled(sphere([0, 0, 0], 0.8, 12), "-s -l 0.05 -t 0.03", "-W 0.02 -d")
    text = streams(pdf_bytes(st))[0].decode("ascii")
    # each cued segment: [width w] x0 y0 m x1 y1 l S, the width only where it changes
    rows = [ln.split() for ln in text.splitlines() if ln.endswith(" l S")]
    assert len(rows) == len(st.seg_start)
    widths, w = [], None
    for r in rows:
        if r[1] == "w":
            w = float(r[0])
        widths.append(w)
    assert np.allclose(np.array(widths) / UNIT, st.seg_width, atol=1e-5)
    xy = np.array([[float(v) for v in r[-7:-5]] for r in rows]) / UNIT
    assert np.allclose(xy, st.ps.points[st.seg_start, :2], atol=1e-4)
    assert text.count(" G") <= 2       # one grey for every cued segment: set once


def test_pdf_draws_the_ink_of_the_eps(tmp_path: Path):
    gs = need_gs()
    st = _styled(_scene(), "-s -p -l 0.05 -t 0.04", "-W 0.02 -d -p h 0.03")
    eps = tmp_path / "s.eps"
    eps.write_text(postscript_text(st))
    pdf = tmp_path / "s.pdf"
    pdf.write_bytes(pdf_bytes(st))
    a = rasterize_cropped(gs, eps, 100)
    b = rasterize_cropped(gs, pdf, 100)
    assert a.shape == b.shape and (a < 128).sum() > 3000
    ratio, iou = ink_agreement(b, a)
    assert 0.99 < ratio < 1.01 and iou > 0.99, (ratio, iou)
    # poppler reads it too, and sees the same drawing
    pdftoppm = need_tool("pdftoppm", "poppler-utils")
    r = subprocess.run([pdftoppm, "-r", "100", "-gray", "-aa", "no", "-aaVector", "no", str(pdf),
                        str(tmp_path / "pop")], capture_output=True, text=True)
    assert r.returncode == 0 and not r.stderr.strip(), r.stderr
    c = read_pnm(next(tmp_path.glob("pop*.pgm")).read_bytes())
    ratio, iou = ink_agreement(c, a)
    assert 0.9 < ratio < 1.1 and iou > 0.85, (ratio, iou)


@pytest.mark.parametrize("pflags", ["-W 0.02", "-c -W 0.02 -D -p f 0.03", "-W 0.01 -d -p c 0.03 -b 200 200 255",
                                    "-W 0.02 -B -0.5 -0.5 0.5 0.4"])
def test_pdf_and_eps_agree_in_every_style(tmp_path: Path, pflags: str):
    gs = need_gs()
    scene = _scene()
    scene.items[1].set_attr("tubular", 0.5)
    scene.items[0].set_attr("IllustrtShadeBG", 0.6)      # a grey filled copy behind
    st = _styled(scene, "-s -p -l 0.05 -t 0.04", pflags)
    assert np.any(st.mode == 3)
    eps = tmp_path / "s.eps"
    eps.write_text(postscript_text(st))
    pdf = tmp_path / "s.pdf"
    pdf.write_bytes(pdf_bytes(st))
    a = rasterize_cropped(gs, eps, 72)
    b = rasterize_cropped(gs, pdf, 72)
    ratio, iou = ink_agreement(b, a, level=200)
    assert 0.99 < ratio < 1.01 and iou > 0.98, (pflags, ratio, iou)


def test_pdf_by_name_flag_and_in_memory(tmp_path: Path, monkeypatch, capsys):
    from irilike.io.itd import save_itd
    src = tmp_path / "b.itd"
    save_itd(str(src), IritList([box([0, 0, 0], 1, 1, 1)]))
    out = tmp_path / "b.pdf"
    assert cli.main_illustrate([str(src), "-o", str(out), "--irit2ps", "-d"]) == 0
    assert out.read_bytes().startswith(b"%PDF-1.4") and out.read_bytes().rstrip().endswith(b"%%EOF")
    # irit2ps writes PostScript to stdout unless -O pdf says otherwise
    assert cli.main_irit2ps([str(src)]) == 0
    assert capsys.readouterr().out.startswith("%!PS-Adobe")
    import io as _io
    import sys
    buf = _io.BytesIO()
    monkeypatch.setattr(sys, "stdout", _io.TextIOWrapper(buf))
    assert cli.main_irit2ps(["-O", "pdf", str(src)]) == 0
    sys.stdout.flush()
    assert buf.getvalue().startswith(b"%PDF-1.4")
    monkeypatch.undo()
    # a name and -O that disagree, and an unknown format, are errors that write nothing
    assert cli.main_irit2ps(["-O", "pdf", "-o", str(tmp_path / "x.svg"), str(src)]) == 1
    assert cli.main_irit2ps(["-O", "gif", str(src)]) == 2
    assert not (tmp_path / "x.svg").exists()
    data = render_bytes(box([0, 0, 0], 1, 1, 1), "pdf", parse_illustrt([])[0], parse_irit2ps([])[0])
    assert data.startswith(b"%PDF-1.4") and b"/FlateDecode" in data


def test_pdf_of_an_empty_drawing_is_a_valid_blank_page(tmp_path: Path):
    qpdf = need_tool("qpdf", "qpdf")
    st = _styled(IritList([]), "", "")
    p = tmp_path / "e.pdf"
    p.write_bytes(pdf_bytes(st))
    r = subprocess.run([qpdf, "--check", str(p)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_far_points_keep_their_place_in_a_coarser_unit(tmp_path: Path):
    """A drawing reaching 500 view units out (allowed, far off the page) still writes
    every coordinate right: the content unit grows instead of numbers clipping."""
    from irilike.illustrate.pdf import content_unit
    from irilike.model.geom import POLYLINES, PolyObj
    pts = np.array([[-500.0, 0.0, 0.0], [0.0, 0.3, 0.0], [500.0, 0.0, 0.0]])
    p = PolyObj(POLYLINES, pts, np.array([0, 3]), np.arange(3))
    io, _ = parse_illustrt([])
    io.unit_matrix = True
    d = illustrt_stage(p, io)
    st = style_drawing(d.ps, d.styles, parse_irit2ps(["-W", "0.5"])[0])
    u = content_unit(st)
    assert u == UNIT / 10
    text = streams(pdf_bytes(st))[0].decode("ascii")
    nums = [[float(v) / u for v in ln.split()[:2]] for ln in text.splitlines()
            if ln.endswith((" m", " l", " l S"))]
    assert np.allclose(nums, pts[:, :2], atol=1e-3)
    assert content_unit(_styled(_scene(), "", "")) == UNIT


def test_whole_number_text_matches_printf_with_and_without_leading_zeros():
    from irilike.illustrate.emit import int_matrix
    rng = np.random.default_rng(4)
    x = np.concatenate([rng.uniform(-99999, 99999, 3000), rng.normal(0, 3, 500), [0.0, -0.4, 0.6, -7.5, 1e7]])
    want = [("%d" % v).replace("-0", "0") if v == 0 else "%d" % v for v in np.rint(x)]
    aligned = [r.tobytes().replace(b"\0", b"").decode().strip() for r in int_matrix(x, 0)]
    assert aligned == want
    padded = [r.tobytes().replace(b"\0", b"").decode() for r in int_matrix(x, 0, zeros=True)]
    assert [int(t) for t in padded] == [int(w) for w in want]
    assert len({len(r) for r in int_matrix(x, 0, zeros=True)}) == 1
