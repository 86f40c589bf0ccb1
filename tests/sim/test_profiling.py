"""RawStepProbe replays exactly the logged window and yields a positive ratio."""

from __future__ import annotations

import numpy as np

from motiontree.robots.interface import Reference
from motiontree.sim.piston_sim import PistonSim
from motiontree.sim.profiling import RawStepProbe


def test_replay_visits_the_same_states_and_gives_a_ratio() -> None:
    sim = PistonSim("gantry")
    goal = sim.robot.state().position + np.array([0.02, 0.0, -0.02])
    sim.robot.command(Reference(position=goal))
    probe = RawStepProbe(sim, window_steps=200)
    assert probe.ratio() is None  # window not filled yet
    for _ in range(250):
        sim.robot.step()
        probe.log()
    # the replay starts from the snapshot and applies the same torques: same end state
    # as the loop had after 200 periods
    sim2 = PistonSim("gantry")
    sim2.robot.command(Reference(position=goal))
    sim2.robot.step(200)
    q_after_window = sim2.scene.data.qpos.copy()
    assert probe.raw_step_rate() is not None
    np.testing.assert_array_equal(probe.replay_data.qpos, q_after_window)
    ratio = probe.ratio()
    assert ratio is not None and ratio > 0.0
