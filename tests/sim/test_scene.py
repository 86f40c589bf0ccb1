"""Scene assembly with MjSpec: environment, robot on its mount, tool at the flange, the
sensors; names namespaced; errors that say which part failed (motiontree.sim.scene)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from motiontree.robot.interface import Reference
from motiontree.sim import (
    GANTRY,
    IIWA,
    ModelBuildError,
    Mount,
    RobotModel,
    SceneParameterError,
    SimScene,
    ToolModel,
    make_robot,
)
from motiontree.sim.scene import SENSORS

from .scenes import PUSH_N, piston_scene, robot_on_deck

DATA = Path(__file__).with_name("data")
PAD = """<mujoco><worldbody>
  <body name="pad" pos="0 0 0">
    <site name="ft" pos="0 0 0"/>
    <geom type="cylinder" size="0.03 0.01" pos="0 0 0.01" mass="0.3"/>
    <site name="tcp" pos="0 0 0.02"/>
  </body></worldbody></mujoco>"""
TABLE = """<mujoco><option timestep="0.001"/><worldbody>
  <body name="table" pos="0.5 0 0.2"><geom type="box" size="0.3 0.3 0.02"/>
  <site name="surface" pos="0 0 0.02"/></body></worldbody></mujoco>"""


def _pad() -> ToolModel:
    return ToolModel(lambda: mujoco.MjSpec.from_string(PAD), root="pad", tcp="tcp", ft="ft")


def _table() -> mujoco.MjSpec:
    return mujoco.MjSpec.from_string(TABLE)


def test_parts_are_namespaced_and_the_sensors_are_the_robots() -> None:
    scene = SimScene(_table(), IIWA, _pad())
    names = [scene.model.body(i).name for i in range(scene.model.nbody)]
    assert names[:3] == ["world", "table", "robot/iiwa_base"]
    assert names[-2:] == ["robot/flange", "tool/pad"]
    assert [scene.model.sensor(i).name for i in range(scene.model.nsensor)] == list(SENSORS)
    assert scene.tool_bodies == range(scene.body_id("tool/pad"), scene.body_id("tool/pad") + 1)
    assert list(scene.robot_dofs) == list(range(7)) and scene.substeps == 1


def test_the_mount_places_the_robot() -> None:
    scene = SimScene(_table(), GANTRY, _pad(), Mount((0.5, 0.1, 0.9)))
    mujoco.mj_kinematics(scene.model, scene.data)
    np.testing.assert_array_equal(scene.data.xpos[scene.body_id("robot/flange")], [0.5, 0.1, 0.9])


def test_a_users_mjcf_arm_tracks_and_senses_like_the_built_in_one() -> None:
    arm = RobotModel.from_mjcf(
        DATA / "arm6.xml",
        joints=("j1", "j2", "j3", "j4", "j5", "j6"),
        flange="tool0",
        seed_postures=((-2.7, -0.1, -2.0, 0.0, 2.1, 2.7),),
    )
    scene = SimScene(_table(), arm, _pad(), Mount((0.0, 0.0, 0.0)))
    start = np.array([0.45, 0.1, 0.45])
    robot = make_robot(scene, start_position=start)
    s = robot.state()
    np.testing.assert_allclose(s.position, start, atol=1e-5)  # IK put the TCP there, upright
    assert abs(s.quaternion[0]) == pytest.approx(1.0, abs=1e-5)
    robot.step(300)
    assert np.linalg.norm(robot.state().position - start) < 1e-4  # gravity compensated
    goal = start + np.array([0.03, -0.02, -0.05])
    robot.command(Reference(position=goal))
    robot.step(1500)
    assert np.linalg.norm(robot.state().position - goal) < 5e-4
    assert np.linalg.norm(robot.state().wrench[:3]) < 0.1  # its pad's weight compensated


def test_missing_parts_are_typed_errors_naming_them() -> None:
    with pytest.raises(ModelBuildError, match="no site 'tip'"):
        SimScene(
            _table(), IIWA, ToolModel(lambda: mujoco.MjSpec.from_string(PAD), "pad", "tip", "ft")
        )
    with pytest.raises(ModelBuildError, match="no flange body 'wrist9'"):
        bad = RobotModel.from_mjcf(DATA / "arm6.xml", joints=("j1",), flange="wrist9")
        SimScene(_table(), bad, _pad())
    with pytest.raises(ModelBuildError, match="cannot build its MJCF"):
        SimScene(
            _table(), RobotModel.from_mjcf("/nonexistent.xml", joints=("a",), flange="f"), _pad()
        )
    with pytest.raises(SceneParameterError) as info:
        piston_scene().body_id("nope")
    assert info.value.field == "body"


def test_a_timestep_that_does_not_divide_the_control_period_is_refused() -> None:
    env = mujoco.MjSpec.from_string(TABLE.replace("0.001", "0.0003"))
    with pytest.raises(SceneParameterError) as info:
        SimScene(env, IIWA, _pad())
    assert info.value.field == "timestep"


def test_the_contact_force_maxima_count_only_the_tool() -> None:
    # the head pressed on the deck: the scene's maximum is the largest contact force on a
    # tool body, as the test reads it from MuJoCo's cfrc_ext itself after every period
    r = robot_on_deck("gantry")
    scene = r.scene
    scene.reset_truth_stats()
    assert scene.max_tool_contact_force_n == 0.0
    tool = range(scene.tool_bodies.start, scene.tool_bodies.stop)
    most = 0.0
    for _ in range(100):
        r.step(1)
        forces = np.linalg.norm(scene.data.cfrc_ext[:, 3:], axis=1)
        most = max(most, *(float(forces[b]) for b in tool))
    assert scene.max_tool_contact_force_n == pytest.approx(most, rel=1e-12)
    assert scene.tool_contact_force_n() == pytest.approx(PUSH_N, rel=0.1)
