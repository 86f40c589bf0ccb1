"""The default piston scene: structure from the paper and sizes that make branch 1 work."""

from __future__ import annotations

import numpy as np

from tests.world.piston_scene import (
    BORE_DIAMETER_M,
    PISTON_HEAD_SIZE_M,
    build_piston_world,
    target_world_position_m,
)


def test_scene_graph_matches_issue() -> None:
    wm = build_piston_world()
    ids = {o.label: o.id for o in wm}
    assert wm.has_relation(ids["robot"], "hasA", ids["gripper"])
    assert wm.has_relation(ids["robot"], "hasA", ids["ft_sensor"])
    assert wm.has_relation(ids["table"], "contain", ids["motor_block"])
    assert wm.has_relation(ids["motor_block"], "contain", ids["target"])
    assert wm.has_relation(ids["gripper"], "contain", ids["piston"])
    assert wm.has_relation(ids["piston"], "hasA", ids["rod"])
    assert wm.by_label("ft_sensor").properties["WrenchNorm"] == 0.0
    assert wm.by_label("target").type == "Cylinder"


def test_target_sits_in_motor_block_and_piston_above_it() -> None:
    wm = build_piston_world()
    target = wm.by_label("target").id
    np.testing.assert_allclose(wm.world_pose(target)[0], target_world_position_m(), atol=1e-12)
    block_lo, block_hi = wm.world_box(wm.by_label("motor_block").id)
    t_lo, t_hi = wm.world_box(target)
    assert np.all(t_lo >= block_lo - 1e-12) and np.all(t_hi <= block_hi + 1e-12)
    assert abs(t_hi[2] - block_hi[2]) < 1e-12  # the bore opens at the block's top face
    piston_lo, _ = wm.world_box(wm.by_label("piston").id)
    assert piston_lo[2] > t_hi[2]
    rod_hi = wm.world_box(wm.by_label("rod").id)[1]
    assert rod_hi[2] <= piston_lo[2] + 1e-12  # rod hangs below the head


def test_clearance_is_one_millimetre_per_side() -> None:
    assert abs((BORE_DIAMETER_M - PISTON_HEAD_SIZE_M[0]) / 2 - 0.001) < 1e-12


def test_syncing_gripper_moves_piston() -> None:
    wm = build_piston_world()
    g, p = wm.by_label("gripper").id, wm.by_label("piston").id
    wm.set_property(g, "position", (0.1, 0.2, 0.3))
    np.testing.assert_allclose(wm.world_pose(p)[0], [0.1, 0.2, 0.22], atol=1e-12)
