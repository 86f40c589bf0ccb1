import threading

import pytest

from motiontree.safety.events import PRIMITIVE_ERROR, TREE_DIED, TREE_ERROR
from motiontree.safety.link import TreeLink
from motiontree.safety.tree_guard import TreeGuard, TreeRunner
from motiontree.tree import Primitive, Sequence, Skill, Status, TickContext, Tree


class Counter:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


class Flaky(Primitive):
    """Runs until tick time 1.0 s, then its hook raises."""

    def on_tick(self, ctx: TickContext) -> Status:
        if ctx.now >= 1.0:
            raise ValueError("encoder glitch")
        return Status.RUNNING


def make_tree() -> Tree:
    return Tree(Skill("Insert", Sequence(), children=[Flaky("Push")]))


def test_a_raising_primitive_is_reported_with_its_node_and_the_tree_is_halted() -> None:
    clock = Counter()
    link = TreeLink(clock)
    tree = make_tree()
    guard = TreeGuard(tree, link)
    clock.t = 0.5
    assert guard.tick(0.5) is Status.RUNNING
    assert link.last_beat_s == 0.5 and link.problem is None
    clock.t = 1.0
    assert guard.tick(1.0) is None
    assert guard.failed and link.problem is not None
    kind, cause, detail = link.problem
    assert kind == PRIMITIVE_ERROR and detail["node"] == "Insert/Push"
    assert "ValueError: encoder glitch" in cause
    assert link.last_beat_s == 0.5  # a failed tick is no heartbeat
    assert all(s is not Status.RUNNING for s in tree.status_snapshot().values())  # halted
    assert guard.tick(1.1) is None  # never ticked again


class Broken:
    def tick(self, now_s: float) -> Status:
        raise KeyError("blackboard")

    def halt(self) -> None:
        raise RuntimeError("halt failed too")


def test_any_other_tick_error_is_a_tree_error_even_if_halting_fails() -> None:
    link = TreeLink(Counter())
    guard = TreeGuard(Broken(), link)
    assert guard.tick(0.0) is None
    assert link.problem is not None and link.problem[0] == TREE_ERROR


class Gate(Primitive):
    """Blocks its tick on an event: the stalled tick of a real tree."""

    gate = threading.Event()
    entered = threading.Event()

    def on_tick(self, ctx: TickContext) -> Status:
        if ctx.now >= 1.0:
            Gate.entered.set()
            Gate.gate.wait(10.0)
        return Status.RUNNING


def test_runner_never_blocks_the_caller_while_a_tick_stalls() -> None:
    link = TreeLink(Counter())
    runner = TreeRunner(TreeGuard(Tree(Gate("Wait")), link))
    try:
        assert runner.request_tick(0.0) and runner.wait_idle(5.0)
        assert link.beats == 1
        assert runner.request_tick(1.0)
        assert Gate.entered.wait(5.0)
        assert not runner.request_tick(1.05)  # skipped: the stalled tick still runs
        assert runner.skipped == 1 and link.beats == 1
    finally:
        Gate.gate.set()
        runner.stop()
    assert not runner.alive


class Exiting(Primitive):
    def on_tick(self, ctx: TickContext) -> Status:
        raise SystemExit("tree process exiting")


def test_runner_thread_death_is_reported_and_the_liveness_probe_turns_false() -> None:
    link = TreeLink(Counter())
    runner = TreeRunner(TreeGuard(Tree(Exiting("Die")), link))
    runner.request_tick(0.0)
    assert not runner.wait_idle(5.0)  # the thread is gone
    runner.stop()
    assert link.problem is not None and link.problem[0] == TREE_DIED
    assert "SystemExit" in link.problem[1]
    assert not link.alive() and isinstance(runner.death, SystemExit)


def test_requests_to_a_dead_runner_are_skipped() -> None:
    link = TreeLink(Counter())
    runner = TreeRunner(TreeGuard(Tree(Exiting("Die")), link))
    runner.request_tick(0.0)
    runner.wait_idle(5.0)
    runner.stop()
    assert not runner.request_tick(1.0)


@pytest.mark.parametrize("n", [1, 5])
def test_runner_ticks_in_lock_step_when_asked(n: int) -> None:
    link = TreeLink(Counter())
    runner = TreeRunner(TreeGuard(make_tree(), link))
    for i in range(n):
        assert runner.request_tick(0.1 * i)
        assert runner.wait_idle(5.0)
    runner.stop()
    assert runner.ticks == n and link.beats == n
