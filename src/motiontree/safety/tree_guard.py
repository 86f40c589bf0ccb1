"""The tree side of the safety layer: tick a tree so that its failures become safe holds.

:class:`TreeGuard` ticks inline (one thread, the loop calls ``guard.tick(now)`` at 20 Hz);
:class:`TreeRunner` ticks in a thread of its own so the 1 kHz loop never waits for a tick,
and a stalled or dead tree is caught by the supervisor's watchdog instead of freezing the
controller.

Example::

    guard = TreeGuard(tree, supervisor.link)
    runner = TreeRunner(guard)          # optional: tick in a background thread
    runner.request_tick(now_s)          # never blocks; skipped if the last tick still runs
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from typing import Protocol, cast

from motiontree.safety.events import PRIMITIVE_ERROR, TREE_DIED, TREE_ERROR
from motiontree.safety.link import TreeLink
from motiontree.tree import SkillExecutionError, Status

log = logging.getLogger("motiontree.safety")


class Tickable(Protocol):
    """Anything ticked with the tree clock's time: a :class:`~motiontree.tree.Tree`."""

    def tick(self, now_s: float) -> Status: ...


class TreeGuard:
    """Ticks a tree; a primitive raising (``SkillExecutionError``) or any other error in
    the tick is reported to the :class:`TreeLink` with its node path, the tree is halted
    and no longer ticked, so the supervisor holds on its next control period.

    A successful tick beats the link's heartbeat even when no new config was published.
    """

    def __init__(self, tree: Tickable, link: TreeLink) -> None:
        self.tree = tree
        self.link = link
        self.failed = False
        self.last_status: Status | None = None

    def tick(self, now_s: float) -> Status | None:
        """Tick once at tree time ``now_s``; ``None`` once the tree has failed."""
        if self.failed:
            return None
        try:
            status = self.tree.tick(now_s)
        except SkillExecutionError as e:
            self._fail(
                PRIMITIVE_ERROR,
                f"primitive {e.node_path} raised {type(e.error).__name__}: {e.error}",
                {"node": e.node_path, "error": type(e.error).__name__},
            )
            return None
        except Exception as e:  # any tick failure must become a safe hold
            self._fail(
                TREE_ERROR, f"tree tick raised {type(e).__name__}: {e}", {"error": type(e).__name__}
            )
            return None
        self.last_status = status
        self.link.beat()
        return status

    def _fail(self, kind: str, cause: str, detail: dict[str, object]) -> None:
        self.failed = True
        log.error("tree fault (%s): %s", kind, cause)
        self.link.report_error(kind, cause, detail)
        halt: Callable[[], None] | None = getattr(self.tree, "halt", None)
        if halt is not None:
            try:
                halt()
            except Exception as e:  # the hold is already requested
                log.error("halting the failed tree raised too: %s: %s", type(e).__name__, e)


class TreeRunner:
    """Runs a :class:`TreeGuard` in a daemon thread, one tick per :meth:`request_tick`.

    :meth:`request_tick` never blocks the controller: a request while a tick still runs is
    skipped (counted in ``skipped``). If the thread dies (an exception the guard does not
    catch, e.g. ``SystemExit``), the link is told at once and its liveness probe turns
    False, so the supervisor stops with ``tree_died`` instead of waiting for the deadline.
    """

    def __init__(self, guard: TreeGuard, *, name: str = "motiontree-tree") -> None:
        self.guard = guard
        self.skipped = 0
        self.ticks = 0
        self.death: BaseException | None = None
        self._cond = threading.Condition()
        self._pending: float | None = None
        self._busy = False
        self._stopping = False
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        guard.link.attach_liveness(self._thread.is_alive)
        self._thread.start()

    @property
    def alive(self) -> bool:
        return self._thread.is_alive()

    def request_tick(self, now_s: float) -> bool:
        """Ask for a tick at tree time ``now_s``; False (skipped) if one is still running."""
        with self._cond:
            if self._busy or self._pending is not None or not self._thread.is_alive():
                self.skipped += 1
                return False
            self._pending = now_s
            self._cond.notify_all()
            return True

    def wait_idle(self, timeout_s: float) -> bool:
        """Wait until no tick runs or is pending (lock-step simulation and tests only: the
        controller never calls this). False on timeout or when the thread is gone."""
        with self._cond:
            done = self._cond.wait_for(
                lambda: not self._thread.is_alive() or (not self._busy and self._pending is None),
                timeout_s,
            )
        return bool(done) and self._thread.is_alive()

    def stop(self, timeout_s: float = 5.0) -> None:
        """Ask the thread to end after its current tick and wait up to ``timeout_s``."""
        with self._cond:
            self._stopping = True
            self._cond.notify_all()
        self._thread.join(timeout_s)

    def _run(self) -> None:
        try:
            while True:
                with self._cond:
                    self._cond.wait_for(lambda: self._stopping or self._pending is not None)
                    if self._stopping:
                        return
                    now_s = cast(float, self._pending)  # the wait returned: a request
                    self._pending = None
                    self._busy = True
                self.guard.tick(now_s)
                self.ticks += 1
                with self._cond:
                    self._busy = False
                    self._cond.notify_all()
        except BaseException as e:  # the thread ends; the supervisor must know
            self.death = e
            cause = f"tree thread died: {type(e).__name__}: {e}"
            log.error(cause)
            self.guard.link.report_error(TREE_DIED, cause, {"error": type(e).__name__})
            with self._cond:
                self._busy = False
                self._cond.notify_all()
