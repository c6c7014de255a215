"""Hidden lines of surfaces whose sheets face each other (a cup's walls, a tube's),
of surfaces inside surfaces and inside and around polygonal solids, in orthographic
and perspective views, against a ray cast (raycast_ref): at most 1 % of the drawn
visible length hidden in truth, and at most 1 % of the truly visible length missing."""
from __future__ import annotations

import io

import numpy as np
import pytest

from irilike.illustrate.hidden_rules import PairRules
from irilike.illustrate.options import IllustrtOptions
from irilike.model.transform import rot_axis, scale
from irilike.model.values import IritList, Matrix
from irilike.session import Session
from raycast_ref import errors

GEOM = {
    # a cup: outer wall, rim, inner wall and inner bottom, one surface of revolution
    "cup": "o = cbspline(2, list(ctlpt(E3, 0, 0, -0.5), ctlpt(E3, 0.5, 0, -0.5), ctlpt(E3, 0.55, 0, 0.5),"
           " ctlpt(E3, 0.5, 0, 0.5), ctlpt(E3, 0.45, 0, -0.4), ctlpt(E3, 0, 0, -0.4)), list(KV_OPEN));"
           " a = surfrev(o);",
    # a thick-walled tube: a closed rectangle turned around the axis
    "tube": "o = cbspline(2, list(ctlpt(E3, 0.3, 0, -0.6), ctlpt(E3, 0.5, 0, -0.6), ctlpt(E3, 0.5, 0, 0.6),"
            " ctlpt(E3, 0.3, 0, 0.6), ctlpt(E3, 0.3, 0, -0.6)), list(KV_OPEN)); a = surfrev(o);",
    # an open bowl: one sheet seen inside and out
    "bowl": "o = cbspline(3, list(ctlpt(E3, 0, 0, -0.5), ctlpt(E3, 0.6, 0, -0.5), ctlpt(E3, 0.7, 0, 0),"
            " ctlpt(E3, 0.75, 0, 0.4)), list(KV_OPEN)); a = surfrev(o);",
    "ball_in_tube": "a = surfrev(ctlpt(E3, 0.6, 0, -0.7) + ctlpt(E3, 0.6, 0, 0.7)); b = spheresrf(0.35);",
    "sphere_in_box": "a = spheresrf(0.5) * tx(0.2) * tz(0.3); b = box(point(-0.7, -0.6, -0.6), 1.2, 1.2, 0.8);",
    "box_in_tube": "a = surfrev(ctlpt(E3, 0.6, 0, -0.6) + ctlpt(E3, 0.6, 0, 0.6));"
                   " b = box(point(-0.3, -0.3, -0.3), 0.6, 0.6, 0.6);",
    "nested_cups": "o = cbspline(2, list(ctlpt(E3, 0, 0, -0.5), ctlpt(E3, 0.6, 0, -0.5), ctlpt(E3, 0.65, 0, 0.5),"
                   " ctlpt(E3, 0.6, 0, 0.5), ctlpt(E3, 0.55, 0, -0.4), ctlpt(E3, 0, 0, -0.4)), list(KV_OPEN));"
                   " a = surfrev(o); b = surfrev(o) * sc(0.55) * tz(0.05);",
    "tori": "a = torussrf(0.5, 0.15); b = torussrf(0.5, 0.15) * rx(90) * tx(0.5);",
    "vase": "o = cbspline(3, list(ctlpt(E3, 0, 0, -0.7), ctlpt(E3, 0.5, 0, -0.7), ctlpt(E3, 0.6, 0, -0.2),"
            " ctlpt(E3, 0.15, 0, 0.3), ctlpt(E3, 0.2, 0, 0.6), ctlpt(E3, 0.35, 0, 0.75)), list(KV_OPEN));"
            " a = surfrev(o);",
}
VIEWS = {"above": (-30, -65), "side": (20, -80), "high": (40, -35)}

CASES = [("cup", "above", False), ("cup", "side", False), ("cup", "above", True), ("tube", "high", False),
         ("tube", "above", True), ("bowl", "side", True), ("ball_in_tube", "high", False),
         ("sphere_in_box", "high", False), ("box_in_tube", "above", True), ("nested_cups", "above", False),
         ("tori", "above", True), ("vase", "high", False)]


def _scene(geom: str, view: str, persp: bool) -> IritList:
    s = Session(out=io.StringIO(), err=io.StringIO())
    assert s.run(GEOM[geom]).ok
    z, x = VIEWS[view]
    vm = Matrix(rot_axis(2, z) @ rot_axis(0, x) @ scale([1.1, 1.1, 1.1]))
    vm.name = "VIEW_MAT"
    items = [vm]
    if persp:
        p = np.eye(4)
        p[2, 3] = -0.35                      # IRIT-style: w = 1 - 0.35 z
        pm = Matrix(p)
        pm.name = "PRSP_MAT"
        items.append(pm)
    items += [v for v in (s.get("a"), s.get("b")) if v is not None]
    return IritList(items)


@pytest.mark.parametrize("geom,view,persp", CASES)
def test_sheets_facing_each_other_agree_with_a_ray_cast(geom, view, persp):
    # before: the cup drew 14-16 % of its visible length where it is hidden in truth,
    # nested cups 12 %, the tube 4-11 %
    e = errors(_scene(geom, view, persp),
               IllustrtOptions(isolines=(8, 8, 8), samples=96, trim=0, silhouettes=True))
    assert e.wrong_visible <= 0.01, str(e)
    assert e.missing_visible <= 0.01, str(e)
    assert e.visible_length > 5 and e.hidden_length > 5


def test_own_sheet_is_near_in_parameters_wrapping_and_at_poles():
    # one segment at u in [3.9, 0.1] (across the seam of a closed u of period 4), v 1..1.2
    seg = np.array([[3.9, 0.1, 1.0, 1.2]])
    tri = np.array([[0.0, 0.5, 1.0, 1.5],      # touches across the seam: near
                    [2.0, 2.5, 1.0, 1.5],      # the far side of the circle: not
                    [0.0, 0.5, 3.0, 3.5],      # the same u, another sheet (v 3..3.5): not
                    [2.0, 2.5, 1.1, 1.3]])     # far in u, but the cell meets a pole: near
    free = np.array([[False, False], [False, False], [False, False], [True, False]])
    rules = PairRules(np.zeros(1), np.zeros(1), seg_uv=seg, tri_uv=tri, tri_free=free,
                       tri_period=np.tile([4.0, 0.0], (4, 1)))
    assert rules.near(np.zeros(4, dtype=np.int64), np.arange(4)).tolist() == [True, False, False, True]
