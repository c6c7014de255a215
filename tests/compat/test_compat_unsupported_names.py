"""IRIT functions and constants irilike lacks are reported as such, with a location."""
from __future__ import annotations

import io

import pytest

from irilike.lang.errors import IritError
from irilike.lang.state import State
from irilike.library import compat_names
from irilike.library.setup import new_interpreter


def _error(src: str) -> str:
    interp = new_interpreter(State(out=io.StringIO(), err=io.StringIO()))
    with pytest.raises(IritError) as e:
        interp.run_text(src, "t.irs")
    return e.value.format(caret=False)


@pytest.mark.parametrize("src, where, name", [
    ("b = box(vector(0, 0, 0), 1, 1, 1);\nx = cpower(b, 0, \"rgb\", \"1,2,3\");", "t.irs:2:5", "cpower"),
    ("s = 1;\n  t = ffmesh(s, s, row, true);", "t.irs:2:7", "ffmesh"),
])
def test_unsupported_function_named_with_location(src, where, name):
    msg = _error(src)
    assert f"{where}: error: '{name}' is an IRIT function irilike does not support yet" in msg


def test_unsupported_constant_named_with_location():
    msg = _error("c = circle(vector(0, 0, 0), 1);\ny = coerce(c, model_type);")
    assert "t.irs:2:15: error: 'model_type' is an IRIT constant irilike does not support yet" in msg


def test_unknown_names_still_undefined():
    assert "t.irs:1:5: error: undefined function 'nosuchfn'" in _error("x = nosuchfn(1);")
    assert "t.irs:1:9: error: undefined variable 'nosuchvar'" in _error("x = 1 + nosuchvar;")


def test_tables_cover_the_manual_names():
    for f in ("cpinclude", "cpower", "spower", "smerge", "pattrib", "ffmesh", "implcttrans"):
        assert compat_names.is_irit_function(f.upper())
    for c in ("model_type", "trimsrf_type", "trisrf_type", "geom_sweep", "param_nielfol", "clients_all"):
        assert compat_names.is_irit_constant(c.upper())
    assert not compat_names.is_irit_constant("nosuchvar")
    assert compat_names._IRIT_FUNCTIONS == sorted(set(compat_names._IRIT_FUNCTIONS))
    assert compat_names._IRIT_CONSTANTS == sorted(set(compat_names._IRIT_CONSTANTS))
    for extra in (compat_names._IRIT_FUNCTIONS_MORE, compat_names._IRIT_STARTUP):
        assert extra == sorted(set(extra)) and not set(extra) & set(compat_names._IRIT_FUNCTIONS)


def test_start_up_file_functions_are_irit_functions():
    # IRIT's start-up file defines these; a script calling one we lack stops by name
    msg = _error("x = 1;\nviewmsave(\"a\");")
    assert "t.irs:2:1: error: 'viewmsave' is an IRIT function irilike does not support yet" in msg
