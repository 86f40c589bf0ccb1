"""A page's outbox: the messages waiting to be sent to one page, bounded in tick frames.

A batch of ticks is one message carrying several frames. When a page does not keep up, the
oldest batch is dropped (its frames counted in :attr:`Outbox.dropped`) to make room; the
``hello`` (the view and history), events and the end carry no tick frame and are never
dropped. ``None`` queued means: stop after what is before it. Used by the server's loop
only (not thread-safe by design: one event loop owns it).

Example::

    box = Outbox(max_frames=64)
    box.offer(hello_text)               # kept whatever comes
    box.offer(batch_text, frames=8)     # may be dropped later for newer ticks
    text, frames = await box.next()
"""

from __future__ import annotations

import asyncio
from collections import deque


class Outbox:
    """The bounded queue of one page (module docstring)."""

    def __init__(self, max_frames: int) -> None:
        if max_frames < 1:
            raise ValueError(f"Outbox: max_frames must be >= 1, got {max_frames}")
        self.max_frames = max_frames
        self.items: deque[tuple[str, int] | None] = deque()  # (message, its tick frames)
        self.queued = 0
        """Tick frames waiting."""
        self.dropped = 0
        """Tick frames dropped to make room."""
        self._wake = asyncio.Event()

    def offer(self, text: str | None, frames: int = 0) -> None:
        """Queue a message carrying ``frames`` tick frames (None: stop after what is
        queued); never waits."""
        if text is not None and frames > 0:
            while self.queued + frames > self.max_frames and self._drop_oldest():
                pass
            self.queued += frames
        self.items.append(None if text is None else (text, frames))
        self._wake.set()

    def _drop_oldest(self) -> bool:
        for i, item in enumerate(self.items):
            if item is not None and item[1] > 0:
                del self.items[i]
                self.queued -= item[1]
                self.dropped += item[1]
                return True
        return False

    async def next(self) -> tuple[str, int] | None:
        """The oldest message (waiting for one), or None: stop."""
        while not self.items:
            self._wake.clear()
            await self._wake.wait()
        item = self.items.popleft()
        if item is not None:
            self.queued -= item[1]
        return item
