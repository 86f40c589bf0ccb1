"""motiontree.robot — the robot interface only: state in, reference out.

:class:`Robot` is what the safety supervisor and the motion generator drive at 1 kHz;
:class:`RobotState` is what a real robot reports (sensed pose, twist and payload-compensated
wrench), :class:`Reference` what it tracks. Backends live elsewhere (:mod:`motiontree.sim`
for MuJoCo).
"""

from motiontree.robot.interface import (
    Reference,
    ReferenceError,
    Robot,
    RobotError,
    RobotState,
    StateFloats,
    Vec,
    reference_floats,
)

__all__ = [
    "Reference",
    "ReferenceError",
    "Robot",
    "RobotError",
    "RobotState",
    "StateFloats",
    "Vec",
    "reference_floats",
]
