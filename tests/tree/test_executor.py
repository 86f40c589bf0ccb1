"""The executor: ticks on an injected clock, records durations and overruns."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from motiontree.tree import (
    Executor,
    ParamSpec,
    Primitive,
    SimClock,
    Status,
    TickContext,
    Tree,
)

from .helpers import Counter


class Wait(Primitive):
    """Succeeds after ``duration_s`` seconds of tick-clock time."""

    params = (ParamSpec("duration_s", "float", default=1.0),)

    def on_start(self, ctx: TickContext) -> None:
        self.t0 = ctx.now

    def on_tick(self, ctx: TickContext) -> Status:
        return Status.SUCCESS if ctx.now - self.t0 >= self["duration_s"] else Status.RUNNING


def _timer(step_s: list[float]) -> Iterator[float]:
    t = 0.0
    for s in step_s:
        yield t
        t += s


def test_wait_reads_time_from_tick_context() -> None:
    clock = SimClock()
    ex = Executor(Tree(Wait(params={"duration_s": 5.0})), clock, rate_hz=20.0)
    assert ex.run(max_ticks=1000) is Status.SUCCESS
    assert clock.now() == pytest.approx(5.0)
    assert ex.stats.count == 101  # t = 0, 0.05, ..., 5.0


def test_durations_and_overruns_with_injected_timer() -> None:
    # each tick takes (timer) 10 ms then 80 ms; the 20 Hz period is 50 ms
    times = iter([0.0, 0.01, 1.0, 1.08, 2.0, 2.01])
    ex = Executor(Tree(Counter("c")), SimClock(), rate_hz=20.0, timer=lambda: next(times))
    for _ in range(3):
        ex.tick()
    assert ex.stats.durations_s == pytest.approx([0.01, 0.08, 0.01])
    assert ex.stats.overruns == 1
    assert ex.stats.max_s == pytest.approx(0.08)
    assert ex.stats.mean_s == pytest.approx(0.1 / 3)


def test_run_stops_at_max_ticks_until_or_max_time() -> None:
    tree = Tree(Counter("c"))
    ex = Executor(tree, SimClock(), rate_hz=10.0)
    assert ex.run(max_ticks=3) is Status.RUNNING and tree.blackboard["n"] == 3
    ex.run(until=lambda e: e.tree.blackboard["n"] >= 7)
    assert tree.blackboard["n"] == 7
    start = ex.clock.now()
    ex.run(max_time_s=1.0)
    assert ex.clock.now() - start == pytest.approx(1.0)


def test_run_without_a_stop_rule_or_paced_clock_is_refused() -> None:
    class Bare:
        def now(self) -> float:
            return 0.0

    with pytest.raises(ValueError, match="never stop"):
        Executor(Tree(Counter("c")), SimClock()).run(stop_when_done=False)
    with pytest.raises(TypeError, match="wait_until"):
        Executor(Tree(Counter("c")), Bare()).run(max_ticks=1)
    with pytest.raises(ValueError, match="rate_hz"):
        Executor(Tree(Counter("c")), SimClock(), rate_hz=0)


def test_a_second_run_continues_one_period_after_the_last_tick() -> None:
    times: list[float] = []

    class Stamp(Counter):
        def on_tick(self, ctx: TickContext) -> Status:
            times.append(ctx.now)
            return super().on_tick(ctx)

    clock = SimClock()
    ex = Executor(Tree(Stamp("c")), clock, rate_hz=10.0)
    ex.run(max_ticks=3)
    ex.run(max_ticks=2)
    ex.tick()  # a single tick in between is a tick too
    ex.run(max_ticks=1)
    assert times == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4, 0.4, 0.5])
    clock.set(2.0)  # a simulator moved the clock on: the run starts at its current time
    ex.run(max_ticks=2)
    assert times[-2:] == pytest.approx([2.0, 2.1])
