"""The start-up helpers of stdlib/init.irs and the small compatibility built-ins."""
from __future__ import annotations

import numpy as np
from tests.compat.compat_helpers import run_vars

from irilike.geom import nurbs as nb
from irilike.model.geom import POLYGONS, POLYLINES, Curve, Surface


def _grid(srf, n=9):
    (ku, kv) = srf.orders
    u = np.linspace(srf.knots_u[ku - 1], srf.knots_u[-ku], n)
    v = np.linspace(srf.knots_v[kv - 1], srf.knots_v[-kv], n)
    uu, vv = np.meshgrid(u, v)
    return nb.pad3(nb.surface_eval(srf, uu.ravel(), vv.ravel()))


def test_freeform_primitives():
    _, v = run_vars("s = spheresrf(2); t = torussrf(3, 1); p = planesrf(0, 0, 2, 3);"
                    "c = cylinsrf(2, 1); k = cone2srf(1, 1, 0.5); a = conesrf(1, 1);",
                    "s", "t", "p", "c", "k", "a")
    assert all(isinstance(x, Surface) for x in v.values())
    sp = _grid(v["s"])
    assert np.allclose(np.linalg.norm(sp, axis=1), 2)
    assert np.allclose((sp[:, 2].min(), sp[:, 2].max()), (-2, 2))   # the whole sphere, pole to pole
    t = _grid(v["t"])
    assert np.allclose(np.hypot(np.hypot(t[:, 0], t[:, 1]) - 3, t[:, 2]), 1)
    p = _grid(v["p"])
    assert np.allclose(p[:, 2], 0) and np.allclose(p.min(axis=0)[:2], 0) and np.allclose(p.max(axis=0)[:2], (2, 3))
    # IRIT's closed cylinder: caps (z = 0 and z = 2, radius up to 1) and the side wall
    c = _grid(v["c"])
    rad, z = np.hypot(c[:, 0], c[:, 1]), c[:, 2]
    cap = np.isclose(z, 0) | np.isclose(z, 2)
    assert np.all(rad < 1 + 1e-9) and np.allclose(rad[~cap], 1) and np.allclose((z.min(), z.max()), (0, 2))
    assert cap.any() and (~cap).any()
    k = _grid(v["k"])
    assert np.allclose(np.hypot(k[:, 0], k[:, 1]), 1 - 0.5 * k[:, 2])
    a = _grid(v["a"])
    assert np.allclose(np.hypot(a[:, 0], a[:, 1]), 1 - a[:, 2])


def test_curve_and_polygon_conversions():
    out, v = run_vars(
        "q = cnvrtCrvToPolygon(circle(point(0, 0, 0), 1), 10, false);\n"
        "l = cnvrtPolyToPtList(q);\n"
        "e = edge2d(0, 0, 1, 1); f = edge3d(0, 0, 0, 1, 2, 3);\n"
        "c = cbspline(3, list(ctlpt(E2, 0, 0), ctlpt(E2, 1, 0), ctlpt(E2, 1, 1), ctlpt(E2, 2, 1)), list(KV_OPEN));\n"
        "pts = getCtlPoints(c, false); vecs = getCtlPoints(c, true); cp = getCtlPolygon(c);\n"
        "m = getCtlMesh(planesrf(0, 0, 1, 1));\n"
        "printf(\"%d %d %d %d %d\\n\", list(sizeof(q), sizeof(l), sizeof(pts), sizeof(cp), sizeof(m)));",
        "q", "l", "e", "f", "pts", "vecs", "cp", "m")
    assert out.split() == ["10", "10", "4", "4", "4"]
    q = v["q"]
    assert q.kind == POLYGONS and np.allclose(np.linalg.norm(q.verts[q.index], axis=1), 1)
    assert isinstance(v["e"], Curve) and v["e"].order == 2 and v["e"].ptype == "E2"
    assert np.allclose(v["f"].ctlpts, [[0, 0, 0], [1, 2, 3]])
    assert [type(x).__name__ for x in v["pts"].items] == ["Point"] * 4
    assert [type(x).__name__ for x in v["vecs"].items] == ["Vector"] * 4
    assert v["cp"].kind == POLYLINES and np.allclose(v["cp"].verts[v["cp"].index][2], (1, 1, 0))
    assert all(isinstance(x, Curve) for x in v["m"].items)


def test_iso_curve_tubes():
    _, v = run_vars("l = getIsoCurveTubes(planesrf(0, 0, 1, 1), 2, 3, 0.1);", "l")
    tubes = v["l"].items
    # nu + 1 and nv + 1 tubes, both domain ends included (IRIT's count: 8, 4 gives 14)
    assert len(tubes) == 7 and all(isinstance(t, Surface) for t in tubes)
    # the tubes across u follow the iso curves u = 0, 0.5, 1 (x = u on this plane) at radius 0.1
    for t, x in zip(tubes[:3], (0.0, 0.5, 1.0)):
        g = _grid(t)
        assert np.allclose(np.hypot(g[:, 0] - x, g[:, 2]), 0.1, atol=1e-9)


def test_matrix_helpers_machine_names_and_no_op_display():
    out, v = run_vars(
        "p = point(1, 2, 3) * tx(1) * ty(2) * tz(3) * sc(2);\n"
        "q = point(1, 0, 0) * rz(90);\n"
        "if (machine == msdos, printf(\"dos\\n\", nil()), printf(\"not dos\\n\", nil()));\n"
        "viewanim(0, 1, 0.1); beep(); milisleep(1);\n", "p", "q")
    assert np.allclose(v["p"].xyz, (4, 8, 12))
    assert np.allclose(v["q"].xyz, (0, 1, 0), atol=1e-12)
    assert out.strip() == "not dos"


def test_compat_report_knows_the_start_up_helpers(tmp_path):
    from irilike.library.compat_names import compat_report
    text, missing = compat_report("a = spheresrf(1) * tx(2);\nb = cmultires(a, 1);\n",
                                  "s.irt")
    assert missing == 1 and "cmultires (first at line 2)" in text
    assert "spheresrf" in text.split("available:")[1] and "tx" in text.split("available:")[1]
