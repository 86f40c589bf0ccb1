"""Primitives and the pull/push of their params through the blackboard (§III-C)."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.tree import (
    BlackboardTypeError,
    ParallelFf,
    ParamAccessError,
    ParamSpec,
    Primitive,
    Skill,
    SkillExecutionError,
    Status,
    TickContext,
    Tree,
    primitive,
)

from .helpers import Counter

R = Status.RUNNING


class Writer(Primitive):
    """Writes its ``value`` param to the ``out`` param."""

    params = (ParamSpec("value", "any"), ParamSpec("out", "any", direction="out"))

    def on_tick(self, ctx: TickContext) -> Status:
        self["out"] = self["value"]
        return R


class Appender(Primitive):
    """Adds its ``item`` to the tick's channel."""

    params = (ParamSpec("item", "str", required=True),)

    def on_tick(self, ctx: TickContext) -> Status:
        ctx.contribute(self["item"], "items")
        return R


class Consumer(Primitive):
    """Records what was contributed to the channel before it in this tick."""

    def __init__(self, *a: Any, **kw: Any) -> None:
        super().__init__(*a, **kw)
        self.seen: list[list[str]] = []

    def on_tick(self, ctx: TickContext) -> Status:
        self.seen.append(list(ctx.contributions("items")))
        return R


def test_pull_before_tick_push_after() -> None:
    tree = Tree(Skill("root", ParallelFf(), children=[Counter("a"), Counter("b")]))
    tree.tick(0.0)
    assert tree.blackboard["n"] == 2  # b pulled what a pushed in the same tick


def test_rightmost_push_wins() -> None:
    tree = Tree(
        Skill(
            "root",
            ParallelFf(),
            children=[
                Writer("left", params={"value": "L"}),
                Writer("right", params={"value": "R"}),
            ],
        )
    )
    tree.tick(0.0)
    assert tree.blackboard["out"] == "R"


def test_literal_param_is_private_and_not_pushed() -> None:
    tree = Tree(Writer("w", params={"value": 3}))
    tree.tick(0.0)
    assert "value" not in tree.blackboard and tree.blackboard["out"] == 3


def test_remap_binds_param_to_other_key() -> None:
    tree = Tree(
        Skill(
            "root",
            ParallelFf(),
            children=[
                Counter("a", remap={"n": "count_a"}),
                Counter("b"),
            ],
        )
    )
    tree.tick(0.0)
    tree.tick(0.1)
    assert (tree.blackboard["count_a"], tree.blackboard["n"]) == (2, 2)


def test_channel_entries_added_by_several_are_seen_by_the_rightmost_in_the_same_tick() -> None:
    consumer = Consumer("MotionCtrl")
    tree = Tree(
        Skill(
            "root",
            ParallelFf(),
            children=[
                Appender("a", params={"item": "align"}),
                Appender("b", params={"item": "shake"}),
                consumer,
            ],
        )
    )
    tree.tick(0.0)
    tree.tick(0.1)
    assert consumer.seen == [["align", "shake"], ["align", "shake"]]
    assert "items" not in tree.blackboard  # the channel is no blackboard state


def test_a_channel_lives_one_tick_even_when_its_consumer_was_not_reached() -> None:
    class FailOnce(Primitive):
        def __init__(self, name: str) -> None:
            super().__init__(name)
            self.calls = 0

        def on_tick(self, ctx: TickContext) -> Status:
            self.calls += 1
            return Status.FAILURE if self.calls == 1 else R

    consumer = Consumer("MotionCtrl")
    tree = Tree(
        Skill(
            "root",
            ParallelFf(),
            children=[Appender("a", params={"item": "push"}), FailOnce("f"), consumer],
        )
    )
    assert tree.tick(0.0) is Status.FAILURE  # the consumer was not ticked
    assert tree.context.contributions("items") == ("push",)
    tree.tick(0.1)
    assert consumer.seen == [["push"]]  # not ["push", "push"]: the failed tick left nothing


def test_only_out_and_inout_params_are_pushed_and_inputs_cannot_be_written() -> None:
    class Reads(Primitive):
        params = (ParamSpec("value", "int", default=1),)

        def on_tick(self, ctx: TickContext) -> Status:
            self["value"] = 7
            return R

    tree = Tree(Reads("r"))
    with pytest.raises(ParamAccessError, match="is an input"):
        tree.tick(0.0)
    assert tree.blackboard["value"] == 1

    class Undeclared(Primitive):
        def on_tick(self, ctx: TickContext) -> Status:
            self["ghost"] = 1
            return R

    with pytest.raises(ParamAccessError, match="not a declared param"):
        Tree(Undeclared("u")).tick(0.0)
    with pytest.raises(ValueError, match="direction"):
        ParamSpec("x", "int", direction="sideways")


def test_push_of_wrong_type_names_skill_and_param() -> None:
    class Bad(Primitive):
        params = (ParamSpec("n", "int", default=0, direction="inout"),)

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
    with pytest.raises(SkillExecutionError) as e:
        Tree(Primitive("bare")).tick(0.0)
    assert isinstance(e.value.__cause__, NotImplementedError) and e.value.node_path == "bare"


def test_failing_hook_and_non_status_result_name_the_node() -> None:
    class Boom(Primitive):
        def on_tick(self, ctx: TickContext) -> Status:
            raise ZeroDivisionError("bad")

    class NotAStatus(Primitive):
        def on_tick(self, ctx: TickContext) -> Status:
            return True  # type: ignore[return-value]

    tree = Tree(Skill("root", ParallelFf(), children=[Boom("B")]))
    with pytest.raises(SkillExecutionError, match="skill root/B: ZeroDivisionError: bad"):
        tree.tick(0.0)
    with pytest.raises(SkillExecutionError, match="not a Status"):
        Tree(NotAStatus()).tick(0.0)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.one_of(st.none(), st.integers(-5, 5)), min_size=1, max_size=8))
def test_rightmost_writer_wins_for_any_layout(values: list[int | None]) -> None:
    # None = a leaf that only reads; the last writer (left to right) decides the tick's output
    kids: list[Primitive] = [
        Writer(f"w{i}", params={"value": v}) if v is not None else Counter(f"r{i}")
        for i, v in enumerate(values)
    ]
    tree = Tree(Skill("root", ParallelFf(), children=kids))
    tree.tick(0.0)
    writers = [v for v in values if v is not None]
    assert tree.blackboard.data.get("out") == (writers[-1] if writers else None)


def test_primitive_resolves_object_params_against_the_world() -> None:
    from motiontree.world.model import WorldModel, WorldObject

    class Grip(Primitive):
        params = (ParamSpec("target", "object", default="peg"),)

        def on_tick(self, ctx: TickContext) -> Status:
            return Status.SUCCESS if self.resolve("target") is not None else Status.FAILURE

    world = WorldModel()
    tree = Tree(Grip(), world=world)
    assert tree.tick(0.0) is Status.FAILURE
    world.add(WorldObject(world.next_id(), "Peg", "peg", {}))
    assert tree.tick(0.1) is Status.SUCCESS
