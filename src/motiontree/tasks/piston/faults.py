"""Faults injected into a real piston run (``motiontree run piston --fault KIND --fault-at S``).

Each kind breaks one link of the closed loop at simulated time ``at_s`` and must end in a
safety stop of the matching kind (docs/safety.md):

* sensor kinds — what the controller *reads* lies (:class:`~motiontree.safety.FaultyRobot`):
  ``wrench_nan``, ``wrench_inf``, ``pose_nan``, ``dropout`` (frozen samples),
  ``sensor_raise`` (the read raises);
* ``primitive_raise`` — MotionCtrl's link to the controller fails, so the primitive raises
  inside a tick (``primitive_error``);
* ``tree_stall`` — from ``at_s`` on no tick completes (the tree thread hangs), the
  supervisor's watchdog fires past the deadline (``tree_stall``);
* ``estop`` — SIGUSR1 is raised at ``at_s``, as ``kill -USR1 <pid>`` would (``estop``);
* ``force_spike`` — a mis-set Push: from ``at_s`` on the published config asks 65 N more
  downward force than the tree's (c_F3 = −145 N while pushing: inside the MG's F_max =
  150 N, so the MG's own screen passes it); pressed on the deck that is a real sustained
  overload, which only the supervisor's force limit (120 N for 10 ms) stops
  (``force_limit``).

Example::

    spec = TrialSpec(experiment="C", robot="gantry", fault="wrench_nan", fault_at_s=2.0)
    r = run_trial(spec)
    r.outcome                        # 'stopped(non_finite_wrench)'
"""

from __future__ import annotations

import dataclasses
import math
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Final

from motiontree.motion import MotionConfig, Superposition
from motiontree.safety.events import (
    ESTOP,
    FORCE_LIMIT,
    NON_FINITE_POSE,
    NON_FINITE_WRENCH,
    PRIMITIVE_ERROR,
    SENSOR_ERROR,
    STALE_SENSOR,
    TREE_STALL,
)
from motiontree.safety.link import TreeLink
from motiontree.safety.signals import stop_on_signals
from motiontree.safety.supervisor import Supervisor

PISTON_FAULTS: Final[dict[str, str]] = {
    "wrench_nan": NON_FINITE_WRENCH,
    "wrench_inf": NON_FINITE_WRENCH,
    "pose_nan": NON_FINITE_POSE,
    "dropout": STALE_SENSOR,
    "sensor_raise": SENSOR_ERROR,
    "primitive_raise": PRIMITIVE_ERROR,
    "tree_stall": TREE_STALL,
    "estop": ESTOP,
    "force_spike": FORCE_LIMIT,
}
"""fault kind → the ``SafetyEvent.kind`` the run must stop with."""

EXTRA_PUSH_N: Final = 65.0
"""``force_spike``: extra downward force the mis-set Push asks for (c_F3 − 65 N)."""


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


def check_fault(kind: str | None, at_s: float) -> tuple[str, str] | None:
    """``(field, reason)`` if ``(kind, at_s)`` is not a valid fault, else None."""
    if kind is None:
        return None
    if kind not in PISTON_FAULTS:
        return "fault", f"unknown fault {kind!r}; known: {', '.join(PISTON_FAULTS)}"
    if not (math.isfinite(at_s) and at_s >= 0.0):
        return "fault_at_s", f"must be a finite time >= 0 s, got {at_s}"
    return None


@contextmanager
def signals_to_estop(sup: Supervisor, enabled: bool) -> Iterator[None]:
    """Within the block (if ``enabled``, main thread only) SIGINT / SIGTERM / SIGUSR1
    e-stop ``sup`` (:func:`motiontree.safety.stop_on_signals`)."""
    if enabled and threading.current_thread() is threading.main_thread():
        with stop_on_signals(sup):
            yield
    else:
        yield


def raise_estop(sup: Supervisor) -> None:
    """The ``estop`` fault: SIGUSR1, as ``kill -USR1 <pid>`` sends it (main thread only;
    elsewhere — a table2 worker thread — the API call it stands for)."""
    if threading.current_thread() is threading.main_thread():
        with stop_on_signals(sup, (signal.SIGUSR1,)):
            signal.raise_signal(signal.SIGUSR1)
    else:
        sup.estop("emergency stop requested (injected fault)")
