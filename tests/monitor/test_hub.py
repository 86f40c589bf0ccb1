"""The hand-off from the run: never blocks, drops the oldest and counts it; a sink that
fails is switched off; pacing waits for the wall clock only."""

from __future__ import annotations

import threading

import pytest

from motiontree.monitor import Pacer, Snapshots, Streamer


def test_offer_never_waits_for_the_consumer_and_counts_what_it_drops() -> None:
    snaps = Snapshots(capacity=8)
    for i in range(100):  # nobody takes: a consumer that stalls
        snaps.offer(i)
    assert snaps.offered == 100 and snaps.dropped == 92
    assert snaps.take(0.0) == list(range(92, 100))  # the newest survive


def test_a_stalled_sink_costs_the_producer_nothing_and_drops_are_counted() -> None:
    release = threading.Event()
    got: list[int] = []

    def slow(batch: list[int]) -> None:
        release.wait(10.0)
        got.extend(batch)

    snaps = Snapshots(capacity=4)
    with Streamer(snaps, [slow]):
        for i in range(1000):
            snaps.offer(i)
        release.set()
    assert snaps.offered == 1000
    # the streamer took at most 4 before it stalled, 4 more wait: everything else dropped
    assert len(got) + snaps.dropped == 1000 and snaps.dropped >= 1000 - 8
    assert got == sorted(got)  # in order
    assert got[-1] == 999


def test_a_failing_sink_is_switched_off_and_the_others_keep_getting_everything() -> None:
    good: list[int] = []

    def bad(batch: list[int]) -> None:
        raise RuntimeError("viewer crashed")

    snaps = Snapshots(capacity=1000)
    with Streamer(snaps, [bad, good.extend]) as streamer:
        for i in range(50):
            snaps.offer(i)
    assert good == list(range(50))
    assert len(streamer.failed) == 1 and "viewer crashed" in streamer.failed[0]


def test_capacity_must_be_a_positive_int() -> None:
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="capacity"):
            Snapshots(capacity=bad)  # type: ignore[arg-type]


def test_pacing_holds_to_the_wall_clock_and_speed_0_never_waits() -> None:
    wall = [100.0]
    slept: list[float] = []

    def sleep(s: float) -> None:
        slept.append(s)
        wall[0] += s

    pace = Pacer(1.0, clock=lambda: wall[0], sleep=sleep)
    pace.wait_until(0.0)
    wall[0] += 0.01  # the tick took 10 ms of wall time for 50 ms simulated
    pace.wait_until(0.05)
    assert slept == [pytest.approx(0.04)]
    wall[0] += 0.2  # a slow tick: behind the wall clock, no wait
    pace.wait_until(0.10)
    assert len(slept) == 1
    fast = Pacer(2.0, clock=lambda: wall[0], sleep=sleep)
    fast.wait_until(1.0)
    fast.wait_until(2.0)  # 1 simulated s at 2x: 0.5 s of wall
    assert slept[-1] == pytest.approx(0.5)
    unpaced = Pacer(0.0, clock=lambda: wall[0], sleep=sleep)
    for t in (0.0, 10.0, 20.0):
        unpaced.wait_until(t)
    assert len(slept) == 2
    for bad in (-1.0, float("inf"), float("nan"), "1"):
        with pytest.raises(ValueError, match="speed"):
            Pacer(bad)  # type: ignore[arg-type]
