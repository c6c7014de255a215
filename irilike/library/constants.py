"""Constants and predefined variables of LANGUAGE.md §5."""
from __future__ import annotations

import math
from types import ModuleType

import numpy as np

from ..lang.state import State
from ..model.geom import PolyObj
from ..model.values import Matrix

# IRIT's object type numbers, as thisobj() returns them.
TYPE_CONSTANTS = {
    "UNDEF_TYPE": 0.0, "POLY_TYPE": 1.0, "NUMERIC_TYPE": 2.0, "POINT_TYPE": 3.0,
    "VECTOR_TYPE": 4.0, "PLANE_TYPE": 5.0, "CTLPT_TYPE": 6.0, "MATRIX_TYPE": 7.0,
    "CURVE_TYPE": 8.0, "SURFACE_TYPE": 9.0, "STRING_TYPE": 10.0, "LIST_TYPE": 11.0,
}
COLOR_CONSTANTS = {"BLACK": 0.0, "BLUE": 1.0, "GREEN": 2.0, "CYAN": 3.0, "RED": 4.0,
                   "MAGENTA": 5.0, "YELLOW": 6.0, "WHITE": 7.0}
# Distinct from the object type numbers above, so coerce(x, POINT_TYPE) is unambiguous.
GEOM_CONSTANTS = {"BEZIER_TYPE": 1401.0, "BSPLINE_TYPE": 1402.0, "POWER_TYPE": 1403.0}

# Fallbacks used until the freeform library defines its own (it owns these names).
_FALLBACK_PTYPES = {f"E{i}": float(i) for i in range(1, 10)} | \
                   {f"P{i}": float(100 + i) for i in range(1, 10)}
_FALLBACK_KV = {"KV_OPEN": 1.0, "KV_FLOAT": 2.0, "KV_PERIODIC": 3.0}
_FALLBACK_DIR = {"ROW": 1.0, "COL": 2.0, "DEPTH": 3.0}
_FALLBACK_PARAM = {"PARAM_UNIFORM": 0.0, "PARAM_CHORD": 1.0, "PARAM_CENTRIP": 2.0}

DEFAULT_VIEW = np.array([[-0.707107, -0.408248, 0.577350, 0.0],
                         [0.707107, -0.408248, 0.577350, 0.0],
                         [0.0, 0.816496, 0.577350, 0.0],
                         [0.0, 0.0, 0.0, 1.0]])
DEFAULT_PRSP = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, -0.35], [0, 0, 0, 1.0]])


def freeform_constants() -> dict[str, float]:
    out: dict[str, float] = {}
    ff: ModuleType | None
    try:
        from . import freeform as ff
    except ImportError:
        ff = None
    for attr, fallback in (("PTYPE_CONSTANTS", _FALLBACK_PTYPES), ("KV_CONSTANTS", _FALLBACK_KV),
                           ("DIR_CONSTANTS", _FALLBACK_DIR), ("PARAM_CONSTANTS", _FALLBACK_PARAM)):
        out.update(getattr(ff, attr, None) or fallback)
    return out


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


def axes_object() -> PolyObj:
    """The three unit axes as polylines."""
    o = np.zeros(3)
    recs = [np.array([o, e]) for e in np.eye(3)]
    return PolyObj.from_records("polylines", recs)


def named_matrix(name: str, m: np.ndarray) -> Matrix:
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
    st.set("view_mat", named_matrix("VIEW_MAT", DEFAULT_VIEW))
    st.set("prsp_mat", named_matrix("PRSP_MAT", DEFAULT_PRSP))
    st.set("axes", axes_object())
    st.set("poly_approx_opt", 0.0)
    st.set("poly_approx_uv", 0.0)
    st.set("poly_approx_tol", 0.01)
    st.set("flat4ply", 0.0)
    st.set("drawctlpt", 0.0)
    st.set("machine", "irilike")
    st.set("dummy", 0.0)
