"""Fault drills in the simulator, plus what the safety layer costs per control period.

Not a test. First the per-period cost of ``Supervisor.step`` (state checks + MG step +
reference) against the bare loop it replaces (MG step + reference), both on a GantrySim
pressing 80 N (physics excluded: ``robot.step`` is not timed), then every fault case of
docs/safety.md via ``motiontree faults --piston`` (one line per case: the drills, then every
piston fault injected into a real insertion run), and as its LAST line
``faults_survived=<n>/<total>``. Arguments are passed on to ``motiontree faults``.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from motiontree.robots.gantry import GantrySim

from motiontree.cli import main
from motiontree.motion import MotionConfig, MotionGenerator, Platform, guarded_motion, superpose
from motiontree.robot.interface import Reference
from motiontree.safety import Supervisor

STEPS = 3000


def _robot() -> GantrySim:
    robot = GantrySim()
    s = robot.state()
    robot.command(Reference(position=s.position - np.array([0.0, 0.0, 0.01])))
    return robot


def bare_us(cfg: MotionConfig) -> float:
    robot = _robot()
    s = robot.state()
    mg = MotionGenerator(Platform())
    mg.reset(s.position.tolist(), s.quaternion.tolist())
    spent = 0.0
    for _ in range(STEPS):
        t0 = time.perf_counter()
        s = robot.state()
        out = mg.step(cfg, s.wrench.tolist())
        # the same Reference construction the supervisor uses, so the difference is the checks
        robot.command(
            Reference.from_floats(out.position, out.quaternion, out.velocity, out.angular_velocity)
        )
        spent += time.perf_counter() - t0
        robot.step(1)
    return spent / STEPS * 1e6


def supervised_us(cfg: MotionConfig) -> float:
    robot = _robot()
    sup = Supervisor(robot, watch_tree=False)
    sup.set_config(cfg)
    spent = 0.0
    for _ in range(STEPS):
        t0 = time.perf_counter()
        sup.step()
        spent += time.perf_counter() - t0
        robot.step(1)
    assert sup.outcome.ok, sup.events
    return spent / STEPS * 1e6


if __name__ == "__main__":
    s0 = GantrySim().state()
    cfg = superpose([guarded_motion(-80.0)], MotionConfig(x_g=tuple(s0.position.tolist()))).config
    bare = min(bare_us(cfg) for _ in range(3))
    sup = min(supervised_us(cfg) for _ in range(3))
    print(
        f"loop_step_bare_us={bare:.1f} loop_step_supervised_us={sup:.1f} "
        f"safety_overhead_us={sup - bare:.1f}"
    )
    sys.exit(main(["faults", "--piston", *sys.argv[1:]]))
