"""The controller side of the loop: the motion generator driving a robot at 1 kHz.

It is the :class:`~motiontree.tasks.piston.primitives.ConfigSink` MotionCtrl publishes to,
and it never waits for the tree: between tree ticks (20 Hz) it keeps integrating the last
config it received, and if no config arrives for ``stale_after_s`` it puts the MG in hold
(docs/DESIGN.md, "the controller side never blocks on the tree").

What it reads from the robot is only what a real arm reports (:class:`RobotState`): the
tool pose and the sensed, weight-compensated wrench — F_d of eq. (1). It never sees the
true cylinder pose.

Example::

    ctrl = ControllerSide(robot, Platform())
    ctrl.publish(superpose([], MotionConfig(x_g=(0.55, 0.0, 0.45))))
    ctrl.run(50)   # 50 control periods
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from motiontree.motion import (
    Conflict,
    MGOutput,
    MotionConfig,
    MotionGenerator,
    Platform,
    Superposition,
)
from motiontree.robots.interface import Reference, Robot


class ControllerSide:
    """MG + robot at the control rate; keeps the last published config between ticks.

    ``torque_feedback`` feeds the sensed torque into the MG's rotational dynamics too
    (the rotational counterpart of eq. (1)); with it off only the force is fed back and the
    attitude is held by the MG's rotational spring alone.
    """

    def __init__(
        self,
        robot: Robot,
        platform: Platform,
        *,
        stale_after_s: float = 0.5,
        torque_feedback: bool = True,
    ) -> None:
        self.robot = robot
        self.platform = platform
        self.dt_s = float(robot.control_dt_s)
        self.mg = MotionGenerator(platform, dt_s=self.dt_s)
        self.stale_after_s = float(stale_after_s)
        self.torque_feedback = torque_feedback
        self.config: MotionConfig | None = None
        self.conflicts: tuple[Conflict, ...] = ()
        self.last_output: MGOutput | None = None
        self.max_force_n = 0.0
        self.steps = 0
        self.on_step: Callable[[], None] | None = None
        """Called after every control period (harness instrumentation, e.g. a torque log)."""
        self._published_at = 0.0
        self.reset()

    def reset(self) -> None:
        """Start the MG at rest at the robot's current pose, holding it there."""
        s = self.robot.state()
        p, q = s.position.tolist(), s.quaternion.tolist()
        self.mg.reset(p, q, t_s=float(s.time_s))
        self.config = MotionConfig(x_g=(p[0], p[1], p[2]), q_g=(q[0], q[1], q[2], q[3]))
        self.conflicts = ()
        self._published_at = float(s.time_s)
        self.max_force_n = 0.0
        self.steps = 0

    # --- ConfigSink -----------------------------------------------------------------------
    def publish(self, superposition: Superposition) -> None:
        """Take the tree's superposed config; used from the next control step on."""
        self.config = superposition.config
        self.conflicts = superposition.conflicts
        self._published_at = self.mg.t_s
        if self.mg.holding and self.mg.fault is None:
            self.mg.release()  # a stale-tree hold ends when the tree speaks again

    # --- the 1 kHz loop ---------------------------------------------------------------------
    def run(self, n_steps: int) -> None:
        """Advance ``n_steps`` control periods: state → MG step → reference → robot step."""
        robot, mg = self.robot, self.mg
        cfg = self.config
        assert cfg is not None  # set in reset()
        fmax = self.max_force_n
        hook = self.on_step
        for _ in range(n_steps):
            s = robot.state()
            w = s.wrench.tolist()
            f = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
            if f > fmax:
                fmax = f
            if not self.torque_feedback:
                w[3] = w[4] = w[5] = 0.0
            if mg.t_s - self._published_at > self.stale_after_s and not mg.holding:
                mg.hold()  # the tree stopped talking: decay to a safe hold
            out = mg.step(cfg, w)
            # Reference converts and validates any array-like; tuples skip four numpy
            # conversions on this 1 kHz path (its fields are typed as the arrays it stores)
            pose: Any = out
            robot.command(Reference(pose[0], pose[1], pose[2], pose[3]))
            robot.step(1)
            if hook is not None:
                hook()
            self.last_output = out
        self.max_force_n = fmax
        self.steps += n_steps
