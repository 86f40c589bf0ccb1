"""Condition evaluation against the piston world (paper §III-A.3 and §IV-B branches)."""

from __future__ import annotations

import pytest

from motiontree.world.allen import AllenRelation
from motiontree.world.conditions import (
    All,
    AllenCondition,
    Any_,
    AnyOf,
    DistanceCompare,
    HasProperty,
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
from motiontree.world.piston import build_piston_world, target_world_position_m

BINDINGS = {"gripper": "gripper", "piston": "piston", "target": "target", "src": "ft_sensor"}


def ctx_for(**world_kw: object) -> StaticContext:
    wm = build_piston_world(**world_kw)  # type: ignore[arg-type]
    return StaticContext(wm, dict(BINDINGS), {"force_max": 10.0, "near_m": 0.04})


def test_is_type_follows_ontology() -> None:
    ctx = ctx_for()
    assert IsType("piston", "Workpiece").evaluate(ctx)
    assert IsType("piston", "Piston").evaluate(ctx)
    assert not IsType("piston", "Fixture").evaluate(ctx)
    assert not IsType("unbound", "Thing").evaluate(ctx)


def test_is_grounded_and_has_property() -> None:
    ctx = ctx_for()
    assert IsGrounded("piston").evaluate(ctx)
    assert not IsGrounded("unbound").evaluate(ctx)
    assert HasProperty("src", "WrenchNorm").evaluate(ctx)
    assert not HasProperty("src", "Colour").evaluate(ctx)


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


def test_relation_uses_direct_scene_graph_edges() -> None:
    ctx = ctx_for()
    assert RelationCondition("gripper", "contain", "piston").evaluate(ctx)
    assert not RelationCondition("piston", "contain", "gripper").evaluate(ctx)
    assert not RelationCondition("gripper", "contain", "unbound").evaluate(ctx)
    wm = ctx.world
    wm.add_relation(wm.by_label("piston").id, "above", wm.by_label("target").id)
    assert RelationCondition("piston", "above", "target").evaluate(ctx)


def aligned(ctx: StaticContext) -> All:
    return All(
        (
            AllenCondition("piston", AllenRelation.DURING, "x", "target"),
            AllenCondition("piston", AllenRelation.DURING, "y", "target"),
        )
    )


def test_branch1_alignment_with_allen_during() -> None:
    tx, ty, tz = target_world_position_m()
    ctx = ctx_for(gripper_position_m=(tx + 0.0005, ty, tz + 0.3))
    assert aligned(ctx).evaluate(ctx)  # 0.5 mm off: within the 1 mm clearance
    ctx = ctx_for(gripper_position_m=(tx + 0.0015, ty, tz + 0.3))
    assert not aligned(ctx).evaluate(ctx)
    # piston above the bore: on z it is after the target
    assert AllenCondition("piston", AllenRelation.AFTER, "z", "target").evaluate(ctx)
    assert AllenCondition("target", AllenRelation.BEFORE, "z", "piston").evaluate(ctx)


def test_allen_on_object_without_size_is_an_error() -> None:
    ctx = ctx_for()
    with pytest.raises(ConditionEvaluationError, match="no extent"):
        AllenCondition("src", AllenRelation.DURING, "x", "target").evaluate(ctx)


def test_branch2_and_branch3_vertical_distance() -> None:
    tx, ty, tz = target_world_position_m()
    ctx = ctx_for(gripper_position_m=(tx, ty, tz + 0.08 + 0.03), wrench_norm_n=15.0)
    near = DistanceCompare("piston", "target", "z", "<", ParamRef("near_m"), absolute=True)
    far = DistanceCompare("piston", "target", "z", ">", 0.08, absolute=True)
    shake = All((PropertyCompare("src", "WrenchNorm", ">", 10), near))
    assert shake.evaluate(ctx) and not far.evaluate(ctx)  # piston 3 cm above the target
    ctx = ctx_for(gripper_position_m=(tx, ty, tz + 0.08 + 0.10), wrench_norm_n=15.0)
    assert not shake.evaluate(ctx) and far.evaluate(ctx)  # 10 cm above
    signed = DistanceCompare("piston", "target", "z", ">", 0.0)
    assert signed.evaluate(ctx)
    assert not DistanceCompare("target", "piston", "z", ">", 0.0).evaluate(ctx)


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
