"""Primitives and the pull/push of their params through the blackboard (§III-C)."""

from __future__ import annotations

from typing import Any

import pytest

from motiontree.tree import (
    BlackboardTypeError,
    ParallelFf,
    ParamSpec,
    Primitive,
    Skill,
    Status,
    TickContext,
    Tree,
    primitive,
)

from .helpers import Counter

R = Status.RUNNING


class Writer(Primitive):
    """Writes its ``value`` param to the ``out`` param."""

    params = (ParamSpec("value", "any"), ParamSpec("out", "any"))

    def on_tick(self, ctx: TickContext) -> Status:
        self["out"] = self["value"]
        return R


class Appender(Primitive):
    params = (ParamSpec("item", "str", required=True), ParamSpec("contributions", "list"))

    def on_tick(self, ctx: TickContext) -> Status:
        if self["contributions"] is None:
            self["contributions"] = []
        self["contributions"].append(self["item"])
        return R


class Consumer(Primitive):
    params = (ParamSpec("contributions", "list"),)

    def __init__(self, *a: Any, **kw: Any) -> None:
        super().__init__(*a, **kw)
        self.seen: list[list[str]] = []

    def on_tick(self, ctx: TickContext) -> Status:
        self.seen.append(list(self["contributions"] or []))
        self["contributions"] = []
        return R


def test_pull_before_tick_push_after() -> None:
    tree = Tree(Skill("root", ParallelFf(), children=[Counter("a"), Counter("b")]))
    tree.tick(0.0)
    assert tree.blackboard["n"] == 2  # b pulled what a pushed in the same tick


def test_rightmost_push_wins() -> None:
    tree = Tree(Skill("root", ParallelFf(), children=[
        Writer("left", params={"value": "L"}), Writer("right", params={"value": "R"}),
    ]))
    tree.tick(0.0)
    assert tree.blackboard["out"] == "R"


def test_literal_param_is_private_and_not_pushed() -> None:
    tree = Tree(Writer("w", params={"value": 3}))
    tree.tick(0.0)
    assert "value" not in tree.blackboard and tree.blackboard["out"] == 3


def test_remap_binds_param_to_other_key() -> None:
    tree = Tree(Skill("root", ParallelFf(), children=[
        Counter("a", remap={"n": "count_a"}), Counter("b"),
    ]))
    tree.tick(0.0)
    tree.tick(0.1)
    assert (tree.blackboard["count_a"], tree.blackboard["n"]) == (2, 2)


def test_list_entry_appended_by_several_and_consumed_by_rightmost() -> None:
    consumer = Consumer("MotionCtrl")
    tree = Tree(Skill("root", ParallelFf(), children=[
        Appender("a", params={"item": "align"}), Appender("b", params={"item": "shake"}),
        consumer,
    ]))
    tree.tick(0.0)
    tree.tick(0.1)
    assert consumer.seen == [["align", "shake"], ["align", "shake"]]
    assert tree.blackboard["contributions"] == []


def test_push_of_wrong_type_names_skill_and_param() -> None:
    class Bad(Primitive):
        params = (ParamSpec("n", "int", default=0),)

        def on_tick(self, ctx: TickContext) -> Status:
            self["n"] = "three"
            return R

    tree = Tree(Skill("root", ParallelFf(), children=[Bad("Broken")]))
    with pytest.raises(BlackboardTypeError) as e:
        tree.tick(0.0)
    assert (e.value.skill, e.value.param, e.value.expected) == ("root/Broken", "n", "int")


def test_unknown_constructor_param_is_rejected() -> None:
    with pytest.raises(ValueError, match="unknown param"):
        Counter("c", params={"m": 1})


def test_function_decorator_makes_a_primitive_class() -> None:
    @primitive(params=[ParamSpec("flag", "bool", default=True)])
    def CheckFlag(node: Primitive, ctx: TickContext) -> Status:  # noqa: N802
        """Succeeds when flag is set."""
        return Status.SUCCESS if node["flag"] else Status.FAILURE

    assert issubclass(CheckFlag, Primitive) and CheckFlag.__doc__ == "Succeeds when flag is set."
    assert Tree(CheckFlag()).tick(0.0) is Status.SUCCESS
    assert Tree(CheckFlag(params={"flag": False})).tick(0.0) is Status.FAILURE
    assert CheckFlag().kind == "primitive"


def test_on_tick_must_be_overridden() -> None:
    with pytest.raises(NotImplementedError):
        Tree(Primitive("bare")).tick(0.0)
