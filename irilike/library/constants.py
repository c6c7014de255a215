"""Constants and predefined variables of LANGUAGE.md §5.

Nothing here imports numpy or geometry: the predefined matrices and the axes
object are made the first time a script reads them (``State.define_lazy``), so
a session that draws nothing starts without them.
"""
from __future__ import annotations

import math
from typing import Any

from ..lang.state import State

# IRIT's object type numbers, as thisobj() returns them.
TYPE_CONSTANTS = {
    "UNDEF_TYPE": 0.0, "POLY_TYPE": 1.0, "NUMERIC_TYPE": 2.0, "POINT_TYPE": 3.0,
    "VECTOR_TYPE": 4.0, "PLANE_TYPE": 5.0, "CTLPT_TYPE": 6.0, "MATRIX_TYPE": 7.0,
    "CURVE_TYPE": 8.0, "SURFACE_TYPE": 9.0, "STRING_TYPE": 10.0, "LIST_TYPE": 11.0,
    "TRIMSRF_TYPE": 12.0, "TRIVAR_TYPE": 13.0,
}
COLOR_CONSTANTS = {"BLACK": 0.0, "BLUE": 1.0, "GREEN": 2.0, "CYAN": 3.0, "RED": 4.0,
                   "MAGENTA": 5.0, "YELLOW": 6.0, "WHITE": 7.0}
# Distinct from the object type numbers above, so coerce(x, POINT_TYPE) is unambiguous.
GEOM_CONSTANTS = {"BEZIER_TYPE": 1401.0, "BSPLINE_TYPE": 1402.0, "POWER_TYPE": 1403.0}

# IRIT numbers its point types E1=1100, P1=1101, E2=1102, ...
PTYPE_CONSTANTS: dict[str, float] = {
    f"{kind}{d}": float(1100 + 2 * (d - 1) + (kind == "P")) for d in range(1, 10) for kind in "EP"}
KV_CONSTANTS: dict[str, float] = {"KV_OPEN": 1201.0, "KV_FLOAT": 1202.0, "KV_PERIODIC": 1203.0}
# COL: the u parameter (a column of the mesh runs along v), ROW: the v parameter.
DIR_CONSTANTS: dict[str, float] = {"COL": 1301.0, "ROW": 1302.0, "DEPTH": 1303.0}
PARAM_CONSTANTS: dict[str, float] = {"PARAM_UNIFORM": 1501.0, "PARAM_CHORD": 1502.0,
                                     "PARAM_CENTRIP": 1503.0}

DEFAULT_VIEW = ((-0.707107, -0.408248, 0.577350, 0.0),
                (0.707107, -0.408248, 0.577350, 0.0),
                (0.0, 0.816496, 0.577350, 0.0),
                (0.0, 0.0, 0.0, 1.0))
DEFAULT_PRSP = ((1.0, 0, 0, 0), (0, 1.0, 0, 0), (0, 0, 1.0, -0.35), (0, 0, 0, 1.0))


def freeform_constants() -> dict[str, float]:
    return {**PTYPE_CONSTANTS, **KV_CONSTANTS, **DIR_CONSTANTS, **PARAM_CONSTANTS}


def constant_help(name: str) -> str | None:
    """What a predefined constant stands for (None for other names)."""
    key = name.upper()
    if key == "PI":
        return "the number pi"
    if key in ("ON", "OFF", "TRUE", "FALSE"):
        return "a truth value (1 or 0), for flags such as iritstate(\"InterCrv\", on)"
    if key in TYPE_CONSTANTS:
        return "an object type number, as thisobj(\"name\") gives it"
    if key in COLOR_CONSTANTS:
        return "a colour number, for color(obj, c)"
    if key in GEOM_CONSTANTS:
        return "a freeform type, for coerce(obj, type)"
    ff = freeform_constants()
    if key not in ff:
        return None
    if len(key) == 2 and key[0] in "EP" and key[1].isdigit():
        kind = "Euclidean" if key[0] == "E" else "rational, the weight first"
        return f"a control-point type of {key[1]} coordinates ({kind}), for ctlpt({key}, ...)"
    if key.startswith("KV_"):
        return "a knot-vector kind, for cbspline and sbspline"
    if key.startswith("PARAM_"):
        return "a parametrization, for cinterp"
    return "a direction of a surface (ROW: along v, COL: along u), for cmesh, sdivide, ..."


# The axes as IRIT draws them: each a unit line from the (white) origin, coloured red,
# green and blue, ending in its letter X, Y or Z drawn a tenth of a unit high.
_Pts = list[tuple[float, float, float]]
_AXIS_LINES: tuple[tuple[str, _Pts, _Pts | None], ...] = (
    ("255,64,64", [(1, 0, 0), (1, 0.1, 0.1)], [(1, 0.1, 0), (1, 0, 0.1)]),
    ("64,255,64", [(0, 1, 0), (0, 1, 0.06), (0.04, 1, 0.1), (0, 1, 0.06), (-0.04, 1, 0.1)], None),
    ("64,64,255", [(0, 0, 1), (0.1, 0, 1), (0, 0.1, 1), (0.1, 0.1, 1)], None),
)


def axes_object() -> Any:
    """The predefined ``axes``: the three unit axes with their letters, as polylines
    whose vertices carry IRIT's colours (an rgb attribute)."""
    from ..io.itd_read import loads_itd

    def line(pts: _Pts, rgbs: list[str]) -> str:
        rows = "".join(f'        [[rgb "{c}"] {x:g} {y:g} {z:g}]\n' for c, (x, y, z) in zip(rgbs, pts))
        return f"    [POLYLINE {len(pts)}\n{rows}    ]\n"

    text = "[OBJECT axes\n"
    for rgb, stem, extra in _AXIS_LINES:
        origin: _Pts = [(0.0, 0.0, 0.0)]
        text += line(origin + stem, ["255,255,255"] + [rgb] * len(stem))
        if extra:
            text += line(extra, [rgb] * len(extra))
    return loads_itd(text + "]\n")[0]


def named_matrix(name: str, m: Any) -> Any:
    from ..model.values import Matrix
    mat = Matrix(m)
    mat.name = name
    return mat


def define_all(st: State) -> None:
    for name, v in {"PI": math.pi, "ON": 1.0, "OFF": 0.0, "TRUE": 1.0, "FALSE": 0.0,
                    **TYPE_CONSTANTS, **COLOR_CONSTANTS, **GEOM_CONSTANTS,
                    **freeform_constants()}.items():
        st.define_constant(name, float(v))
    # Predefined variables: settable.
    st.set("resolution", 20.0)
    st.define_lazy("view_mat", lambda: named_matrix("VIEW_MAT", DEFAULT_VIEW))
    st.define_lazy("prsp_mat", lambda: named_matrix("PRSP_MAT", DEFAULT_PRSP))
    st.define_lazy("axes", axes_object)
    st.set("poly_approx_opt", 0.0)
    st.set("poly_approx_uv", 0.0)
    st.set("poly_approx_tol", 0.01)
    st.set("flat4ply", 0.0)
    st.set("drawctlpt", 0.0)
    st.set("machine", "irilike")
    st.set("dummy", 0.0)
