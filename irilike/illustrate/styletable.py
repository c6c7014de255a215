"""Per-object drawing style read from attributes, checked, in a small table.

Every attribute value that reaches a writer goes through here first: numbers
are checked to be finite and in range, a ``dash`` string must be a PostScript
dash array of numbers, colours are parsed to three integers 0..255.  A bad
value raises IritError naming the object and the attribute.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..lang.errors import IritError

# IRIT's colour numbers (the 8 named ones and their light variants).
IRIT_COLORS = [
    (0, 0, 0), (0, 0, 255), (0, 255, 0), (0, 255, 255), (255, 0, 0), (255, 0, 255),
    (255, 255, 0), (255, 255, 255), (128, 128, 128), (128, 128, 255), (128, 255, 128),
    (128, 255, 255), (255, 128, 128), (255, 128, 255), (255, 255, 128), (255, 255, 255),
]

HIDDEN_MODES = ("remove", "thin", "dashed", "gray")
_NUM = r"(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?"
_DASH_RE = re.compile(rf"^\s*\[\s*((?:{_NUM}\s*)*)\]\s*({_NUM})\s*$")


def _obj_label(name: str | None) -> str:
    return f"object '{name}'" if name else "an unnamed object"


def _number(v: Any, what: str, name: str | None, lo: float = -math.inf,
            hi: float = math.inf) -> float:
    if isinstance(v, str):
        try:
            v = float(v.strip())
        except ValueError:
            raise IritError(f"attribute {what} of {_obj_label(name)} must be a number, got {v!r}") from None
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise IritError(f"attribute {what} of {_obj_label(name)} must be a number")
    v = float(v)
    if not math.isfinite(v) or v < lo or v > hi:
        raise IritError(f"attribute {what} of {_obj_label(name)} is out of range: {v:g}")
    return v


def parse_dash(v: Any, name: str | None = None) -> tuple[tuple[float, ...], float]:
    """A dash attribute "[on off ...] offset" as numbers (nothing else is accepted)."""
    if not isinstance(v, str):
        raise IritError(f"attribute dash of {_obj_label(name)} must be a string like \"[0.01 0.02] 0\"")
    m = _DASH_RE.match(v)
    if not m:
        raise IritError(f"attribute dash of {_obj_label(name)} is not a dash pattern "
                        f"\"[numbers] offset\": {v!r}")
    arr = tuple(float(x) for x in m.group(1).split())
    if arr and all(x == 0 for x in arr):
        raise IritError(f"attribute dash of {_obj_label(name)} has only zero lengths")
    return arr, float(m.group(2))


def parse_rgb(v: Any, name: str | None = None) -> tuple[int, int, int]:
    """An rgb attribute "r,g,b" (0..255 each)."""
    if isinstance(v, str):
        parts = [p for p in re.split(r"[,\s]+", v.strip()) if p]
    elif isinstance(v, (list, tuple)):
        parts = list(v)
    else:
        parts = [getattr(v, "xyz", None)]
        if parts[0] is None:
            raise IritError(f"attribute rgb of {_obj_label(name)} must be \"r,g,b\"")
        parts = list(parts[0])
    if len(parts) != 3:
        raise IritError(f"attribute rgb of {_obj_label(name)} must have three components: {v!r}")
    return tuple(int(round(_number(p, "rgb", name, 0, 255))) for p in parts)  # type: ignore[return-value]


def _empty_list(v: Any) -> bool:
    """No value: what getattr gives for an attribute an object lacks (IRIT's is an empty
    object list, ours the undefined value), so a script copying one colour to another
    object (attrib(b, "color", getattr(a, "color"))) may set it; IRIT's display then
    draws the default colour, as we do."""
    from ..model.values import UNDEF, IritList
    return v is UNDEF or (isinstance(v, IritList) and not v.items)


def _truthy(v: Any) -> bool:
    if isinstance(v, str):
        return v.strip().lower() not in ("0", "off", "false", "no", "")
    try:
        return float(v) != 0
    except (TypeError, ValueError):
        return True


@dataclass
class ObjStyle:
    """The checked style of one scene object."""

    name: str | None = None
    width: float | None = None           # None: the irit2ps default
    gray: float = 0.0
    rgb: tuple[int, int, int] | None = None
    dash: tuple[tuple[float, ...], float] | None = None
    tubular: float = 0.0
    depth_cue: bool = True
    width_cue: bool = True
    halo: float | None = None            # trim delta where this object is the far one
    shade_bg: float | None = None
    hidden: str | None = None            # hidden-line treatment: remove, thin, dashed, gray
    hidden_width: float | None = None    # width of thin hidden pieces (attribute hiddenwidth / -h)
    silhouette: bool | None = None       # draw silhouettes of this object (None: as -S says)
    sil_width: float | None = None       # width of silhouette lines (attribute silwidth)
    crease: float | None = None          # crease angle in degrees (attribute crease; < 0: every edge)
    polygonal: bool = False              # a polygonal solid's boundary (set by the scene)
    faced: bool = False                  # isocurves cut at contours, FLAG_BACKFACE set (scene)
    closed_surface: bool = False         # ... of a closed surface: its far side is hidden
    leaf: int = -1                       # the object's position in walk order (scene)
    attrs: dict = field(default_factory=dict)  # the raw attributes, for data-file output


def style_from_attrs(attrs: dict[str, tuple[str, Any]], name: str | None) -> ObjStyle:
    """Read and check the drawing attributes (lower-case keys, (name, value) items)."""
    def get(key: str) -> Any:
        item = attrs.get(key)
        return None if item is None else item[1]

    s = ObjStyle(name=name, attrs=dict(attrs))
    if (v := get("width")) is not None:
        s.width = _number(v, "width", name, 0.0, 10.0)
    if (v := get("gray")) is not None:
        s.gray = _number(v, "gray", name, 0.0, 1.0)
    if (v := get("rgb")) is not None:
        s.rgb = parse_rgb(v, name)
    elif (v := get("color")) is not None and not _empty_list(v):
        c = int(_number(v, "color", name, 0, len(IRIT_COLORS) - 1))
        s.rgb = IRIT_COLORS[c]
    if (v := get("dash")) is not None:
        s.dash = parse_dash(v, name)
    if (v := get("tubular")) is not None:
        s.tubular = _number(v, "tubular", name, 0.0, 1.0)
    if (v := get("depthcue")) is not None:
        s.depth_cue = _truthy(v)
    if (v := get("widthcue")) is not None:
        s.width_cue = _truthy(v)
    if (v := get("halo")) is not None:
        s.halo = _number(v, "halo", name, 0.0, 10.0)
    if (v := get("hidden")) is not None:
        mode = v.strip().lower().replace("grey", "gray") if isinstance(v, str) else None
        if mode not in HIDDEN_MODES:
            raise IritError(f"attribute hidden of {_obj_label(name)} must be one of "
                            f"{', '.join(HIDDEN_MODES)}")
        s.hidden = mode
    if (v := get("hiddenwidth")) is not None:
        s.hidden_width = _number(v, "hiddenwidth", name, 0.0, 10.0)
    if (v := get("silhouette")) is not None:
        s.silhouette = _truthy(v)
    if (v := get("silwidth")) is not None:
        s.sil_width = _number(v, "silwidth", name, 0.0, 10.0)
    if (v := get("crease")) is not None:
        s.crease = _number(v, "crease", name, -1.0, 180.0)
    if (v := get("illustrtshadebg")) is not None:
        s.shade_bg = _number(v, "IllustrtShadeBG", name, 0.0, 1.0)
    return s


@dataclass
class StyleTable:
    """Styles indexed by object index, with array views for vectorized stages."""

    styles: list[ObjStyle] = field(default_factory=list)

    def add(self, s: ObjStyle) -> int:
        self.styles.append(s)
        return len(self.styles) - 1

    def __len__(self) -> int:
        return len(self.styles)

    def array(self, attr: str, default: float) -> np.ndarray:
        """A per-object float array of ``attr`` (None replaced by ``default``)."""
        vals = [default if getattr(s, attr) is None else float(getattr(s, attr))
                for s in self.styles]
        return np.array(vals or [default], dtype=np.float64)

    def rgb_array(self) -> tuple[np.ndarray, np.ndarray]:
        """(K, 3) colours in 0..1 and a mask of objects that have one."""
        rgb = np.zeros((max(len(self.styles), 1), 3))
        has = np.zeros(max(len(self.styles), 1), dtype=bool)
        for i, s in enumerate(self.styles):
            if s.rgb is not None:
                rgb[i] = np.array(s.rgb) / 255.0
                has[i] = True
        return rgb, has
