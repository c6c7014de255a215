"""What the live view draws and sends: page matrices checked, view_mat taken out of the
display list, wireframes packed (within their budget), the drawing budget said."""
from __future__ import annotations

import json
import struct

import numpy as np
import pytest

from irilike.model.values import IritList, Matrix, Point
from irilike.view.drawing import DRAW_BUDGET, BadMessage, budget_note, envelope, matrix_from, pack_wire, strip_view


def test_page_matrices_are_checked():
    good = [0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0.1, 0.2, 0, 1]
    assert np.allclose(matrix_from(good), np.array(good).reshape(4, 4))
    for bad in (None, "x", [1] * 15, [1] * 17, ["1"] * 16, [True] * 16, [float("nan")] + good[1:],
                [1e9] + good[1:], good[:3] + [1] + good[4:], [0] * 16):
        with pytest.raises(BadMessage):
            matrix_from(bad)


def test_view_mat_is_taken_out_of_the_display_list_and_nothing_else():
    vm = Matrix(np.eye(4) * 2)
    vm.name = "VIEW_MAT"
    other = Matrix(np.eye(4))
    other.name = "prsp_mat"
    p = Point(1, 2, 3)
    inner = IritList([vm, p])
    inner.name = "scene"
    inner.set_attr("width", 0.01)
    items = [vm, IritList([other, inner]), p]
    out = strip_view(items)
    assert len(out) == 2 and out[1] is p and out[0].items[0] is other and out[0].items[1].items == [p]
    assert out[0].items[1].name == "scene" and out[0].items[1].get_attr("width") == 0.01
    assert inner.items == [vm, p] and items[0] is vm          # the values themselves are unchanged
    assert strip_view([p])[0] is p


def test_a_wireframe_is_packed_as_float32_points_and_uint32_offsets():
    pts = np.arange(30, dtype=float).reshape(10, 3)
    off = np.array([0, 4, 6, 10])
    w = pack_wire(3, pts, off)
    assert (w.points, w.records, w.segments, w.sent) == (10, 3, 7, 7)
    got = np.frombuffer(w.payload[:120], dtype=np.float32).reshape(10, 3)
    assert np.array_equal(got, pts) and np.array_equal(np.frombuffer(w.payload[120:], dtype=np.uint32), off)
    # past the budget: every k-th line, whole
    w = pack_wire(3, pts, off, budget=4)
    n = w.points
    assert (w.records, w.segments, w.sent) == (2, 7, 6)
    got = np.frombuffer(w.payload[:12 * n], dtype=np.float32).reshape(n, 3)
    assert np.array_equal(got, np.concatenate([pts[0:4], pts[6:10]]))
    assert list(np.frombuffer(w.payload[12 * n:], dtype=np.uint32)) == [0, 4, 8]


def test_messages_are_a_length_a_json_header_and_the_payload():
    data = envelope({"t": "svg", "ver": 2}, b"<svg/>")
    (n,) = struct.unpack("<I", data[:4])
    assert json.loads(data[4:4 + n]) == {"t": "svg", "ver": 2} and data[4 + n:] == b"<svg/>"
    with pytest.raises(ValueError):
        envelope({"x": float("nan")})


def test_the_budget_note_says_what_was_left_out():
    assert budget_note({"segments": 10, "drawn": 10}) == ""
    note = budget_note({"segments": 1_000_000, "drawn": DRAW_BUDGET})
    assert "1,000,000 segments" in note and f"{DRAW_BUDGET:,}" in note and "export draws them all" in note
