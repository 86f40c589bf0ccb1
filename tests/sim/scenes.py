"""Test helpers: the piston scene built as its task file builds it (not a test module)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motiontree.robot.interface import Reference
from motiontree.sim import (
    GANTRY,
    IIWA,
    HangingPart,
    Mount,
    SimRobot,
    SimScene,
    ToolModel,
    make_robot,
)
from motiontree.tasks.piston.params import PistonSceneParams
from motiontree.tasks.piston.scene import engine_block, piston_tool

PUSH_N = 80.0
TARGET = np.array(PistonSceneParams().deck_center_m)
"""The nominal bore opening centre on the deck top (world frame)."""
HALF_HEAD_M = PistonSceneParams().head_height_m / 2
MOUNTS = {"iiwa": Mount(), "gantry": Mount((0.5, 0.0, 0.7))}


def piston_scene(robot: str = "gantry", **params: object) -> SimScene:
    """The engine block, the robot on the piston task's mount and the piston tool."""
    p = dict(params)
    tool = ToolModel(
        lambda: piston_tool(p),
        root="gripper",
        tcp="tool",
        ft="ft",
        hanging=(HangingPart("rod", (0.0, 0.0, -PistonSceneParams().pin_offset_m)),),
    )
    return SimScene(engine_block(p), IIWA if robot == "iiwa" else GANTRY, tool, MOUNTS[robot])


def move_block(scene: SimScene, offset: tuple[float, float, float]) -> None:
    """Put the block at nominal + ``offset`` (the placement error of a run)."""
    import mujoco

    b = scene.body_id("block")
    scene.model.body_pos[b] = TARGET + np.asarray(offset)
    mujoco.mj_kinematics(scene.model, scene.data)


def robot_at(robot: str = "gantry", start: NDArray[np.float64] | None = None) -> SimRobot:
    """A robot in a fresh scene, its TCP 25 cm over the nominal opening (or at ``start``)."""
    scene = piston_scene(robot)
    return make_robot(
        scene, start_position=TARGET + np.array([0.0, 0.0, 0.25]) if start is None else start
    )


def robot_on_deck(robot: str, offset_m: float = 0.003, push_n: float = PUSH_N) -> SimRobot:
    """Head resting on the deck beside the bore (block shifted by ``offset_m`` in x), the
    reference pushed below the deck so the robot's stiffness presses with ~``push_n``."""
    scene = piston_scene(robot)
    move_block(scene, (offset_m, 0.0, 0.0))
    r = make_robot(scene, start_position=TARGET + np.array([0.0, 0.0, HALF_HEAD_M + 0.002]))
    stiffness = float(r.gains.stiffness_n_per_m)  # type: ignore[attr-defined]
    r.command(Reference(position=TARGET + np.array([0.0, 0.0, HALF_HEAD_M - push_n / stiffness])))
    r.step(1000)
    return r
