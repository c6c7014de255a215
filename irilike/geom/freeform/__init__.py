"""Constructors and operations on Curve/Surface objects.

Everything here takes and returns model objects (never modifying them) and
raises ``FreeformError(message, arg)`` for bad input, where ``arg`` is the
0-based index of the offending argument of the calling built-in when the
caller passes it through (see ``irilike.library.freeform``).  ``base`` holds
the shared plumbing, ``construct`` the constructors, ``ops`` the operations
``morph`` metamorphosis and offsets and ``sweep`` the sweep surfaces; this package is their one namespace.
"""
from __future__ import annotations

from .adapiso import adaptive_isocurves  # noqa: F401
from .base import (  # noqa: F401
    DIR_U,
    DIR_V,
    MAX_ORDER,
    SQ2,
    FreeformError,
    FreeformT,
    check_param,
    check_srf_param,
    common_ptype,
    convert_points,
    ctlpts_array,
    curve_domain,
    make_knots,
    to_bezier,
    to_bspline,
    to_bspline_any,
    to_bspline_srf,
    with_ptype,
)
from .construct import (  # noqa: F401
    arc,
    arc360,
    cbezier,
    cbspline,
    cinterp,
    circle,
    extrude,
    join,
    join_ctlpt,
    pcircle,
    ruledsrf,
    sbezier,
    sbspline,
    sfromcrvs,
    surfprev,
    surfrev,
)
from .matching import compose as compose_by  # noqa: F401  (crv(r(t)) for knots and values of r)
from .matching import ffmatch  # noqa: F401
from .morph import (  # noqa: F401
    cmorph,
    cmorph_corner_cut,
    offset_curve,
    offset_surface,
    smorph,
)
from .ops import (  # noqa: F401
    cderive,
    cdivide,
    check_order,
    craise,
    crefine,
    cregion,
    creparam,
    ffcompat,
    isocurve,
    make_compatible,
    mesh_curve,
    reverse_curve,
    reverse_surface,
    sderive,
    sdivide,
    smerge,
    sraise,
    srefine,
    sregion,
    sreparam,
)
from .sweep import refine_knots, sweepsrf, swpsclsrf  # noqa: F401
