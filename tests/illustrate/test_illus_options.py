"""Flag parsing of the two filters: IRIT's letters, defaults and usage errors."""
from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as hst

from irilike.illustrate.options import DEFAULT_WIDTH, UsageError, parse_illustrt, parse_irit2ps, split_flags


def test_illustrt_defaults_are_irits():
    o, files = parse_illustrt([])
    assert o.isolines == (10, 10, 10) and o.samples == 32 and o.poly_opti == 0
    assert not o.sort and not o.split and not o.vertex_points
    assert o.angular and o.trim == 0.03 and o.same_z == 0.03 and files == []


def test_illustrt_flags():
    o, files = parse_illustrt("-s -p -l 0.1 -t 0.05 -I 5:7 -f 1 0.01 -Z 0.1 -M -O -a- in.itd".split())
    assert o.sort and o.vertex_points and o.split and o.max_len == 0.1 and o.trim == 0.05
    assert o.isolines == (5, 7, 5) and o.poly_opti == 1 and o.samples == 0.01
    assert o.same_z == 0.1 and o.draw_mesh and o.open_polys and not o.angular
    assert files == ["in.itd"]
    assert parse_illustrt(["-I", "4"])[0].isolines == (4, 4, 4)


def test_irit2ps_flags():
    o, files = parse_irit2ps("-W 0.05 -d -0.7 1.6 -p h 0.05 -u -".split())
    assert o.width == 0.05 and o.depth_width and o.depth_range == (-0.7, 1.6)
    assert o.point_type == "h" and o.point_size == 0.05 and o.unit_matrix and files == ["-"]
    o, files = parse_irit2ps("-d -p f 0.05 x.itd".split())
    assert o.depth_range is None and files == ["x.itd"]
    o, _ = parse_irit2ps("-D -w 0.1 2 -c -b 10 20 30 -B -1 -1 1 1 -s 5 -i".split())
    assert o.depth_gray and o.widen == (0.1, 2.0) and o.color and o.background == (10, 20, 30)
    assert o.clip == (-1, -1, 1, 1) and o.size == 5 and o.show_internal
    assert parse_irit2ps([])[0].line_width() == DEFAULT_WIDTH
    assert parse_irit2ps(["-W", "-2"])[0].line_width() == pytest.approx(2 * DEFAULT_WIDTH)


@pytest.mark.parametrize("argv", [
    "-q", "-l", "-l x", "-l -1", "-I a:b", "-f 0", "-t -1", "-xyz", "-s-1",
])
def test_illustrt_bad_flags(argv):
    with pytest.raises(UsageError):
        parse_illustrt(argv.split())


@pytest.mark.parametrize("argv", [
    "-d -D", "-w 0.1 2", "-p q 0.1", "-p h", "-b 1 2", "-b 300 0 0", "-B 1 1 0 0", "-W 0",
    "-s 0", "-d 1", "-Q",
])
def test_irit2ps_bad_flags(argv):
    with pytest.raises(UsageError):
        parse_irit2ps(argv.split())


@given(hst.text(alphabet="-abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789. :",
                max_size=40))
def test_parsers_never_raise_anything_but_usage_errors(text):
    for parse in (parse_illustrt, parse_irit2ps):
        try:
            parse(split_flags(text, "x"))
        except UsageError as e:
            assert "\n" not in str(e)


def test_z_lists_every_flag_with_its_setting():
    from irilike.illustrate.options import _ILLUSTRT, _IRIT2PS, describe, parse_illustrt, parse_irit2ps
    o, _ = parse_illustrt(["-s", "-I", "4:5", "-h", "0.003", "-t", "0.05"])
    text = describe(o)
    assert {ln.split()[0] for ln in text.splitlines()} == {"-" + k for k in _ILLUSTRT}
    assert "[4:5]" in text and "[0.003]" in text and "[0.05]" in text
    assert "ours: remove hidden lines  [off]" in text
    o2, _ = parse_irit2ps(["-d", "-W", "0.02", "-p", "h", "0.07"])
    text2 = describe(o2)
    listed = {ln.split()[0] for ln in text2.splitlines() if ln.startswith("  -")}
    assert listed == {"-" + k for k in _IRIT2PS}
    assert "[0.02]" in text2 and "[h 0.07]" in text2
