"""Faults as wrappers: around the robot (what the controller reads, when an e-stop comes),
the sink (what the tree publishes) and the tick (whether a tick completes) — never as
branches of the control loop (docs/safety.md, "Faults in a run").

Each :data:`FAULTS` kind breaks one link of the closed loop at simulated time ``at_s`` and
must end in a safety stop of the matching kind:

* sensor kinds — what the controller *reads* lies (:class:`FaultyRobot`): ``wrench_nan``,
  ``wrench_inf``, ``pose_nan``, ``dropout`` (frozen samples), ``sensor_raise`` (the read
  raises); the physics underneath stays honest;
* ``primitive_raise`` — MotionCtrl's link to the controller fails, so the primitive raises
  inside a tick (:class:`FaultySink`; ``primitive_error``);
* ``force_spike`` — a mis-set press: from ``at_s`` on the published config asks 65 N more
  downward force than the tree's (inside the MG's F_max, so only the supervisor's force
  limit stops it; :class:`FaultySink`; ``force_limit``);
* ``tree_stall`` — from ``at_s`` on no tick completes (the tree thread hangs), the
  supervisor's watchdog fires past the deadline (:class:`StalledTicks`; ``tree_stall``);
* ``tree_death`` — at ``at_s`` the tick raises ``SystemExit`` in the tree's thread (a
  threaded run), which dies; the supervisor notices through the link's liveness probe
  (:class:`DyingTicks`; ``tree_died``);
* ``estop`` — SIGUSR1 at ``at_s``, as ``kill -USR1 <pid>`` would (:class:`EStopAt`).

Example::

    robot = FaultyRobot(sim_robot)
    robot.inject("wrench_nan", at_s=1.0)           # from t = 1 s on the wrench reads NaN
    robot.inject("dropout", at_s=2.0, duration_s=0.05)
"""

from __future__ import annotations

import dataclasses
import math
import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import Any, Final

import numpy as np

from motiontree.motion import MotionConfig, Superposition
from motiontree.robot.interface import Reference, Robot, RobotState
from motiontree.safety.errors import SafetyConfigError
from motiontree.safety.events import (
    ESTOP,
    FORCE_LIMIT,
    NON_FINITE_POSE,
    NON_FINITE_WRENCH,
    PRIMITIVE_ERROR,
    SENSOR_ERROR,
    STALE_SENSOR,
    TREE_DIED,
    TREE_STALL,
)
from motiontree.safety.link import TreeLink
from motiontree.safety.signals import stop_on_signals

SENSOR_FAULTS: Final = ("wrench_nan", "wrench_inf", "pose_nan", "dropout", "sensor_raise")
FAULTS: Final[dict[str, str]] = {
    "wrench_nan": NON_FINITE_WRENCH,
    "wrench_inf": NON_FINITE_WRENCH,
    "pose_nan": NON_FINITE_POSE,
    "dropout": STALE_SENSOR,
    "sensor_raise": SENSOR_ERROR,
    "primitive_raise": PRIMITIVE_ERROR,
    "tree_stall": TREE_STALL,
    "tree_death": TREE_DIED,
    "estop": ESTOP,
    "force_spike": FORCE_LIMIT,
}
"""fault kind → the ``SafetyEvent.kind`` a run must stop with."""
EXTRA_PUSH_N: Final = 65.0
"""``force_spike``: extra downward force the mis-set press asks for (c_F3 − 65 N)."""


class SensorReadError(RuntimeError):
    """What a failing state read raises in the ``sensor_raise`` fault."""


@dataclass(frozen=True)
class Injection:
    kind: str
    at_s: float
    duration_s: float

    def active(self, t_s: float) -> bool:
        return self.at_s <= t_s < self.at_s + self.duration_s


class FaultyRobot:
    """Forwards everything to ``inner``; :meth:`state` applies the active injections
    (robot time, s): NaN/inf in the wrench, NaN in the pose, a frozen (stale) sample, or
    a read that raises :class:`SensorReadError`."""

    def __init__(self, inner: Robot) -> None:
        self.inner = inner
        self.control_dt_s = inner.control_dt_s
        self.injections: list[Injection] = []
        self._last: RobotState | None = None

    def inject(self, kind: str, at_s: float, duration_s: float = math.inf) -> None:
        if kind not in SENSOR_FAULTS:
            raise SafetyConfigError(
                "FaultyRobot", "kind", f"unknown {kind!r}; known: {', '.join(SENSOR_FAULTS)}"
            )
        if not math.isfinite(at_s):
            raise SafetyConfigError("FaultyRobot", "at_s", f"needs a finite time, got {at_s}")
        if not duration_s > 0:  # also refuses NaN
            raise SafetyConfigError(
                "FaultyRobot", "duration_s", f"must be > 0 (inf: forever), got {duration_s}"
            )
        self.injections.append(Injection(kind, float(at_s), float(duration_s)))

    def reset(self) -> None:
        self.inner.reset()
        self._last = None

    def command(self, ref: Reference) -> None:
        self.inner.command(ref)

    def step(self, n: int = 1) -> None:
        self.inner.step(n)

    def state(self) -> RobotState:
        s = self.inner.state()
        active = {i.kind for i in self.injections if i.active(float(s.time_s))}
        if "sensor_raise" in active:
            raise SensorReadError(f"F/T driver: no frame at t={float(s.time_s):.3f} s")
        if "dropout" in active and self._last is not None:
            return self._last  # the same old sample again: its timestamp does not advance
        if "wrench_nan" in active:
            w = s.wrench.copy()
            w[2] = np.nan
            s = replace(s, wrench=w)
        if "wrench_inf" in active:
            w = s.wrench.copy()
            w[0] = np.inf
            s = replace(s, wrench=w)
        if "pose_nan" in active:
            p = s.position.copy()
            p[:] = np.nan
            s = replace(s, position=p)
        self._last = s
        return s


def check_fault(kind: str | None, at_s: float) -> tuple[str, str] | None:
    """``(field, reason)`` if ``(kind, at_s)`` is not a valid fault, else None."""
    if kind is None:
        return None
    if kind not in FAULTS:
        return "fault", f"unknown fault {kind!r}; known: {', '.join(FAULTS)}"
    if not (math.isfinite(at_s) and at_s >= 0.0):
        return "fault_at_s", f"must be a finite time >= 0 s, got {at_s}"
    return None


class LinkLostError(RuntimeError):
    """What MotionCtrl's ``sink.publish`` raises in the ``primitive_raise`` fault."""


class FaultySink:
    """The ``sink`` MotionCtrl publishes to: forwards to the supervisor's :class:`TreeLink`
    until ``at_s`` (controller clock), then misbehaves as ``kind`` says."""

    def __init__(self, link: TreeLink, kind: str, at_s: float) -> None:
        self.link = link
        self.kind = kind
        self.at_s = float(at_s)

    def publish(self, superposition: Superposition) -> None:
        now = self.link.now()
        if now >= self.at_s and self.kind == "primitive_raise":
            raise LinkLostError(f"controller link lost at t={now:.3f} s (injected fault)")
        if now >= self.at_s and self.kind == "force_spike":
            cfg = superposition.config
            fx, fy, fz = cfg.c_F
            pushed: MotionConfig = dataclasses.replace(cfg, c_F=(fx, fy, fz - EXTRA_PUSH_N))
            superposition = superposition._replace(config=pushed)
        self.link.publish(superposition)


class StalledTicks:
    """Wraps the tick of a run (``tick(t_s, *args)``): from ``at_s`` on no tick completes,
    as when the tree's thread hangs — the controller keeps running on the last config and
    the supervisor's watchdog must notice."""

    def __init__(self, tick: Callable[..., Any], at_s: float) -> None:
        self.inner = tick
        self.at_s = float(at_s)

    def __call__(self, t_s: float, *args: Any) -> Any:
        if t_s >= self.at_s:
            return None
        return self.inner(t_s, *args)


class DyingTicks(StalledTicks):
    """Wraps the tick of a threaded run: from ``at_s`` on the tick raises ``SystemExit``
    (the tree's process exiting), which no guard catches, so the tree's thread dies."""

    def __call__(self, t_s: float, *args: Any) -> Any:
        if t_s >= self.at_s:
            raise SystemExit("tree process exiting (injected fault)")
        return self.inner(t_s, *args)


def raise_estop(stoppable: Any) -> None:
    """The ``estop`` fault: SIGUSR1, as ``kill -USR1 <pid>`` sends it (main thread only;
    elsewhere — a worker thread — the API call it stands for)."""
    if threading.current_thread() is threading.main_thread():
        with stop_on_signals(stoppable, (signal.SIGUSR1,)):
            signal.raise_signal(signal.SIGUSR1)
    else:
        stoppable.estop("emergency stop requested (injected fault)")


class EStopAt:
    """Wraps the robot the control loop steps: after the control period that brings the
    controller clock to ``at_s`` the e-stop is raised (:func:`raise_estop`), so the next
    period's supervisor step acts on it."""

    def __init__(self, inner: Robot, supervisor: Any, at_s: float) -> None:
        self.inner = inner
        self.supervisor = supervisor
        self.at_s = float(at_s)
        self.control_dt_s = inner.control_dt_s
        self._armed = True

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self.inner.step(1)
            self.after_period()

    def after_period(self) -> None:
        """What the wrapper adds to a control period once the robot has stepped: the
        e-stop, in the period that brings the clock to ``at_s`` (the compiled loop, which
        steps the robot itself, calls this after each period)."""
        sup = self.supervisor
        if self._armed and sup.now() >= self.at_s and not sup.stopped:
            raise_estop(sup)
            self._armed = False

    def __getattr__(self, name: str) -> Any:  # state, command, reset: the robot's own
        return getattr(self.inner, name)


@contextmanager
def signals_to_estop(stoppable: Any, enabled: bool) -> Iterator[None]:
    """Within the block (if ``enabled``, main thread only) SIGINT / SIGTERM / SIGUSR1
    e-stop ``stoppable`` (:func:`motiontree.safety.stop_on_signals`)."""
    if enabled and threading.current_thread() is threading.main_thread():
        with stop_on_signals(stoppable):
            yield
    else:
        yield
