"""A for loop reaches its end within IRIT's small tolerance (summed steps drift)."""
from __future__ import annotations

import pytest

from support import run


@pytest.mark.parametrize("loop, count", [
    ("a = 0, 0.1, 0.3", 4),          # 0.1 + 0.1 + 0.1 is a hair above 0.3
    ("a = -0.04, -0.02, -0.5", 24),  # polytrnc.irt's loop ends on -0.5 too
    ("a = 0.1, 0.1, 1", 10),
    ("a = 0, 1, 1.999999", 3),       # within the tolerance
    ("a = 0, 1, 1.99999", 2),        # beyond it
    ("a = 0, -1, -1.99999", 2),
    ("a = 0, 1e-9, 1e-8", 11),       # a tiny step keeps a tolerance of its own size
])
def test_loop_counts_as_in_irit(loop, count):
    out = run(f'n = 0; for ({loop}, n = n + 1); printf("%d\\n", list(n));', init=False)
    assert out == f"{count}\n"
