"""The controller side on a fake robot: last config kept between ticks, stale tree → hold."""

from __future__ import annotations

import numpy as np
import pytest

from motiontree.motion import MotionConfig, Platform, superpose
from motiontree.robots.interface import Reference, RobotState
from motiontree.tasks.piston.controller import ControllerSide


class FakeRobot:
    """Tracks the reference perfectly; senses a scripted constant wrench."""

    control_dt_s = 0.001

    def __init__(self, position: tuple[float, float, float], wrench: tuple[float, ...]) -> None:
        self.p = np.array(position, dtype=float)
        self.t = 0.0
        self.wrench = np.array(wrench, dtype=float)
        self.commands = 0

    def reset(self) -> None:
        self.t = 0.0

    def state(self) -> RobotState:
        z = np.zeros(3)
        return RobotState(
            self.t, self.p.copy(), np.array([1.0, 0, 0, 0]), z, z.copy(), self.wrench.copy()
        )

    def command(self, ref: Reference) -> None:
        self.p = ref.position.copy()
        self.commands += 1

    def step(self, n: int = 1) -> None:
        self.t += n * self.control_dt_s


def test_keeps_integrating_the_last_config_between_publishes() -> None:
    robot = FakeRobot((0.5, 0.0, 0.3), (0.0,) * 6)
    ctrl = ControllerSide(robot, Platform(), stale_after_s=10.0)
    ctrl.publish(superpose([], MotionConfig(x_g=(0.52, 0.0, 0.3))))
    ctrl.run(3000)  # one publish, three seconds of control: no tree needed in between
    assert robot.commands == 3000
    assert robot.p[0] == pytest.approx(0.52, abs=1e-3)  # converged on the goal
    assert ctrl.steps == 3000


def test_hold_when_the_tree_goes_quiet_and_release_when_it_speaks() -> None:
    robot = FakeRobot((0.5, 0.0, 0.3), (0.0,) * 6)
    ctrl = ControllerSide(robot, Platform(), stale_after_s=0.2)
    ctrl.publish(superpose([], MotionConfig(x_g=(0.6, 0.0, 0.3))))
    ctrl.run(300)
    assert ctrl.mg.holding  # 0.3 s without a config
    held = robot.p.copy()
    ctrl.run(100)
    assert robot.p == pytest.approx(held)  # frozen reference
    ctrl.publish(superpose([], MotionConfig(x_g=(0.6, 0.0, 0.3))))
    ctrl.run(50)
    assert not ctrl.mg.holding and robot.p[0] > held[0]


def test_sensed_force_is_fed_back_and_its_maximum_kept() -> None:
    robot = FakeRobot((0.5, 0.0, 0.3), (0.0, 0.0, 30.0, 0.0, 0.0, 0.0))
    ctrl = ControllerSide(robot, Platform(), stale_after_s=10.0)
    cfg = MotionConfig(x_g=(0.5, 0.0, 0.3), k=(2000.0, 2000.0, 0.0))
    ctrl.publish(superpose([], cfg))
    ctrl.run(500)
    assert ctrl.max_force_n == pytest.approx(30.0)
    assert robot.p[2] > 0.3 + 0.01  # F_d of eq. (1) pushes the free axis up (30 N / b)


def test_torque_feedback_off_ignores_the_sensed_torque() -> None:
    robot = FakeRobot((0.5, 0.0, 0.3), (0.0, 0.0, 0.0, 0.0, 2.0, 0.0))
    off = ControllerSide(robot, Platform(), stale_after_s=10.0, torque_feedback=False)
    off.publish(superpose([], MotionConfig(x_g=(0.5, 0.0, 0.3))))
    off.run(200)
    assert off.last_output is not None
    assert off.last_output.quaternion == pytest.approx((1.0, 0.0, 0.0, 0.0))
    robot2 = FakeRobot((0.5, 0.0, 0.3), (0.0, 0.0, 0.0, 0.0, 2.0, 0.0))
    on = ControllerSide(robot2, Platform(), stale_after_s=10.0, torque_feedback=True)
    on.publish(superpose([], MotionConfig(x_g=(0.5, 0.0, 0.3))))
    on.run(200)
    assert on.last_output is not None and abs(on.last_output.quaternion[2]) > 1e-4
