"""-w (widen / darken trimmed ends) measured along the whole trimmed polyline, also when
illustrt's -l splits and -s sorts it, and through the illustrt | irit2ps data file."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st_

from irilike.illustrate.itdio import drawing_to_objects, dumps_objects
from irilike.illustrate.options import parse_illustrt, parse_irit2ps
from irilike.illustrate.pipeline import illustrt_stage, irit2ps_scene
from irilike.illustrate.polylines import FLAG_TRIM_END, FLAG_TRIM_START, PolylineSet
from irilike.illustrate.split_sort import TRIM_CARRY, sort_by_depth, split_long
from irilike.illustrate.style import style_drawing
from irilike.io.itd import read_bytes_itd
from irilike.model.geom import PolyObj
from irilike.model.values import IritList


def _poly(pts) -> PolyObj:
    pts = np.asarray(pts, dtype=np.float64)
    p = PolyObj("polylines", pts, [0, len(pts)], np.arange(len(pts)))
    p.name = f"L{id(p)}"  # (objects of equal names and attributes share a style)
    return p


def _scene(z_far: float = 0.0) -> IritList:
    # a far line along x (two points: one long segment) crossed at x = 0 by a near line
    far = np.array([[-1.0, 0.0, z_far], [1.0, 0.0, z_far]])
    near = np.array([[0.0, -1.0, 1.0], [0.0, 1.0, 1.0]])
    return IritList([_poly(far), _poly(near)])


def _styled(value, iflags: str, pflags: str, pipe: bool = False):
    io, _ = parse_illustrt(iflags.split())
    io.unit_matrix = True
    po, _ = parse_irit2ps(pflags.split())
    d = illustrt_stage(value, io)
    if pipe:
        text = dumps_objects(drawing_to_objects(d))
        d = irit2ps_scene(IritList(read_bytes_itd(text.encode("ascii"), "<pipe>")), po)
    return style_drawing(d.ps, d.styles, po)


def _far_segments(st):
    """(distance of each far-line piece's middle from the cut at x = 0, its width, grey)."""
    far = st.ps.obj[st.seg_rec] == 0
    p0 = st.ps.points[st.seg_start[far]]
    p1 = st.ps.points[st.seg_start[far] + 1]
    mid_x = 0.5 * (p0[:, 0] + p1[:, 0])
    return np.abs(mid_x), st.seg_width[far], st.seg_color[far, 0]


@pytest.mark.parametrize("iflags", ["-t 0.1 -a- -l 0.02", "-t 0.1 -a- -s -l 0.02"])
def test_widen_ramp_follows_the_trimmed_polyline_after_split(iflags):
    st = _styled(_scene(), iflags, "-W 0.01 -d 0 1 -w 0.2 3")
    dist, w, _ = _far_segments(st)
    assert len(w) > 40                                  # the far line is in short pieces
    base = w.min()
    # the trimmed ends are at |x| = 0.1; the ramp falls from 3 there to 1 at 0.2 further
    from_end = dist - 0.1
    expect = 1.0 + 2.0 * np.clip(1.0 - from_end / 0.2, 0.0, 1.0)
    assert np.allclose(w / base, expect, rtol=1e-6, atol=1e-6)
    # pieces within the ramp are wider, and more than the one next to the cut
    assert np.sum(w > base * 1.01) >= 18
    assert w.max() / base == pytest.approx(3.0, rel=0.06)


def test_widen_without_split_and_with_split_agree_on_the_ramp():
    a = _styled(_scene(), "-t 0.1 -a-", "-W 0.01 -d 0 1 -w 0.2 3")
    b = _styled(_scene(), "-t 0.1 -a- -s -l 0.001", "-W 0.01 -d 0 1 -w 0.2 3")
    _, wa, _ = _far_segments(a)
    db, wb, _ = _far_segments(b)
    # unsplit: each trimmed half is one segment, its middle 0.45 from the end: no ramp;
    # split very finely, the widest piece sits at the cut
    assert np.allclose(wa, wa[0])
    assert wb.max() / wb.min() == pytest.approx(3.0, rel=0.01)
    assert np.all(db[wb > wb.min() * 1.001] < 0.1 + 0.2 + 1e-3)


def test_darken_ramp_after_split_and_sort():
    st = _styled(_scene(0.5), "-t 0.1 -a- -s -l 0.02", "-W 0.01 -D 0 1 -w 0.2 1.8")
    dist, w, g = _far_segments(st)
    assert np.allclose(w, 0.01)
    assert g.max() == pytest.approx(0.5, abs=1e-6)       # away from the cut
    assert g[dist < 0.125].max() < 0.15                   # next to the cut: darker
    assert np.sum(g < 0.49) >= 18                          # the whole ramp, not one piece


@pytest.mark.parametrize("pflags", ["-W 0.01 -d 0 1 -w 0.2 3", "-W 0.01 -D 0 1 -w 0.2 1.8"])
def test_pipe_draws_the_same_ramp(pflags):
    one = _styled(_scene(0.5), "-t 0.1 -a- -s -l 0.02", pflags)
    two = _styled(_scene(0.5), "-t 0.1 -a- -s -l 0.02", pflags, pipe=True)
    assert one.ps.n_records == two.ps.n_records
    assert np.array_equal(one.seg_width, two.seg_width)
    assert np.array_equal(one.seg_color, two.seg_color)
    assert len(np.unique(one.seg_width if "-d" in pflags else one.seg_color[:, 0])) > 5


@settings(max_examples=40, deadline=None)
@given(st_.lists(st_.floats(-1.0, 1.0), min_size=3, max_size=12),
       st_.floats(0.01, 0.3), st_.sampled_from([0, FLAG_TRIM_START, FLAG_TRIM_END,
                                                  FLAG_TRIM_START | FLAG_TRIM_END]))
def test_split_and_sort_keep_each_piece_s_place_on_its_polyline(zs, tau, flag):
    """For every record after split + sort: the offsets plus its own length equal the
    whole polyline's length, and the start offset is the arc length to its first point."""
    n = len(zs)
    line = np.stack([np.linspace(0.0, 1.0, n), np.zeros(n), np.asarray(zs)], axis=1)
    ps = PolylineSet.from_records([line], flags=flag)
    out = sort_by_depth(split_long(ps, tau))
    total = float(np.sum(np.hypot(np.diff(line[:, 0]), np.diff(line[:, 1]))))
    e = out.end_offsets()
    for i in range(out.n_records):                     # a test loop over a few records
        r = out.record(i)
        own = float(np.sum(np.hypot(np.diff(r[:, 0]), np.diff(r[:, 1]))))
        if flag:
            assert e[i, 0] + own + e[i, 1] == pytest.approx(total, abs=1e-6)
            assert e[i, 0] == pytest.approx(r[0, 0], abs=1e-6)   # x is the arc length here
        # an end's mark stays on the pieces within TRIM_CARRY of that end
        want = flag
        if e[i, 0] > TRIM_CARRY:
            want &= ~FLAG_TRIM_START
        if e[i, 1] > TRIM_CARRY:
            want &= ~FLAG_TRIM_END
        assert out.flags[i] == want
