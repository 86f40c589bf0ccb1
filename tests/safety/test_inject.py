import math

import numpy as np
import pytest

from motiontree.safety.errors import SafetyConfigError
from motiontree.safety.faults import FaultyRobot, SensorReadError

from ._fakes import PointRobot


def advance(robot: FaultyRobot, n: int) -> None:
    robot.step(n)


def test_injections_apply_only_inside_their_window() -> None:
    robot = FaultyRobot(PointRobot())
    robot.inject("wrench_nan", at_s=0.005, duration_s=0.003)
    robot.inject("pose_nan", at_s=0.006, duration_s=0.001)
    seen = []
    for _ in range(10):
        s = robot.state()
        seen.append((math.isnan(s.wrench[2]), bool(np.isnan(s.position).all())))
        advance(robot, 1)
    assert [w for w, _ in seen] == [False] * 5 + [True] * 3 + [False] * 2
    assert [p for _, p in seen] == [False] * 6 + [True] + [False] * 3
    assert not np.isnan(robot.inner.state().wrench).any()  # the truth is untouched


def test_inf_dropout_and_raising_reads() -> None:
    robot = FaultyRobot(PointRobot())
    robot.inject("wrench_inf", at_s=0.0, duration_s=0.001)
    assert math.isinf(robot.state().wrench[0])
    advance(robot, 1)
    robot.inject("dropout", at_s=0.002)
    advance(robot, 1)
    frozen = robot.state()
    advance(robot, 3)
    assert robot.state() is frozen and robot.state().time_s == frozen.time_s
    robot.inject("sensor_raise", at_s=0.0)
    with pytest.raises(SensorReadError):
        robot.state()


def test_bad_injections_are_typed_errors() -> None:
    robot = FaultyRobot(PointRobot())
    with pytest.raises(SafetyConfigError, match="kind"):
        robot.inject("gremlins", at_s=1.0)
    with pytest.raises(SafetyConfigError, match="at_s"):
        robot.inject("dropout", at_s=math.nan)
    with pytest.raises(SafetyConfigError, match="duration_s"):
        robot.inject("dropout", at_s=1.0, duration_s=0.0)
