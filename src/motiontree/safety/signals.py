"""Emergency stop from outside: SIGINT / SIGTERM / SIGUSR1 → :meth:`Supervisor.estop`.

Example (the CLI's run loop)::

    with stop_on_signals(supervisor):
        while not supervisor.stopped or not at_rest():
            supervisor.step(); robot.step(1)

A second SIGINT while the first is being handled raises ``KeyboardInterrupt`` so a user can
always get out; the previous handlers are restored on exit. Handlers run in the main
thread only (Python's rule), so enter the context there.
"""

from __future__ import annotations

import signal
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from types import FrameType
from typing import Any, Protocol


class Stoppable(Protocol):
    def estop(self, cause: str = ...) -> None: ...


DEFAULT_SIGNALS: tuple[signal.Signals, ...] = (signal.SIGINT, signal.SIGTERM, signal.SIGUSR1)


@contextmanager
def stop_on_signals(
    target: Stoppable, signals: Sequence[signal.Signals] = DEFAULT_SIGNALS
) -> Iterator[list[str]]:
    """Within the block the given signals e-stop ``target``; yields the list of signal
    names received (in order)."""
    received: list[str] = []
    previous: dict[signal.Signals, Any] = {}

    def handler(signum: int, frame: FrameType | None) -> None:
        name = signal.Signals(signum).name
        if signum == signal.SIGINT and "SIGINT" in received:
            raise KeyboardInterrupt
        received.append(name)
        target.estop(f"emergency stop: {name} received")

    for sig in signals:
        previous[sig] = signal.signal(sig, handler)
    try:
        yield received
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
