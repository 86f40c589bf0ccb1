"""TickHooks on a node (what BT.CPP's pre/post scripts plug into) and SKIPPED, the answer of
a skipped node: the node keeps its status; a replaced tick finishes the node without its
body; the post hook runs once per finish; the halted hook after a halt."""

from __future__ import annotations

from typing import Any

from motiontree.tree import Blackboard, Sequence, SerialStar, Skill, Status, Tree
from motiontree.tree.status import SKIPPED

from .helpers import F, R, S, Scripted, ticks


class Hooks:
    """Answers ``answers[i]`` before the i-th tick (None: tick the node) and logs."""

    def __init__(self, answers: list[Status | None], log: list[tuple[Any, ...]]) -> None:
        self.answers, self.log, self.i = answers, log, 0

    def before(self, node: Any, ctx: Any) -> Status | None:
        got = self.answers[min(self.i, len(self.answers) - 1)]
        self.i += 1
        return got

    def after(self, node: Any, ctx: Any, status: Status) -> None:
        self.log.append(("after", node.name, status))

    def halted(self, node: Any, ctx: Any) -> None:
        self.log.append(("halted", node.name))


def test_skipped_leaf_keeps_its_status_and_is_passed_over_by_a_sequence() -> None:
    log: list[tuple[Any, ...]] = []
    a = Scripted("a", [S], log)
    a.hooks = Hooks([SKIPPED], log)
    b = Scripted("b", [S], log)
    tree = Tree(Skill("root", Sequence(), children=[a, b]))
    assert tree.tick(0.0) is S
    assert ticks(log) == ["b"]
    assert a.status is Status.IDLE
    assert not [e for e in log if e[0] == "after"]  # no post hook after SKIPPED


def test_every_child_skipped_makes_the_sequence_answer_skipped() -> None:
    log: list[tuple[Any, ...]] = []
    kids = [Scripted(n, [S], log) for n in "ab"]
    for k in kids:
        k.hooks = Hooks([SKIPPED], log)
    tree = Tree(Skill("root", SerialStar(), children=kids))
    assert tree.tick(0.0) is SKIPPED
    assert ticks(log) == []


def test_a_replaced_tick_finishes_without_the_body_and_runs_the_post_hook() -> None:
    log: list[tuple[Any, ...]] = []
    a = Scripted("a", [S], log)
    a.hooks = Hooks([F, None], log)
    tree = Tree(a)
    assert tree.tick(0.0) is F
    assert ticks(log) == []
    assert tree.tick(0.1) is S
    assert ticks(log) == ["a"]
    assert [e for e in log if e[0] == "after"] == [("after", "a", F), ("after", "a", S)]


def test_the_halted_hook_runs_when_a_running_node_is_halted() -> None:
    log: list[tuple[Any, ...]] = []
    a = Scripted("a", [R], log)
    a.hooks = Hooks([None], log)
    b = Scripted("b", [F], log)
    tree = Tree(Skill("root", SerialStar(), children=[a, b]))
    tree.tick(0.0)
    tree.halt()
    assert ("halted", "a") in log
    assert [e for e in log if e[0] == "after"] == []  # halting is not finishing


def test_unset_key_reads_none_and_is_not_in_the_board_until_written() -> None:
    bb = Blackboard()
    bb.declare("x", "int", 3)
    bb.unset("x")
    assert "x" not in bb and bb.data["x"] is None
    bb.write("x", "text")  # BT.CPP's typing decided: no param-type check
    assert "x" in bb and bb["x"] == "text"
