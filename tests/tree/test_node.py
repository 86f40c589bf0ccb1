"""The paper's tick rules for skills (§III-B): activation, pre/post/hold, preemption."""

from __future__ import annotations

from motiontree.tree import ParallelFf, Selector, Skill, Status, Tree

from .helpers import F, Flag, R, S, Scripted, ends, ticks


def test_pre_checked_only_at_activation() -> None:
    state = {"pre": True}
    pre = Flag(state, "pre")
    log: list = []
    tree = Tree(Scripted("A", [R, R, S], log, pre=[pre]))
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is R
    assert pre.evaluations == 1  # not re-checked while running


def test_failed_pre_is_failure_without_ticking_body() -> None:
    log: list = []
    tree = Tree(Scripted("A", [S], log, pre=[Flag({"p": False}, "p")]))
    assert tree.tick(0.0) is F
    assert log == []  # neither on_start nor on_tick ran


def test_running_skill_keeps_running_when_pre_becomes_false() -> None:
    # the CheckCollision example: activated by a force threshold, ignores it afterwards
    state = {"force_high": True}
    log: list = []
    tree = Tree(Scripted("CheckCollision", [R, R, S], log, pre=[Flag(state, "force_high")]))
    assert tree.tick(0.0) is R
    state["force_high"] = False
    assert tree.tick(0.1) is R
    assert tree.tick(0.2) is S


def test_reactivation_after_finish_checks_pre_again() -> None:
    state = {"p": True}
    pre = Flag(state, "p")
    tree = Tree(Scripted("A", [S], [], pre=[pre]))
    assert tree.tick(0.0) is S
    state["p"] = False
    assert tree.tick(0.1) is F
    assert pre.evaluations == 2


def test_post_false_turns_success_into_failure() -> None:
    state = {"post": False}
    tree = Tree(Scripted("A", [S], [], post=[Flag(state, "post")]))
    assert tree.tick(0.0) is F
    state["post"] = True
    assert tree.tick(0.1) is S


def test_post_not_checked_while_running() -> None:
    post = Flag({"post": False}, "post")
    tree = Tree(Scripted("A", [R], [], post=[post]))
    assert tree.tick(0.0) is R
    assert post.evaluations == 0


def test_hold_false_preempts_body_and_fails() -> None:
    state = {"hold": True}
    log: list = []
    body = Scripted("Body", [R], log)
    tree = Tree(Skill("Guarded", Selector(), children=[body], hold=[Flag(state, "hold")]))
    assert tree.tick(0.0) is R
    state["hold"] = False
    assert tree.tick(0.1) is F
    assert ends(log) == [("Body", True)]
    assert ticks(log) == ["Body"]  # the body was not ticked on the failing tick
    assert body.status is Status.IDLE


def test_hold_not_checked_at_activation() -> None:
    hold = Flag({"hold": False}, "hold")
    tree = Tree(Scripted("A", [R], [], hold=[hold]))
    assert tree.tick(0.0) is R  # only pre-conditions gate activation
    assert hold.evaluations == 0


def test_finished_primitive_gets_on_end_not_preempted() -> None:
    log: list = []
    tree = Tree(Scripted("A", [R, S], log))
    tree.tick(0.0)
    tree.tick(0.1)
    assert log == [("start", "A"), ("tick", "A"), ("tick", "A"), ("end", "A", False)]


def test_halt_preempts_running_descendants_with_on_end_true() -> None:
    log: list = []
    a, b, c = Scripted("a", [R], log), Scripted("b", [S], log), Scripted("c", [R], log)
    inner = Skill("inner", ParallelFf(), children=[a, b])
    tree = Tree(Skill("root", ParallelFf(), children=[inner, c]))
    assert tree.tick(0.0) is R
    tree.halt()
    assert sorted(ends(log)) == [("a", True), ("b", False), ("c", True)]
    assert all(s is Status.IDLE for p, s in tree.status_snapshot().items() if p != "root/inner/b")
