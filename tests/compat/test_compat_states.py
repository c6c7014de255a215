"""IRIT's states: modelled ones act, the others are kept with a one-line warning."""
from __future__ import annotations

from tests.compat.compat_helpers import run_vars


def test_unmodelled_state_warns_once_and_returns_old_value():
    out, v = run_vars('a = iritstate("PrimType", 2); b = iritstate("PrimType", 0);'
                      'c = iritstate("Coplanar", true); d = iritstate("BspProdMethod", 0);', "a", "b")
    lines = [ln for ln in out.splitlines() if ln.startswith("warning:")]
    assert len(lines) == 3
    # PrimType 1 (surfaces) is modelled; 2 (IRIT's model objects) is not
    assert "'PrimType' is accepted but not modelled: model objects are not supported" in lines[0]
    assert v["b"] == 2.0


def test_modelled_and_display_states_are_silent():
    out, v = run_vars('a = iritstate("RandomInit", 5); b = iritstate("InterCrv", 0);'
                      'c = iritstate("DumpLevel", 2); d = iritstate("PolySort", 0);'
                      'e = iritstate("EchoSource", 0); f = iritstate("PrimType", 1);'
                      'g = iritstate("PrimRatSrfs", 0); h = iritstate("PrimType", 0);', "c")
    assert "warning" not in out
