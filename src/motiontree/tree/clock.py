"""Clocks the executor ticks on; injected so tests never sleep."""

from __future__ import annotations

import time
from typing import Protocol, runtime_checkable


@runtime_checkable
class Clock(Protocol):
    """Anything with ``now() -> float`` (seconds). Primitives read it via ``ctx.now``."""

    def now(self) -> float: ...


@runtime_checkable
class PacedClock(Clock, Protocol):
    """A clock the executor can wait on between ticks (:meth:`Executor.run`)."""

    def wait_until(self, t_s: float) -> None: ...


class WallClock:
    """Real time (monotonic); ``wait_until`` sleeps."""

    __slots__ = ()

    def now(self) -> float:
        return time.monotonic()

    def wait_until(self, t_s: float) -> None:
        delay = t_s - time.monotonic()
        if delay > 0:
            time.sleep(delay)


class SimClock:
    """Simulated time that only moves when told: by a simulator (:meth:`advance`/:meth:`set`)
    or by the executor waiting for the next tick (``wait_until`` jumps there at once)."""

    __slots__ = ("_t_s",)

    def __init__(self, start_s: float = 0.0) -> None:
        self._t_s = float(start_s)

    def now(self) -> float:
        return self._t_s

    def advance(self, dt_s: float) -> None:
        if dt_s < 0:
            raise ValueError(f"SimClock cannot go back in time (dt_s={dt_s})")
        self._t_s += dt_s

    def set(self, t_s: float) -> None:
        if t_s < self._t_s:
            raise ValueError(f"SimClock cannot go back in time ({t_s} < {self._t_s})")
        self._t_s = float(t_s)

    def wait_until(self, t_s: float) -> None:
        if t_s > self._t_s:
            self._t_s = float(t_s)
