"""motiontree.sim — MuJoCo: scene assembly, the built-in robots, sensing, ground truth.

:class:`SimScene` assembles an environment, a robot on its mount and a tool at its flange
with MuJoCo's MjSpec; :func:`make_robot` gives the :class:`~motiontree.robot.Robot` that
drives it at 1 kHz (:class:`ArmSim` or :class:`GantrySim` by the robot's control law);
:class:`TruthProbe` reads what only the simulator knows, for judging. See
docs/simulation.md.
"""

from __future__ import annotations

from motiontree.robot.interface import Vec
from motiontree.sim.arm import ArmGains, ArmSim
from motiontree.sim.backend import SimRobot
from motiontree.sim.errors import IkError, ModelBuildError, SceneParameterError, SimulationError
from motiontree.sim.gantry import GantryGains, GantrySim
from motiontree.sim.robot_models import BUILTIN_ROBOTS, GANTRY, IIWA, RobotModel
from motiontree.sim.scene import CONTROL_DT_S, HangingPart, Mount, SimScene, ToolModel
from motiontree.sim.truth import TruthProbe


def make_robot(scene: SimScene, *, start_position: Vec | None = None) -> SimRobot:
    """The backend of ``scene``'s robot (by its control law), at ``start_position``."""
    if scene.robot_model.control == "gantry":
        return GantrySim(scene, start_position=start_position)
    return ArmSim(scene, start_position=start_position)


__all__ = [
    "BUILTIN_ROBOTS",
    "CONTROL_DT_S",
    "GANTRY",
    "IIWA",
    "ArmGains",
    "ArmSim",
    "GantryGains",
    "GantrySim",
    "HangingPart",
    "IkError",
    "ModelBuildError",
    "Mount",
    "RobotModel",
    "SceneParameterError",
    "SimRobot",
    "SimScene",
    "SimulationError",
    "ToolModel",
    "TruthProbe",
    "make_robot",
]
