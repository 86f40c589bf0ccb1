"""Processor semantics: order, memory, reactivity, parallel policies, preemption."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.tree import (
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    Selector,
    SelectorStar,
    Sequence,
    SerialStar,
    Skill,
    Status,
    Tree,
)

from .helpers import F, Flag, R, S, Scripted, ends, ticks


def _tree(proc: object, scripts: dict[str, list[Status]], log: list, **pre: Flag) -> Tree:
    kids = [Scripted(n, sc, log, pre=[pre[n]] if n in pre else []) for n, sc in scripts.items()]
    return Tree(Skill("root", proc, children=kids))  # type: ignore[arg-type]


def test_children_visited_left_to_right() -> None:
    log: list = []
    _tree(ParallelFf(), {"a": [R], "b": [R], "c": [R]}, log).tick(0.0)
    assert ticks(log) == ["a", "b", "c"]


def test_sequence_reticks_succeeded_children() -> None:
    log: list = []
    tree = _tree(Sequence(), {"a": [S], "b": [R]}, log)
    tree.tick(0.0)
    tree.tick(0.1)
    assert ticks(log) == ["a", "b", "a", "b"]


def test_sequence_failure_stops_and_halts_right_running() -> None:
    log: list = []
    tree = _tree(Sequence(), {"a": [S, F], "b": [R]}, log)
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is F
    assert ends(log) == [("a", False), ("a", False), ("b", True)]
    assert tree.node("root/b").status is Status.IDLE


def test_serial_star_does_not_rerun_succeeded_children() -> None:
    log: list = []
    tree = _tree(SerialStar(), {"a": [S], "b": [R, R, S], "c": [S]}, log)
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is R
    assert tree.tick(0.2) is S
    assert ticks(log) == ["a", "b", "b", "b", "c"]


def test_serial_star_restarts_from_first_after_finishing() -> None:
    log: list = []
    tree = _tree(SerialStar(), {"a": [S], "b": [S]}, log)
    tree.tick(0.0)
    tree.tick(0.1)
    assert ticks(log) == ["a", "b", "a", "b"]


def test_selector_returns_first_non_failure() -> None:
    log: list = []
    tree = _tree(Selector(), {"a": [F], "b": [S], "c": [S]}, log)
    assert tree.tick(0.0) is S
    assert ticks(log) == ["a", "b"]


def test_selector_all_fail_is_failure() -> None:
    assert _tree(Selector(), {"a": [F], "b": [F]}, []).tick(0.0) is F


def test_selector_higher_priority_preempts_running_lower() -> None:
    # Selector(Done, Push, Align): Align runs until Push's pre-condition becomes true
    state = {"push": False}
    log: list = []
    tree = _tree(Selector(), {"Push": [R], "Align": [R]}, log, Push=Flag(state, "push"))
    assert tree.tick(0.0) is R
    assert tree.node("root/Align").status is R
    state["push"] = True
    assert tree.tick(0.1) is R
    assert tree.node("root/Push").status is R
    assert tree.node("root/Align").status is Status.IDLE
    assert ends(log) == [("Align", True)]


def test_selector_star_does_not_retry_failed_children() -> None:
    log: list = []
    tree = _tree(SelectorStar(), {"a": [F, S], "b": [R, R, S]}, log)
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is R
    assert tree.tick(0.2) is S
    assert ticks(log) == ["a", "b", "b", "b"]


def test_parallel_ff_fails_on_first_failure_and_halts_others() -> None:
    log: list = []
    tree = _tree(ParallelFf(), {"a": [R], "b": [R, F], "c": [R]}, log)
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is F
    assert sorted(ends(log)) == [("a", True), ("b", False), ("c", True)]
    assert ticks(log)[3:] == ["a", "b"]  # c is not ticked after b failed


def test_parallel_ff_succeeds_when_all_succeed_in_one_tick() -> None:
    tree = _tree(ParallelFf(), {"a": [S], "b": [R, S]}, [])
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is S


def test_parallel_reticks_finished_children() -> None:
    # a conditional branch whose pre-condition failed is re-activated on the next tick
    state = {"contact": True}
    pre = Flag(state, "contact")
    log: list = []
    tree = _tree(ParallelFf(), {"Config": [R], "Check": [S]}, log, Check=pre)
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is R
    assert ticks(log) == ["Config", "Check", "Config", "Check"]
    assert pre.evaluations == 2  # re-activated, so its pre-condition was checked again


def test_parallel_fs_first_finished_decides() -> None:
    log: list = []
    tree = _tree(ParallelFs(), {"a": [R], "b": [R, S], "c": [R]}, log)
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is S
    assert sorted(ends(log)) == [("a", True), ("b", False), ("c", True)]
    assert ticks(log)[3:] == ["a", "b"]  # c is halted, not ticked, once b finished
    assert tree.node("root/c").status is Status.IDLE


def test_parallel_ff_star_waits_for_all() -> None:
    log: list = []
    tree = _tree(ParallelFfStar(), {"a": [S], "b": [R, R, S]}, log)
    assert tree.tick(0.0) is R
    assert tree.tick(0.1) is R
    assert tree.tick(0.2) is S
    assert ticks(log).count("a") == 1


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.lists(st.sampled_from([S, F, R]), min_size=1, max_size=4), min_size=1, max_size=5),
    st.integers(1, 5),
)
def test_selector_and_sequence_leave_at_most_one_child_running(
    scripts: list[list[Status]], n_ticks: int
) -> None:
    for proc in (Selector, Sequence, SelectorStar, SerialStar):
        log: list = []
        tree = _tree(proc(), {f"c{i}": sc for i, sc in enumerate(scripts)}, log)
        for k in range(n_ticks):
            result = tree.tick(0.1 * k)
            running = [c for c in tree.root.children if c.status is R]
            assert len(running) <= 1
            assert (result is R) == bool(running)
