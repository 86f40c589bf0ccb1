"""The tick loop: ticks a tree at a fixed rate on an injected clock and times each tick."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from motiontree.tree.clock import Clock, PacedClock
from motiontree.tree.status import RUNNING, Status
from motiontree.tree.tree import Tree


@dataclass
class TickStats:
    """Tick durations (s, measured with ``timer``) and overruns (ticks longer than the period)."""

    durations_s: list[float]
    overruns: int = 0

    @property
    def count(self) -> int:
        return len(self.durations_s)

    @property
    def max_s(self) -> float:
        return max(self.durations_s, default=0.0)

    @property
    def mean_s(self) -> float:
        return sum(self.durations_s) / len(self.durations_s) if self.durations_s else 0.0


class Executor:
    """Ticks ``tree`` at ``rate_hz`` on ``clock`` (20 Hz in the paper).

    ``tick()`` ticks once at ``clock.now()``; ``run()`` loops, waiting on the clock between
    ticks (a :class:`~motiontree.tree.clock.SimClock` jumps, a
    :class:`~motiontree.tree.clock.WallClock` sleeps). ``timer`` measures tick durations
    (default ``time.perf_counter``; inject one in tests)::

        ex = Executor(tree, SimClock(), rate_hz=20.0)
        ex.run(max_ticks=100)
    """

    def __init__(
        self,
        tree: Tree,
        clock: Clock,
        *,
        rate_hz: float = 20.0,
        timer: Callable[[], float] = time.perf_counter,
        keep_durations: bool = True,
    ) -> None:
        if not rate_hz > 0:
            raise ValueError(f"rate_hz must be > 0, got {rate_hz}")
        self.tree = tree
        self.clock = clock
        self.rate_hz = float(rate_hz)
        self.period_s = 1.0 / self.rate_hz
        self.timer = timer
        self.keep_durations = keep_durations
        self.stats = TickStats([])
        self.last_status: Status = tree.status
        self._last_tick_s: float | None = None  # clock time of the latest tick

    def tick(self) -> Status:
        """Tick the tree once at the clock's current time; record duration and overrun."""
        t0 = self.timer()
        now = self.clock.now()
        status = self.tree.tick(now)
        self._last_tick_s = now
        dt = self.timer() - t0
        if self.keep_durations:
            self.stats.durations_s.append(dt)
        if dt > self.period_s:
            self.stats.overruns += 1
        self.last_status = status
        return status

    def run(
        self,
        *,
        until: Callable[[Executor], bool] | None = None,
        max_ticks: int | None = None,
        max_time_s: float | None = None,
        stop_when_done: bool = True,
    ) -> Status:
        """Tick at the configured rate until the root finishes (``stop_when_done``), ``until(self)``
        is true, ``max_ticks`` ticks ran or ``max_time_s`` clock seconds passed.

        A run continues from the clock's current time, but never sooner than one period
        after the previous tick: a second ``run()`` on a clock nobody moved does not tick
        twice at the same time."""
        if max_ticks is None and until is None and max_time_s is None and not stop_when_done:
            raise ValueError("run() would never stop: give until, max_ticks or max_time_s")
        if not isinstance(self.clock, PacedClock):
            raise TypeError("run() needs a clock with wait_until(); use tick() otherwise")
        start = self.clock.now()
        first = start
        if self._last_tick_s is not None:
            first = max(start, self._last_tick_s + self.period_s)
        next_t = first
        n = 0
        status = self.last_status
        while max_ticks is None or n < max_ticks:
            if max_time_s is not None and self.clock.now() - start >= max_time_s:
                break
            self.clock.wait_until(next_t)
            status = self.tick()
            n += 1
            # multiply instead of accumulating so the tick times do not drift
            next_t = first + n * self.period_s
            if stop_when_done and status is not RUNNING:
                break
            if until is not None and until(self):
                break
        return status
