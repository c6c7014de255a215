"""swpsclsrf and swpcircsrf: sweeps with a scale along the axis."""
from __future__ import annotations

import numpy as np
import pytest
from tests.compat.compat_helpers import run_vars

from irilike.geom import nurbs as nb
from irilike.lang.errors import IritError

AXIS = "cbspline(3, list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 0, 1), ctlpt(E3, 0, 0, 2)), list(KV_OPEN))"


def _radii(srf, v: float) -> np.ndarray:
    u0, u1 = srf.knots_u[srf.orders[0] - 1], srf.knots_u[-srf.orders[0]]
    u = np.linspace(u0, u1, 17)
    p = nb.pad3(nb.surface_eval(srf, u, np.full_like(u, v)))
    return np.hypot(p[:, 0], p[:, 1]), p[:, 2]


def test_constant_scale_is_a_tube():
    _, v = run_vars(f"s = swpsclsrf(circle(point(0, 0, 0), 1), {AXIS}, 0.5, off, 4);", "s")
    s = v["s"]
    for t in (0.0, 0.3, 0.7, 1.0):
        r, z = _radii(s, t)
        assert np.allclose(r, 0.5, atol=1e-9)
        assert np.ptp(z) < 1e-9


def test_scalar_curve_scales_linearly_along_a_straight_axis():
    _, v = run_vars(f"s = swpsclsrf(circle(point(0, 0, 0), 1), {AXIS}, "
                    "cbspline(2, list(ctlpt(E1, 1), ctlpt(E1, 2)), list(KV_OPEN)), off, 0);", "s")
    s = v["s"]
    r0, z0 = _radii(s, 0.0)
    r1, z1 = _radii(s, 1.0)
    rm, zm = _radii(s, 0.5)
    assert np.allclose(r0, 1) and np.allclose(z0, 0)
    assert np.allclose(r1, 2) and np.allclose(z1, 2)
    assert np.allclose(rm, 1.5) and np.allclose(zm, 1)


def test_e2_scale_curve_uses_its_y():
    # IRIT's (parameter, scale) profiles: y goes 0.1 -> 1 -> 0.1
    _, v = run_vars(f"s = swpsclsrf(circle(point(0, 0, 0), 1), {AXIS}, cbezier(list("
                    "ctlpt(E2, 0, 0.1), ctlpt(E2, 0.5, 1.9), ctlpt(E2, 1, 0.1))), off, 6);", "s")
    r0, _ = _radii(v["s"], 0.0)
    rm, _ = _radii(v["s"], 0.5)
    assert np.allclose(r0, 0.1, atol=1e-9)
    assert rm.min() > 0.8   # the middle bulges (the refined sweep follows the scale closely)


def test_swpcircsrf_helper_and_errors():
    _, v = run_vars("t = swpcircsrf(edge3d(0, 0, 0, 0, 0, 3), 0.25, 0);", "t")
    r, _ = _radii(v["t"], 0.5)
    assert np.allclose(r, 0.25)
    with pytest.raises(IritError, match="refine") as e:
        run_vars(f"s = swpsclsrf(circle(point(0, 0, 0), 1), {AXIS}, 1, off, -2);")
    assert e.value.arg == 4
    with pytest.raises(IritError, match="argument 4") as e:
        run_vars(f"s = swpsclsrf(circle(point(0, 0, 0), 1), {AXIS}, 1, 7, 0);")
    assert e.value.arg == 3
