"""Robot MJCF: the iiwa's published link lengths, limits and torque limits."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from motiontree.sim.mjcf_robots import IIWA_JOINT_LIMITS_RAD, IIWA_TORQUE_LIMITS_NM
from motiontree.sim.scene import PistonScene


@pytest.fixture(scope="module")
def iiwa() -> PistonScene:
    return PistonScene(robot="iiwa")


def test_iiwa_link_lengths_are_the_data_sheet_values(iiwa: PistonScene) -> None:
    m, d = iiwa.model, iiwa.data
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)  # all joints zero: the arm stands straight up
    z = {i: d.xpos[m.body(f"iiwa_link{i}").id][2] for i in range(1, 8)}
    assert z[2] == pytest.approx(0.34)
    assert z[4] - z[2] == pytest.approx(0.40)
    assert z[6] - z[4] == pytest.approx(0.40)
    assert d.xpos[m.body("flange").id][2] - z[6] == pytest.approx(0.126)


def test_iiwa_limits(iiwa: PistonScene) -> None:
    m = iiwa.model
    degs = [math.degrees(v) for v in IIWA_JOINT_LIMITS_RAD]
    assert degs == pytest.approx([170, 120, 170, 120, 170, 120, 175])
    for i in range(7):
        np.testing.assert_allclose(
            m.jnt_range[i], [-IIWA_JOINT_LIMITS_RAD[i], IIWA_JOINT_LIMITS_RAD[i]]
        )
        np.testing.assert_allclose(
            m.actuator_ctrlrange[i], [-IIWA_TORQUE_LIMITS_NM[i], IIWA_TORQUE_LIMITS_NM[i]]
        )
    masses = [m.body_mass[m.body(f"iiwa_link{i}").id] for i in range(1, 5)]
    assert all(3.4 <= x <= 4.1 for x in masses)
