"""Loops and functions compiled to Python (lang/codegen.py) do what the closures do:
the same output, the same values, the same errors at the same positions with the
same call chains.  Each program runs both ways and the two transcripts must agree."""
from __future__ import annotations

import io
import re
import signal
import sys

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from irilike.lang import codegen
from irilike.lang.errors import ExitRequest, Interrupt, IritError
from irilike.lang.interp import MAX_DEPTH, set_recursion_limit
from irilike.lang.state import State
from irilike.library.setup import new_interpreter

# each runs at top level, as the body of a top-level loop, and inside a function
BODIES = [
    # numbers, the fast paths and their errors
    'x = 1 + 2 * 3 - 4 / 8; y = x ^ 2; printf("%f %f\\n", list(x, y));',
    'x = 1e308 * 10;',
    'x = 1e308 + 1e308;',
    'x = 1 + 2 + 1e308 + 1e308;',
    'x = 3 / 0;',
    'x = (0 - 1) ^ 0.5;',
    'x = 10 ^ 400;',
    'x = -(2 + 3); y = !x; z = !0; printf("%f %f %f\\n", list(x, y, z));',
    'x = !"s";',
    'x = -"s";',
    'x = (1 < 2) + (2 <= 2) * 2 + (3 > 4) * 4 + (3 >= 4) * 8 + (1 == 1) * 16 + (1 != 1) * 32; '
    'printf("%f\\n", list(x));',
    'x = ("a" < "b") + ("b" >= "a") * 2 + ("a" == "a") * 4; printf("%f\\n", list(x));',
    'x = 1 < "a";',
    'x = "a" < 1;',
    'x = vector(1, 2, 3) < 1;',
    'x = (1 && 0) + (0 || 2) * 2 + (1 && 3) * 4; printf("%f\\n", list(x));',
    'x = 0 && "never looked at"; y = 1 || "nor this"; printf("%f %f\\n", list(x, y));',
    'x = "s" && 1;',
    'x = 1 && "s";',
    'x = 0 || "s";',
    # geometry through the overload table
    'v = vector(1, 2, 3) + vector(1, 1, 1) * 2; p = point(0, 0, 0) + v + v; printf("%v %p\\n", list(v, p));',
    'x = point(0, 0, 0) + 1;',
    'x = 1 + 2 + point(0, 0, 0);',
    'x = vector(1, 0, 0) == vector(1, 0, 0); y = vector(1, 0, 0) != 3; printf("%f %f\\n", list(x, y));',
    'm = rotx(30) * roty(20); v = vector(1, 2, 3) * m; printf("%v\\n", list(v));',
    'l = list(1, 2); l2 = l; snoc(3, l2); printf("%d %d\\n", list(sizeof(l), sizeof(l2)));',
    # names
    'x = undefined_thing + 1;',
    'x = rotx + 1;',
    'x = sqrt(4) + sqrt(9); printf("%f\\n", list(x));',
    'x = sqrt("four");',
    'x = no_such_function(printf("not printed\\n"));',
    'x = 3; y = x(1);',
    'pi = 3;',
    's = "a"; t = s + "b";',
    # control forms
    'n = 0; for (i = 1, 1, 5, n = n + i); printf("%f %f\\n", list(n, i));',
    'n = 0; for (i = 5, -1, 1, n = n * 2 + i); printf("%f\\n", list(n));',
    'n = 0; st = -0.5; for (i = 2, st, 0, n = n + 1); printf("%f\\n", list(n));',
    'n = 0; for (i = 0, 0.1, 0.3, n = n + 1); printf("%f\\n", list(n));',
    'n = 0; for (i = 1, 1, 3, for (j = 1, 1, i, n = n + j)); printf("%f\\n", list(n));',
    'n = 0; for (1, 1, 3, n = n + 1); printf("%f\\n", list(n));',
    'for (i = 1, 0, 3, 1);',
    'for (i = "a", 1, 3, 1);',
    'for (i = 1, 1, "b", 1);',
    'for (i = 1, "c", 3, 1);',
    'for (i = 1, 1, 3, i = "s");',
    'for (i = 1, 1, 3, free(i));',
    'for (i = 1, 1, 3, i = i + 1); printf("%f\\n", list(i));',
    'n = 0; while (n < 5, n = n + 1); printf("%f\\n", list(n));',
    'while ("s", 1);',
    'n = 0; while (n < 3, n = n + 1 : if (n == 2, printf("two\\n"), printf("not two\\n")));',
    'if ("s", 1);',
    'if (1, printf("then\\n"), printf("else\\n")); if (0, printf("then\\n"));',
    'x = if (1, 2);',
    'x = 1 : y = 2 : z = x + y; printf("%f\\n", list(z));',
    # user functions
    'sq = function(a): return = a * a; printf("%f\\n", list(sq(3) + sq(4)));',
    'sq = function(a): return = a * a; x = sq(1, 2);',
    'sq = function(a): return = a * a; x = sq("s");',
    'nothing = function(a): a = a; x = nothing(1); printf("%s\\n", list(x));',
    'pr = procedure(a): printf("in pr %f\\n", list(a)); pr(2); x = pr(3);',
    'f1 = function(a): return = f2(a) + 1; f2 = function(b): return = b * "s"; x = f1(1);',
    'deep = function(n): return = deep(n + 1); x = deep(0);',
    'fib = function(n): if (n < 2, return = n, return = fib(n - 1) + fib(n - 2)); '
    'printf("%f\\n", list(fib(12)));',
    'g = function(a, b): c: c = a + b: return = c * 2; printf("%f\\n", list(g(1, 2)));',
    'g = function(a): c: return = c + a; x = g(1);',
    'g = function(v): v = v + vector(1, 0, 0): return = v; w = vector(0, 0, 1); x = g(w); '
    'printf("%v %v\\n", list(w, x));',
    'mk = function(k): return = function(x): return = x * 2; h = mk(1); printf("%f\\n", list(h(4)));',
    'ff = function(a): return = a + 1; hh = ff; printf("%f\\n", list(hh(1)));',
    'ct = function(n): i: for (i = 1, 1, n, return = return + i); x = ct(3);',
    'ct = function(n): i: return = 0: for (i = 1, 1, n, return = return + i); printf("%f\\n", list(ct(4)));',
    'w = function(n): return = 0: while (n > 0, n = n - 1 : return = return + 2); printf("%f\\n", list(w(5)));',
    'fr = function(a): free(a): return = a; x = fr(1);',
    'r = function(): return = rr; rr = 5; printf("%f\\n", list(r()));',
]


def _ends(src: str, on: bool, seconds: float = 5.0) -> str | None:
    """``_transcript`` of a random program, or None when it runs past ``seconds`` (the
    generators can make a loop that never ends, in both compilers alike)."""
    def stop(signum, frame):  # noqa: ARG001
        raise Interrupt("the test's time limit")
    old = signal.signal(signal.SIGALRM, stop)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        return _transcript(src, on)
    except Interrupt:
        return None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _agree(src: str) -> None:
    """Both compilers show the same for a random program that ends."""
    a = _ends(src, True)
    assume(a is not None)
    b = _ends(src, False)
    assume(b is not None)
    assert a == b, src


def _transcript(src: str, on: bool) -> str:
    """What running ``src`` shows (its output, then its error as printed), codegen on or off."""
    saved, limit = codegen.ENABLED, sys.getrecursionlimit()
    codegen.ENABLED = on
    set_recursion_limit()   # as the command line: a deep recursion ends at MAX_DEPTH both ways
    out = io.StringIO()
    try:
        interp = new_interpreter(State(out=out, err=out), load_init=False)
        try:
            interp.run_text(src, "<t>")
        except IritError as e:
            out.write("\n" + e.format())
        except ExitRequest:
            out.write("\nexit")
    finally:
        codegen.ENABLED = saved
        sys.setrecursionlimit(limit)
    text = out.getvalue()
    # The one difference: a deep recursion through built-in calls can run out of Python's
    # stack in the closures (several Python frames a call) before MAX_DEPTH, which the
    # generated code (one a call) reaches: the same error at the same place, the depth
    # in its message and the count of calls in its chain differ
    text = text.replace(f"recursion too deep (more than {MAX_DEPTH} nested calls)", "recursion too deep")
    return re.sub(r"\.\.\. \d+ more calls \.\.\.", "... more calls ...", text)


def _forms(body: str) -> list[str]:
    return [body,
            f"for (k = 1, 1, 2, {body.rstrip(';')});",
            f"wrap = function(q): {body.rstrip(';')}; wrap(0);",
            f"wrap = procedure(q): k: for (k = 1, 1, 2, {body.rstrip(';')}); wrap(0);"]


@pytest.mark.parametrize("body", BODIES)
def test_codegen_agrees_with_closures(body):
    for src in _forms(body):
        assert _transcript(src, True) == _transcript(src, False), src


def test_the_hot_shapes_are_compiled():
    """The loop and the recursion of benchmarks/interp.py run as generated Python (a
    regression to the closures would be slow, not wrong: this says so)."""
    interp = new_interpreter(State(out=io.StringIO()), load_init=False)
    (_, code, _), = interp.compile_program("s = 0 : for (i = 1, 1, 10, s = s + i * 2);", "<t>")
    loop = code.codes[1]
    assert loop.__code__.co_filename.startswith("<irilike")
    interp.run_text("fib = function(n): if (n < 2, return = n, return = fib(n - 1) + fib(n - 2));"
                    "f = fib(5);", "<t>")
    fib = interp.state.get("fib")
    assert fib.call.__code__.co_filename.startswith("<irilike")
    assert interp.state.get("f") == 5.0


TOKENS = ["(", ")", ",", ":", "+", "-", "*", "/", "^", "=", "==", "<", ">=", "&&", "||", "!",
          "1", "0", "2.5", "1e300", '"s"', "x", "y", "i", "for", "if", "while", "return",
          "list", "vector", "sqrt", "printf", "free", "pi"]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(TOKENS), max_size=16))
def test_random_bodies_agree(toks):
    body = " ".join(toks)
    # bounded loops only (a random while may not end): while becomes a one-pass if
    body = body.replace("while", "if")
    for src in (f"x = 1; y = 2; for (i = 1, 1, 2, {body});",
                f"x = 1; f = function(y): i: {body}; f(2);"):
        # a random body may still loop for ever (a for loop of step 0): those are left out
        _agree(src)


_LEAF = st.sampled_from(["0", "1", "2.5", "1e300", '"s"', '"t"', "x", "y", "i", "pi",
                         "vector(1, 2, 3)", "point(0, 1, 0)", "undefined_name"])


def _grow(sub: st.SearchStrategy[str], calls: bool = True) -> st.SearchStrategy[str]:
    binop = st.sampled_from(["+", "-", "*", "/", "^", "==", "!=", "<", ">", "<=", ">=", "&&", "||"])
    return st.one_of(
        st.tuples(sub, binop, sub).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        st.tuples(sub, sub, sub).map(lambda t: f"{t[0]} + {t[1]} + {t[2]}"),
        sub.map(lambda a: f"-{a}"), sub.map(lambda a: f"!{a}"),
        st.tuples(st.sampled_from(["x", "y"]), sub).map(lambda t: f"{t[0]} = {t[1]}"),
        st.tuples(sub, sub).map(lambda t: f"if ({t[0]}, {t[1]})"),
        st.tuples(sub, sub, sub).map(lambda t: f"if ({t[0]}, {t[1]}, {t[2]})"),
        st.tuples(sub, sub).map(lambda t: f"for (i = 0, {t[0]}, 2, {t[1]})"),
        st.tuples(sub, sub).map(lambda t: f"{t[0]} : {t[1]}"),
        sub.map(lambda a: f"sqrt({a})"), sub.map(lambda a: f"g({a})" if calls else f"-{a}"),
        sub.map(lambda a: f'printf("%f\\n", list({a}))'),
    )


_EXPR = st.recursive(_LEAF, _grow, max_leaves=12)
# g's body does not call g: where a deep recursion runs out of Python's stack is not the
# language's (BODIES has one that reaches MAX_DEPTH both ways)
_G_BODY = st.recursive(_LEAF, lambda sub: _grow(sub, calls=False), max_leaves=12)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_EXPR, _G_BODY)
def test_random_expressions_agree(e1, e2):
    # g is a user function (its body compiled too).  Loops should end (a step that is not
    # a positive number is an error or a loop from 0 down to 2, no pass); one that does
    # not all the same (an inner loop setting i back) is left out by _agree
    pre = f"x = 1; y = 2; g = function(y): return = {e2};"
    for src in (f"{pre} for (i = 1, 1, 2, {e1});", f"{pre} f = function(x): i: {e1}; f(2);",
                f"{pre} {e1};"):
        _agree(src)
