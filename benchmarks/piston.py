"""Speed of the closed loop (tree 20 Hz + MG + robot 1 kHz + MuJoCo) and of Table II.

Not a test. For each robot it runs
  * the free phase (the first second: Align, no contact) and
  * whole trials (experiment C at 0.5 mm and at 3 mm, seed 1, up to 60 s simulated),
and prints the real-time factor (simulated s / wall s of the loop), ``raw_step_ratio``
(physics steps per wall second in the loop / raw ``mj_step`` per second of the same scene
at its start state) and the wall time per trial. ``--table2`` also times
``motiontree table2 --trials 20 --workers 2`` on the gantry (the issue's 5 minute budget).

Run: ``.venv/bin/python benchmarks/piston.py [--table2] [--robots iiwa gantry]``
"""

from __future__ import annotations

import argparse
import time

from motiontree.tasks.piston.experiment import TrialSpec, run_trial
from motiontree.tasks.piston.table2 import run_table2

TARGETS = {"iiwa": 10.0, "gantry": 30.0}


def bench_robot(robot: str) -> None:
    cases = [
        (
            "free phase 1 s",
            TrialSpec(experiment="C", misalignment_mm=0.5, seed=1, robot=robot, time_limit_s=1.0),
        ),
        ("C 0.5 mm", TrialSpec(experiment="C", misalignment_mm=0.5, seed=1, robot=robot)),
        ("C 3 mm", TrialSpec(experiment="C", misalignment_mm=3.0, seed=1, robot=robot)),
    ]
    for label, spec in cases:
        t0 = time.perf_counter()
        r = run_trial(spec, raw_replay=True)
        total = time.perf_counter() - t0
        print(
            f"{robot:6s} {label:15s} success={r.success!s:5s} sim={r.sim_time_s:6.2f} s "
            f"loop wall={r.wall_time_s:6.2f} s  real_time_factor={r.real_time_factor:5.1f}x "
            f"(target {TARGETS[robot]:.0f}x)  raw_step_ratio={r.raw_step_ratio:4.2f} "
            f"(loop {r.loop_steps_per_s:7.0f} steps/s, raw {r.raw_steps_per_s:7.0f}/s)  "
            f"trial wall incl. build={total:5.2f} s"
        )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--robots", nargs="+", default=["gantry", "iiwa"])
    p.add_argument("--table2", action="store_true", help="also time table2 (20 x 9 trials)")
    args = p.parse_args()
    for robot in args.robots:
        bench_robot(robot)
    if args.table2:
        t0 = time.perf_counter()
        table = run_table2(trials=20, workers=2, robot="gantry", seed=0)
        wall = time.perf_counter() - t0
        print(table.markdown())
        print(f"table2_wall_s={wall:.1f} (budget 300 s)")


if __name__ == "__main__":
    main()
