"""The :class:`Condition` base of every skill condition and what the kinds share: the
comparison operators, ``$name`` thresholds (:class:`ParamRef`) and the lookups of bound,
placed objects, so each condition kind only says what it tests."""

from __future__ import annotations

import operator
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from motiontree.world.condition_context import ConditionContext
from motiontree.world.errors import ConditionEvaluationError
from motiontree.world.model import WorldObject

OPERATORS: dict[str, Callable[[Any, Any], bool]] = {
    "==": operator.eq,
    "!=": operator.ne,
    ">": operator.gt,
    "<": operator.lt,
    ">=": operator.ge,
    "<=": operator.le,
}
ORDERING_OPERATORS: frozenset[str] = frozenset({">", "<", ">=", "<="})


@dataclass(frozen=True)
class ParamRef:
    """A threshold that is the current value of skill parameter ``name`` (``"$name"``)."""

    name: str

    def __str__(self) -> str:
        return f"${self.name}"


Value = float | int | bool | str | ParamRef


def resolve_value(v: Value, ctx: ConditionContext) -> Any:
    """The threshold ``v`` now: a literal, or the current value of the param it names."""
    return ctx.value(v.name) if isinstance(v, ParamRef) else v


def value_spec(v: Value) -> Any:
    """The YAML form of ``v`` (``"$name"`` for a :class:`ParamRef`)."""
    return str(v) if isinstance(v, ParamRef) else v


def value_params(v: Value) -> frozenset[str]:
    """The param ``v`` reads, if it is a :class:`ParamRef`."""
    return frozenset({v.name}) if isinstance(v, ParamRef) else frozenset()


def compare(cond: Condition, left: Any, op: str, right: Any) -> bool:
    """``left op right``; values that cannot be compared are a :class:`ConditionEvaluationError`."""
    try:
        return bool(OPERATORS[op](left, right))
    except TypeError as exc:
        raise ConditionEvaluationError(
            str(cond), f"cannot compare {left!r} {op} {right!r}"
        ) from exc


def placed(ctx: ConditionContext, param: str) -> WorldObject | None:
    """The bound object if it is an instance of the context's world (has a pose)."""
    obj = ctx.resolve(param)
    if obj is None or obj.id < 0 or obj.id not in ctx.world:
        return None
    return obj


class Condition(ABC):
    """A boolean test of the world, evaluated every tick a skill checks its conditions."""

    @abstractmethod
    def evaluate(self, ctx: ConditionContext) -> bool:
        """Whether the condition holds for the current world and bindings."""

    @abstractmethod
    def param_names(self) -> frozenset[str]:
        """Every skill parameter the condition reads (objects and ``$`` thresholds)."""

    @abstractmethod
    def to_spec(self) -> object:
        """The YAML form; ``condition_from_spec(c.to_spec()) == c``."""
