"""Clocks: SimClock is moved only explicitly; WallClock is monotonic."""

from __future__ import annotations

import pytest

from motiontree.tree import Clock, PacedClock, SimClock, WallClock


def test_sim_clock_moves_only_when_told() -> None:
    c = SimClock(1.0)
    assert c.now() == 1.0
    c.advance(0.5)
    c.wait_until(2.0)
    c.wait_until(1.0)  # waiting for the past returns at once
    assert c.now() == 2.0
    c.set(3.0)
    assert c.now() == 3.0
    with pytest.raises(ValueError):
        c.advance(-1.0)
    with pytest.raises(ValueError):
        c.set(2.0)


def test_wall_clock_is_monotonic_and_never_waits_for_the_past() -> None:
    c = WallClock()
    t0 = c.now()
    c.wait_until(t0 - 10.0)
    assert c.now() >= t0
    assert isinstance(c, PacedClock) and isinstance(SimClock(), Clock)
