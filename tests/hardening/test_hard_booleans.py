"""Booleans on hostile meshes: an IritError with a message or a valid closed solid
(open where an open operand makes it so, as in IRIT), never another exception or a crash."""
from __future__ import annotations

import numpy as np
import pytest

from hard_helpers import quiet_interp, run_guarded
from irilike.model.geom import PolyObj

BOX = "box(point(0, 0, 0), 1, 1, 1)"
OPERANDS = {
    "open_triangle": "poly(list(point(0,0,0), point(1,0,0), point(0,1,0)), 0)",
    "self_intersecting": f"mergepoly(list({BOX}, {BOX} * trans(vector(0.5, 0.5, 0.5))))",
    "edge_sharing": f"mergepoly(list({BOX}, {BOX} * trans(vector(1, 1, 0))))",
    "bowtie": "poly(list(point(0,0,0), point(1,1,0), point(1,0,0), point(0,1,0)), 0)",
    "huge": f"{BOX} * scale(vector(1e150, 1e150, 1e150))",
    "tiny": f"{BOX} * scale(vector(1e-300, 1e-300, 1e-300))",
    "flat": f"{BOX} * scale(vector(1, 1, 0))",
    "inside_out": f"-{BOX}",
    "polyline": "poly(list(point(0,0,0), point(1,0,0), point(1,1,0)), 1)",
    "duplicate_faces": f"mergepoly(list({BOX}, {BOX}))",
}

OPEN = {"open_triangle", "bowtie"}


def _closed(p: PolyObj) -> bool:
    """Every undirected edge of the polygons is used an even number of times."""
    starts = p.index
    nxt = np.empty_like(starts)
    for k in range(p.n_records):  # per record: offsets are CSR, a few records only
        a, b = p.offsets[k], p.offsets[k + 1]
        nxt[a:b] = np.roll(starts[a:b], -1)
    e = np.sort(np.stack([starts, nxt], 1), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return bool((counts % 2 == 0).all())


@pytest.fixture(scope="module")
def interp():
    it, _, _ = quiet_interp()
    for k, src in OPERANDS.items():
        run_guarded(it, f"{k} = {src};")
    return it


@pytest.mark.parametrize("left", sorted(OPERANDS))
@pytest.mark.parametrize("op", ["+", "*", "-"])
def test_boolean_with_hostile_operand(interp, left, op):
    if not interp.state.is_defined(left):
        pytest.skip(f"{left} itself is refused at construction")
    for a, b in ((left, "sane"), ("sane", left)):
        run_guarded(interp, f"sane = {BOX} * trans(vector(0.3, 0.2, 0.1));")
        e = run_guarded(interp, f"r = {a} {op} {b};", seconds=20)
        if e is not None:
            continue
        r = interp.state.get("r")
        assert isinstance(r, PolyObj)
        if r.kind == "polygons" and r.n_records:
            assert np.isfinite(r.verts).all()
            if left in OPEN:
                continue  # IRIT's Booleans with an open operand give open results
            assert _closed(r), f"{a} {op} {b} is not a closed solid"
            ev = run_guarded(interp, "v = volume(r);")
            if "inside_out" in (a, b):
                continue  # an inside-out operand may give an inside-out (negative) result
            assert ev is not None or interp.state.get("v") >= -1e-9 * max(
                1.0, float(np.abs(r.verts).max()) ** 3)


def test_construction_of_hostile_operands_reports_errors(interp):
    """Each operand is either built or refused with a message (never an internal error)."""
    for k, src in OPERANDS.items():
        e = run_guarded(interp, f"{k}_again = {src};")
        assert e is None or e.message


def test_a_union_of_many_boxes_stays_a_solid(interp):
    e = run_guarded(interp, "u = " + " + ".join(
        f"{BOX} * trans(vector({i * 0.5}, {i * 0.25}, 0))" for i in range(6)) + ";")
    assert e is None
    u = interp.state.get("u")
    assert _closed(u)
    assert run_guarded(interp, "v = volume(u);") is None
    # Six unit boxes each overlapping the next in a 0.5 x 0.75 x 1 block.
    assert interp.state.get("v") == pytest.approx(6 - 5 * 0.5 * 0.75, rel=1e-6)
