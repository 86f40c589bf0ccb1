"""Opt-in SIGTERM handling so that ``kill <pid>`` finishes a recording like Ctrl-C does.

Python turns SIGINT into :class:`KeyboardInterrupt`, which unwinds ``with McapRecorder(...)``
blocks and so writes the MCAP footer. SIGTERM (what ``kill``, systemd and container runtimes
send) terminates the process without unwinding anything. :func:`terminate_gracefully` makes
SIGTERM raise :class:`TerminationRequested`, a ``KeyboardInterrupt`` subclass, so the code that
already handles Ctrl-C handles ``kill`` too. SIGKILL cannot be caught; for it the recorder's
periodic fsync is the guarantee.

Example::

    with terminate_gracefully(), McapRecorder("run.mcap") as rec:
        run(rec)
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType
from typing import Final

from motiontree._errors import reduce_without_init
from motiontree.record.errors import RecordingError


class TerminationRequested(KeyboardInterrupt):
    """Raised in the main thread when the process receives SIGTERM inside
    :func:`terminate_gracefully`. ``signum`` is the signal number received."""

    def __init__(self, signum: int) -> None:
        self.signum = signum
        super().__init__(f"terminated by signal {signal.Signals(signum).name}")

    __reduce__ = reduce_without_init  # a KeyboardInterrupt, so not a TransportableError


def _raise_termination(signum: int, frame: FrameType | None) -> None:
    raise TerminationRequested(signum)


@contextmanager
def terminate_gracefully(
    signals: tuple[signal.Signals, ...] = (signal.SIGTERM,),
) -> Iterator[None]:
    """Within the block, the given signals raise :class:`TerminationRequested`.

    The previous handlers are restored on exit. Must be entered from the main thread (a
    limitation of :func:`signal.signal`); raises :class:`RecordingError` otherwise.
    """
    if threading.current_thread() is not threading.main_thread():
        raise RecordingError("terminate_gracefully() must be used from the main thread")
    previous = {sig: signal.signal(sig, _raise_termination) for sig in signals}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


# Ctrl-C and SIGTERM raise in the main thread at the next bytecode, which may
# be in the middle of the mcap writer emitting a record. While the writer works we hold them
# and re-raise them right after, so the footer that the unwinding `with` block writes follows
# consistent data. (Blocking with pthread_sigmask is not enough: a process-directed signal is
# then delivered to another thread, e.g. a BLAS worker, and Python still raises in ours.)
_DEFERRED_SIGNALS: Final = (signal.SIGINT, signal.SIGTERM)


@contextmanager
def signals_held() -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM are held and re-raised when it ends.

    For short critical sections such as the recorder handing a chunk to the mcap writer.
    Outside the main thread it does nothing, as no Python signal handler runs there.
    """
    if threading.current_thread() is not threading.main_thread():
        yield  # Python runs signal handlers in the main thread only
        return
    held: list[int] = []

    def hold(signum: int, frame: FrameType | None) -> None:
        held.append(signum)

    previous = {}
    for sig in _DEFERRED_SIGNALS:
        handler = signal.getsignal(sig)
        if handler is not None:  # None: installed outside Python, leave it alone
            previous[sig] = signal.signal(sig, hold)
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for signum in held:
            signal.raise_signal(signum)  # now through the restored handler
