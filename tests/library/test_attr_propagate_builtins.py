"""attrprop: the list, and every object inside it at any depth, get the attribute."""
import pytest

from irilike.lang.errors import IritError
from irilike.model.values import UNDEF


def test_attrprop_reaches_nested_objects_not_nested_lists(run):
    st = run("""a = box(vector(0, 0, 0), 1, 1, 1);
c = circle(vector(0, 0, 0), 1);
L = list(a, list(c, list(point(1, 2, 3))), 3);
attrprop(L, "Color", 4);
ta = getattr(nth(L, 1), "color");
tc = getattr(nth(nth(L, 2), 1), "color");
tp = getattr(nth(nth(nth(L, 2), 2), 1), "color");
tl = getattr(L, "color");
tn = getattr(nth(L, 2), "color");
orig = getattr(a, "color");""")
    assert (st.get("ta"), st.get("tc"), st.get("tp"), st.get("tl")) == (4.0, 4.0, 4.0, 4.0)
    # as in IRIT: a nested list gets it only through its items; the variable a is a copy
    assert st.get("tn") is UNDEF and st.get("orig") is UNDEF


def test_attrprop_on_one_object_is_attrib_and_values_are_not_shared(run):
    st = run("""b = sphere(point(0, 0, 0), 1);
attrprop(b, "rgb", "1,2,3");
L = list(b, b);
attrprop(L, "tag", list(1, 2));
attrib(nth(L, 1), "x", 1);
r = getattr(b, "rgb");""")
    assert st.get("r") == "1,2,3"
    items = st.get("L").items
    assert items[0].get_attr("tag") is not items[1].get_attr("tag")


def test_attrprop_mistakes(run):
    with pytest.raises(IritError, match="cannot carry attributes"):
        run('attrprop(3, "color", 2);')
    with pytest.raises(IritError, match="attribute name is empty"):
        run('b = sphere(point(0, 0, 0), 1); attrprop(b, " ", 2);')
