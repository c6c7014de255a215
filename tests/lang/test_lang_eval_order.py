"""Operands are evaluated as IRIT evaluates them: a binary operator's right operand
first, a function's arguments left to right (seen through a function that prints)."""
from __future__ import annotations

from support import run

PRINTS = 'f = function(x): printf("%d|", list(x)): return = x;\n'


def test_right_operand_first_arguments_left_to_right():
    out = run(PRINTS + """
a = f(1) + f(2);
a = f(3) - f(4) * f(5);
a = list(f(6), f(7), f(8));
a = f(9) == f(10);
a = sin(f(11)) + cos(f(12));
a = -f(15) + f(16);
a = f(17) + f(18) + f(19);
a = f(20) < f(21);
""", init=False)
    assert out == "2|1|5|4|3|6|7|8|10|9|12|11|16|15|19|18|17|21|20|"


def test_a_chain_of_sums_still_adds_left_to_right():
    # the order of evaluation changes, not the order of the sum (strings concatenate in order)
    out = run(PRINTS + 'a = "x" + f(1) + "y" + f(2); printf("%s\\n", list(a));', init=False)
    assert out == "2|1|x1y2\n"


def test_logical_operators_still_short_circuit_left_first():
    out = run(PRINTS + "if (f(0) && f(3), a = 1);\nif (f(4) || f(5), a = 1);", init=False)
    assert out == "0|4|"


def test_a_variable_on_the_left_is_read_after_the_right_operand():
    out = run('s = 1;\ng = function(): s = 10: return = 2;\na = s + g(); printf("%g\\n", list(a));',
              init=False)
    assert out == "12\n"
