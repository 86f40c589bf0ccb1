"""Test doubles for the piston task: a recording config sink and the Insert tree over the
task's own controller world (built from task.yaml, no physics)."""

from __future__ import annotations

from typing import Any

import numpy as np

from motiontree.motion import Superposition
from motiontree.robot.interface import RobotState
from motiontree.runtime import load_task, task_path
from motiontree.runtime.run import controller_world, load_task_tree, task_env
from motiontree.runtime.world import ControllerWorld
from motiontree.tree import Tree

TARGET = (0.55, 0.0, 0.25)
TASK = load_task(task_path("piston"))


class RecordingSink:
    """A ConfigSink that keeps every superposition it is given."""

    def __init__(self) -> None:
        self.published: list[Superposition] = []

    def publish(self, superposition: Superposition) -> None:
        self.published.append(superposition)

    @property
    def last(self) -> Superposition:
        return self.published[-1]


def piston_world(target: tuple[float, float, float] = TARGET) -> ControllerWorld:
    """The piston task's controller world with the target estimated at ``target``."""
    return controller_world(TASK, task_env(TASK), {"target": target})


def insert_tree(
    experiment: str = "C", **params: Any
) -> tuple[Tree, ControllerWorld, RecordingSink]:
    world = piston_world()
    tree = load_task_tree(TASK, world.model, experiment, params, task_env(TASK))
    sink = RecordingSink()
    tree.blackboard["sink"] = sink
    return tree, world, sink


def state(
    position: Any, quaternion: Any = (1.0, 0.0, 0.0, 0.0), force_n: float = 0.0
) -> RobotState:
    """What the robot would report: a TCP pose and a vertical contact force."""
    return RobotState(
        time_s=0.0,
        position=np.array(position, dtype=float),
        quaternion=np.array(quaternion, dtype=float),
        linear_velocity=np.zeros(3),
        angular_velocity=np.zeros(3),
        wrench=np.array([0.0, 0.0, force_n, 0.0, 0.0, 0.0]),
    )


def place(world: ControllerWorld, dx: float, dy: float, dz: float, force_n: float = 0.0) -> None:
    """Put the tool (head centre) at TARGET + (dx, dy, dz), upright, sensing force_n."""
    tx, ty, tz = TARGET
    world.sync(state((tx + dx, ty + dy, tz + dz), force_n=force_n))


def sources(sink: RecordingSink) -> list[str]:
    return [s.rsplit("/", 1)[-1] for s in sink.last.sources]
