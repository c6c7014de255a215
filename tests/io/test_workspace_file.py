"""Workspace files (io/workspace.py): every kind of value comes back exactly; a damaged or
foreign file is a clear error and builds nothing but the model's classes."""
from __future__ import annotations

import io
import json
import zipfile

import numpy as np
import pytest

from irilike.io.workspace import FunctionText, is_workspace, read_workspace, write_workspace
from irilike.lang.errors import IritError
from irilike.model.values import UNDEF
from irilike.session import Session
from support import same_value

SCRIPT = """
n = 0.1 + 0.2; z = -0.0; s = "a \\"q\\" b\\\\ c\\n%d";
p = point(1, 2.5, 1/3); v = vector(1, 0, 0); pl = plane(1, 0, 0, 2); cp = ctlpt(P3, 0.5, 1, 2, 3);
m = rotx(30) * trans(vector(1, 2, 3));
b = box(point(-1, -0.6, -0.25), 2, 1.2, 0.5);
d = b - con2(point(0, 0, -1.5), vector(0, 0, 3), 0.7, 0.3, 3);
attrib(d, "width", 0.05); attrib(d, "rgb", "255,0,0");
t = gpolygon(surfrev(ctlpt(E3, 0.5, 0, 0) + ctlpt(E3, 0.5, 0, 1)), 1);
pattrib(t, 2, "uv", "0.5,0.5");
c = circle(point(0, 0, 0), 1); srf = sbezier(list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 1, 0, 0)),
    list(ctlpt(E3, 0, 1, 0), ctlpt(E3, 1, 1, 1))));
l = list(n, s, list(p, v), d, nil());
"""


def _values():
    s = Session(out=io.StringIO(), err=io.StringIO())
    out = s.run(SCRIPT)
    assert out.ok, out.error
    return s, [(n, s.get(n)) for n in "n z s p v pl cp m b d t c srf l".split()]


def test_every_value_comes_back_exactly(tmp_path):
    _, values = _values()
    path = str(tmp_path / "w.iws")
    size, skipped = write_workspace(path, values)
    assert skipped == [] and size > 1000 and is_workspace(path)
    back = read_workspace(path, lambda f: f)
    assert [n for n, _ in back] == [n for n, _ in values]
    for (name, a), (_, b) in zip(values, back):
        assert same_value(a, b, name) is None
    # the Boolean's provenance and shared vertices, which an .itd would lose, are there
    d = dict(back)["d"]
    assert d.source is not None and len(d.verts) < len(d.index)


def test_functions_are_kept_as_their_source(tmp_path):
    s = Session(out=io.StringIO(), err=io.StringIO())
    s.run('f = function(x): y: y = x * 2: return = y; g = procedure(): printf("hi\\n", nil());')
    path = str(tmp_path / "w.iws")
    write_workspace(path, [("f", s.get("f")), ("g", s.get("g")), ("u", UNDEF)])
    back = dict(read_workspace(path, lambda f: f))
    assert back["f"] == FunctionText("function(x): y: y = x * 2: return = y", "f")
    assert back["g"].source.startswith("procedure(): printf(") and back["u"] is UNDEF


def test_values_a_workspace_cannot_hold_are_left_out_by_name(tmp_path):
    path = str(tmp_path / "w.iws")
    _, skipped = write_workspace(path, [("ok", 1.0), ("bad", object()), ("arr", np.array(["x"]))])
    assert [x.split(" ")[0] for x in skipped] == ["bad", "arr"]
    assert read_workspace(path, lambda f: f) == [("ok", 1.0)]


def _zip(path, manifest, arrays=()):
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("workspace.json", manifest if isinstance(manifest, str) else json.dumps(manifest))
        for i, a in enumerate(arrays):
            buf = io.BytesIO()
            np.save(buf, a)
            z.writestr(f"arrays/{i}.npy", buf.getvalue())


@pytest.mark.parametrize("manifest,what", [
    ("not json", "is not JSON"),
    ({"format": "other"}, "does not say it is one"),
    ({"format": "irilike workspace", "version": 99, "variables": []}, "version 99"),
    ({"format": "irilike workspace", "version": 1, "variables": [["x", {"object": "os.system"}]]},
     "unknown object kind"),
    ({"format": "irilike workspace", "version": 1, "variables": [["x", {"array": 5}]]}, "missing array"),
    ({"format": "irilike workspace", "version": 1,
      "variables": [["x", {"object": "PolyObj", "slots": {"attrs": {"dict": []}, "name": None}}]]},
     "without its kind"),
])
def test_damaged_files_are_clear_errors(tmp_path, manifest, what):
    path = tmp_path / "w.iws"
    _zip(path, manifest)
    with pytest.raises(IritError, match=what):
        read_workspace(str(path), lambda f: f)


def test_inconsistent_geometry_is_refused(tmp_path):
    path = tmp_path / "w.iws"
    slots = {"attrs": {"dict": []}, "name": None, "kind": "polygons", "verts": {"array": 0},
             "offsets": {"array": 1}, "index": {"array": 2}, "planes": None, "normals": None,
             "internal": None, "source": None, "rec_attrs": None, "corner_attrs": None}
    _zip(path, {"format": "irilike workspace", "version": 1,
                "variables": [["x", {"object": "PolyObj", "slots": slots}]]},
         [np.zeros((3, 3)), np.array([0, 3]), np.array([0, 1, 7])])   # vertex 7 of 3
    with pytest.raises(IritError, match="arrays do not agree"):
        read_workspace(str(path), lambda f: f)


def test_not_a_zip_and_missing_files(tmp_path):
    (tmp_path / "x.iws").write_text("[OBJECT a [NUMBER 1]]")
    with pytest.raises(IritError, match="not a workspace file"):
        read_workspace(str(tmp_path / "x.iws"), lambda f: f)
    with pytest.raises(IritError, match="no such workspace file"):
        read_workspace(str(tmp_path / "nope.iws"), lambda f: f)


def test_trimmed_surfaces_and_trivariates_come_back_exactly(tmp_path):
    from irilike.model.geom import TrimSurface, Trivar
    s = Session(out=io.StringIO(), err=io.StringIO())
    assert s.run("s = sbspline(2, 2, list(list(ctlpt(E3, 0, 0, 0), ctlpt(E3, 0, 2, 0)),"
                 " list(ctlpt(E3, 3, 0, 0), ctlpt(E3, 3, 2, 1))), list(list(KV_OPEN), list(KV_OPEN)));"
                 " a = trimsrf(s, circle(vector(0.5, 0.5, 0), 0.2), false);").ok
    tv = Trivar((2, 2, 2), "E1", np.arange(8.0).reshape(2, 2, 2, 1))
    values = [("a", s.get("a")), ("tv", tv)]
    path = str(tmp_path / "w.iws")
    assert write_workspace(path, values)[1] == []
    back = read_workspace(path, lambda f: f)
    assert isinstance(back[0][1], TrimSurface) and isinstance(back[1][1], Trivar)
    for (name, a), (_, b) in zip(values, back):
        assert same_value(a, b, name) is None
