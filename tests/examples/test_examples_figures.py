"""The paper's figures (examples/fig*.irs): each script runs, every PostScript
file it writes renders with Ghostscript, and each figure shows what its
caption promises, measured on the drawing itself (the PostScript records or
the pipeline's counts)."""
from __future__ import annotations

import dataclasses
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from irilike.illustrate import pipeline
from irilike.illustrate.scene import build_scene
from irilike.illustrate.view import scene_matrix
from irilike.library.setup import new_interpreter
from support import need_gs

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
# the checkout's own stdlib first, whatever copy an installed package points at
STDLIB = REPO / "stdlib"
SCRIPTS = sorted(EXAMPLES.glob("fig*.irs")) + sorted(EXAMPLES.glob("beyond*.irs"))


class Run:
    """One script run: its interpreter, the files it wrote and each render call."""

    def __init__(self, interp, cwd: Path, calls: dict):
        self.interp = interp
        self.cwd = cwd
        self.calls = calls     # output name -> (value, iopts, popts, default_view, Report)

    def ps(self, name: str) -> "PS":
        return PS((self.cwd / name).read_text())


def interpreter():
    interp = new_interpreter()
    interp.echo = False
    interp.state.include_dirs.insert(0, str(STDLIB))
    return interp


def run_script(path: Path, cwd: Path, monkeypatch) -> Run:
    """Run a figure script in-process with ``cwd`` as working directory, recording
    every call of the illustration pipeline."""
    calls: dict = {}
    real = pipeline.render

    def recording(value, out, iopts, popts, default_view=None, **kw):
        rep = real(value, out, iopts, popts, default_view, **kw)
        calls[os.path.basename(out)] = (value, iopts, popts, default_view, rep)
        return rep

    monkeypatch.setattr(pipeline, "render", recording)
    monkeypatch.chdir(cwd)
    interp = interpreter()
    interp.state.include_stack.append(str(path))
    interp.run_text(path.read_text(), str(path))
    return Run(interp, cwd, calls)


_NUM = r"(-?[\d.]+)"
_L = re.compile(rf"^{_NUM} {_NUM} {_NUM} {_NUM} {_NUM} {_NUM} L$", re.M)
_PT = re.compile(rf"^{_NUM} {_NUM} {_NUM} {_NUM} ([FHX])$", re.M)
_WIDTH = re.compile(rf"^{_NUM} setlinewidth", re.M)


class PS:
    """The records of one EPS file as the writer emits them."""

    def __init__(self, text: str):
        self.text = text
        seg = np.array(_L.findall(text), dtype=np.float64).reshape(-1, 6)
        self.seg = seg                      # x0 y0 x1 y1 width grey, drawing order
        self.points = _PT.findall(text)     # (x, y, radius, grey, kind)
        self.widths = {float(w) for w in _WIDTH.findall(text)}

    def seg_lengths(self) -> np.ndarray:
        return np.hypot(self.seg[:, 2] - self.seg[:, 0], self.seg[:, 3] - self.seg[:, 1])


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Every figure script run once, each in its own temporary directory."""
    mp = pytest.MonkeyPatch()
    out = {}
    try:
        for s in SCRIPTS:
            d = tmp_path_factory.mktemp(s.stem)
            key = s.stem.split("_")[0] if s.stem.startswith("fig") else s.stem
            out[key] = run_script(s, d, mp)
            mp.undo()
    finally:
        mp.undo()
    return out


def test_every_figure_has_a_script():
    have = {s.name.split("_")[0] for s in SCRIPTS}
    for n in range(1, 14):
        assert f"fig{n:02d}" in have


def test_every_postscript_renders_with_ghostscript(runs):
    gs = need_gs()
    files = [f for r in runs.values() for f in sorted(r.cwd.glob("*.ps"))]
    assert len(files) == 33
    for f in files:
        head = f.read_text()[:200]
        assert head.startswith("%!PS-Adobe-3.0 EPSF-3.0")
        r = subprocess.run([gs, "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-sDEVICE=nullpage", str(f)],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, (f.name, r.stderr)
        assert "Error" not in r.stdout + r.stderr, f.name


def test_fig01_teapot_width_cue_and_trimming(runs):
    rep = runs["fig01"].calls["fig01.ps"][4]
    assert rep.counts["polylines"] >= 32 * 10      # 5 + 5 isocurves on each of 32 patches
    assert rep.counts["valid"] > 100               # haloed crossings
    assert rep.counts["trimmed"] > 50
    w = runs["fig01"].ps("fig01.ps").seg[:, 4]
    assert len(w) > 1000 and w.max() > 5 * w.min()  # nearer is wider


def test_fig02_width_varies_with_depth_in_a_only(runs):
    a, b = runs["fig02"].ps("fig02a.ps"), runs["fig02"].ps("fig02b.ps")
    assert len(a.seg) > 200
    assert len(np.unique(np.round(a.seg[:, 4], 4))) > 20
    assert a.seg[:, 4].max() > 5 * a.seg[:, 4].min()
    assert len(b.seg) == 0 and b.widths == {0.01}   # plain paths, one width


def test_fig03_unsorted_vs_depth_sorted_grey(runs):
    a, b = runs["fig03"].ps("fig03a.ps"), runs["fig03"].ps("fig03b.ps")
    # the same pieces in both
    assert len(a.seg) == len(b.seg) > 200
    assert np.allclose(np.sort(a.seg[:, 5]), np.sort(b.seg[:, 5]))
    # (b) back to front: farther (lighter) first, so grey never rises along the file
    assert np.all(np.diff(b.seg[:, 5]) <= 1e-4)
    # (a) input order: many darker pieces come before lighter ones
    assert np.sum(np.diff(a.seg[:, 5]) > 1e-3) > 0.1 * len(a.seg)


def test_fig04_grey_depth_cue(runs):
    for name, edges in (("fig04a.ps", 30), ("fig04b.ps", 30)):
        ps = runs["fig04"].ps(name)
        g = ps.seg[:, 5]
        assert g.min() < 0.05 and g.max() > 0.8     # near edges black, far ones pale
        # the pieces together are as long as the solid's 30 edges
        assert ps.seg_lengths().sum() > edges * 0.3


def test_fig05_and_fig08_grey_cue_with_trimming(runs):
    for fig, name in (("fig05", "fig05.ps"), ("fig08", "fig08.ps")):
        rep = runs[fig].calls[name][4]
        ps = runs[fig].ps(name)
        assert ps.seg[:, 5].max() - ps.seg[:, 5].min() > 0.5
        assert rep.counts["valid"] > 20


def test_fig06_isocurves_double_and_far_pieces_vanish(runs):
    r = runs["fig06"]
    names = ["fig06a.ps", "fig06b.ps", "fig06c.ps", "fig06d.ps"]
    iso = [r.calls[n][1].isolines[0] for n in names]
    assert iso == [iso[0] * 2 ** k for k in range(4)]
    lines = [r.calls[n][4].counts["polylines"] for n in names]
    for k in range(3):
        assert lines[k + 1] >= 2 * lines[k] - 2
    # the share of the drawing that lies far away (width under 40 % of the full
    # width) shrinks at every stage: the trimming eats the hidden curves away
    far = []
    for n in names:
        ps = r.ps(n)
        w, ln = ps.seg[:, 4], ps.seg_lengths()
        far.append(ln[w < 0.4 * w.max()].sum() / ln.sum())
    assert all(far[k + 1] < far[k] for k in range(3)), far
    assert far[-1] < 0.85 * far[0], far


def _drawn_length(value, iopts, view) -> float:
    """Projected length of everything illustrt keeps of a scene."""
    ps = pipeline.illustrt_stage(value, iopts, view).ps
    s = ps.segment_starts()
    d = ps.points[s + 1, :2] - ps.points[s, :2]
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def test_fig07_angular_trimming_cuts_more(runs):
    a, b = runs["fig07"].ps("fig07a.ps"), runs["fig07"].ps("fig07b.ps")
    ca, cb = runs["fig07"].calls["fig07a.ps"], runs["fig07"].calls["fig07b.ps"]
    assert not ca[1].angular and cb[1].angular
    valid = ca[4].counts["valid"]
    assert valid == cb[4].counts["valid"] > 10
    delta = ca[1].trim
    full = _drawn_length(ca[0], dataclasses.replace(ca[1], trim=0.0), ca[3])
    gap_a = full - _drawn_length(*ca[0:2], ca[3])
    gap_b = full - _drawn_length(*cb[0:2], cb[3])
    # (a) every crossing takes delta from each side of the far line
    assert gap_a == pytest.approx(2 * delta * valid, rel=0.02)
    # (b) delta / sin(theta): longer at every crossing that is not square,
    # at most the 4 delta clamp
    assert 1.1 * gap_a < gap_b < 4 * gap_a
    # and the written drawings agree
    assert b.seg_lengths().sum() < a.seg_lengths().sum() - 0.5 * (gap_b - gap_a)


def _matched(a: PS, b: PS) -> tuple[np.ndarray, np.ndarray]:
    """Segments of two drawings of the same pieces, matched by coordinates."""
    ka = [tuple(r) for r in np.round(a.seg[:, :4], 4)]
    kb = {tuple(r): i for i, r in enumerate(np.round(b.seg[:, :4], 4))}
    ia = [i for i, k in enumerate(ka) if k in kb]
    ib = [kb[ka[i]] for i in ia]
    return np.array(ia), np.array(ib)


def test_fig09_trimmed_ends_wider_or_darker(runs):
    r = runs["fig09"]
    a, b, c, d = (r.ps(f"fig09{x}.ps") for x in "abcd")
    assert r.calls["fig09a.ps"][4].counts["trimmed"] >= 6   # the rings cross one another
    # (a) vs (c): same pieces; near trimmed ends (a) is wider, never narrower
    ia, ic = _matched(a, c)
    assert len(ia) > 0.9 * len(c.seg)
    ratio = a.seg[ia, 4] / c.seg[ic, 4]
    assert ratio.min() > 0.999 and ratio.max() > 2.0
    assert np.sum(ratio > 1.01) > 20
    # (b) vs (d): darker (smaller grey) near trimmed ends, never lighter
    ib, id_ = _matched(b, d)
    assert len(ib) > 0.9 * len(d.seg)
    dg = d.seg[id_, 5] - b.seg[ib, 5]
    assert dg.min() > -1e-3 and dg.max() > 0.2
    # (c), (d): plain ends: width and grey follow depth only, as in (a) and (b)
    # away from the ends
    assert np.allclose(np.median(ratio), 1.0) and np.allclose(np.median(dg), 0.0)


def test_fig10_hidden_removed_in_a_thin_in_b(runs):
    r = runs["fig10"]
    a, b = r.ps("fig10a.ps"), r.ps("fig10b.ps")
    ra, rb = r.calls["fig10a.ps"][4], r.calls["fig10b.ps"][4]
    assert ra.counts["hidden"] > 0 and ra.counts["removed"] == ra.counts["hidden"]
    assert rb.counts["hidden"] > 0 and rb.counts["removed"] == 0
    thin = r.calls["fig10b.ps"][1].hidden_width
    assert thin == pytest.approx(0.003)
    # (a): no hidden piece is drawn: nothing at the thin width; widths follow depth
    assert not np.any(np.isclose(a.seg[:, 4], thin)) and thin not in a.widths
    assert a.seg[:, 4].max() > 5 * a.seg[:, 4].min()
    # (b): the same visible set plus thin hidden pieces
    tb = np.isclose(b.seg[:, 4], thin)
    assert tb.sum() > 100
    assert b.seg_lengths()[~tb].sum() == pytest.approx(a.seg_lengths().sum(), rel=0.02)


def test_beyond_surface_hidden_lines_and_silhouettes(runs):
    r = runs["beyond_teapot_hidden"]
    ra, rb = r.calls["beyond_a.ps"][4], r.calls["beyond_b.ps"][4]
    a, b = r.ps("beyond_a.ps"), r.ps("beyond_b.ps")
    # the patches occlude each other and themselves: hidden pieces found, (a) drops
    # them all, (b) keeps them thin; silhouettes asked with -S
    assert ra.counts["hidden"] > 100 and ra.counts["removed"] == ra.counts["hidden"]
    assert rb.counts["hidden"] == ra.counts["hidden"] and rb.counts["removed"] == 0
    assert r.calls["beyond_a.ps"][1].silhouettes
    # (widths are depth cued: a few visible pieces happen to be as thin)
    thin = np.isclose(b.seg[:, 4], 0.002)
    assert thin.sum() > 1000 and np.isclose(a.seg[:, 4], 0.002).sum() < 0.05 * thin.sum()
    # the visible sets agree
    assert b.seg_lengths()[~thin].sum() == pytest.approx(a.seg_lengths().sum(), rel=0.02)


def test_beyond_trimmed_surfaces_hide_behind_their_regions_only(runs):
    r = runs["beyond_trimmed"]
    re_, rf = r.calls["beyond_e.ps"][4], r.calls["beyond_f.ps"][4]
    # (e) the tube's front wall hides the ball and the back wall, except at the window
    assert re_.counts["hidden"] > 100 and re_.counts["removed"] == re_.counts["hidden"]
    # (f) the block's hidden edges are kept (grey); pieces seen through the holes are not
    assert rf.counts["hidden"] > 5 and rf.counts["removed"] == 0
    f = r.ps("beyond_f.ps")
    assert len(f.seg) > 200


def test_fig11_visible_molecule_and_thin_trimmed_polyhedron(runs):
    r = runs["fig11"]
    ra, rb = r.calls["fig11a.ps"][4], r.calls["fig11b.ps"][4]
    a, b = r.ps("fig11a.ps"), r.ps("fig11b.ps")
    # (a) the molecule's visible set: hidden pieces found and all removed, width cue
    assert ra.counts["hidden"] > 100 and ra.counts["removed"] == ra.counts["hidden"]
    assert a.seg[:, 4].max() > 3 * a.seg[:, 4].min()
    # (b) hidden lines drawn thin and trimmed at crossings
    assert rb.counts["hidden"] > 20 and rb.counts["removed"] == 0
    assert rb.counts["valid"] > 20 and rb.counts["trimmed"] > 10
    thin = np.isclose(b.seg[:, 4], r.calls["fig11b.ps"][1].hidden_width)
    assert thin.sum() > 50 and (~thin).sum() > 50


def test_fig12_one_point_per_vertex(runs):
    a, b = runs["fig12"].ps("fig12a.ps"), runs["fig12"].ps("fig12b.ps")
    assert len(a.points) == 20 and {p[4] for p in a.points} == {"F"}   # dodecahedron
    assert len(b.points) == 12 and {p[4] for p in b.points} == {"H"}   # icosahedron, hollow
    # sized by depth
    rad = np.array([float(p[2]) for p in b.points])
    assert rad.max() > 2 * rad.min()
    # sorted with the segments: the points sit among the lines, not all at the end
    text = runs["fig12"].ps("fig12b.ps").text
    first_pt = text.index(" H\n")
    assert text.count(" L\n", first_pt) > 0


def test_fig13_heat_waves_and_speed_lines(runs, tmp_path, monkeypatch):
    r = runs["fig13"]
    for name, samples in (("fig13a.ps", 40), ("fig13b.ps", 2)):
        value, iopts, popts, view, rep = r.calls[name]
        m = scene_matrix(value, view)
        sc = build_scene(value, iopts, m, np.random.default_rng(0))
        waves = sc.waves
        assert waves.n_records >= 5
        assert set(waves.counts().tolist()) == {samples}
        if samples == 40:
            # heat waves rise: along the view image of +Z
            up = (np.array([0.0, 0.0, 1.0, 0.0]) @ m)[:3]
            p = waves.points.reshape(-1, 40, 3)
            assert np.all((p[:, -1] - p[:, 0]) @ up > 0)
        else:
            # speed lines are straight and all parallel to the view image of -X
            back = (np.array([-1.0, 0.0, 0.0, 0.0]) @ m)[:3]
            p = waves.points.reshape(-1, 2, 3)
            d = p[:, 1] - p[:, 0]
            cos = d @ back / (np.linalg.norm(d, axis=1) * np.linalg.norm(back))
            assert np.all(cos > 0.999)
    # seeded: a second run writes the same bytes
    again = run_script(EXAMPLES / "fig13_speed.irs", tmp_path, monkeypatch)
    for name in ("fig13a.ps", "fig13b.ps"):
        assert (again.cwd / name).read_bytes() == (r.cwd / name).read_bytes()


def test_stdlib_models_are_what_they_say(runs, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    interp = interpreter()
    interp.run_text('resolution = 12; include("molecule.irs"); include("polyhedron.irs"); '
                    'include("solid.irs"); include("borromean.irs"); include("glass.irs"); '
                    'include("torus.irs"); include("dish.irs"); include("airplane.irs"); '
                    'mv = volume(molecule); pv = volume(polyhedron); sv = volume(solid);')
    st = interp.state
    # the molecule: one solid, more than the carbon sphere, less than all parts apart
    assert 4 / 3 * np.pi * 0.45 ** 3 * 0.9 < st.get("mv") < 4 / 3 * np.pi * (0.45 ** 3 + 4 * 0.28 ** 3) + 1.0
    # three cubes of edge 2/sqrt(3): the union exceeds one cube and is below three
    cube = (2 / np.sqrt(3)) ** 3
    assert cube < st.get("pv") < 3 * cube
    # the block minus its cutters
    assert 0.5 < st.get("sv") < 2 * 1.4 * 1
    assert len(st.get("borromean").items) == 3
    assert st.get("dish").items[1].get_attr("heatwave") is not None
    assert st.get("airplane").get_attr("speedwave") is not None
