"""iritstate("InterCrv", on): Booleans give their intersection curves as polylines."""
from __future__ import annotations

import numpy as np
from tests.compat.compat_helpers import run_vars

from irilike.geom import booleans as boo
from irilike.geom import polyops
from irilike.geom import primitives as prim
from irilike.model.geom import POLYGONS, POLYLINES


def test_sphere_box_curve_is_one_closed_circle():
    c = boo.intersection_curves(prim.sphere((0, 0, 0), 1, 32), prim.box((0, -2, -2), 4, 4, 4))
    assert c.kind == POLYLINES and c.n_records == 1
    pts = c.verts[c.index]
    assert np.allclose(pts[0], pts[-1])                    # a closed loop
    assert np.allclose(pts[:, 0], 0, atol=1e-12)           # in the plane x = 0
    assert np.allclose(np.linalg.norm(pts, axis=1), 1, atol=1e-9)  # on the sphere's equator


def test_disjoint_operands_give_no_curve():
    c = boo.intersection_curves(prim.box((0, 0, 0), 1, 1, 1), prim.box((3, 0, 0), 1, 1, 1))
    assert c.kind == POLYLINES and c.n_records == 0


def test_script_state_switches_and_restores():
    out, v = run_vars(
        'b1 = box(vector(-3, -2, -1), 6, 4, 2);\n'
        'b2 = box(vector(-4, -3, -2), 2, 2, 4);\n'
        'old = iritstate("intercrv", true);\n'
        'crv = b2 * b1;\n'
        'dummy = iritstate("intercrv", old);\n'
        'sld = b2 * b1;\n'
        'printf("%d %d\\n", list(thisobj("crv") == poly_type, sizeof(sld)));\n',
        "crv", "sld")
    crv, sld = v["crv"], v["sld"]
    assert crv.kind == POLYLINES and crv.n_records == 1
    # the corner of b2 sticking into b1: a closed 6-sided loop on b1's boundary
    pts = crv.verts[crv.index]
    assert np.allclose(pts[0], pts[-1])
    lo, hi = np.array([-3, -2, -1]), np.array([-2, -1, 1])
    assert np.all(pts >= lo - 1e-12) and np.all(pts <= hi + 1e-12)   # inside b1 * b2
    on_b1 = np.isclose(np.abs(pts[:, 0]), 3) | np.isclose(np.abs(pts[:, 1]), 2) | np.isclose(np.abs(pts[:, 2]), 1)
    assert on_b1.all()
    # the six corners of the loop, each once
    assert len(np.unique(np.round(pts[:-1], 9), axis=0)) == len(pts) - 1 >= 6
    assert sld.kind == POLYGONS
    assert abs(polyops.volume(sld) - 2.0) < 1e-9   # [-3, -2] x [-2, -1] x [-1, 1]
    assert out.split()[0] == "1"   # the curves are a polygonal (polyline) object
