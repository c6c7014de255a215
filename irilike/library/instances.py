"""IRIT's instances: instance(name, mat) places the object of a variable by a matrix,
referring to it by name (looked up where the instance is used: the display, bbox)."""
from __future__ import annotations

from typing import Any

from ..lang.builtins import STR, P, builtin, type_name
from ..lang.errors import IritError
from ..model import transform as tf
from ..model.geom import Instance
from ..model.values import IObj, IritList, Matrix

#: instances of instances followed at most this deep (a cycle is an error, not a hang)
_MAX_DEPTH = 64


def has_instances(value: Any) -> bool:
    """Whether a value holds an instance at any depth."""
    if isinstance(value, Instance):
        return True
    if isinstance(value, IritList):
        return any(has_instances(v) for v in value.items)
    return False


def expand_instances(st: Any, value: Any, depth: int = 0) -> Any:
    """``value`` with every instance replaced by a copy of the object it names, moved by
    its matrix (named as the instance, with its attributes over the original's); values
    without instances come back as they are."""
    if not has_instances(value):
        return value
    if depth > _MAX_DEPTH:
        raise IritError(f"instances refer to each other more than {_MAX_DEPTH} levels deep "
                        "(a cycle?)")
    if isinstance(value, IritList):
        out = IritList(expand_instances(st, v, depth) for v in value.items)
        out.attrs = dict(value.attrs)
        out.name = value.name
        return out
    target = st.get(value.ref)
    if target is None:
        raise IritError(f"instance '{value.name or ''}': no object named '{value.ref}' to "
                        "instantiate (it was freed or renamed)")
    try:
        placed = tf.transform(expand_instances(st, target, depth + 1), value.m)
    except TypeError:
        raise IritError(f"instance '{value.name or ''}': '{value.ref}' holds a "
                        f"{type_name(target)}, which cannot be placed by a matrix") from None
    placed.name = value.name
    placed.attrs = {**placed.attrs, **value.attrs}
    return placed


@builtin("instance", P("name", STR), P("mat", Matrix), group="transforms",
         help="instance(name, mat): an instance of the object the variable called name holds, "
              "placed by the matrix mat. It refers to the object by name: drawing it or bbox "
              "uses what the variable holds then; save writes the reference (an INSTANCE "
              "record) and load reads it back. As in IRIT, multiplying an instance by a matrix "
              "leaves it as it is (make a new instance with the product of the matrices), and "
              "Booleans and other geometry do not take instances.")
def _instance(st: Any, name: str, mat: Matrix) -> Instance:
    ref = name.strip()
    target = st.get(ref)
    if not ref or target is None:
        raise IritError(f"instance: no object named '{name}' to instantiate", arg=0)
    if not isinstance(target, IObj) or isinstance(target, Matrix):
        raise IritError(f"instance: '{name}' holds a {type_name(target)}; an instance places "
                        "geometry", arg=0)
    return Instance(ref, mat.m)
