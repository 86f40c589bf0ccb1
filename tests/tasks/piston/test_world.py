"""The piston task's controller world (task.yaml's world, synced from what the robot
reports): the gripper over the tool point, tilts, the force that never reads calm, and the
Allen alignment of Branch 1 holding exactly within clearance + chamfer."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.tasks.piston.params import PistonSceneParams
from motiontree.world.condition_spec import condition_from_spec
from motiontree.world.conditions import StaticContext

from .helpers import TARGET, piston_world, place, state

P = PistonSceneParams()
ALIGNED = condition_from_spec(
    [
        {"allen": ["gripper", "during", "x", "target"]},
        {"allen": ["gripper", "during", "y", "target"]},
    ]
)
ABOVE = P.head_height_m / 2 + P.gripper_length_m / 2


def _ctx(world: object) -> StaticContext:
    return StaticContext(
        world.model,  # type: ignore[attr-defined]
        {"gripper": "gripper", "target": "target", "piston": "piston", "src": "ft_sensor"},
    )


def test_sync_puts_the_piston_at_the_tool_point_and_the_gripper_above() -> None:
    w = piston_world()
    w.sync(state((0.5, 0.1, 0.4), force_n=12.5))
    assert w.position("piston") == pytest.approx((0.5, 0.1, 0.4))
    assert w.position("gripper") == pytest.approx((0.5, 0.1, 0.4 + ABOVE))
    assert w.model.by_label("ft_sensor").properties["WrenchNorm"] == 12.5
    assert w.position("target") == pytest.approx(TARGET)  # the estimate, not synced


def test_tilted_tool_moves_the_gripper_along_the_tool_axis() -> None:
    w = piston_world()
    a = 0.1  # rotation about y: the tool z axis leans towards +x
    w.sync(state((0.0, 0.0, 0.0), (math.cos(a / 2), 0.0, math.sin(a / 2), 0.0)))
    assert w.position("gripper") == pytest.approx(
        (ABOVE * math.sin(a), 0.0, ABOVE * math.cos(a)), abs=1e-12
    )


def test_non_finite_force_reads_as_infinite_never_as_calm() -> None:
    w = piston_world()
    place(w, 0.0, 0.0, 0.1, force_n=math.nan)
    assert w.model.by_label("ft_sensor").properties["WrenchNorm"] == math.inf


@given(st.floats(-0.003, 0.003), st.floats(-0.003, 0.003))
def test_aligned_exactly_when_within_clearance_plus_chamfer(dx: float, dy: float) -> None:
    tol = P.opening_radius_m - P.head_radius_m  # 1.2 mm by default
    w = piston_world()
    place(w, dx, dy, 0.2)
    margin = 1e-7  # keep clear of the boundary, where rounding decides
    if abs(abs(dx) - tol) < margin or abs(abs(dy) - tol) < margin:
        return
    assert ALIGNED.evaluate(_ctx(w)) == (abs(dx) < tol and abs(dy) < tol)
