"""irilike's binary data files (.ibd): exact round trips; IRIT's memory-image .ibd
files and damaged ones are refused by name."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.io import ibd
from irilike.io.itd import load_itd, loads_itd, save_itd
from irilike.lang.errors import IritError
from irilike.model.geom import Curve


def test_round_trip_is_exact_and_smaller(tmp_path):
    rng = np.random.default_rng(3)
    c = Curve(4, "P3", rng.normal(size=(40, 4)) + [3, 0, 0, 0], np.concatenate([[0] * 4, np.arange(1, 37), [37] * 4]))
    c.name = "WIGGLE"
    save_itd(str(tmp_path / "c.ibd"), c)
    save_itd(str(tmp_path / "c.itd"), c)
    (back,) = load_itd(str(tmp_path / "c.ibd"))
    assert back == c and back.name == "WIGGLE"
    assert np.array_equal(back.ctlpts, c.ctlpts)  # exact, not merely close
    assert (tmp_path / "c.ibd").stat().st_size < (tmp_path / "c.itd").stat().st_size
    assert (tmp_path / "c.ibd").read_bytes().startswith(ibd.MAGIC)


def test_foreign_and_damaged_binary_files_are_refused(tmp_path):
    f = tmp_path / "irit.ibd"
    f.write_bytes(b"\x0b\x00\x00\x00" + bytes(200))  # what IRIT's memory image starts like
    with pytest.raises(IritError, match="irit.ibd: a binary data file irilike cannot read"):
        load_itd(str(f))
    g = tmp_path / "bad.ibd"
    g.write_bytes(ibd.MAGIC + b"not zlib")
    with pytest.raises(IritError, match="damaged binary data file"):
        load_itd(str(g))


def test_binary_content_under_another_name_still_loads(tmp_path):
    f = tmp_path / "x.dat"
    f.write_bytes(ibd.pack(b"[OBJECT N [NUMBER 4]]"))
    assert load_itd(str(f)) == [4.0]
    assert loads_itd("[OBJECT N [NUMBER 4]]") == [4.0]
