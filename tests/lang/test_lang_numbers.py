"""Numbers read as IRIT's reader reads them: the longest number at the front of
a run of digits and dots, the rest of the run dropped."""
from __future__ import annotations

import pytest

from irilike.lang.errors import IritError, Source
from irilike.lang.lexer import NUM, tokenize


def _numbers(text: str) -> list[float]:
    return [t.number for t in tokenize(Source("<t>", text)) if t.kind == NUM]


@pytest.mark.parametrize("text, value", [
    ("0.2.5", 0.2), ("1.0.0", 1.0), ("1.2.3.4", 1.2), ("1..5", 1.0), ("5.", 5.0),
    (".5.5", 0.5), ("1.5e1.5", 15.0), ("1e-5", 1e-5), ("2.5E+2", 250.0), ("12", 12.0),
])
def test_a_run_of_digits_and_dots_is_one_number(text, value):
    assert _numbers(text) == [value]


def test_the_dropped_tail_is_not_a_second_argument():
    toks = tokenize(Source("<t>", "ctlpt(E3, 0.2.5, 0, 0)"))
    assert [t.value for t in toks if t.kind == NUM] == [0.2, 0.0, 0.0]
    # ctlpt ( E3 , 0.2 , 0 , 0 ) and the end
    assert len(toks) == 11


def test_columns_after_a_dropped_tail_stay_right():
    toks = tokenize(Source("<t>", "x = 1.0.0 + y"))
    plus = [t for t in toks if t.value == "+"][0]
    assert plus.span.col == 11


def test_a_huge_number_is_still_refused():
    with pytest.raises(IritError, match="too large"):
        tokenize(Source("<t>", "1e999.5"))
