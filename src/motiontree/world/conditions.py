"""Conditions over world objects (paper §III-A.3): the pre-/post-conditions of skills.

Each condition is a small frozen dataclass whose fields are the whole meaning, so a static
analyser can read them (and prune contradicting branches) without evaluating anything.
:meth:`Condition.evaluate` reads the world through a :class:`ConditionContext` that maps
skill parameter names to the world objects they are bound to right now.

A condition about a parameter that is unbound (``resolve`` returns ``None``) is false,
so ``Not`` of it is true; a missing property makes a comparison false. Values that cannot
be compared raise :class:`ConditionEvaluationError` — that is a bug, not a world state.

Sections, in order: the contexts (what a condition reads the world through), the base and
what the kinds share, one-object conditions (type, grounded, property), two-object ones
(scene-graph relation, Allen interval, axis distance) and the combinators not / all / any.
The YAML form is parsed by :func:`~motiontree.world.condition_spec.condition_from_spec` and
checked by :func:`~motiontree.world.condition_spec.validate_condition`.
"""

from __future__ import annotations

import operator
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from motiontree.world.allen import ALLEN_TOLERANCE_M, AXES, AllenRelation, allen_relation
from motiontree.world.errors import ConditionEvaluationError
from motiontree.world.model import WorldModel, WorldObject

# --------------------------------------------------------------------------------------
# What a condition reads the world through: the :class:`ConditionContext` protocol (the
# running tree's world and the current bindings of skill params to world objects) and
# :class:`StaticContext`, fixed bindings for tests, tools and the CLI.


class ConditionContext(Protocol):
    """What a condition needs from the running tree: the world and the current bindings."""

    world: WorldModel

    def resolve(self, param: str) -> WorldObject | None:
        """The world object ``param`` is bound to now; ``None`` if unbound or abstract."""
        ...

    def value(self, param: str) -> Any:
        """The current (blackboard) value of skill parameter ``param``."""
        ...


@dataclass
class StaticContext:
    """A :class:`ConditionContext` over fixed bindings — for tests, tools and the CLI.

    ``bindings`` maps a parameter to an object id or label (``None`` = unbound);
    ``values`` maps a parameter to its plain value (thresholds referenced by ``$name``).
    """

    world: WorldModel
    bindings: Mapping[str, int | str | None] = field(default_factory=dict)
    values: Mapping[str, Any] = field(default_factory=dict)

    def resolve(self, param: str) -> WorldObject | None:
        ref = self.bindings.get(param)
        if ref is None:
            return None
        obj = self.world.get(ref) if isinstance(ref, int) else self.world.by_label(ref)
        return obj if obj.is_grounded else None

    def value(self, param: str) -> Any:
        return self.values.get(param)


# --------------------------------------------------------------------------------------
# The :class:`Condition` base of every skill condition and what the kinds share: the
# comparison operators, ``$name`` thresholds (:class:`ParamRef`) and the lookups of bound,
# placed objects, so each condition kind only says what it tests.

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


# --------------------------------------------------------------------------------------
# Conditions on one bound object (paper §III-A.3): its type in the ontology, whether it is
# grounded, whether it has a property, and a comparison of a property with a threshold.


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


# --------------------------------------------------------------------------------------
# Conditions between two placed objects of the world: a scene-graph relation, an Allen
# interval relation of their boxes on a world axis, and the distance of their origins along
# an axis (the alignment and contact tests of the paper's insertion branches).


@dataclass(frozen=True)
class RelationCondition(Condition):
    """``relation(s, predicate, o)``: the direct edge or stored triple exists."""

    subject: str
    predicate: str
    obj: str

    def evaluate(self, ctx: ConditionContext) -> bool:
        s, o = placed(ctx, self.subject), placed(ctx, self.obj)
        return (
            s is not None and o is not None and ctx.world.has_relation(s.id, self.predicate, o.id)
        )

    def param_names(self) -> frozenset[str]:
        return frozenset({self.subject, self.obj})

    def to_spec(self) -> object:
        return {"relation": [self.subject, self.predicate, self.obj]}

    def __str__(self) -> str:
        return f"relation({self.subject}, {self.predicate}, {self.obj})"


@dataclass(frozen=True)
class AllenCondition(Condition):
    """ "a RELATION b on AXIS" between the world-axis-aligned boxes of two objects.

    ``AllenCondition("gripper", AllenRelation.DURING, "x", "target")`` holds when the
    gripper's x-extent lies strictly inside the target's.
    """

    a: str
    relation: AllenRelation
    axis: str
    b: str
    tolerance_m: float = ALLEN_TOLERANCE_M

    def evaluate(self, ctx: ConditionContext) -> bool:
        oa, ob = placed(ctx, self.a), placed(ctx, self.b)
        if oa is None or ob is None:
            return False
        i = AXES[self.axis]
        a_lo, a_hi = ctx.world.world_box(oa.id)
        b_lo, b_hi = ctx.world.world_box(ob.id)
        try:
            rel = allen_relation(
                float(a_lo[i]), float(a_hi[i]), float(b_lo[i]), float(b_hi[i]), self.tolerance_m
            )
        except ValueError as exc:
            raise ConditionEvaluationError(
                str(self), f"{oa.label!r} or {ob.label!r} has no extent on {self.axis}: {exc}"
            ) from exc
        return rel is self.relation

    def param_names(self) -> frozenset[str]:
        return frozenset({self.a, self.b})

    def to_spec(self) -> object:
        spec: list[object] = [self.a, self.relation.value, self.axis, self.b]
        if self.tolerance_m != ALLEN_TOLERANCE_M:
            spec.append(self.tolerance_m)
        return {"allen": spec}

    def __str__(self) -> str:
        return f"allen({self.a} {self.relation.value} {self.b} on {self.axis})"


@dataclass(frozen=True)
class DistanceCompare(Condition):
    """Signed ``a − b`` (or ``|a − b|``) of the object origins along a world axis, in m.

    The paper's "vertical distance to the target < 4 cm" is
    ``DistanceCompare("piston", "target", "z", "<", 0.04, absolute=True)``.
    """

    a: str
    b: str
    axis: str
    op: str
    value: Value
    absolute: bool = False

    def evaluate(self, ctx: ConditionContext) -> bool:
        oa, ob = placed(ctx, self.a), placed(ctx, self.b)
        if oa is None or ob is None:
            return False
        i = AXES[self.axis]
        d = float(ctx.world.world_pose(oa.id)[0][i] - ctx.world.world_pose(ob.id)[0][i])
        if self.absolute:
            d = abs(d)
        return compare(self, d, self.op, resolve_value(self.value, ctx))

    def param_names(self) -> frozenset[str]:
        return frozenset({self.a, self.b}) | value_params(self.value)

    def to_spec(self) -> object:
        key = "abs_distance" if self.absolute else "distance"
        return {key: [self.a, self.b, self.axis, self.op, value_spec(self.value)]}

    def __str__(self) -> str:
        d = f"|{self.a} - {self.b}|" if self.absolute else f"({self.a} - {self.b})"
        return f"distance_{self.axis}{d} {self.op} {self.value}"


# --------------------------------------------------------------------------------------
# The logic combinators of conditions: ``not``, ``all`` and ``any``; they read what their
# children read, and ``all`` / ``any`` evaluate left to right and short-circuit.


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

__all__ = [
    "OPERATORS",
    "ORDERING_OPERATORS",
    "All",
    "AllenCondition",
    "AnyOf",
    "Any_",
    "Condition",
    "ConditionContext",
    "DistanceCompare",
    "HasProperty",
    "IsGrounded",
    "IsType",
    "Not",
    "ParamRef",
    "PropertyCompare",
    "RelationCondition",
    "StaticContext",
    "Value",
]
