"""FaultyRobot: a :class:`Robot` wrapper that corrupts what the controller *reads*, on cue.

For drills and tests: the physics underneath stays honest (the real state is still at
``robot.inner``), only :meth:`state` lies, the way a broken sensor or a dropped fieldbus
frame would.

Example::

    robot = FaultyRobot(GantrySim())
    robot.inject("wrench_nan", at_s=1.0)           # from t = 1 s on the wrench reads NaN
    robot.inject("dropout", at_s=2.0, duration_s=0.05)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Final

import numpy as np

from motiontree.robots.interface import Reference, Robot, RobotState
from motiontree.safety.errors import SafetyConfigError

SENSOR_FAULTS: Final = ("wrench_nan", "wrench_inf", "pose_nan", "dropout", "sensor_raise")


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
