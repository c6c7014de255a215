"""AST nodes. Every node keeps the span of the token that names it."""
from __future__ import annotations

from dataclasses import dataclass, field

from .errors import Span


@dataclass(slots=True)
class Node:
    span: Span


@dataclass(slots=True)
class Num(Node):
    value: float


@dataclass(slots=True)
class Str(Node):
    value: str


@dataclass(slots=True)
class Name(Node):
    name: str


@dataclass(slots=True)
class Assign(Node):
    name: str
    value: Node


@dataclass(slots=True)
class Binary(Node):
    op: str
    left: Node
    right: Node


@dataclass(slots=True)
class Unary(Node):
    op: str
    operand: Node


@dataclass(slots=True)
class Call(Node):
    name: str
    args: list[Node]


@dataclass(slots=True)
class Seq(Node):
    """``a : b : c`` — evaluate in order, the value is the last one."""

    items: list[Node]


@dataclass(slots=True)
class FuncDef(Node):
    is_procedure: bool
    params: list[str]
    locals: list[str]
    body: list[Node] = field(default_factory=list)
    source: str = ""   # the definition's own text, from 'function' to the end of its body
