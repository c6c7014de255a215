"""Random source never makes the language raise anything but IritError."""
from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from irilike.cli import _Timeout
from irilike.lang.errors import ExitRequest, IritError
from irilike.lang.state import State
from irilike.library.setup import new_interpreter

TOKENS = ["(", ")", ",", ":", ";", "+", "-", "*", "/", "^", "=", "==", "!=", "<", ">", "<=",
          ">=", "&&", "||", "!", "1", "0", "2.5", "1e3", '"s"', "x", "y", "a", "function",
          "procedure", "for", "if", "while", "return", "list", "point", "vector", "sqrt",
          "nth", "sizeof", "printf", "rotx", "free", "pi", "e3", "snoc", "coord"]

_INTERP = new_interpreter(State(out=open("/dev/null", "w"), err=open("/dev/null", "w")))


def _run(src: str) -> None:
    # A random "while (1, ...)" must not hang the suite: a timer stops it (as --timeout does).
    try:
        with _Timeout(2.0):
            _INTERP.run_text(src, "<fuzz>")
    except (IritError, ExitRequest):
        pass


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(TOKENS), max_size=30))
def test_random_token_streams(toks):
    _run(" ".join(toks) + ";")


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet=st.characters(min_codepoint=32, max_codepoint=126), max_size=60))
def test_random_printable_text(text):
    _run(text)
