"""One object for an experiment: the scene, its robot and the ground truth kept apart.

The experiment harness builds a :class:`PistonSim`, hands ``sim.robot`` (a
:class:`~motiontree.robots.interface.Robot`) and ``sim.target_estimate()`` to the
controller side, and keeps ``sim.truth()`` for itself (success, plots).

Example::

    sim = PistonSim("iiwa", misalignment_m=(0.003, 0.0), start_position=[0.45, 0.05, 0.45])
    robot = sim.robot
    ...
    done = sim.truth().inserted
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motiontree.robots._backend import SimRobotBase
from motiontree.robots.gantry import GantrySim
from motiontree.robots.iiwa import IiwaSim
from motiontree.sim.errors import SceneParameterError
from motiontree.sim.params import PistonSceneParams
from motiontree.sim.scene import ROBOT_KINDS, PistonScene, RobotKind
from motiontree.sim.truth import Truth


class PistonSim:
    """The piston insertion with one robot: ``robot`` for the controller, ``truth()`` not."""

    def __init__(
        self,
        robot: RobotKind = "iiwa",
        params: PistonSceneParams | None = None,
        *,
        misalignment_m: ArrayLike = (0.0, 0.0),
        start_position: ArrayLike | None = None,
        rod_angle_rad: float = 0.0,
    ) -> None:
        if robot not in ROBOT_KINDS:
            raise SceneParameterError("PistonSim", "robot", f"must be one of {ROBOT_KINDS}")
        self.scene = PistonScene(params, robot=robot)
        self.scene.set_misalignment(misalignment_m)
        cls: type[SimRobotBase] = IiwaSim if robot == "iiwa" else GantrySim
        start = None if start_position is None else np.asarray(start_position, dtype=float)
        self.robot: SimRobotBase = cls(self.scene, start_position=start)
        if rod_angle_rad:
            self.robot.reset(rod_angle_rad=rod_angle_rad)

    def reset(
        self,
        *,
        misalignment_m: ArrayLike | None = None,
        start_position: ArrayLike | None = None,
        rod_angle_rad: float = 0.0,
    ) -> None:
        """New trial: optionally move the block and the start pose; time restarts at 0."""
        if misalignment_m is not None:
            self.scene.set_misalignment(misalignment_m)
        start = None if start_position is None else np.asarray(start_position, dtype=float)
        self.robot.reset(start, rod_angle_rad=rod_angle_rad)

    def target_estimate(self) -> NDArray[np.float64]:
        """What the controller may know: the nominal bore opening centre (world frame)."""
        return self.scene.nominal_target_position()

    def truth(self) -> Truth:
        """Ground truth now: never hand it to the controller."""
        return self.scene.truth()

    def raw_step_rate(self, steps: int = 1000) -> float:
        """MuJoCo ``mj_step``/s of this scene from its current state (no controller)."""
        return self.scene.measure_raw_step_rate(steps)

    @property
    def physics_steps_per_control_step(self) -> int:
        """Physics substeps per :meth:`Robot.step` (for ``raw_step_ratio``)."""
        return self.scene.params.substeps
