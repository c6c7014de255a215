"""Drawing attributes read from objects: a copied missing colour draws the default."""
from __future__ import annotations

import pytest

from irilike.illustrate.styletable import style_from_attrs
from irilike.lang.errors import IritError
from irilike.model.values import UNDEF, IritList


@pytest.mark.parametrize("none", [UNDEF, IritList([])])
def test_a_colour_with_no_value_is_the_default(none):
    # attrib(b, "color", getattr(a, "color")) when a has none (IRIT: an empty list)
    s = style_from_attrs({"color": ("color", none)}, "b")
    assert s.rgb is None


def test_a_wrong_colour_is_still_an_error():
    with pytest.raises(IritError, match="color of object 'b' must be a number"):
        style_from_attrs({"color": ("color", IritList([1.0]))}, "b")
