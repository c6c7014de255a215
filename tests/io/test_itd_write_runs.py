"""Runs of polyline objects written as one body read the same as each written alone."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from irilike.io.itd import dumps_itd, dumps_many_itd, loads_itd
from irilike.model.geom import POLYLINES, PolyObj
from irilike.model.recattrs import RecordAttrs
from irilike.model.values import Point


def _obj(rng: np.random.Generator, i: int, with_attrs: bool) -> PolyObj:
    n = int(rng.integers(1, 5))
    counts = rng.integers(1, 5, size=n)
    off = np.concatenate([[0], np.cumsum(counts)])
    p = PolyObj(POLYLINES, rng.normal(size=(int(off[-1]), 3)), off, np.arange(int(off[-1])))
    p.name = ["BODY", "LID", None][i % 3]
    if i % 2:
        p.set_attr("color", float(i % 7))
    if with_attrs:
        recs = np.flatnonzero(rng.random(n) < 0.6)
        if len(recs):
            p.rec_attrs = RecordAttrs([(("widenend", "trimstart"), recs,
                                        np.column_stack([np.full(len(recs), 3.0), rng.random(len(recs))]))])
    return p


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2 ** 31), st.integers(1, 30))
def test_many_objects_write_as_each_alone(seed, n):
    rng = np.random.default_rng(seed)
    objs: list = [_obj(rng, i, bool(rng.random() < 0.7)) for i in range(n)]
    if n > 3:
        objs.insert(2, Point(1.0, 2.0, 3.0))  # something else in between breaks a run
    text = dumps_many_itd(objs)
    assert text == "".join(dumps_itd(o) for o in objs)
    back = loads_itd(text)
    assert len(back) == len(objs)
