"""Conditions on one bound object (paper §III-A.3): its type in the ontology, whether it is
grounded, whether it has a property, and a comparison of a property with a threshold."""

from __future__ import annotations

from dataclasses import dataclass

from motiontree.world.condition_base import (
    Condition,
    Value,
    compare,
    resolve_value,
    value_params,
    value_spec,
)
from motiontree.world.condition_context import ConditionContext


@dataclass(frozen=True)
class IsType(Condition):
    """``isType(x, t)``: the object bound to ``param`` is a ``type_name`` (or a subclass)."""

    param: str
    type_name: str

    def evaluate(self, ctx: ConditionContext) -> bool:
        obj = ctx.resolve(self.param)
        return obj is not None and ctx.world.is_type(obj, self.type_name)

    def param_names(self) -> frozenset[str]:
        return frozenset({self.param})

    def to_spec(self) -> object:
        return {"is_type": [self.param, self.type_name]}

    def __str__(self) -> str:
        return f"isType({self.param}, {self.type_name})"


@dataclass(frozen=True)
class IsGrounded(Condition):
    """``isGrounded(x)``: ``param`` is bound to an instantiated object (id >= 0)."""

    param: str

    def evaluate(self, ctx: ConditionContext) -> bool:
        obj = ctx.resolve(self.param)
        return obj is not None and obj.id >= 0

    def param_names(self) -> frozenset[str]:
        return frozenset({self.param})

    def to_spec(self) -> object:
        return {"is_grounded": self.param}

    def __str__(self) -> str:
        return f"isGrounded({self.param})"


@dataclass(frozen=True)
class HasProperty(Condition):
    """``hasProperty(x, p)``: the object bound to ``param`` has property ``key``."""

    param: str
    key: str

    def evaluate(self, ctx: ConditionContext) -> bool:
        obj = ctx.resolve(self.param)
        return obj is not None and self.key in obj.properties

    def param_names(self) -> frozenset[str]:
        return frozenset({self.param})

    def to_spec(self) -> object:
        return {"has_property": [self.param, self.key]}

    def __str__(self) -> str:
        return f"hasProperty({self.param}, {self.key})"


@dataclass(frozen=True)
class PropertyCompare(Condition):
    """``property(op x[key] value)``: e.g. ``src[WrenchNorm] > 10`` (N)."""

    param: str
    key: str
    op: str
    value: Value

    def evaluate(self, ctx: ConditionContext) -> bool:
        obj = ctx.resolve(self.param)
        if obj is None or self.key not in obj.properties:
            return False
        return compare(self, obj.properties[self.key], self.op, resolve_value(self.value, ctx))

    def param_names(self) -> frozenset[str]:
        return frozenset({self.param}) | value_params(self.value)

    def to_spec(self) -> object:
        return {"property": [self.param, self.key, self.op, value_spec(self.value)]}

    def __str__(self) -> str:
        return f"property({self.param}[{self.key}] {self.op} {self.value})"
