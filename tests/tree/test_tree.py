"""Trees: stable paths, introspection, status snapshots, events."""

from __future__ import annotations

import pytest

from motiontree.tree import (
    ForceSuccess,
    ParallelFf,
    ParamSpec,
    Selector,
    Skill,
    Status,
    Tree,
    TreeDefinitionError,
    TreeEvent,
)

from .helpers import Counter, Flag, R, S, Scripted


def _tree(state: dict[str, bool], log: list) -> Tree:
    branch = Skill(
        "Branch1",
        Selector(),
        children=[
            Scripted("Push", [R], log, pre=[Flag(state, "aligned")]),
            Scripted("Align", [R], log),
        ],
    )
    return Tree(
        Skill(
            "Insert",
            ParallelFf(),
            children=[
                branch,
                Skill("guard", ForceSuccess(), children=[Scripted("Align", [S], log)]),
            ],
        )
    )


def test_paths_are_stable_and_unique() -> None:
    tree = _tree({"aligned": False}, [])
    assert tree.paths() == [
        "Insert",
        "Insert/Branch1",
        "Insert/Branch1/Push",
        "Insert/Branch1/Align",
        "Insert/guard",
        "Insert/guard/Align",
    ]
    dup = Tree(Skill("r", ParallelFf(), children=[Counter("c"), Counter("c")]))
    assert dup.paths() == ["r", "r/c", "r/c[1]"]


def test_status_snapshot() -> None:
    tree = _tree({"aligned": False}, [])
    assert set(tree.status_snapshot().values()) == {Status.IDLE}
    tree.tick(0.0)
    snap = tree.status_snapshot()
    assert snap["Insert/Branch1/Push"] is Status.FAILURE
    assert snap["Insert/Branch1/Align"] is R
    assert snap["Insert/guard/Align"] is S


def test_info_lists_kind_processor_params_and_conditions() -> None:
    tree = Tree(
        Skill(
            "root",
            Selector(),
            children=[
                Counter("c", remap={"n": "count"}),
            ],
            specs=[ParamSpec("target", "object", default="hole")],
            pre=[Flag({"x": True}, "x")],
        )
    )
    infos = {i.path: i for i in tree.info()}
    root, leaf = infos["root"], infos["root/c"]
    assert (root.kind, root.processor, len(root.pre)) == ("skill", "Selector", 1)
    assert root.children == ("root/c",)
    assert (leaf.kind, leaf.processor, leaf.blackboard_keys) == ("primitive", None, {"n": "count"})
    assert leaf.declared_params["n"].type == "int" and leaf.effective_params == {"n": 0}
    deco = Tree(Skill("d", ForceSuccess(), children=[Counter("c")]))
    assert next(deco.info()).kind == "decorator"


def test_events_for_activation_status_change_and_preemption() -> None:
    state = {"aligned": False}
    events: list[TreeEvent] = []
    tree = _tree(state, [])
    tree.add_listener(events.append)
    tree.tick(0.0)
    assert ("activate", "Insert/Branch1/Align") in [(e.kind, e.path) for e in events]
    events.clear()
    state["aligned"] = True
    tree.tick(0.1)
    kinds = [(e.kind, e.path) for e in events]
    assert ("preempt", "Insert/Branch1/Align") in kinds
    assert ("status", "Insert/Branch1/Push") in kinds
    assert all(e.time_s == 0.1 for e in events)
    tree.remove_listener(events.append)


def test_node_used_twice_is_a_definition_error() -> None:
    c = Counter("c")
    with pytest.raises(TreeDefinitionError, match="used twice"):
        Tree(Skill("r", ParallelFf(), children=[c, c]))


def test_tree_level_params_are_declared_on_the_blackboard() -> None:
    tree = Tree(
        Counter("c"), params={"force_threshold_n": ParamSpec("force_threshold_n", "float", 10.0)}
    )
    assert tree.blackboard["force_threshold_n"] == 10.0
    assert tree.node("c") is tree.root and list(tree.nodes()) == [tree.root]


def test_a_primitive_given_children_is_refused_naming_it() -> None:
    """A control node written as a primitive would tick, export and analyse without its
    children; the tree refuses it (a control node is a Processor)."""
    log: list = []
    leaf = Scripted("Leaf", [S], log)
    leaf.children.append(Scripted("Inner", [S], log))
    with pytest.raises(TreeDefinitionError) as e:
        Tree(Skill("Root", Selector(), children=[leaf]))
    assert (e.value.node_path, e.value.field) == ("Root/Leaf", "children")
    assert "primitive Scripted has 1 children" in e.value.reason
