"""The hand-off between the run and the streaming side: a bounded queue that never blocks
the run, and the thread that empties it into the sinks (the page server, Foxglove).

The run's thread calls :meth:`Snapshots.offer` once per tick: one lock, one append, one
notify — never a wait. When the streaming thread has fallen behind by ``capacity``
snapshots, the oldest is dropped and counted (:attr:`Snapshots.dropped`): a live view
wants the newest state, and the run must not wait for a viewer. A sink that raises is
logged and switched off; the run is never told.

Example::

    snaps = Snapshots(capacity=256)
    with Streamer(snaps, [lambda batch: server.publish([frame_of(s) for s in batch])]):
        run.run(on_sample=lambda s: snaps.offer(s))
"""

from __future__ import annotations

import logging
import threading
import time
from collections import deque
from collections.abc import Callable, Sequence
from types import TracebackType
from typing import Any

log = logging.getLogger("motiontree.monitor")

Sink = Callable[[list[Any]], None]
"""Gets a batch: everything pending, oldest first."""


class Snapshots:
    """A bounded, drop-oldest queue from one producer (the run) to one consumer."""

    def __init__(self, capacity: int = 256) -> None:
        if not isinstance(capacity, int) or isinstance(capacity, bool) or capacity < 1:
            raise ValueError(f"Snapshots: capacity must be an int >= 1, got {capacity!r}")
        self.capacity = capacity
        self._items: deque[Any] = deque()
        self._cond = threading.Condition(threading.Lock())
        self._closed = False
        self.offered = 0
        """Snapshots offered so far."""
        self.dropped = 0
        """Snapshots dropped because the consumer was ``capacity`` behind."""

    def offer(self, item: Any) -> None:
        """Hand ``item`` over without waiting; drops (and counts) the oldest when full."""
        with self._cond:
            if self._closed:
                return
            if len(self._items) >= self.capacity:
                self._items.popleft()
                self.dropped += 1
            self._items.append(item)
            self.offered += 1
            self._cond.notify()

    def take(self, timeout_s: float | None = None) -> list[Any]:
        """Everything pending (waiting up to ``timeout_s`` for something); empty when the
        wait timed out or the queue is closed and drained."""
        with self._cond:
            if not self._items and not self._closed:
                self._cond.wait(timeout_s)
            items = list(self._items)
            self._items.clear()
            return items

    def close(self) -> None:
        """No more offers; a waiting :meth:`take` returns what is left."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()

    @property
    def closed(self) -> bool:
        return self._closed


class Streamer:
    """The thread that empties :class:`Snapshots` into ``sinks``: each sink gets the list
    of what was pending, in order. After a delivery it rests ``batch_interval_s``, so a
    run faster than real time is sent in batches (one message per batch, not per tick)
    while a paced 20 Hz one goes out tick by tick. 25 ms: the page redraws at most every
    40 ms, and every hand-over wakes a thread (measured: ~0.1-0.2 ms of a loaded core
    each, more than encoding a tick). Leaving the ``with`` block (or :meth:`stop`)
    closes the queue, delivers what is left and joins."""

    def __init__(
        self, snapshots: Snapshots, sinks: Sequence[Sink], *, batch_interval_s: float = 0.025
    ) -> None:
        self.snapshots = snapshots
        self.sinks = list(sinks)
        self.batch_interval_s = batch_interval_s
        self.batches = 0
        self.delivered = 0
        self.failed: list[str] = []
        """Sinks switched off because they raised (their error, for the report)."""
        self._thread = threading.Thread(target=self._loop, name="motiontree-monitor", daemon=True)

    def start(self) -> Streamer:
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 5.0) -> None:
        self.snapshots.close()
        if self._thread.is_alive():
            self._thread.join(timeout_s)

    def __enter__(self) -> Streamer:
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.stop()

    def _loop(self) -> None:
        snaps = self.snapshots
        while True:
            items = snaps.take(0.5)
            if items:
                self._deliver(items)
                if not snaps.closed:
                    time.sleep(self.batch_interval_s)
            elif snaps.closed:
                return

    def _deliver(self, items: list[Any]) -> None:
        for sink in list(self.sinks):
            try:
                sink(items)
            except Exception as e:  # a viewer's failure never reaches the run
                log.error("monitor: a sink failed and is switched off: %r", e)
                self.failed.append(f"{getattr(sink, '__qualname__', sink)}: {e!r}")
                self.sinks.remove(sink)
        self.delivered += len(items)
        self.batches += 1
