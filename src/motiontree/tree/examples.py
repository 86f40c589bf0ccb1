"""A small runnable eBT over a changing world model (used by ``make demo`` until the piston
simulation exists).

The tree is the shape of Branch 1 of the paper's Fig. 6: a reactive ``Selector(Done, Push,
Align)`` whose children are chosen by their pre-conditions, in parallel with a ``MotionCtrl``
primitive that consumes the motion contributions the branch appended to the blackboard and
moves the gripper in the world model, so different children win on later ticks.
"""

from __future__ import annotations

from collections.abc import Callable

from motiontree.tree.clock import SimClock
from motiontree.tree.context import TickContext
from motiontree.tree.executor import Executor
from motiontree.tree.loader import load_tree_text
from motiontree.tree.params import ParamSpec
from motiontree.tree.primitive import Primitive
from motiontree.tree.registry import Registry
from motiontree.tree.status import RUNNING, SUCCESS, Status
from motiontree.tree.tree import Tree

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
    """Appends its ``motion`` to the shared ``contributions`` list; keeps running unless
    ``finish`` is set (then SUCCESS right after contributing)."""

    params = (
        ParamSpec("motion", "str", required=True),
        ParamSpec("finish", "bool", default=False),
        ParamSpec("contributions", "list"),
    )

    def on_tick(self, ctx: TickContext) -> Status:
        if self["contributions"] is None:
            self["contributions"] = []
        self["contributions"].append(self["motion"])
        return SUCCESS if self["finish"] else RUNNING


class MotionCtrl(Primitive):
    """Consumes (and clears) the contributions of this tick and moves the gripper: ``align``
    steps along x towards the target, ``push`` steps down z; SUCCESS on ``stop``."""

    params = (
        ParamSpec("contributions", "list"),
        ParamSpec("step_m", "float", default=0.02),
    )

    def on_tick(self, ctx: TickContext) -> Status:
        motions = self["contributions"] or []
        self["contributions"] = []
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
    from motiontree.world.model import WorldModel, WorldObject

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
