"""Typed skill parameters: declaration (:class:`ParamSpec`) and the type checks used on push."""

from __future__ import annotations

import functools
import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

# The types a param may declare. ``vector[N]`` is a vector of fixed length N.
PARAM_TYPES = (
    "bool",
    "int",
    "float",
    "str",
    "vector",
    "mapping",
    "list",
    "object",
    "condition",
    "any",
)
# Port directions (BT.CPP's input / output / bidirectional ports, py_trees' READ / WRITE):
# a primitive reads every param before its tick; only "out" and "inout" are pushed after it.
DIRECTIONS = ("in", "out", "inout")

Checker = Callable[[Any], bool]


def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _is_finite_number(v: Any) -> bool:
    # one rule for every entry point (docs/semantics.md): NaN and inf are no parameter values
    # unless the ParamSpec allows them (finite=False); an int beyond the float range is none
    if not _is_number(v):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:
        return False


def _is_vector(v: Any, length: int | None, number: Checker = _is_number) -> bool:
    # numpy arrays are accepted as vectors too (duck-typed through tolist()).
    if hasattr(v, "tolist") and hasattr(v, "ndim"):
        if v.ndim != 1:
            return False
        v = v.tolist()
    if not isinstance(v, list | tuple):
        return False
    if length is not None and len(v) != length:
        return False
    return all(number(x) for x in v)


def _is_mapping(v: Any, number: Checker = _is_number) -> bool:
    if not isinstance(v, dict):
        return False
    for k, x in v.items():
        if not isinstance(k, str):
            return False
        if not (number(x) or isinstance(x, bool | str) or _is_vector(x, None, number)):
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


@functools.lru_cache(maxsize=256)
def make_checker(type_name: str, *, finite: bool = True) -> Checker:
    """A predicate telling whether a value fits ``type_name``; ``None`` (unset) always fits.

    With ``finite`` (the default) a NaN or infinite number does not fit a ``float``, nor
    inside a ``vector`` or ``mapping``. Cached: a pure function of its arguments, called
    for every param of every node a loader builds (a BT.CPP import of 100,000 leaves spent
    half its time here, benchmarks/loaders.py)."""
    base, length = parse_type(type_name)
    number = _is_finite_number if finite else _is_number
    checks: dict[str, Checker] = {
        "bool": lambda v: isinstance(v, bool),
        "int": lambda v: isinstance(v, int) and not isinstance(v, bool),
        "float": number,
        "str": lambda v: isinstance(v, str),
        "vector": lambda v: _is_vector(v, length, number),
        "mapping": lambda v: _is_mapping(v, number),
        "list": lambda v: isinstance(v, list),
        # an object param holds a world-object label (str) or id (int), or the object itself
        "object": lambda v: (
            (isinstance(v, str | int) and not isinstance(v, bool)) or hasattr(v, "label")
        ),
        # a condition param holds a parsed condition (the loader parses its spec)
        "condition": lambda v: callable(getattr(v, "evaluate", None)),
        "any": lambda v: True,
    }
    inner = checks[base]
    return lambda v: v is None or inner(v)


@dataclass(frozen=True, slots=True)
class ParamSpec:
    """Declares one skill parameter: its name, type, default, direction and whether the tree
    must set it.

    Example::

        ParamSpec("timeout_s", "float", default=5.0, description="how long Wait waits")
        ParamSpec("target", "object", required=True)
        ParamSpec("contact_lost_t_s", "float", direction="out")

    ``type`` is one of :data:`PARAM_TYPES` or ``"vector[N]"``. A required param has no
    default; the tree (file or code) must give it a value or bind it to the blackboard.
    ``direction`` is ``"in"`` (the default: read before the tick, never written back),
    ``"out"`` or ``"inout"`` (what the primitive assigns is pushed to the blackboard after
    its tick, docs/semantics.md "Blackboard"). Assigning an ``in`` param is an error.
    """

    name: str
    type: str = "any"
    default: Any = None
    required: bool = False
    description: str = ""
    #: ontology class of an ``object`` param (checked against the world's ontology)
    object_class: str | None = None
    direction: str = "in"
    finite: bool = True
    """Numbers must be finite (NaN / inf refused at load and on push); False allows them."""

    def __post_init__(self) -> None:
        parse_type(self.type)
        if self.direction not in DIRECTIONS:
            raise ValueError(
                f"direction of param {self.name!r} must be one of {', '.join(DIRECTIONS)}, "
                f"got {self.direction!r}"
            )
        if not self.name.isidentifier():
            raise ValueError(f"param name {self.name!r} is not an identifier")
        if self.default is not None and not make_checker(self.type, finite=self.finite)(
            self.default
        ):
            raise ValueError(
                f"default {self.default!r} of param {self.name!r} is not a {self.type}"
            )

    @property
    def writes(self) -> bool:
        """True for ``out`` / ``inout`` params: pushed to the blackboard after a tick."""
        return self.direction != "in"

    def check(self, value: Any) -> bool:
        """True when ``value`` fits this param's type (``None`` = unset always fits)."""
        return make_checker(self.type, finite=self.finite)(value)
