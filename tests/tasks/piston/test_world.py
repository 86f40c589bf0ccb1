"""The task world: synced from the sensed pose, sized so the Allen checks mean alignment."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.tasks.piston.world import InsertGeometry, TaskWorld
from motiontree.world.conditions import StaticContext, condition_from_spec

from .helpers import TARGET, place

ALIGNED = condition_from_spec(
    [
        {"allen": ["gripper", "during", "x", "target"]},
        {"allen": ["gripper", "during", "y", "target"]},
    ]
)


def _ctx(tw: TaskWorld) -> StaticContext:
    return StaticContext(
        tw.world, {"gripper": "gripper", "target": "target", "piston": "piston", "src": "ft_sensor"}
    )


def test_sync_puts_the_piston_at_the_tool_point_and_the_gripper_above() -> None:
    g = InsertGeometry()
    tw = TaskWorld(g, TARGET)
    tw.sync(position=(0.5, 0.1, 0.4), quaternion=(1.0, 0.0, 0.0, 0.0), force_norm_n=12.5)
    piston = tw.world.world_pose(tw.piston_id)[0]
    gripper = tw.world.world_pose(tw.gripper_id)[0]
    assert piston == pytest.approx((0.5, 0.1, 0.4))
    assert gripper == pytest.approx((0.5, 0.1, 0.4 + g.gripper_above_tool_m))
    assert tw.world.get(tw.sensor_id).properties["WrenchNorm"] == 12.5


def test_tilted_tool_moves_the_gripper_along_the_tool_axis() -> None:
    g = InsertGeometry()
    tw = TaskWorld(g, TARGET)
    a = 0.1  # rotation about y: the tool z axis leans towards +x
    tw.sync(
        position=(0.0, 0.0, 0.0),
        quaternion=(math.cos(a / 2), 0.0, math.sin(a / 2), 0.0),
        force_norm_n=0.0,
    )
    gripper = tw.world.world_pose(tw.gripper_id)[0]
    h = g.gripper_above_tool_m
    assert gripper == pytest.approx((h * math.sin(a), 0.0, h * math.cos(a)), abs=1e-12)


def test_non_finite_force_reads_as_infinite_never_as_calm() -> None:
    tw = TaskWorld(InsertGeometry(), TARGET)
    place(tw, 0.0, 0.0, 0.1, force_n=math.nan)
    assert tw.world.get(tw.sensor_id).properties["WrenchNorm"] == math.inf


@given(st.floats(-0.003, 0.003), st.floats(-0.003, 0.003))
def test_aligned_exactly_when_within_clearance_plus_chamfer(dx: float, dy: float) -> None:
    g = InsertGeometry()
    tol = g.opening_radius_m - g.head_radius_m  # 1.2 mm by default
    tw = TaskWorld(g, TARGET)
    place(tw, dx, dy, 0.2)
    margin = 1e-7  # keep clear of the boundary, where rounding decides
    if abs(abs(dx) - tol) < margin or abs(abs(dy) - tol) < margin:
        return
    assert ALIGNED.evaluate(_ctx(tw)) == (abs(dx) < tol and abs(dy) < tol)
