"""Tick cost of motiontree against py_trees and BehaviorTree.CPP on the same tree shapes,
measured in one run.

Shapes: the paper's Fig. 6 tree (12 nodes, pre-conditions over a world model, motion
contributions on the per-tick channel), a 1 000-node Sequence of succeeding leaves, a
1 000-node Parallel of running leaves, and a 10 000-node tree (a Parallel of 100 Selectors of
99 leaves, 98 failing and one running). py_trees gets the equivalent classic BT: each
pre-condition is a condition leaf in a Sequence with memory (Fig. 4), the contributions on
its blackboard through a client (py_trees has no per-tick channel). BT.CPP — the real C++
runtime through ``behaviortreepy`` — gets the three generic shapes with its built-in leaves
(``AlwaysSuccess``, ``AlwaysFailure``, ``Sleep`` of a day as the running leaf;
``ReactiveFallback`` for our reactive Selector), ticked with
``tick_exactly_once`` (one ``executeTick`` of the root, like one of our ticks); Fig. 6 needs
conditions over a world model, which BT.CPP's built-ins do not have.

Prints µs per tick and per node (each library's own node count), the load+validate time of a
generated 10 000-node YAML tree, ``ratio_vs_btcpp=<float>`` — the geometric mean over the two
1 000-node shapes of motiontree's per-node cost divided by BT.CPP's (goal <= 2; issue 11) —
and as its LAST line ``ratio_vs_py_trees=<float>``: the geometric mean over all shapes of
motiontree's per-node cost divided by py_trees'.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import py_trees
from py_trees.common import Status as PtStatus

from motiontree.tree import (
    ForceSuccess,
    ParallelFf,
    ParamSpec,
    Primitive,
    Registry,
    Selector,
    Sequence,
    Skill,
    Status,
    TickContext,
    Tree,
    load_tree_text,
)
from motiontree.world.condition_spec import condition_from_spec
from motiontree.world.model import WorldModel, WorldObject

SUCCESS, FAILURE, RUNNING = Status.SUCCESS, Status.FAILURE, Status.RUNNING


# ------------------------------------------------------------------ motiontree side
class Leaf(Primitive):
    """Returns a fixed status (set per instance)."""

    __slots__ = ("result",)
    result: Status

    def on_tick(self, ctx: TickContext) -> Status:
        return self.result


def leaf(name: str, result: Status) -> Leaf:
    n = Leaf(name)
    n.result = result
    return n


class Contribute(Primitive):
    """Adds its ``motion`` to the tick's motion channel (what a motion skill does)."""

    params = (ParamSpec("motion", "str", default="x"),)

    def on_tick(self, ctx: TickContext) -> Status:
        ctx.contribute(self["motion"])
        return RUNNING


class MotionCtrl(Primitive):
    """Reads what was contributed this tick (what MotionCtrl superposes)."""

    def on_tick(self, ctx: TickContext) -> Status:
        ctx.contributions()
        return RUNNING


def world() -> WorldModel:
    w = WorldModel()
    w.add(WorldObject(w.next_id(), "Hole", "hole", {"position": (0.5, 0, 0), "size": (0.04,) * 3}))
    w.add(
        WorldObject(
            w.next_id(), "Gripper", "gripper", {"position": (0.4, 0, 0.06), "size": (0.02,) * 3}
        )
    )
    w.add(WorldObject(w.next_id(), "Tool", "src", {"position": (0, 0, 0), "WrenchNorm": 3.0}))
    return w


def mt_fig6(w: WorldModel) -> Tree:
    aligned = condition_from_spec({"allen": ["gripper", "during", "target", "x"]})
    down = condition_from_spec({"distance": ["gripper", "target", "z", "<=", 0.0]})
    force = condition_from_spec({"property": ["src", "WrenchNorm", ">", "$force_threshold_n"]})
    objs = [
        ParamSpec("gripper", "object", "gripper"),
        ParamSpec("target", "object", "hole"),
        ParamSpec("src", "object", "src"),
    ]
    branch1 = Skill(
        "Branch1",
        Selector(),
        children=[
            Contribute("Done", params={"motion": "stop"}, pre=[aligned, down]),
            Contribute("Push", params={"motion": "push"}, pre=[aligned]),
            Contribute("Align", params={"motion": "align"}),
        ],
    )
    check = Skill(
        "CheckCollision",
        ParallelFf(),
        pre=[force],
        children=[Contribute("ConfigMotion", params={"motion": "retreat"}), Contribute("Wait")],
    )
    config = Skill(
        "Config",
        ParallelFf(),
        children=[
            branch1,
            Contribute("Shake", params={"motion": "shake"}),
            Skill("B3", ForceSuccess(), children=[check]),
        ],
    )
    root = Skill("Insert", ParallelFf(), children=[config, MotionCtrl("MotionCtrl")], specs=objs)
    return Tree(
        root, world=w, params={"force_threshold_n": ParamSpec("force_threshold_n", "float", 10.0)}
    )


def mt_sequence(n: int) -> Tree:
    return Tree(Skill("root", Sequence(), children=[leaf(f"l{i}", SUCCESS) for i in range(n - 1)]))


def mt_parallel(n: int) -> Tree:
    return Tree(
        Skill("root", ParallelFf(), children=[leaf(f"l{i}", RUNNING) for i in range(n - 1)])
    )


def mt_big(groups: int, per: int) -> Tree:
    sels = [
        Skill(
            f"s{g}",
            Selector(),
            children=[leaf(f"l{i}", FAILURE if i < per - 1 else RUNNING) for i in range(per)],
        )
        for g in range(groups)
    ]
    return Tree(Skill("root", ParallelFf(), children=sels))


# ------------------------------------------------------------------ py_trees side
class PtLeaf(py_trees.behaviour.Behaviour):
    def __init__(self, name: str, result: PtStatus) -> None:
        super().__init__(name)
        self.result = result

    def update(self) -> PtStatus:
        return self.result


class PtCond(py_trees.behaviour.Behaviour):
    def __init__(self, name: str, check: Callable[[], bool]) -> None:
        super().__init__(name)
        self.check = check

    def update(self) -> PtStatus:
        return PtStatus.SUCCESS if self.check() else PtStatus.FAILURE


class PtContribute(py_trees.behaviour.Behaviour):
    def __init__(self, name: str, motion: str) -> None:
        super().__init__(name)
        self.motion = motion
        self.bb = self.attach_blackboard_client(name)
        self.bb.register_key("contributions", access=py_trees.common.Access.WRITE)

    def update(self) -> PtStatus:
        c = self.bb.get("contributions") if self.bb.exists("contributions") else []
        c.append(self.motion)
        self.bb.set("contributions", c)
        return PtStatus.RUNNING


class PtMotionCtrl(PtContribute):
    def update(self) -> PtStatus:
        self.bb.set("contributions", [])
        return PtStatus.RUNNING


def _all() -> py_trees.common.ParallelPolicy.Base:
    return py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=False)


def pt_fig6(w: WorldModel) -> py_trees.behaviour.Behaviour:
    def pose(label: str) -> Any:
        return w.world_box(w.by_label(label).id)

    def aligned() -> bool:
        (glo, ghi), (tlo, thi) = pose("gripper"), pose("hole")
        return bool(tlo[0] < glo[0] and ghi[0] < thi[0])

    def down() -> bool:
        return bool(
            w.world_pose(w.by_label("gripper").id)[0][2] - w.world_pose(w.by_label("hole").id)[0][2]
            <= 0.0
        )

    def force() -> bool:
        return bool(w.by_label("src").properties["WrenchNorm"] > 10.0)

    def guarded(name: str, conds: list[Callable[[], bool]], motion: str) -> Any:
        kids = [PtCond(f"{name}?{i}", c) for i, c in enumerate(conds)]
        return py_trees.composites.Sequence(
            name, memory=True, children=[*kids, PtContribute(name, motion)]
        )

    branch1 = py_trees.composites.Selector(
        "Branch1",
        memory=False,
        children=[
            guarded("Done", [aligned, down], "stop"),
            guarded("Push", [aligned], "push"),
            PtContribute("Align", "align"),
        ],
    )
    check = py_trees.composites.Sequence(
        "CheckCollision",
        memory=True,
        children=[
            PtCond("force?", force),
            py_trees.composites.Parallel(
                "CheckBody",
                policy=_all(),
                children=[PtContribute("ConfigMotion", "retreat"), PtContribute("Wait", "x")],
            ),
        ],
    )
    config = py_trees.composites.Parallel(
        "Config",
        policy=_all(),
        children=[
            branch1,
            PtContribute("Shake", "shake"),
            py_trees.decorators.FailureIsSuccess("B3", check),
        ],
    )
    return py_trees.composites.Parallel(
        "Insert", policy=_all(), children=[config, PtMotionCtrl("MotionCtrl", "")]
    )


def pt_sequence(n: int) -> Any:
    return py_trees.composites.Sequence(
        "root", memory=False, children=[PtLeaf(f"l{i}", PtStatus.SUCCESS) for i in range(n - 1)]
    )


def pt_parallel(n: int) -> Any:
    return py_trees.composites.Parallel(
        "root", policy=_all(), children=[PtLeaf(f"l{i}", PtStatus.RUNNING) for i in range(n - 1)]
    )


def pt_big(groups: int, per: int) -> Any:
    sels = [
        py_trees.composites.Selector(
            f"s{g}",
            memory=False,
            children=[
                PtLeaf(f"l{i}", PtStatus.FAILURE if i < per - 1 else PtStatus.RUNNING)
                for i in range(per)
            ],
        )
        for g in range(groups)
    ]
    return py_trees.composites.Parallel("root", policy=_all(), children=sels)


# ------------------------------------------------------------------ BT.CPP side
RUNNING_LEAF = '<Sleep msec="86400000"/>'
"""BT.CPP's built-in leaf that answers RUNNING (for a day): a StatefulActionNode."""


def btcpp_xml(body: str) -> str:
    return (
        '<root BTCPP_format="4" main_tree_to_execute="M"><BehaviorTree ID="M">'
        f"{body}</BehaviorTree></root>"
    )


def btcpp_shapes() -> dict[str, tuple[str, int]]:
    """The generic shapes as BT.CPP XML and their node count."""
    # ReactiveFallback: re-ticked from its first child every tick, as our Selector; BT.CPP's
    # plain Fallback would resume at the running child and skip the 98 failing ones
    sel = "<ReactiveFallback>" + "<AlwaysFailure/>" * 98 + RUNNING_LEAF + "</ReactiveFallback>"
    par = '<Parallel success_count="-1" failure_count="1">'
    return {
        "sequence_1000": (
            btcpp_xml("<Sequence>" + "<AlwaysSuccess/>" * 999 + "</Sequence>"),
            1000,
        ),
        "parallel_1000": (btcpp_xml(par + RUNNING_LEAF * 999 + "</Parallel>"), 1000),
        "tree_10000": (btcpp_xml(par + sel * 100 + "</Parallel>"), 1 + 100 * 100),
    }


def btcpp_tickers() -> dict[str, tuple[Callable[[], object], int]]:
    """``shape -> (one tick, node count)`` in BT.CPP; empty without behaviortreepy (it has
    wheels for cp311 linux x86_64 only: the dev extra)."""
    try:
        import behaviortreepy as bt
    except ImportError:
        return {}
    factory = bt.BehaviorTreeFactory()
    out: dict[str, tuple[Callable[[], object], int]] = {}
    for name, (xml, nodes) in btcpp_shapes().items():
        tree = factory.create_tree_from_text(xml)
        out[name] = (tree.tick_exactly_once, nodes)
        out[name + "_tree"] = (lambda t=tree: t, nodes)  # keep the tree alive
    return out


# ------------------------------------------------------------------ measuring
def best_us_per_tick(tick: Callable[[], object], ticks: int, repeats: int = 3) -> float:
    tick()  # warm up (first activation)
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(ticks):
            tick()
        best = min(best, (time.perf_counter() - t0) / ticks)
    return best * 1e6


def generated_yaml(groups: int, per: int) -> str:
    lines = [
        "params:",
        "  force_threshold_n: {type: float, default: 10.0}",
        "skills:",
        "  Guarded:",
        "    primitive: Contribute",
        '    pre: {property: [src, WrenchNorm, ">", "$force_threshold_n"]}',
        "  Group:",
        "    params: {src: {type: object, default: src}}",
        "    processor: Selector",
        "    children:",
    ]
    lines += [
        f"      - {{skill: Guarded, name: g{i}, params: {{motion: m{i}}}}}" for i in range(per)
    ]
    lines += ["tree:", "  processor: ParallelFf", "  name: root", "  children:"]
    lines += [f"    - {{skill: Group, name: grp{g}}}" for g in range(groups)]
    return "\n".join(lines) + "\n"


def main() -> None:
    w = world()
    shapes: list[tuple[str, Tree, Any, int]] = [
        ("fig6", mt_fig6(w), pt_fig6(w), 2000),
        ("sequence_1000", mt_sequence(1000), pt_sequence(1000), 100),
        ("parallel_1000", mt_parallel(1000), pt_parallel(1000), 100),
        ("tree_10000", mt_big(100, 99), pt_big(100, 99), 8),
    ]
    ratios = []
    bt_ratios: dict[str, float] = {}
    btcpp = btcpp_tickers()
    print(
        f"{'shape':15s} {'nodes mt/pt':>12s} {'mt us/tick':>11s} {'pt us/tick':>11s} "
        f"{'mt us/node':>11s} {'pt us/node':>11s} {'ratio':>6s} "
        f"{'bt us/node':>11s} {'vs bt':>6s}"
    )
    for name, mt, pt, ticks in shapes:
        mt_nodes = len(mt.paths())
        pt_nodes = sum(1 for _ in pt.iterate())

        def mt_tick(tree: Tree = mt, now: list[float] = [0.0]) -> object:  # noqa: B006
            now[0] += 0.05  # the tick clock moves 50 ms per tick (20 Hz)
            return tree.tick(now[0])

        mt_us = best_us_per_tick(mt_tick, ticks)
        pt_us = best_us_per_tick(pt.tick_once, ticks)
        r = (mt_us / mt_nodes) / (pt_us / pt_nodes)
        ratios.append(r)
        bt_text = f"{'-':>11s} {'-':>6s}"
        if name in btcpp:
            bt_tick, bt_nodes = btcpp[name]
            bt_per_node = best_us_per_tick(bt_tick, ticks * 10) / bt_nodes
            bt_ratios[name] = (mt_us / mt_nodes) / bt_per_node
            bt_text = f"{bt_per_node:11.3f} {bt_ratios[name]:6.2f}"
        print(
            f"{name:15s} {mt_nodes:>5d}/{pt_nodes:<6d} {mt_us:11.1f} {pt_us:11.1f} "
            f"{mt_us / mt_nodes:11.3f} {pt_us / pt_nodes:11.3f} {r:6.3f} {bt_text}"
        )
    lib = Registry()
    lib.register(Contribute)
    text = generated_yaml(100, 99)
    t0 = time.perf_counter()
    tree = load_tree_text(text, lib, file="<generated>", world=w)
    load_s = time.perf_counter() - t0
    print(
        f"load+validate generated YAML tree: {len(tree.paths())} nodes, "
        f"{text.count(chr(10))} lines, {load_s:.3f} s (target <= 1 s)"
    )
    one_k = [bt_ratios[k] for k in ("sequence_1000", "parallel_1000") if k in bt_ratios]
    if one_k:
        bt_geo = math.exp(sum(math.log(r) for r in one_k) / len(one_k))
        print(f"ratio_vs_btcpp={bt_geo:.4f}  (1,000-node shapes; goal <= 2)")
    else:
        print("ratio_vs_btcpp=nan  (behaviortreepy not installed: pip install -e '.[dev]')")
    geo = math.exp(sum(math.log(r) for r in ratios) / len(ratios))
    print(f"ratio_vs_py_trees={geo:.4f}")


if __name__ == "__main__":
    main()
