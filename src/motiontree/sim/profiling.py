"""Measure ``raw_step_ratio`` inside a run: loop physics steps/s ÷ raw ``mj_step``/s.

The denominator must be MuJoCo's cost on the *same* states, so the probe snapshots the
state when it starts, logs the joint torques of a window of control periods while the real
loop runs, and afterwards replays exactly that window with plain ``mj_step`` (MuJoCo is
deterministic, so the replay visits the same contacts).

Example::

    probe = RawStepProbe(sim, window_steps=5000)
    for _ in range(steps):
        ...                      # state / MG / command
        sim.robot.step()
        probe.log()
    ratio = probe.ratio()        # None if the window never filled
"""

from __future__ import annotations

import time

import mujoco
import numpy as np

from motiontree.sim.piston_sim import PistonSim


class RawStepProbe:
    """Logs one window of the loop and replays it raw (see module docstring)."""

    def __init__(self, sim: PistonSim, window_steps: int = 5000) -> None:
        self._sim = sim
        m, d = sim.scene.model, sim.scene.data
        self._start = mujoco.MjData(m)
        mujoco.mj_copyData(self._start, m, d)
        self._ctrl = np.zeros((max(1, int(window_steps)), m.nu))
        self._n = 0
        self._t0 = time.perf_counter()
        self._loop_wall_s: float | None = None

    def log(self) -> None:
        """Call once after every control step of the loop (cheap; stops after the window)."""
        if self._loop_wall_s is not None:
            return
        self._ctrl[self._n] = self._sim.scene.data.ctrl
        self._n += 1
        if self._n == len(self._ctrl):
            self._loop_wall_s = time.perf_counter() - self._t0

    @property
    def loop_wall_s(self) -> float | None:
        """Wall time the loop took for the window (None before it filled)."""
        return self._loop_wall_s

    @property
    def replay_data(self) -> mujoco.MjData:
        """The replay's MjData: the snapshot before, the window's end state after a replay."""
        return self._start

    def raw_step_rate(self) -> float | None:
        """``mj_step``/s replaying the logged window, or None before it filled."""
        if self._loop_wall_s is None:
            return None
        m, d = self._sim.scene.model, self._start
        sub = self._sim.physics_steps_per_control_step
        step = mujoco.mj_step
        t0 = time.perf_counter()
        for ctrl in self._ctrl:
            d.ctrl[:] = ctrl
            for _ in range(sub):
                step(m, d)
        return len(self._ctrl) * sub / (time.perf_counter() - t0)

    def ratio(self) -> float | None:
        """Loop physics steps/s ÷ raw ``mj_step``/s over the window (None if unfilled)."""
        raw = self.raw_step_rate()
        if raw is None or self._loop_wall_s is None:
            return None
        loop_rate = len(self._ctrl) * self._sim.physics_steps_per_control_step / self._loop_wall_s
        return loop_rate / raw
