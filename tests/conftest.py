"""Fixtures shared by every test directory (helpers live in support.py)."""
from __future__ import annotations

import pytest

from support import run


@pytest.fixture
def irun():
    return run
