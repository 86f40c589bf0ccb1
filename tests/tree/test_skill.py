"""Compound skills and abstract procedures."""

from __future__ import annotations

from motiontree.tree import ParallelFf, ParamSpec, Procedure, Sequence, Skill, Status, Tree

from .helpers import Counter, F, Flag, R, S, Scripted, ticks


def test_compound_with_only_a_processor() -> None:
    tree = Tree(Skill("seq", Sequence(), children=[Scripted("a", [S], [])]))
    assert tree.tick(0.0) is S
    assert tree.root.kind == "skill" and tree.root.processor_name == "Sequence"


def test_compound_publishes_literal_params_at_activation() -> None:
    # Insert(target=peg) makes its children see target=peg through the blackboard
    skill = Skill(
        "Insert",
        Sequence(),
        children=[Counter("c")],
        specs=[ParamSpec("target", "object", default="hole")],
        params={"target": "peg"},
    )
    tree = Tree(skill)
    tree.tick(0.0)
    assert tree.blackboard["target"] == "peg"
    assert skill.values["target"] == "peg"


def test_compound_resyncs_instead_of_clobbering_children_pushes() -> None:
    skill = Skill("S", Sequence(), children=[Counter("c")], specs=[ParamSpec("n", "int", 0)])
    tree = Tree(skill)
    tree.tick(0.0)
    tree.tick(0.1)
    assert tree.blackboard["n"] == 2 and skill.values["n"] == 2


def test_procedure_expands_to_first_implementation_whose_pre_holds() -> None:
    state = {"a": False, "b": True, "c": True}
    log: list = []
    impls = [Scripted(n, [R, S], log, pre=[Flag(state, n)]) for n in "abc"]
    tree = Tree(Procedure("Grasp", impls))
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is S
    assert ticks(log) == ["b", "b"]
    assert tree.root.kind == "procedure"


def test_procedure_without_applicable_implementation_fails() -> None:
    impls = [Scripted("a", [S], [], pre=[Flag({"x": False}, "x")])]
    assert Tree(Procedure("P", impls)).tick(0.0) is F


def test_procedure_halt_preempts_chosen_implementation() -> None:
    log: list = []
    tree = Tree(Procedure("P", [Scripted("a", [R], log)]))
    tree.tick(0.0)
    tree.halt()
    assert ("end", "a", True) in log and tree.status is Status.IDLE


def test_compound_remap_applies_to_its_subtree() -> None:
    inner = Skill(
        "Inner",
        Sequence(),
        children=[Counter("c")],
        remap={"n": "count_inner"},
        specs=[ParamSpec("n", "int", 0)],
    )
    outer = Skill(
        "Outer", ParallelFf(), children=[inner, Counter("d")], remap={"count_inner": "total"}
    )
    tree = Tree(outer)
    tree.tick(0.0)
    assert tree.node("Outer/Inner/c").blackboard_key("n") == "total"
    assert tree.node("Outer/Inner").blackboard_key("n") == "total"
    assert tree.node("Outer/d").blackboard_key("n") == "n"
    assert (tree.blackboard["total"], tree.blackboard["n"]) == (1, 1)
