"""instance(): a reference by name with a matrix; drawn and measured as what the name
holds, saved as an INSTANCE record and read back."""
import numpy as np
import pytest

from irilike.io.itd import dumps_itd, load_itd
from irilike.lang.errors import IritError
from irilike.model.geom import Instance, PolyObj


def test_instance_bbox_follows_the_named_object(run):
    st = run("""b = box(vector(0, 0, 0), 1, 1, 1);
f = instance("B", scale(vector(2, 2, 2)) * trans(vector(1, 0, 0)));
bb1 = bbox(f);
b = box(vector(0, 0, 0), 2, 1, 1);
bb2 = bbox(list(f, b));""")
    f = st.get("f")
    assert isinstance(f, Instance) and f.ref == "B"
    assert [v for v in st.get("bb1").items] == [1.0, 3.0, 0.0, 2.0, 0.0, 2.0]
    # the changed original: x to 2 * 2 + 1
    assert [v for v in st.get("bb2").items] == [0.0, 5.0, 0.0, 2.0, 0.0, 2.0]


def test_transforming_an_instance_keeps_it_as_it_is(run):
    # IRIT 11 leaves an instance times a matrix unchanged (checked with IRIT)
    st = run("""b = box(vector(0, 0, 0), 1, 1, 1);
f = instance("b", trans(vector(2, 0, 0)));
g = f * trans(vector(0, 0, 5));""")
    assert np.allclose(st.get("g").m, st.get("f").m)


def test_instance_round_trips_through_a_data_file(tmp_path):
    m = np.eye(4)
    m[3, :3] = (2.0, 0.0, 1.5)
    inst = Instance("final", m)
    inst.name = "f1"
    inst.set_attr("color", 3.0)
    text = dumps_itd(inst)
    assert "[INSTANCE FINAL" in text
    p = tmp_path / "i.itd"
    p.write_text(text)
    [back] = load_itd(str(p))
    assert isinstance(back, Instance) and back.ref == "FINAL"
    assert np.allclose(back.m, m) and back.get_attr("color") == 3.0


def test_view_draws_the_instance_as_its_object(run):
    st = run("""b = box(vector(0, 0, 0), 1, 1, 1);
f = instance("b", trans(vector(2, 0, 0)));
viewobj(f);""")
    shown = st.display[-1]
    assert isinstance(shown, PolyObj) and shown.name == "f"
    assert np.isclose(shown.verts[:, 0].min(), 2.0)


def test_instance_mistakes(run):
    with pytest.raises(IritError, match="no object named 'nosuch'"):
        run('f = instance("nosuch", trans(vector(1, 0, 0)));')
    with pytest.raises(IritError, match="no object named 'b'"):
        run('b = box(vector(0, 0, 0), 1, 1, 1); f = instance("b", trans(vector(1, 0, 0))); free(b); x = bbox(f);')
    with pytest.raises(IritError, match="cycle"):
        run('b = box(vector(0, 0, 0), 1, 1, 1); a = instance("b", trans(vector(1, 0, 0))); '
            'b = instance("a", trans(vector(1, 0, 0))); x = bbox(a);')
    with pytest.raises(IritError, match="holds a number"):
        run('b = 3; f = instance("b", trans(vector(1, 0, 0)));')
    with pytest.raises(IritError, match="cannot be placed by a matrix"):
        run('b = box(vector(0, 0, 0), 1, 1, 1); f = instance("b", trans(vector(1, 0, 0))); '
            'b = list(1, 2); x = bbox(f);')
