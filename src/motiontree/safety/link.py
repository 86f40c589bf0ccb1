"""TreeLink: the one place where the tree (any thread, 20 Hz) meets the controller (1 kHz).

The tree side publishes superposed configs and beats a heartbeat; the controller side reads
the latest of both without ever waiting (docs/DESIGN.md: the controller never blocks on the
tree). Every field is replaced by one attribute assignment of an immutable value, which is
atomic in CPython, so no lock sits on the 1 kHz path.

Example (a MotionCtrl primitive holds the link as its ``ConfigSink``)::

    link = supervisor.link
    link.publish(superpose(contributions, base))   # tree thread, every tick
    supervisor.step()                              # controller thread, every period
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from motiontree.motion import MotionConfig, Superposition

Problem = tuple[str, str, Mapping[str, object]]
"""(kind, cause, detail) of a tree-side fault, as reported by :class:`TreeGuard`."""


class TreeLink:
    """Latest config + heartbeat from the tree, stamped on the controller's clock.

    ``clock`` is the controller clock (s) the heartbeat is stamped with, so the watchdog
    compares times of one clock. A ``ConfigSink`` (``publish(superposition)``) for the
    piston task's MotionCtrl; plain :class:`MotionConfig` objects are accepted too.
    """

    def __init__(self, clock: Callable[[], float]) -> None:
        self._clock = clock
        self.config: MotionConfig | None = None
        self.superposition: Superposition | None = None
        self.last_beat_s: float = clock()
        self.beats = 0
        self.problem: Problem | None = None
        self._liveness: Callable[[], bool] | None = None

    def reset(self) -> None:
        """Forget config, problem and liveness probe; the heartbeat restarts now."""
        self.config = None
        self.superposition = None
        self.problem = None
        self._liveness = None
        self.beat()

    # --- tree side --------------------------------------------------------------------------
    def publish(self, superposition: Superposition | MotionConfig) -> None:
        """Hand over the tree's config (used from the next control period on); beats too."""
        if isinstance(superposition, MotionConfig):
            self.config = superposition
        else:
            self.superposition = superposition
            self.config = superposition.config
        self.beat()

    def beat(self) -> None:
        """The tree is alive: a tick completed (with or without a new config)."""
        self.last_beat_s = self._clock()
        self.beats += 1

    def report_error(self, kind: str, cause: str, detail: Mapping[str, object]) -> None:
        """A tick failed (a primitive raised): the supervisor stops on its next period.
        The first report wins; later ones would only describe consequences of it."""
        if self.problem is None:
            self.problem = (kind, cause, dict(detail))

    def attach_liveness(self, probe: Callable[[], bool]) -> None:
        """``probe()`` is False once the tree's thread or process is gone (``is_alive``)."""
        self._liveness = probe

    # --- controller side --------------------------------------------------------------------
    def now(self) -> float:
        """The controller clock the link stamps with (s)."""
        return self._clock()

    def alive(self) -> bool:
        """False only if a liveness probe is attached and says the tree is gone."""
        probe = self._liveness
        return True if probe is None else bool(probe())

    def heartbeat_age_s(self, now_s: float) -> float:
        return now_s - self.last_beat_s
