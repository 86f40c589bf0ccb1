"""Pacing a simulated run to the wall clock, so a person can watch it tick.

A simulation runs as fast as the machine allows (``timing.real_time_factor``); a run that
is watched (``--serve``, ``--foxglove``) is paced by default to ``speed`` simulated seconds
per wall second (1: real time), as a real robot would tick. Pacing only waits between
ticks: the simulated run — its physics, its tree, its result — is the same.

Example::

    pace = Pacer(speed=1.0)
    run.run(on_sample=lambda s: pace.wait_until(s.t_s))
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable


class Pacer:
    """Holds the caller until the wall clock has caught up with simulated time /
    ``speed``; ``speed`` 0 never waits. ``clock``/``sleep`` are injectable for tests."""

    def __init__(
        self,
        speed: float = 1.0,
        *,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        if isinstance(speed, bool) or not isinstance(speed, int | float):
            raise ValueError(f"speed: expected a number, got {speed!r}")
        if not (math.isfinite(speed) and speed >= 0.0):
            raise ValueError(f"speed: must be a finite number >= 0 (0: unpaced), got {speed!r}")
        self.speed = float(speed)
        self._clock = clock
        self._sleep = sleep
        self._start: tuple[float, float] | None = None  # (wall, simulated) at the first call
        self.waited_s = 0.0
        """Wall time spent waiting so far."""

    def wait_until(self, t_s: float) -> None:
        """Return once the wall clock has reached simulated time ``t_s`` (at ``speed``)."""
        if self.speed == 0.0:
            return
        now = self._clock()
        if self._start is None:
            self._start = (now, t_s)
            return
        wall0, sim0 = self._start
        due = wall0 + (t_s - sim0) / self.speed
        if due > now:
            self._sleep(due - now)
            self.waited_s += due - now
