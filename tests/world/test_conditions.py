"""Condition evaluation against the piston world (paper §III-A.3 and §IV-B branches): the
rules docs/world.md states, across condition kinds, through ``motiontree.world.conditions``.
Per-kind tests: test_object_conditions.py, test_spatial_conditions.py, test_logic_conditions.py."""

from __future__ import annotations

import pytest

from motiontree.world.allen import AllenRelation
from motiontree.world.conditions import (
    All,
    AllenCondition,
    Any_,
    AnyOf,
    DistanceCompare,
    IsGrounded,
    IsType,
    Not,
    ParamRef,
    PropertyCompare,
    RelationCondition,
    StaticContext,
)
from motiontree.world.errors import ConditionEvaluationError
from motiontree.world.model import WorldObject

from .helpers import ctx_for


def test_paper_wrench_condition_with_literal_and_param_threshold() -> None:
    ctx = ctx_for(wrench_norm_n=12.0)
    assert PropertyCompare("src", "WrenchNorm", ">", 10).evaluate(ctx)
    assert PropertyCompare("src", "WrenchNorm", ">", ParamRef("force_max")).evaluate(ctx)
    ctx.world.set_property(ctx.world.by_label("ft_sensor").id, "WrenchNorm", 5.0)
    assert not PropertyCompare("src", "WrenchNorm", ">", ParamRef("force_max")).evaluate(ctx)
    assert PropertyCompare("src", "WrenchNorm", "<=", 5.0).evaluate(ctx)
    assert PropertyCompare("src", "WrenchNorm", "==", 5.0).evaluate(ctx)
    assert not PropertyCompare("src", "WrenchNorm", "!=", 5.0).evaluate(ctx)
    assert not PropertyCompare("src", "Missing", ">", 0).evaluate(ctx)


def test_incomparable_values_raise_typed_error() -> None:
    ctx = ctx_for()
    with pytest.raises(ConditionEvaluationError, match="cannot compare"):
        PropertyCompare("src", "WrenchNorm", ">", "high").evaluate(ctx)


def test_allen_on_object_without_size_is_an_error() -> None:
    ctx = ctx_for()
    with pytest.raises(ConditionEvaluationError, match="no extent"):
        AllenCondition("src", AllenRelation.DURING, "x", "target").evaluate(ctx)


def test_logic_combinators_and_unbound_params() -> None:
    ctx = ctx_for()
    t, f = IsGrounded("piston"), IsGrounded("unbound")
    assert Not(f).evaluate(ctx) and not Not(t).evaluate(ctx)
    assert All((t, t)).evaluate(ctx) and not All((t, f)).evaluate(ctx)
    assert AnyOf((f, t)).evaluate(ctx) and not AnyOf((f, f)).evaluate(ctx)
    assert Any_ is AnyOf
    assert not DistanceCompare("unbound", "target", "z", "<", 1.0).evaluate(ctx)


def test_abstract_object_is_not_grounded() -> None:
    ctx = ctx_for()

    class AbstractCtx(StaticContext):
        def resolve(self, param: str) -> WorldObject | None:
            return WorldObject(-1, "Piston", "some_piston")

    a = AbstractCtx(ctx.world)
    assert not IsGrounded("x").evaluate(a)
    assert IsType("x", "Workpiece").evaluate(a)  # the type of an abstract object is known
    assert not DistanceCompare("x", "x", "z", "==", 0.0).evaluate(a)  # but it has no pose


def test_param_names_include_thresholds() -> None:
    c = All(
        (
            PropertyCompare("src", "WrenchNorm", ">", ParamRef("force_max")),
            Not(DistanceCompare("piston", "target", "z", "<", ParamRef("near_m"), absolute=True)),
            RelationCondition("gripper", "contain", "piston"),
        )
    )
    assert c.param_names() == {"src", "force_max", "piston", "target", "near_m", "gripper"}


def test_str_is_readable() -> None:
    assert str(PropertyCompare("src", "WrenchNorm", ">", 10)) == "property(src[WrenchNorm] > 10)"
    assert str(AllenCondition("g", AllenRelation.DURING, "x", "t")) == "allen(g during t on x)"
    assert str(Not(IsGrounded("p"))) == "not isGrounded(p)"
    assert (
        str(DistanceCompare("p", "t", "z", "<", ParamRef("d"), absolute=True))
        == "distance_z|p - t| < $d"
    )
    assert str(AnyOf((IsGrounded("a"), IsType("b", "T")))) == "(isGrounded(a) or isType(b, T))"
