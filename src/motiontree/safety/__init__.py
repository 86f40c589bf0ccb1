"""motiontree.safety — controller-side guards: faults, e-stop, tree watchdog, safe hold.

The :class:`Supervisor` sits between the motion generator and the robot in the 1 kHz loop;
the tree reaches it only through its :class:`TreeLink` (configs + heartbeat), ticked by a
:class:`TreeGuard` (inline) or a :class:`TreeRunner` (own thread). See docs/safety.md.
Faults are wrappers around the robot, the sink and the tick (:mod:`motiontree.safety.faults`).
"""

from motiontree.safety.errors import SafetyConfigError, SafetyError
from motiontree.safety.events import FAULT_KINDS, OK, Outcome, SafetyEvent
from motiontree.safety.faults import (
    FAULTS,
    SENSOR_FAULTS,
    DyingTicks,
    EStopAt,
    FaultyRobot,
    FaultySink,
    SensorReadError,
    StalledTicks,
    check_fault,
)
from motiontree.safety.limits import SafetyLimits
from motiontree.safety.link import TreeLink
from motiontree.safety.signals import stop_on_signals
from motiontree.safety.supervisor import Supervisor
from motiontree.safety.tree_guard import TreeGuard, TreeRunner

__all__ = [
    "FAULTS",
    "FAULT_KINDS",
    "OK",
    "SENSOR_FAULTS",
    "DyingTicks",
    "EStopAt",
    "FaultyRobot",
    "FaultySink",
    "Outcome",
    "SafetyConfigError",
    "SafetyError",
    "SafetyEvent",
    "SafetyLimits",
    "SensorReadError",
    "StalledTicks",
    "Supervisor",
    "TreeGuard",
    "TreeLink",
    "TreeRunner",
    "check_fault",
    "stop_on_signals",
]
