"""Decorators: Inverter, ForceSuccess, Retry, Repeat, Timeout (on the injected clock)."""

from __future__ import annotations

import pytest

from motiontree.tree import (
    ForceSuccess,
    Inverter,
    ParallelFf,
    Repeat,
    Retry,
    Skill,
    Status,
    Timeout,
    Tree,
)

from .helpers import F, Flag, R, S, Scripted, ends, ticks


def _dec(proc: object, script: list[Status], log: list | None = None) -> Tree:
    return Tree(Skill("d", proc, children=[Scripted("c", script, [] if log is None else log)]))  # type: ignore[arg-type]


def test_inverter_swaps_success_and_failure() -> None:
    assert _dec(Inverter(), [S]).tick(0) is F
    assert _dec(Inverter(), [F]).tick(0) is S
    assert _dec(Inverter(), [R]).tick(0) is R


def test_force_success_turns_failure_into_success() -> None:
    assert _dec(ForceSuccess(), [F]).tick(0) is S
    assert _dec(ForceSuccess(), [R]).tick(0) is R


def test_force_success_keeps_parallel_alive_when_branch_pre_fails() -> None:
    state = {"contact": False}
    log: list = []
    check = Scripted("CheckCollision", [R], log, pre=[Flag(state, "contact")])
    tree = Tree(
        Skill(
            "root",
            ParallelFf(),
            children=[
                Scripted("ConfigMotion", [R], log),
                Skill("guard", ForceSuccess(), children=[check]),
            ],
        )
    )
    assert tree.tick(0.0) is R
    state["contact"] = True
    assert tree.tick(0.1) is R
    assert check.status is R  # activated on the tick its pre-condition became true


def test_retry_gives_n_attempts_one_per_tick() -> None:
    log: list = []
    tree = _dec(Retry(3), [F, F, S], log)
    assert [tree.tick(t) for t in range(3)] == [R, R, S]
    tree = _dec(Retry(2), [F], log)
    assert [tree.tick(t) for t in range(2)] == [R, F]


def test_repeat_runs_child_to_success_n_times() -> None:
    log: list = []
    tree = _dec(Repeat(3), [S], log)
    assert [tree.tick(t) for t in range(3)] == [R, R, S]
    assert ticks(log) == ["c", "c", "c"]
    assert _dec(Repeat(3), [F]).tick(0) is F


def test_timeout_fails_and_preempts_child_on_injected_clock() -> None:
    log: list = []
    tree = _dec(Timeout(1.0), [R], log)
    assert tree.tick(0.0) is R
    assert tree.tick(0.99) is R
    assert tree.tick(1.0) is F
    assert ends(log) == [("c", True)]


def test_timeout_restarts_at_reactivation() -> None:
    tree = _dec(Timeout(1.0), [R, S, R])
    assert tree.tick(10.0) is R
    assert tree.tick(10.5) is S
    assert tree.tick(11.2) is R  # a new activation: its own 1 s window


def test_decorator_needs_exactly_one_child() -> None:
    with pytest.raises(ValueError, match="exactly one child"):
        Skill("d", Inverter(), children=[Scripted("a", [S], []), Scripted("b", [S], [])])
    with pytest.raises(ValueError, match=">= 1"):
        Retry(0)
    with pytest.raises(ValueError, match="> 0"):
        Timeout(0.0)
