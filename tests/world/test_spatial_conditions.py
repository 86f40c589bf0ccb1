"""Conditions between two placed objects: scene-graph relations, Allen relations on an axis
and distances of the origins (the alignment and contact tests of the paper's branches)."""

from __future__ import annotations

from motiontree.world.allen import AllenRelation
from motiontree.world.condition_spec import condition_from_spec
from motiontree.world.conditions import (
    All,
    AllenCondition,
    DistanceCompare,
    ParamRef,
    PropertyCompare,
    RelationCondition,
    StaticContext,
)
from tests.world.piston_scene import target_world_position_m

from .helpers import ctx_for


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


def test_spatial_conditions_round_trip_through_their_spec() -> None:
    for cond in (
        RelationCondition("gripper", "contain", "piston"),
        AllenCondition("piston", AllenRelation.DURING, "x", "target"),
        AllenCondition("piston", AllenRelation.MEETS, "z", "target", tolerance_m=0.002),
        DistanceCompare("piston", "target", "z", "<", ParamRef("near_m"), absolute=True),
        DistanceCompare("piston", "target", "y", ">=", 0.0),
    ):
        assert condition_from_spec(cond.to_spec()) == cond
    assert "abs_distance" in DistanceCompare("a", "b", "z", "<", 1.0, absolute=True).to_spec()  # type: ignore[operator]
    assert AllenCondition("a", AllenRelation.DURING, "x", "b").to_spec() == {
        "allen": ["a", "during", "x", "b"]
    }
