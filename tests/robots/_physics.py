"""Shared short physics scenarios for the robot backend tests (not a test module)."""

from __future__ import annotations

import numpy as np

from motiontree.robots._backend import SimRobotBase
from motiontree.robots.interface import Reference
from motiontree.sim.scene import PistonScene

PUSH_N = 80.0


def robot_on_deck(
    cls: type[SimRobotBase], offset_m: float = 0.003, push_n: float = PUSH_N
) -> tuple[SimRobotBase, PistonScene]:
    """Head resting on the deck beside the bore (block shifted by ``offset_m`` in x), the
    reference pushed below the deck so the robot's stiffness presses with ~``push_n``."""
    scene = PistonScene(robot=cls.kind)
    scene.set_misalignment((offset_m, 0.0))
    target = scene.nominal_target_position()
    half = scene.params.head_height_m / 2
    robot = cls(scene, start_position=target + np.array([0.0, 0.0, half + 0.002]))
    stiffness = float(robot.gains.stiffness_n_per_m)  # type: ignore[attr-defined]
    robot.command(Reference(position=target + np.array([0.0, 0.0, half - push_n / stiffness])))
    robot.step(1000)
    return robot, scene


def step_response(cls: type[SimRobotBase], delta_m: np.ndarray, steps: int) -> np.ndarray:
    """Tool position error after ``steps`` control periods tracking a step of ``delta_m``."""
    robot = cls()
    goal = robot.state().position + delta_m
    robot.command(Reference(position=goal))
    robot.step(steps)
    return robot.state().position - goal
