"""What the condition kinds share: operators, ``$name`` thresholds, comparisons, placement."""

from __future__ import annotations

import pytest

from motiontree.world.conditions import (
    OPERATORS,
    ORDERING_OPERATORS,
    IsGrounded,
    ParamRef,
    StaticContext,
    compare,
    placed,
    resolve_value,
    value_params,
    value_spec,
)
from motiontree.world.errors import ConditionEvaluationError
from motiontree.world.model import WorldObject

from .helpers import ctx_for


def test_operators() -> None:
    assert set(OPERATORS) == {"==", "!=", ">", "<", ">=", "<="}
    assert set(OPERATORS) - {"==", "!="} == ORDERING_OPERATORS
    assert OPERATORS["<="](1, 1) and not OPERATORS["!="](1, 1)


def test_param_ref_thresholds() -> None:
    ctx = ctx_for()
    ref = ParamRef("force_max")
    assert str(ref) == "$force_max" and value_spec(ref) == "$force_max" and value_spec(3) == 3
    assert resolve_value(ref, ctx) == 10.0 and resolve_value(2.5, ctx) == 2.5
    assert value_params(ref) == {"force_max"} and value_params(1.0) == frozenset()


def test_compare_raises_a_typed_error_naming_the_condition() -> None:
    cond = IsGrounded("x")
    assert compare(cond, 2, ">", 1) and not compare(cond, 2, "<", 1)
    with pytest.raises(ConditionEvaluationError, match="cannot compare 'red' > 10") as e:
        compare(cond, "red", ">", 10)
    assert "isGrounded(x)" in str(e.value)


def test_placed_needs_an_instance_of_the_world() -> None:
    ctx = ctx_for()
    obj = placed(ctx, "piston")
    assert obj is not None and obj.label == "piston"
    assert placed(ctx, "unbound") is None

    class Elsewhere(StaticContext):
        def resolve(self, param: str) -> WorldObject | None:
            return WorldObject(10_000, "Piston", "other_world_piston")

    assert placed(Elsewhere(ctx.world), "x") is None
