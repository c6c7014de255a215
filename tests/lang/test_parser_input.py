"""What the parser tells the front ends about input: whether more lines could finish it,
each statement's own text, and a function literal's source."""
from __future__ import annotations

import pytest

from irilike.lang.errors import Source
from irilike.lang.parser import needs_more, parse_program, ready_to_run
from irilike.session import Session


@pytest.mark.parametrize("text", ["a = (1 + * 2;", "b = (2 + ;", "x = 3 4", "a = 1;)",
                                  "f = function(x): return = x; )", "c = (1 + * 2"])
def test_input_that_can_never_become_valid_runs_now(text):
    assert not needs_more(text) and ready_to_run(text)


@pytest.mark.parametrize("text", ["a = (1 +", "f = function(x):", 'printf("abc', "a = 1",
                                  "COMMENT ! still open", "a = 1; b = (", "if (a,\n  b = 2"])
def test_unfinished_input_waits_for_more_lines(text):
    assert needs_more(text) and not ready_to_run(text)


def test_complete_statements_run_and_blank_input_does_not():
    assert ready_to_run("a = 1;") and ready_to_run("f = function(x): return = x;")
    assert ready_to_run("COMMENT ! ; ( ! a = 1;")   # a bracket in a COMMENT block is no bracket
    assert not ready_to_run("") and not ready_to_run("   \n")
    assert Session(load_init=False).is_complete("a = (1 + * 2;")


def test_statement_texts_and_function_sources():
    text = 'a = 1;  # one\nf = function(x): y:\n    y = x * 2:\n    return = y;\nprintf("%d\\n", list(f(a)));'
    stmts, texts = parse_program(Source("<t>", text))
    assert texts == ["a = 1;", "f = function(x): y:\n    y = x * 2:\n    return = y;",
                     'printf("%d\\n", list(f(a)));']
    assert stmts[1].value.source == "function(x): y:\n    y = x * 2:\n    return = y"
