"""Fault drills in the simulator, plus what the safety layer costs per control period.

Not a test. First the per-period cost of ``Supervisor.step`` (state checks + MG step +
reference) against the bare loop it replaces (MG step + reference), both on a GantrySim
pressing 80 N (physics excluded: ``robot.step`` is not timed), then every fault case of
docs/safety.md via ``motiontree faults --piston`` (one line per case: the drills, then every
piston fault injected into a real insertion run), and as its LAST line
``faults_survived=<n>/<total>``. Arguments are passed on to ``motiontree faults``.

The robot is the piston task's gantry (:class:`~motiontree.runtime.run.Run` builds it),
its head on the deck beside the bore (3 mm off) under an 80 N guarded motion.
"""

from __future__ import annotations

import sys
import time

from motiontree.cli import main
from motiontree.motion import MotionConfig, MotionGenerator, Platform, guarded_motion, superpose
from motiontree.robot.interface import Reference
from motiontree.runtime import Run, RunSpec
from motiontree.safety import Supervisor
from motiontree.sim import SimRobot

STEPS = 3000


def _robot() -> SimRobot:
    """The piston run's gantry with the head resting on the deck 3 mm beside the bore."""
    run = Run(
        RunSpec(task="piston", robot="gantry", params={"misalignment_mm": 3.0, "direction_deg": 0})
    )
    robot = run.sim_robot
    tx, ty, tz = run.estimates["target"]
    robot.reset([tx, ty, tz + run.env["head_half_height_m"] + 0.001])
    return robot


def _press(robot: SimRobot) -> MotionConfig:
    s = robot.state()
    base = MotionConfig(x_g=tuple(s.position.tolist()), q_g=tuple(s.quaternion.tolist()))
    return superpose([guarded_motion(-80.0)], base).config


def bare_us() -> float:
    robot = _robot()
    cfg = _press(robot)
    s = robot.state()
    mg = MotionGenerator(Platform())
    mg.reset(s.position.tolist(), s.quaternion.tolist())
    spent = 0.0
    for _ in range(STEPS):
        t0 = time.perf_counter()
        # the state read the supervisor uses (the float fast path), so the difference is
        # the checks
        wrench = robot.state_floats()[4]
        out = mg.step(cfg, wrench)
        # ... and the same Reference construction
        robot.command(
            Reference.from_floats(out.position, out.quaternion, out.velocity, out.angular_velocity)
        )
        spent += time.perf_counter() - t0
        robot.step(1)
    return spent / STEPS * 1e6


def supervised_us() -> float:
    robot = _robot()
    sup = Supervisor(robot, watch_tree=False)
    sup.set_config(_press(robot))
    spent = 0.0
    for _ in range(STEPS):
        t0 = time.perf_counter()
        sup.step()
        spent += time.perf_counter() - t0
        robot.step(1)
    assert sup.outcome.ok, sup.events
    return spent / STEPS * 1e6


if __name__ == "__main__":
    bare = min(bare_us() for _ in range(3))
    sup = min(supervised_us() for _ in range(3))
    print(
        f"loop_step_bare_us={bare:.1f} loop_step_supervised_us={sup:.1f} "
        f"safety_overhead_us={sup - bare:.1f}"
    )
    sys.exit(main(["faults", "--piston", *sys.argv[1:]]))
