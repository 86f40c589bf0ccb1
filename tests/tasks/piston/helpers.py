"""Test doubles for the piston task: a recording config sink and a tree over a TaskWorld."""

from __future__ import annotations

from typing import Any

from motiontree.motion import Superposition
from motiontree.tasks.piston.tree import load_insert_tree
from motiontree.tasks.piston.world import InsertGeometry, TaskWorld
from motiontree.tree import Tree

TARGET = (0.55, 0.0, 0.25)


class RecordingSink:
    """A ConfigSink that keeps every superposition it is given."""

    def __init__(self) -> None:
        self.published: list[Superposition] = []

    def publish(self, superposition: Superposition) -> None:
        self.published.append(superposition)

    @property
    def last(self) -> Superposition:
        return self.published[-1]


def insert_tree(experiment: str = "C", **params: Any) -> tuple[Tree, TaskWorld, RecordingSink]:
    tw = TaskWorld(InsertGeometry(), TARGET)
    sink = RecordingSink()
    tree = load_insert_tree(experiment, world=tw.world, params=params)
    tree.blackboard["sink"] = sink
    return tree, tw, sink


def place(tw: TaskWorld, dx: float, dy: float, dz: float, force_n: float = 0.0) -> None:
    """Put the tool (head centre) at TARGET + (dx, dy, dz), upright, sensing force_n."""
    tx, ty, tz = TARGET
    tw.sync(
        position=(tx + dx, ty + dy, tz + dz), quaternion=(1.0, 0.0, 0.0, 0.0), force_norm_n=force_n
    )


def sources(sink: RecordingSink) -> list[str]:
    return [s.rsplit("/", 1)[-1] for s in sink.last.sources]
