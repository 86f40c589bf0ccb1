"""Speed of the closed loop (tree 20 Hz + MG + robot 1 kHz + MuJoCo) and of Table II.

Not a test. For each robot it runs
  * the free phase (the first second: Align, no contact) and
  * whole trials (experiment C at 0.5 mm and at 3 mm, seed 1, up to 60 s simulated),
and prints the real-time factor (simulated s / wall s of the loop), ``raw_step_ratio``
(physics steps per wall second in the loop / raw ``mj_step`` per second replaying the
run's own joint torques from its start state, :mod:`motiontree.sim.replay`: the same
trajectory and contacts, measured in the same process right after the run) and the wall
time per trial. ``--table2`` also times ``motiontree table2 --trials 20 --workers 2
--seed 0`` on each robot of ``--table2-robots`` and prints its cells.
``--breakdown`` prints the per-period µs of each piece of the reference 1 kHz path
(timeit at the state of a trial after 0.5 s: free flight), and of the whole loop of a
trial on each path split into the 1 kHz control and the 20 Hz tick side (tree, world sync,
truth, sensing), in process CPU time.

Both paths of the 1 kHz loop run, interleaved: ``reference`` (the Python objects) and
``compiled`` (:mod:`motiontree.runtime.compiled`, the default where available; Table II's
workers get the path through ``MOTIONTREE_COMPILED``). ``raw_step_ratio`` is printed with
its twin in process CPU time, which the shared machine's load moves least.

Run: ``.venv/bin/python benchmarks/piston.py [--repeat 3] [--table2] [--breakdown]
[--robots iiwa gantry] [--paths ...] [--table2-robots gantry iiwa]``. Last line:
``gantry_trial_rtf=… iiwa_trial_rtf=…``, the slower whole-trial case per robot (of the
last path, the compiled one by default), median of ``--repeat`` runs.
"""

from __future__ import annotations

import argparse
import logging
import os
import time
import timeit
from collections import Counter
from collections.abc import Callable
from typing import Any

import mujoco

from motiontree.robot.interface import Reference
from motiontree.runtime import Run, RunSpec
from motiontree.runtime.compiled import ENV
from motiontree.runtime.outputs import run_with_outputs
from motiontree.tasks.piston.table2 import run_table2

TARGETS = {"iiwa": 10.0, "gantry": 30.0}


def trial(
    robot: str, misalignment_mm: float, *, seed: int = 1, time_limit_s: float = 60.0
) -> RunSpec:
    """Experiment C at ``misalignment_mm`` (direction drawn from the seed)."""
    return RunSpec(
        task="piston",
        variant="C",
        params={"misalignment_mm": misalignment_mm},
        seed=seed,
        robot=robot,
        time_limit_s=time_limit_s,
    )


PATHS = {"reference": False, "compiled": True}


def bench_robot(
    robot: str, repeat: int, paths: list[str]
) -> dict[str, tuple[list[float], list[float], list[float]]]:
    """Each case ``repeat`` times per path, the paths interleaved (the same outside load);
    prints the run with the median real-time factor, the spread and the medians of
    raw_step_ratio (wall clock, and in process CPU time). Returns per path the medians of
    the whole-trial cases: real-time factors, raw_step_ratios, CPU-time ratios."""
    cases = [
        ("free phase 1 s", trial(robot, 0.5, time_limit_s=1.0)),
        ("C 0.5 mm", trial(robot, 0.5)),
        ("C 3 mm", trial(robot, 3.0)),
    ]
    out: dict[str, tuple[list[float], list[float], list[float]]] = {p: ([], [], []) for p in paths}
    for label, spec in cases:
        runs: dict[str, list[Any]] = {p: [] for p in paths}
        for _ in range(repeat):
            for path in paths:
                t0 = time.perf_counter()
                res = run_with_outputs(Run(spec, compiled=PATHS[path]), raw_replay=True)[0]
                runs[path].append((res, res.timing, time.perf_counter() - t0))
        for path in paths:
            rs = sorted(runs[path], key=lambda rt: rt[1]["real_time_factor"])
            r, tm, total = rs[len(rs) // 2]
            rtfs = [x["real_time_factor"] for _, x, _ in rs]
            ratios = sorted(x["raw_step_ratio"] for _, x, _ in rs)
            cpu = sorted(x["raw_step_ratio_cpu"] for _, x, _ in rs)
            ratio, ratio_cpu = ratios[len(ratios) // 2], cpu[len(cpu) // 2]
            print(
                f"{robot:6s} {label:15s} {path:9s} success={r.success!s:5s} "
                f"sim={r.sim_time_s:6.2f} s loop wall={tm['wall_time_s']:6.2f} s  "
                f"real_time_factor={tm['real_time_factor']:5.1f}x "
                f"(target {TARGETS[robot]:.0f}x; {min(rtfs):.1f}-{max(rtfs):.1f} over {repeat})  "
                f"raw_step_ratio={ratio:4.2f} ({min(ratios):.2f}-{max(ratios):.2f}; "
                f"in CPU time {ratio_cpu:4.2f}; loop {tm['loop_steps_per_s']:7.0f} steps/s, "
                f"raw {tm['raw_steps_per_s']:7.0f}/s)  trial wall incl. build={total:5.2f} s",
                flush=True,
            )
            if label != "free phase 1 s":
                out[path][0].append(tm["real_time_factor"])
                out[path][1].append(ratio)
                out[path][2].append(ratio_cpu)
    return out


def _us(fn: Callable[[], Any], number: int = 5000) -> float:
    """Best of 5 × ``number`` calls, µs per call (the best: least disturbed by the others'
    jobs on the shared cores)."""
    return min(timeit.repeat(fn, number=number, repeat=5)) / number * 1e6


def breakdown(robot: str) -> None:
    """Per-period µs of the pieces of the 1 kHz path, and of the whole loop of two trials."""
    logging.disable(logging.CRITICAL)  # a stalled tree below would log its safety stop
    tr = Run(trial(robot, 0.5, time_limit_s=0.5))
    tr.run()
    sup, r = tr.supervisor, tr.sim_robot
    out = sup.last_output
    assert out is not None
    cfg = sup.link.config or sup.base_config
    wrench = list(sup._wrench)
    p, q, v, w = out.position, out.quaternion, out.velocity, out.angular_velocity
    fast = r.state_floats()
    parts = {
        "state() [public]": _us(r.state),
        "state_floats()": _us(r.state_floats),
        "supervisor checks": _us(lambda: sup._check(sup.now(), (*fast[:4], list(fast[4])))),
        "MG step": _us(lambda: sup.mg.step(cfg, wrench)),
        "Reference+command [public]": _us(lambda: r.command(Reference.from_floats(p, q, v, w))),
        "command_floats()": _us(lambda: r.command_floats(p, q, v, w)),
        "control law": _us(r._apply_control),
        "truth record": _us(tr.scene.record_step),
    }
    # whole calls; the tree is not ticked here, so its deadline is off while timing
    sup.watch_tree = False
    parts["robot.step(1) whole"] = _us(lambda: r.step(1), 2000)
    parts["one period: step_fast + robot.step"] = _us(lambda: (sup.step_fast(), r.step(1)), 2000)
    assert not sup.stopped, "the timed periods must run the MG, not the safe hold"
    m, d = r.model, r.data
    parts["MuJoCo mj_step2+mj_step1"] = _us(
        lambda: (mujoco.mj_step2(m, d), mujoco.mj_step1(m, d)), 2000
    )
    sup.watch_tree = True
    print(f"{robot}: " + ", ".join(f"{k} {t:.2f}" for k, t in parts.items()) + " (us/period)")
    for label, spec, path in (
        (label, spec, path)
        for label, spec in (
            ("free 1 s", trial(robot, 0.5, time_limit_s=1.0)),
            ("C 3 mm", trial(robot, 3.0)),
        )
        for path in PATHS
    ):
        tr = Run(spec, compiled=PATHS[path])
        spent: Counter[str] = Counter()
        for obj, name, key in (
            (tr, "_control", "1 kHz control"),
            (tr.guard, "tick", "tree tick"),
            (tr.world, "sync", "world sync"),
            (tr.judge, "observe", "judge (truth)"),
            (tr, "_sense", "sense"),
        ):
            setattr(obj, name, _timed(getattr(obj, name), spent, key))
        res = tr.run()
        n = tr.control_steps
        other = res.timing["cpu_time_s"] - sum(spent.values())
        print(
            f"{robot} {label} {path}: loop {res.timing['cpu_time_s'] / n * 1e6:.1f} us/period "
            "(CPU) = "
            + ", ".join(f"{k} {t / n * 1e6:.2f}" for k, t in spent.items())
            + f", rest of the tick {other / n * 1e6:.2f}"
        )
    logging.disable(logging.NOTSET)


def _timed(fn: Callable[..., Any], spent: Counter[str], key: str) -> Callable[..., Any]:
    def timed(*args: Any, **kwargs: Any) -> Any:
        t0 = time.process_time()
        try:
            return fn(*args, **kwargs)
        finally:
            spent[key] += time.process_time() - t0

    return timed


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--robots", nargs="+", default=["gantry", "iiwa"])
    p.add_argument("--paths", nargs="+", choices=sorted(PATHS), default=list(PATHS))
    p.add_argument("--table2", action="store_true", help="also time table2 (20 x 9 trials)")
    p.add_argument("--table2-robots", nargs="+", default=["gantry"], help="robots of --table2")
    p.add_argument("--breakdown", action="store_true", help="per-period us of each piece")
    p.add_argument("--repeat", type=int, default=3, help="runs per case (median printed)")
    args = p.parse_args()
    for path in args.paths:  # load the compiled library before anything is timed
        Run(trial("gantry", 0.5, time_limit_s=0.01), compiled=PATHS[path]).run()
    results = {robot: bench_robot(robot, args.repeat, args.paths) for robot in args.robots}
    for path in args.paths:
        print(
            f"{path}: trials' raw_step_ratio (the lower whole-trial case, median of "
            f"--repeat; in CPU time): "
            + " ".join(
                f"{robot}={min(r[path][1]):.2f} ({min(r[path][2]):.2f})"
                for robot, r in results.items()
            )
        )
    if args.breakdown:
        for robot in args.robots:
            breakdown(robot)
    if args.table2:
        for path in args.paths:
            os.environ[ENV] = "1" if PATHS[path] else "0"  # the pool's workers inherit it
            for robot in args.table2_robots:
                t0 = time.perf_counter()
                table = run_table2(trials=20, workers=2, robot=robot, seed=0)
                wall = time.perf_counter() - t0
                print(f"Table II, {robot}, {path} loop, 20 trials/cell, seed 0, 2 workers:")
                print(table.markdown())
                print(f"table2_{robot}_{path}_wall_s={wall:.1f} (budget 300 s)", flush=True)
        os.environ.pop(ENV, None)
    # last line: the slower whole-trial case per robot, median of --repeat runs
    last = args.paths[-1]
    print(" ".join(f"{robot}_trial_rtf={min(r[last][0]):.1f}" for robot, r in results.items()))


if __name__ == "__main__":
    main()
