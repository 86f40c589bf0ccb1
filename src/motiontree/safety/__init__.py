"""motiontree.safety — controller-side guards: faults, e-stop, tree watchdog, safe hold.

The :class:`Supervisor` sits between the motion generator and the robot in the 1 kHz loop;
the tree reaches it only through its :class:`TreeLink` (configs + heartbeat), ticked by a
:class:`TreeGuard` (inline) or a :class:`TreeRunner` (own thread). See docs/safety.md.
The in-simulator drills live in :mod:`motiontree.safety.drills` (imports MuJoCo).
"""

from motiontree.safety.errors import SafetyConfigError, SafetyError
from motiontree.safety.events import FAULT_KINDS, OK, Outcome, SafetyEvent
from motiontree.safety.inject import SENSOR_FAULTS, FaultyRobot, SensorReadError
from motiontree.safety.limits import SafetyLimits
from motiontree.safety.link import TreeLink
from motiontree.safety.signals import stop_on_signals
from motiontree.safety.supervisor import Supervisor
from motiontree.safety.tree_guard import TreeGuard, TreeRunner

__all__ = [
    "FAULT_KINDS",
    "OK",
    "SENSOR_FAULTS",
    "FaultyRobot",
    "Outcome",
    "SafetyConfigError",
    "SafetyError",
    "SafetyEvent",
    "SafetyLimits",
    "SensorReadError",
    "Supervisor",
    "TreeGuard",
    "TreeLink",
    "TreeRunner",
    "stop_on_signals",
]
