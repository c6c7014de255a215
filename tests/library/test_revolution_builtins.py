"""surfrevaxs: surfrev about any axis; about Z it is surfrev itself."""
import numpy as np
import pytest

from irilike.geom import nurbs as nb
from irilike.lang.errors import IritError

LINE = "c = ctlpt(E3, 1, 0, 0) + ctlpt(E3, 1, 0.5, 2);\n"


def _points(srf, n=9):
    u0, u1, v0, v1 = nb.surface_domain(srf)
    uu, vv = np.meshgrid(np.linspace(u0, u1, n), np.linspace(v0, v1, n))
    return np.asarray(nb.surface_eval(srf, uu.ravel(), vv.ravel()))[:, :3]


def test_surfrevaxs_about_z_is_surfrev_and_keeps_distance_to_the_axis(run):
    st = run(LINE + """a = surfrevaxs(c, vector(0, 0, 3)); b = surfrev(c);
s = surfrevaxs(c, vector(1, 0, 1));""")
    assert np.allclose(st.get("a").ctlpts, st.get("b").ctlpts, atol=1e-12)
    p = _points(st.get("s"))
    ax = np.array([1, 0, 1]) / np.sqrt(2)
    along = p @ ax
    radial = np.linalg.norm(p - np.outer(along, ax), axis=1)
    # each row of the profile turns about the axis: height along it and radius constant
    c0 = np.array([1.0, 0, 0])
    assert np.isclose(radial[0], np.linalg.norm(c0 - (c0 @ ax) * ax))
    rows = radial.reshape(9, 9)
    assert np.allclose(rows, rows[:, :1], atol=1e-9)
    # the first row is the profile itself, as IRIT's (1, 1, 0, 0) first control point
    assert np.allclose(st.get("s").ctlpts[0, 0], [1, 1, 0, 0], atol=1e-12)


def test_surfrevaxs_zero_axis(run):
    with pytest.raises(IritError, match="non-zero vector"):
        run(LINE + "s = surfrevaxs(c, vector(0, 0, 0));")
