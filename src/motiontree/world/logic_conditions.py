"""The logic combinators of conditions: ``not``, ``all`` and ``any``; they read what their
children read, and ``all`` / ``any`` evaluate left to right and short-circuit."""

from __future__ import annotations

from dataclasses import dataclass

from motiontree.world.condition_base import Condition
from motiontree.world.condition_context import ConditionContext


@dataclass(frozen=True)
class Not(Condition):
    """Negation of one condition."""

    child: Condition

    def evaluate(self, ctx: ConditionContext) -> bool:
        return not self.child.evaluate(ctx)

    def param_names(self) -> frozenset[str]:
        return self.child.param_names()

    def to_spec(self) -> object:
        return {"not": self.child.to_spec()}

    def __str__(self) -> str:
        return f"not {self.child}"


@dataclass(frozen=True)
class All(Condition):
    """Conjunction: every child holds (evaluated left to right, short-circuit)."""

    children: tuple[Condition, ...]

    def evaluate(self, ctx: ConditionContext) -> bool:
        return all(c.evaluate(ctx) for c in self.children)

    def param_names(self) -> frozenset[str]:
        return frozenset().union(*(c.param_names() for c in self.children))

    def to_spec(self) -> object:
        return {"all": [c.to_spec() for c in self.children]}

    def __str__(self) -> str:
        return "(" + " and ".join(str(c) for c in self.children) + ")"


@dataclass(frozen=True)
class AnyOf(Condition):
    """Disjunction: at least one child holds (left to right, short-circuit)."""

    children: tuple[Condition, ...]

    def evaluate(self, ctx: ConditionContext) -> bool:
        return any(c.evaluate(ctx) for c in self.children)

    def param_names(self) -> frozenset[str]:
        return frozenset().union(*(c.param_names() for c in self.children))

    def to_spec(self) -> object:
        return {"any": [c.to_spec() for c in self.children]}

    def __str__(self) -> str:
        return "(" + " or ".join(str(c) for c in self.children) + ")"


Any_ = AnyOf
"""Alias of :class:`AnyOf` (the contract's name)."""
