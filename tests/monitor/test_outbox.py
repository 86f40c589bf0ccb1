"""A page's outbox: bounded in tick frames, the oldest batch dropped and counted, the hello
and events never dropped, in order."""

from __future__ import annotations

import asyncio

import pytest

from motiontree.monitor.outbox import Outbox


def drain(box: Outbox) -> list[tuple[str, int] | None]:
    async def take() -> list[tuple[str, int] | None]:
        out = []
        while box.items:
            out.append(await box.next())
        return out

    return asyncio.run(take())


def test_a_slow_page_loses_its_oldest_batches_not_its_hello() -> None:
    box = Outbox(max_frames=10)
    box.offer("hello")
    for i in range(6):
        box.offer(f"batch{i}", frames=4)
    box.offer("event")
    box.offer(None)
    got = drain(box)
    assert got == [("hello", 0), ("batch4", 4), ("batch5", 4), ("event", 0), None]
    assert box.dropped == 16 and box.queued == 0


def test_a_batch_larger_than_the_bound_still_goes_alone() -> None:
    box = Outbox(max_frames=4)
    box.offer("small", frames=2)
    box.offer("big", frames=9)
    assert drain(box) == [("big", 9)] and box.dropped == 2


def test_the_bound_must_be_positive() -> None:
    with pytest.raises(ValueError, match="max_frames"):
        Outbox(0)
