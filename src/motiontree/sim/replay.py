"""``raw_step_ratio`` measured on the run itself: the loop against raw ``mj_step``.

The harness logs the joint torques the robot backend applied in every control period;
after the run it restores the start state and replays exactly those torques with plain
``mj_step`` calls (MuJoCo is deterministic, so the replay visits the same contacts). The
ratio ``loop physics steps/s ÷ replay mj_step/s`` is then the cost of everything the loop
adds (tree, world sync, MG, references, sensors, records) over bare physics of the *same*
trajectory — free flight and contacts in their true proportions. The replay's process CPU
time is kept too (``replay_cpu_s``), for the same ratio in CPU time, which the load of a
shared machine moves much less. Harness-only: it reads the simulator's data, which the
controller never does.
"""

from __future__ import annotations

import time
from typing import Any

import mujoco
import numpy as np


class ControlLog:
    """Logs ``data.ctrl`` after every control period (up to ``max_steps``) and replays it."""

    def __init__(self, scene: Any, max_steps: int) -> None:
        self._model, self._data = scene.model, scene.data
        self._start = mujoco.MjData(self._model)
        mujoco.mj_copyData(self._start, self._model, self._data)
        self._ctrl = np.zeros((max(1, int(max_steps)), self._model.nu))
        self._substeps = int(scene.substeps)
        self.steps = 0
        self.replay_cpu_s = 0.0
        """Process CPU time of the last replay, s (beside its wall-clock rate)."""

    def log(self) -> None:
        """Call after each control period (a row copy; stops when full)."""
        if self.steps < len(self._ctrl):
            self._ctrl[self.steps] = self._data.ctrl
            self.steps += 1

    def replay_steps_per_s(self) -> float:
        """Physics steps per wall second replaying the logged periods with ``mj_step``."""
        if self.steps == 0:
            return 0.0
        m, d = self._model, self._start
        sub, step = self._substeps, mujoco.mj_step
        t0, c0 = time.perf_counter(), time.process_time()
        for ctrl in self._ctrl[: self.steps]:
            d.ctrl[:] = ctrl
            for _ in range(sub):
                step(m, d)
        self.replay_cpu_s = time.process_time() - c0
        return self.steps * sub / (time.perf_counter() - t0)

    def final_position(self, body: int) -> np.ndarray:
        """A body's position at the end of the replay (tests: the replay is the run)."""
        return np.array(self._start.xpos[body])
