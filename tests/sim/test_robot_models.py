"""The built-in robots: the iiwa's published link lengths, limits and torque limits; what
only the arm (IK) and only the gantry (tool-data placement) do; a robot for the wrong
control law is refused."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from motiontree.sim import ArmSim, GantrySim, IkError, SimulationError, make_robot
from motiontree.sim.robot_models import IIWA_JOINT_LIMITS_RAD, IIWA_TORQUE_LIMITS_NM

from .scenes import TARGET, piston_scene


@pytest.fixture(scope="module")
def iiwa() -> object:
    return piston_scene("iiwa")


def test_iiwa_link_lengths_are_the_data_sheet_values(iiwa: object) -> None:
    m, d = iiwa.model, iiwa.data  # type: ignore[attr-defined]
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)  # all joints zero: the arm stands straight up
    z = {i: d.xpos[m.body(f"robot/iiwa_link{i}").id][2] for i in range(1, 8)}
    assert z[2] == pytest.approx(0.34)
    assert z[4] - z[2] == pytest.approx(0.40)
    assert z[6] - z[4] == pytest.approx(0.40)
    assert d.xpos[m.body("robot/flange").id][2] - z[6] == pytest.approx(0.126)


def test_iiwa_limits(iiwa: object) -> None:
    m = iiwa.model  # type: ignore[attr-defined]
    degs = [math.degrees(v) for v in IIWA_JOINT_LIMITS_RAD]
    assert degs == pytest.approx([170, 120, 170, 120, 170, 120, 175])
    for i in range(7):
        np.testing.assert_allclose(
            m.jnt_range[i], [-IIWA_JOINT_LIMITS_RAD[i], IIWA_JOINT_LIMITS_RAD[i]]
        )
        np.testing.assert_allclose(
            m.actuator_ctrlrange[i], [-IIWA_TORQUE_LIMITS_NM[i], IIWA_TORQUE_LIMITS_NM[i]]
        )
    masses = [m.body_mass[m.body(f"robot/iiwa_link{i}").id] for i in range(1, 5)]
    assert all(3.4 <= x <= 4.1 for x in masses)


def test_unreachable_start_is_a_typed_error() -> None:
    with pytest.raises(IkError, match="no IK solution"):
        make_robot(piston_scene("iiwa"), start_position=np.array([2.0, 0.0, 0.5]))


def test_a_scene_for_another_control_law_is_rejected() -> None:
    with pytest.raises(SimulationError):
        ArmSim(piston_scene("gantry"))
    with pytest.raises(SimulationError):
        GantrySim(piston_scene("iiwa"))


@pytest.mark.parametrize("robot", ["iiwa", "gantry"])
def test_the_start_puts_the_tcp_where_asked(robot: str) -> None:
    start = TARGET + np.array([0.02, -0.01, 0.22])
    r = make_robot(piston_scene(robot), start_position=start)
    np.testing.assert_allclose(r.state().position, start, atol=1e-6)
