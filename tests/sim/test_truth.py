"""Truth's success criterion is the issue's: head >= 20 mm below the deck."""

from __future__ import annotations

import numpy as np

from motiontree.sim.truth import INSERTION_SUCCESS_DEPTH_M, Truth


def _truth(depth: float) -> Truth:
    z = np.zeros(3)
    return Truth(
        time_s=0.0, target_position=z, block_offset_m=z, block_yaw_rad=0.0, head_position=z,
        head_depth_m=depth, head_center_depth_m=depth - 0.025, rod_angle_rad=0.0,
        rod_rate_rad_s=0.0, big_end_offset_m=np.zeros(2), big_end_height_m=0.0,
        head_force_n=0.0, rod_force_n=0.0, gripper_force_n=0.0, max_head_force_n=0.0,
        max_rod_force_n=0.0, max_contact_force_n=0.0, max_penetration_m=0.0,
        head_bore_contact=False, rod_block_contact=False,
    )  # fmt: skip


def test_inserted_threshold() -> None:
    assert INSERTION_SUCCESS_DEPTH_M == 0.020
    assert _truth(0.020).inserted
    assert not _truth(0.0199).inserted
