"""A kinematic stand-in robot for the supervisor's unit tests (not a test module)."""

from __future__ import annotations

import numpy as np

from motiontree.robot.interface import Reference, RobotState


class PointRobot:
    """Tracks its reference with a first-order lag (``gain`` 1: perfectly); the wrench is
    set by the test, as is whether time advances. 1 ms control period."""

    control_dt_s = 0.001

    def __init__(
        self, position: tuple[float, float, float] = (0.5, 0.0, 0.3), gain: float = 1.0
    ) -> None:
        self.gain = gain  # fraction of the reference error closed per period (1: perfect)
        self.t_s = 0.0
        self.position = np.array(position, dtype=float)
        self.quaternion = np.array([1.0, 0.0, 0.0, 0.0])
        self.velocity = np.zeros(3)
        self.wrench = np.zeros(6)
        self.commands: list[Reference] = []
        self.raise_on_state: Exception | None = None

    def reset(self) -> None:
        self.t_s = 0.0

    def state(self) -> RobotState:
        if self.raise_on_state is not None:
            raise self.raise_on_state
        return RobotState(
            self.t_s,
            self.position.copy(),
            self.quaternion.copy(),
            self.velocity.copy(),
            np.zeros(3),
            self.wrench.copy(),
        )

    def command(self, ref: Reference) -> None:
        self.commands.append(ref)

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            if not self.commands:  # nothing commanded yet: only time passes
                self.t_s += self.control_dt_s
                continue
            ref = self.commands[-1]
            step = (ref.position - self.position) * self.gain
            self.velocity = step / self.control_dt_s
            self.position = self.position + step
            self.t_s += self.control_dt_s
