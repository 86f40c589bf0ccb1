"""What both simulated robots guarantee: they hold still, track, sense contact honestly
(weight compensated from the tool's load data), are deterministic and reset
(motiontree.sim.backend)."""

from __future__ import annotations

import numpy as np
import pytest

from motiontree.robot.interface import Reference, ReferenceError, Robot
from motiontree.sim import TruthProbe

from .scenes import PUSH_N, robot_at, robot_on_deck


@pytest.fixture(params=["iiwa", "gantry"])
def robot_name(request: pytest.FixtureRequest) -> str:
    return str(request.param)


def test_is_a_robot(robot_name: str) -> None:
    robot = robot_at(robot_name)
    assert isinstance(robot, Robot)
    assert robot.control_dt_s == pytest.approx(0.001)


def test_gravity_compensation_holds_still(robot_name: str) -> None:
    robot = robot_at(robot_name)
    start = robot.state()
    robot.step(500)
    end = robot.state()
    assert end.time_s == pytest.approx(0.5)
    assert np.linalg.norm(end.position - start.position) < 1e-5
    assert np.linalg.norm(end.wrench[:3]) < 0.05  # weight compensated, nothing touching


def test_step_reference_converges(robot_name: str) -> None:
    robot = robot_at(robot_name)
    goal = robot.state().position + np.array([0.04, -0.03, -0.05])
    robot.command(Reference(position=goal))
    robot.step(1500)
    assert np.linalg.norm(robot.state().position - goal) < 5e-4


def test_sensed_wrench_matches_the_deck_reaction(robot_name: str) -> None:
    robot = robot_on_deck(robot_name)
    probe = TruthProbe(
        robot.scene, contacts={"head": (("tool/piston",), None), "rod": (("tool/rod",), None)}
    )
    touching = probe.touching()
    wrench = robot.state().wrench
    assert touching["head"] and not touching["rod"]
    head_force = float(
        np.linalg.norm(robot.scene.data.cfrc_ext[robot.scene.body_id("tool/piston"), 3:])
    )
    assert wrench[2] == pytest.approx(head_force, rel=0.03)  # deck pushes up: +z
    assert wrench[2] == pytest.approx(PUSH_N, rel=0.1)
    assert abs(wrench[0]) < 3.0 and abs(wrench[1]) < 3.0
    assert robot.scene.tool_contact_force_n() == pytest.approx(head_force)


def test_resting_penetration_is_far_below_the_clearance(robot_name: str) -> None:
    robot = robot_on_deck(robot_name)
    probe = TruthProbe(robot.scene)
    assert robot.scene.tool_contact_force_n() > 0.9 * PUSH_N
    assert probe.max_penetration_m() < 0.5 * 0.0002  # the piston scene's radial clearance


def test_same_inputs_same_result(robot_name: str) -> None:
    def run() -> np.ndarray:
        robot = robot_at(robot_name)
        goal = robot.state().position + np.array([0.05, 0.0, -0.1])
        robot.command(Reference(position=goal, linear_velocity=np.array([0.0, 0.0, -0.01])))
        robot.step(300)
        s = robot.state()
        return np.concatenate([s.position, s.quaternion, s.wrench])

    np.testing.assert_array_equal(run(), run())


def test_reset_restores_the_start(robot_name: str) -> None:
    robot = robot_at(robot_name)
    first = robot.state()
    robot.command(Reference(position=first.position + np.array([0.05, 0.0, 0.0])))
    robot.step(200)
    robot.reset()
    again = robot.state()
    assert again.time_s == 0.0
    np.testing.assert_allclose(again.position, first.position, atol=1e-6)


def test_a_tool_joint_can_start_deflected(robot_name: str) -> None:
    robot = robot_at(robot_name)
    robot.reset(tool_joints={"pin": 0.2})
    qpos = robot.scene.data.qpos[robot.model.jnt_qposadr[robot.scene.joint_id("tool/pin")]]
    assert qpos == pytest.approx(0.2, abs=1e-3)  # one settling step has passed


def test_state_floats_are_state_bit_for_bit(robot_name: str) -> None:
    robot = robot_at(robot_name)
    robot.command(Reference(position=robot.state().position + np.array([0.01, -0.02, 0.03])))
    for _ in range(5):
        robot.step(7)
        s = robot.state()
        t, p, q, v, w = robot.state_floats()
        assert t == s.time_s
        assert p == s.position.tolist() and q == s.quaternion.tolist()
        assert v == s.linear_velocity.tolist() + s.angular_velocity.tolist()
        assert w == s.wrench.tolist() == robot.sensed_wrench().tolist()
        assert q[0] >= 0.0


def test_command_floats_tracks_as_command_does(robot_name: str) -> None:
    a, b = robot_at(robot_name), robot_at(robot_name)
    p = (a.state().position + np.array([0.02, 0.01, -0.03])).tolist()
    q = (0.0, 1.0, 0.0, 0.0)  # not w >= 0 and not the start attitude: normalised as given
    v, w = (0.01, 0.0, -0.02), (0.0, 0.05, 0.0)
    a.command(Reference.from_floats(p, q, v, w))
    b.command_floats(p, q, v, w)
    ra, rb = a.last_reference, b.last_reference
    for f in ("position", "quaternion", "linear_velocity", "angular_velocity"):
        assert getattr(ra, f).tolist() == getattr(rb, f).tolist(), f
    a.step(50)
    b.step(50)
    assert a.data.qpos.tolist() == b.data.qpos.tolist()
    assert a.state_floats() == b.state_floats()


def test_command_floats_rejects_what_from_floats_rejects(robot_name: str) -> None:
    robot = robot_at(robot_name)
    before = robot.last_reference
    with pytest.raises(ReferenceError) as e:
        robot.command_floats((0.5, 0.0, float("nan")), (1.0, 0.0, 0.0, 0.0), (0,) * 3, (0,) * 3)
    assert e.value.field == "position"
    with pytest.raises(ReferenceError) as e:
        robot.command_floats((0.5, 0.0, 0.3), (0.0, 0.0, 0.0, 0.0), (0,) * 3, (0,) * 3)
    assert e.value.field == "quaternion"
    assert robot.last_reference is before  # a rejected command changes nothing
