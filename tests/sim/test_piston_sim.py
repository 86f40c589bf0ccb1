"""PistonSim keeps the controller's view (robot, estimate) apart from the truth."""

from __future__ import annotations

import numpy as np
import pytest

from motiontree.robots.interface import Robot
from motiontree.sim.errors import SceneParameterError
from motiontree.sim.params import PistonSceneParams
from motiontree.sim.piston_sim import PistonSim


def test_controller_view_and_truth_differ_by_the_misalignment() -> None:
    sim = PistonSim("gantry", misalignment_m=(0.002, -0.001))
    assert isinstance(sim.robot, Robot)
    truth = sim.truth()
    np.testing.assert_allclose(truth.target_position - sim.target_estimate(), [0.002, -0.001, 0])


def test_reset_moves_block_start_and_rod() -> None:
    sim = PistonSim("gantry")
    start = sim.target_estimate() + np.array([0.02, 0.0, 0.2])
    sim.reset(misalignment_m=(0.004, 0.0), start_position=start, rod_angle_rad=0.05)
    np.testing.assert_allclose(sim.robot.state().position, start, atol=1e-6)
    truth = sim.truth()
    assert truth.time_s == 0.0
    assert truth.rod_angle_rad == pytest.approx(0.05, abs=1e-3)
    np.testing.assert_allclose(truth.block_offset_m, [0.004, 0.0, 0.0])


def test_both_robots_default_to_one_physics_step_per_control_period() -> None:
    assert PistonSim("gantry").physics_steps_per_control_step == 1
    assert PistonSim("iiwa").physics_steps_per_control_step == 1


def test_a_finer_physics_step_is_still_available() -> None:
    sim = PistonSim("iiwa", PistonSceneParams(timestep_s=0.0005))
    assert sim.physics_steps_per_control_step == 2
    sim.robot.step(10)
    assert sim.robot.state().time_s == pytest.approx(0.01)


def test_unknown_robot_is_a_typed_error() -> None:
    with pytest.raises(SceneParameterError) as info:
        PistonSim("scara")  # type: ignore[arg-type]
    assert info.value.field == "robot"
