"""Trimmed surfaces (TRIMSRF) and trivariates (TRIVAR) in data files: read, written
back in IRIT's layout, and read again the same."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.io.itd import dumps_itd, loads_itd
from irilike.lang.errors import IritError
from irilike.model.geom import Curve, Surface, TrimSurface, Trivar
from irilike.model.transform import transform, translate

TRIM = """[OBJECT [color 3] HOLED
    [TRIMSRF
        [SURFACE BSPLINE 3 2 2 2 E3
            [KV 0 0 1 2 2]
            [KV 0 0 1 1]
            [0 0 0] [1 0 0] [2 0 0.5]
            [0 1 0] [1 1 0] [2 1 0.5]
        ]
        [TRIMCRV
            [TRIMCRVSEG [CURVE BSPLINE 2 2 E2 [KV 0 0 1 1] [0 0] [2 0]]]
            [TRIMCRVSEG [CURVE BSPLINE 3 2 E2 [KV 0 0 1 2 2] [2 0] [2 1] [0 1]]]
            [TRIMCRVSEG [CURVE BEZIER 2 E2 [0 1] [0 0]]]
        ]
        [TRIMCRV /* a round hole */
            [TRIMCRVSEG
                [CURVE BSPLINE 4 3 P3
                    [KVP 0 1 2 3 4 5 6 7 8]
                    [1 0.8 0.3 0] [0.7 0.84 0.49 0] [1 1.2 0.7 0] [0.7 0.56 0.21 0]
                ]
            ]
        ]
    ]
]
"""


def test_a_trimmed_surface_reads_with_its_loops_and_round_trips():
    (t,) = loads_itd(TRIM)
    assert isinstance(t, TrimSurface) and t.name == "HOLED" and t.get_attr("color") == 3.0
    assert isinstance(t.surface, Surface) and t.surface.size == (3, 2)
    assert [len(loop) for loop in t.loops] == [3, 1]
    assert t.loops[1][0].periodic and t.loops[1][0].ptype == "P3"
    text = dumps_itd(t)
    assert text.count("[TRIMCRVSEG") == 4 and text.count("[TRIMCRV\n") == 2
    (back,) = loads_itd(text)
    assert back == t and back.name == "HOLED"


def test_a_trivariate_reads_in_u_v_w_order_and_round_trips():
    rng = np.random.default_rng(1)
    pts = rng.normal(size=(4, 3, 2, 3))          # w, v, u
    rows = " ".join(f"[{a!r} {b!r} {c!r}]" for a, b, c in pts.reshape(-1, 3).tolist())
    text = (f"[OBJECT VOL [TRIVAR BSPLINE 2 3 4 2 2 3 E3 [KV 0 0 1 1] [KV 0 0 1 2 2] "
            f"[KVP 0 1 2 3 4 5 6 7 8] {rows}]]")
    (tv,) = loads_itd(text)
    assert isinstance(tv, Trivar) and tv.size == (2, 3, 4) and tv.orders == (2, 2, 3)
    assert np.array_equal(tv.ctlpts, pts) and tv.periodic == (False, False, True)
    (back,) = loads_itd(dumps_itd(tv))
    assert back == tv
    bz = Trivar((2, 2, 2), "E1", np.arange(8.0).reshape(2, 2, 2, 1))
    (b2,) = loads_itd(dumps_itd(bz))
    assert b2 == bz and b2.is_bezier


def test_moving_a_trimmed_surface_moves_its_surface_not_its_loops():
    (t,) = loads_itd(TRIM)
    m = transform(t, translate([0, 0, 2]))
    assert np.allclose(m.surface.ctlpts[..., 2] - t.surface.ctlpts[..., 2], 2)
    assert all(a == b for a, b in zip(m.loops[1], t.loops[1]))


@pytest.mark.parametrize("bad,msg", [
    ("[OBJECT X [TRIMSRF [CURVE BEZIER 2 E2 [0 0] [1 1]]]]", "expected its '\\[SURFACE'"),
    ("[OBJECT X [TRIMSRF [SURFACE BEZIER 2 2 E3 [0 0 0] [1 0 0] [0 1 0] [1 1 0]] [NUMBER 1]]]",
     "expected '\\[TRIMCRV'"),
    ("[OBJECT X [TRIMSRF [SURFACE BEZIER 2 2 E3 [0 0 0] [1 0 0] [0 1 0] [1 1 0]]\n"
     " [TRIMCRV [TRIMCRVSEG [CURVE BEZIER 2 E1 [0] [1]]]]]]", ":2: trimming curve: needs"),
    ("[OBJECT X [TRIVAR BEZIER 2 2 2 E1 [0] [1]]]", "expected 8 control points"),
    ("[OBJECT X [TRIVAR BSPLINE 2 2 2 3 2 2 E1]]", "order is larger"),
])
def test_bad_trimmed_surfaces_and_trivariates_say_where(bad, msg):
    with pytest.raises(IritError, match=msg):
        loads_itd(bad)


def test_curves_of_a_trimming_loop_are_curves():
    (t,) = loads_itd(TRIM)
    assert all(isinstance(c, Curve) for loop in t.loops for c in loop)
