"""Record attributes held by column: the Mapping view, columns, and their round trip."""
from __future__ import annotations

import numpy as np

from irilike.illustrate.polylines import FLAG_HIDDEN, FLAG_SILHOUETTE, FLAG_TRIM_END, FLAG_TRIM_START
from irilike.illustrate.scene import _trim_distances, _widen_flags
from irilike.io.itd import dumps_itd, loads_itd
from irilike.model.geom import POLYLINES, PolyObj
from irilike.model.recattrs import RecordAttrs, column_or_dicts


def _table() -> RecordAttrs:
    return RecordAttrs([(("widenEnd", "trimstart"), np.array([1, 4]), np.array([[2, 0.5], [1, 0.25]])),
                        (("hidden",), np.array([0, 3]), np.array([[1.0], [0.0]]))])


def test_mapping_view_matches_the_dict_shape():
    t = _table()
    assert len(t) == 4 and list(t) == [0, 1, 3, 4]
    assert t[1] == {"widenend": ("widenEnd", 2.0), "trimstart": ("trimstart", 0.5)}
    assert 3 in t and 2 not in t
    assert dict(t) == {0: {"hidden": ("hidden", 1.0)}, 1: t[1], 3: {"hidden": ("hidden", 0.0)},
                       4: {"widenend": ("widenEnd", 1.0), "trimstart": ("trimstart", 0.25)}}
    r, v = t.column("WIDENEND")
    assert r.tolist() == [1, 4] and v.tolist() == [2.0, 1.0]


def test_columns_agree_between_the_two_shapes():
    t = _table()
    for key in ("widenend", "trimstart", "hidden", "absent"):
        a = column_or_dicts(t, key)
        b = column_or_dicts(dict(t), key)
        assert a[0].tolist() == b[0].tolist() and a[1].tolist() == b[1].tolist()


def _polylines(rec_attrs) -> PolyObj:
    v = np.arange(30, dtype=np.float64).reshape(10, 3)
    return PolyObj(POLYLINES, v, np.arange(0, 11, 2), np.arange(10), rec_attrs=rec_attrs)


def test_styling_flags_read_the_same_from_columns_and_dicts():
    t = _table()
    for table in (t, dict(t)):
        p = _polylines(table)
        f = _widen_flags(p)
        assert f.tolist() == [FLAG_HIDDEN, FLAG_TRIM_END, 0, 0, FLAG_TRIM_START]
        e = _trim_distances(p)
        assert e[:, 0].tolist() == [0, 0.5, 0, 0, 0.25] and not e[:, 1].any()
    sil = RecordAttrs([(("silhouette",), np.array([2]), np.array([[1.0]]))])
    assert _widen_flags(_polylines(sil)).tolist() == [0, 0, FLAG_SILHOUETTE, 0, 0]


def test_round_trip_through_a_data_file_keeps_every_value(monkeypatch):
    import irilike.io.itd_polys as itd_polys
    p = _polylines(_table())
    # a small body goes with the others in the batch (attributes as dicts), a big one
    # alone (attributes as columns): the same values either way
    q = loads_itd(dumps_itd(p))[0]
    assert dict(q.rec_attrs) == dict(p.rec_attrs)
    monkeypatch.setattr(itd_polys, "_PLAIN_MIN", 0)
    q = loads_itd(dumps_itd(p))[0]
    assert isinstance(q.rec_attrs, RecordAttrs)
    assert dict(q.rec_attrs) == dict(p.rec_attrs)
    assert np.array_equal(q.verts, p.verts)
    # the same text as the writer makes from plain dicts
    assert dumps_itd(_polylines(dict(_table()))) == dumps_itd(p)
