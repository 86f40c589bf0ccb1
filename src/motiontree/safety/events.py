"""What the supervisor reports: one :class:`SafetyEvent` per fault and the run :class:`Outcome`.

Example::

    sup.step()
    if sup.outcome.stopped:
        print(sup.outcome, sup.events[0].cause)   # stopped(force_limit) |F| = 121.3 N > 120 N
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Final

ESTOP: Final = "estop"
NON_FINITE_WRENCH: Final = "non_finite_wrench"
NON_FINITE_POSE: Final = "non_finite_pose"
STALE_SENSOR: Final = "stale_sensor"
SENSOR_ERROR: Final = "sensor_error"
FORCE_LIMIT: Final = "force_limit"
TREE_STALL: Final = "tree_stall"
TREE_DIED: Final = "tree_died"
PRIMITIVE_ERROR: Final = "primitive_error"
TREE_ERROR: Final = "tree_error"
MG_FAULT: Final = "mg_fault"

FAULT_KINDS: Final = (
    ESTOP,
    NON_FINITE_WRENCH,
    NON_FINITE_POSE,
    STALE_SENSOR,
    SENSOR_ERROR,
    FORCE_LIMIT,
    TREE_STALL,
    TREE_DIED,
    PRIMITIVE_ERROR,
    TREE_ERROR,
    MG_FAULT,
)
"""Every ``SafetyEvent.kind`` the supervisor can log (docs/safety.md, "fault model")."""


@dataclass(frozen=True)
class SafetyEvent:
    """One fault as logged: when (controller clock, s), what kind, why, and the numbers.

    ``cause`` is one human sentence (``"|F| = 121.3 N > limit 120 N"``); ``detail`` holds
    the values behind it (``{"force_n": 121.3, "limit_n": 120.0}``) for programs.
    """

    t_s: float
    kind: str
    cause: str
    detail: Mapping[str, object] = field(default_factory=dict)

    def __str__(self) -> str:
        return f"t={self.t_s:.3f}s {self.kind}: {self.cause}"


@dataclass(frozen=True)
class Outcome:
    """The run's result: ``ok`` while nothing went wrong, else ``stopped(<kind>)``.

    ``kind`` is the kind of the *first* fault (the one that caused the stop); later faults
    are in the event log only.
    """

    kind: str | None = None

    @property
    def stopped(self) -> bool:
        return self.kind is not None

    @property
    def ok(self) -> bool:
        return self.kind is None

    def __str__(self) -> str:
        return "ok" if self.kind is None else f"stopped({self.kind})"


OK: Final = Outcome()
