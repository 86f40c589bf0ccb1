"""A small runnable eBT over a changing world model: the loader tests' and corpus' base.

The tree is the shape of Branch 1 of the paper's Fig. 6: a reactive ``Selector(Done, Push,
Align)`` whose children are chosen by their pre-conditions, in parallel with a ``MotionCtrl``
stand-in that reads what the branch contributed to the tick's channel and moves the gripper
in the world model, so different children win on later ticks. No robot, no motion package:
the contributions are plain words. ``tests/corpus/make_corpus.py`` cuts ``EXAMPLE_YAML``
into the malformed files of the corpus (its ``contributions`` declaration is kept for that
reason: the committed corpus files carry it).
"""

from __future__ import annotations

from collections.abc import Callable

from motiontree.tree import (
    Executor,
    ParamSpec,
    Primitive,
    Registry,
    SimClock,
    Status,
    TickContext,
    Tree,
    load_tree_text,
)
from motiontree.tree.status import RUNNING, SUCCESS
from motiontree.world import WorldModel, WorldObject

EXAMPLE_YAML = """\
params:
  contributions: {type: list, description: motion contributions of this tick}
  align_step_m: {type: float, default: 0.02}
skills:
  Done:
    primitive: Contribute
    params: {motion: stop, finish: true}
    pre:
      - {allen: [gripper, during, target, x]}
      - {distance: [gripper, target, z, "<=", 0.0]}
  Push:
    primitive: Contribute
    params: {motion: push}
    pre: {allen: [gripper, during, target, x]}
  Align:
    primitive: Contribute
    params: {motion: align}
  Branch1:
    params:
      gripper: {type: object, default: gripper}
      target: {type: object, default: hole}
    processor: Selector
    children: [Done, Push, Align]
tree:
  processor: ParallelFf
  name: Insert
  children:
    - skill: Branch1
    - skill: MotionCtrl
      remap: {step_m: align_step_m}
"""


class Contribute(Primitive):
    """Adds its ``motion`` to the tick's ``motion`` channel; keeps running unless ``finish``
    is set (then SUCCESS right after contributing)."""

    params = (
        ParamSpec("motion", "str", required=True),
        ParamSpec("finish", "bool", default=False),
    )

    def on_tick(self, ctx: TickContext) -> Status:
        ctx.contribute(self["motion"])
        return SUCCESS if self["finish"] else RUNNING


class MotionCtrl(Primitive):
    """Reads what was contributed in this tick and moves the gripper: ``align`` steps along
    x towards the target, ``push`` steps down z; SUCCESS on ``stop``."""

    params = (ParamSpec("step_m", "float", default=0.02),)

    def on_tick(self, ctx: TickContext) -> Status:
        motions = ctx.contributions()
        world = ctx.world
        g = world.by_label("gripper")
        t = world.by_label("hole")
        x, y, z = g.properties["position"]
        step = self["step_m"]
        if "stop" in motions:
            return SUCCESS
        if "push" in motions:
            z -= step
        elif "align" in motions:
            dx = t.properties["position"][0] - x
            x += max(-step, min(step, dx))
        world.set_property(g.id, "position", (x, y, z))
        return RUNNING


def example_registry() -> Registry:
    lib = Registry()
    lib.register(Contribute)
    lib.register(MotionCtrl)
    return lib


def example_world() -> object:
    """A gripper 10 cm beside and 6 cm above a hole."""
    world = WorldModel()
    world.add(
        WorldObject(
            world.next_id(),
            "Hole",
            "hole",
            {"position": (0.5, 0.0, 0.0), "size": (0.04, 0.04, 0.04)},
        )
    )
    world.add(
        WorldObject(
            world.next_id(),
            "Gripper",
            "gripper",
            {"position": (0.4, 0.0, 0.06), "size": (0.02, 0.02, 0.02)},
        )
    )
    return world


def build_example() -> Tree:
    return load_tree_text(EXAMPLE_YAML, example_registry(), file="<example>", world=example_world())


def run_example(out: Callable[[str], object] = print, max_ticks: int = 40) -> Status:
    """Tick the example at 20 Hz on a simulated clock, printing the Branch1 winner per tick."""
    tree = build_example()
    ex = Executor(tree, SimClock(), rate_hz=20.0)
    status = tree.status
    for _ in range(max_ticks):
        status = ex.tick()
        ex.clock.wait_until(ex.clock.now() + ex.period_s)  # type: ignore[attr-defined]
        snap = tree.status_snapshot()
        active = [
            p.rsplit("/", 1)[1]
            for p in ("Insert/Branch1/Done", "Insert/Branch1/Push", "Insert/Branch1/Align")
            if snap[p] is not Status.IDLE and snap[p] is not Status.FAILURE
        ]
        pos = tree.world.by_label("gripper").properties["position"]
        out(
            f"tick {ex.tree.context.tick_count:2d} t={tree.context.now:4.2f}s "
            f"root={status.value:8s} active={','.join(active) or '-':6s} "
            f"gripper=({pos[0]:.3f}, {pos[2]:.3f})"
        )
        if status is not RUNNING:
            break
    return status
