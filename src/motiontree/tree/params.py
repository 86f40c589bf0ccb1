"""Typed skill parameters: declaration (:class:`ParamSpec`) and the type checks used on push."""

from __future__ import annotations

import numbers
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

# The types a param may declare. ``vector[N]`` is a vector of fixed length N.
PARAM_TYPES = ("bool", "int", "float", "str", "vector", "mapping", "list", "object", "any")

Checker = Callable[[Any], bool]


def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _is_vector(v: Any, length: int | None) -> bool:
    # numpy arrays are accepted as vectors too (duck-typed through tolist()).
    if hasattr(v, "tolist") and hasattr(v, "ndim"):
        if v.ndim != 1:
            return False
        v = v.tolist()
    if not isinstance(v, list | tuple):
        return False
    if length is not None and len(v) != length:
        return False
    return all(_is_number(x) for x in v)


def _is_mapping(v: Any) -> bool:
    if not isinstance(v, dict):
        return False
    for k, x in v.items():
        if not isinstance(k, str):
            return False
        if not (_is_number(x) or isinstance(x, bool | str) or _is_vector(x, None)):
            return False
    return True


def parse_type(type_name: str) -> tuple[str, int | None]:
    """Split ``"vector[3]"`` into ``("vector", 3)``; raise ``ValueError`` for unknown types."""
    base, length = type_name, None
    if type_name.startswith("vector[") and type_name.endswith("]"):
        base = "vector"
        try:
            length = int(type_name[7:-1])
        except ValueError:
            raise ValueError(f"bad vector length in {type_name!r}") from None
        if length < 1:
            raise ValueError(f"vector length must be >= 1 in {type_name!r}")
    if base not in PARAM_TYPES:
        raise ValueError(f"unknown param type {type_name!r}; known: {', '.join(PARAM_TYPES)}")
    return base, length


def make_checker(type_name: str) -> Checker:
    """A predicate telling whether a value fits ``type_name``; ``None`` (unset) always fits."""
    base, length = parse_type(type_name)
    checks: dict[str, Checker] = {
        "bool": lambda v: isinstance(v, bool),
        "int": lambda v: isinstance(v, int) and not isinstance(v, bool),
        "float": _is_number,
        "str": lambda v: isinstance(v, str),
        "vector": lambda v: _is_vector(v, length),
        "mapping": _is_mapping,
        "list": lambda v: isinstance(v, list),
        # an object param holds a world-object label (str) or id (int), or the object itself
        "object": lambda v: (
            (isinstance(v, str | int) and not isinstance(v, bool)) or hasattr(v, "label")
        ),
        "any": lambda v: True,
    }
    inner = checks[base]
    return lambda v: v is None or inner(v)


@dataclass(frozen=True, slots=True)
class ParamSpec:
    """Declares one skill parameter: its name, type, default and whether the tree must set it.

    Example::

        ParamSpec("timeout_s", "float", default=5.0, description="how long Wait waits")
        ParamSpec("target", "object", required=True)

    ``type`` is one of :data:`PARAM_TYPES` or ``"vector[N]"``. A required param has no
    default; the tree (file or code) must give it a value or bind it to the blackboard.
    """

    name: str
    type: str = "any"
    default: Any = None
    required: bool = False
    description: str = ""
    #: ontology class of an ``object`` param (checked against the world's ontology)
    object_class: str | None = None

    def __post_init__(self) -> None:
        parse_type(self.type)
        if not self.name.isidentifier():
            raise ValueError(f"param name {self.name!r} is not an identifier")
        if self.default is not None and not make_checker(self.type)(self.default):
            raise ValueError(
                f"default {self.default!r} of param {self.name!r} is not a {self.type}"
            )

    def check(self, value: Any) -> bool:
        """True when ``value`` fits this param's type (``None`` = unset always fits)."""
        return make_checker(self.type)(value)
