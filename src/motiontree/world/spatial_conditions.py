"""Conditions between two placed objects of the world: a scene-graph relation, an Allen
interval relation of their boxes on a world axis, and the distance of their origins along
an axis (the alignment and contact tests of the paper's insertion branches)."""

from __future__ import annotations

from dataclasses import dataclass

from motiontree.world.allen import ALLEN_TOLERANCE_M, AXES, AllenRelation, allen_relation
from motiontree.world.condition_base import (
    Condition,
    Value,
    compare,
    placed,
    resolve_value,
    value_params,
    value_spec,
)
from motiontree.world.condition_context import ConditionContext
from motiontree.world.errors import ConditionEvaluationError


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
