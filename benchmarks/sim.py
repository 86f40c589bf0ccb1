"""Speed of the 1 kHz controller path against raw ``mj_step``, free flight and contact.

For each robot (iiwa, gantry) and phase it builds the piston task's run
(:class:`~motiontree.runtime.run.Run`: scene, robot, supervisor, signals) and drives the
runtime's own 1 kHz loop (``Run._control``: supervisor checks + MG step + reference, the
robot's impedance law, MuJoCo's split step, the signal filters) without the tree:

* ``free``: the MG on a 40 N force circle at 0.5 Hz (a ~2 cm circle in the air, no contact);
* ``contact``: the head pressed on the deck beside the bore (3 mm misalignment) by an
  80 N guarded motion (the MG's ``c_F3 = -80`` with ``k_3 = 0``), after 300 ms of settling.

Each measured window is logged (:class:`~motiontree.sim.replay.ControlLog`) and replayed
with plain ``mj_step`` from its start state right after, in the same process: the ratio
``loop physics steps/s ÷ replay mj_step/s`` (``raw_step_ratio``) is the cost of everything
the controller adds to the physics of the *same* trajectory. Medians of ``--repeat``
windows; the shared machine's load moves the absolute times, much less the ratios, and
the ratio in process CPU time (printed beside it) least.

Both paths of the loop are measured, interleaved: ``reference`` (the Python objects) and
``compiled`` (:mod:`motiontree.runtime.compiled`, the default where available).

Run: ``.venv/bin/python benchmarks/sim.py [--repeat 5] [--steps 4000] [--paths ...]``; the
last line is ``iiwa_rtf=<float>`` (of the last path, the compiled one by default).
"""

from __future__ import annotations

import argparse
import logging
import statistics
import time

from motiontree.motion import MotionConfig, circular_search, guarded_motion, superpose
from motiontree.runtime import Run, RunSpec
from motiontree.sim.replay import ControlLog

ROBOTS = ("iiwa", "gantry")
PHASES = ("free", "contact")


def _run(robot: str, phase: str, compiled: bool) -> Run:
    """The piston run's controller and robot, started for ``phase``, the tree unwatched."""
    run = Run(
        RunSpec(
            task="piston",
            robot=robot,
            params={"misalignment_mm": 3.0, "direction_deg": 0.0},
            seed=1,
        ),
        compiled=compiled,
    )
    sup = run.supervisor
    if phase == "contact":  # the head bottom 1 mm over the deck at the (wrong) estimate
        half = run.env["head_half_height_m"]
        tx, ty, tz = run.estimates["target"]
        run.sim_robot.reset([tx, ty, tz + half + 0.001])
        sup.reset()
    sup.watch_tree = False  # no tree in this loop: no heartbeat is due
    s = run.sim_robot.state()
    base = MotionConfig(x_g=tuple(s.position.tolist()), q_g=tuple(s.quaternion.tolist()))
    motion = circular_search(40.0, 0.5) if phase == "free" else guarded_motion(-80.0)
    sup.set_config(superpose([motion], base).config)
    if phase == "contact":
        run._control(300, None)  # land and settle on the deck
    return run


def measure(robot: str, phase: str, steps: int, compiled: bool) -> dict[str, float]:
    """One window of ``steps`` control periods of the runtime's 1 kHz loop."""
    run = _run(robot, phase, compiled)
    log = ControlLog(run.scene, steps)
    t0, c0 = time.perf_counter(), time.process_time()
    run._control(steps, log)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    sup = run.supervisor
    if not sup.outcome.ok:
        raise RuntimeError(f"{robot} {phase}: the loop stopped: {sup.events}")
    raw = log.replay_steps_per_s()
    loop = steps * run.scene.substeps / wall
    return {
        "rtf": steps * run.robot.control_dt_s / wall,
        "us_per_period": wall / steps * 1e6,
        "raw_us_per_step": 1e6 / raw,
        "ratio": loop / raw,
        "ratio_cpu": log.replay_cpu_s / cpu,
        "contacts": float(run.scene.data.ncon),
        "force_n": abs(sup.last_force[2]),
    }


PATHS = {"reference": False, "compiled": True}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5, help="windows per case (medians printed)")
    ap.add_argument("--steps", type=int, default=4000, help="control periods per window")
    ap.add_argument("--paths", nargs="+", choices=sorted(PATHS), default=list(PATHS))
    args = ap.parse_args()
    logging.disable(logging.CRITICAL)
    for compiled in {PATHS[p] for p in args.paths}:  # compile / load the kernels first
        measure("gantry", "free", 10, compiled)
        measure("iiwa", "free", 10, compiled)
    results: dict[tuple[str, str, str], dict[str, float]] = {}
    for robot in ROBOTS:
        for phase in PHASES:
            runs: dict[str, list[dict[str, float]]] = {p: [] for p in args.paths}
            for _ in range(args.repeat):  # the paths interleaved: the same outside load
                for path in args.paths:
                    runs[path].append(measure(robot, phase, args.steps, PATHS[path]))
            for path in args.paths:
                rs = runs[path]
                med = {k: statistics.median(r[k] for r in rs) for k in rs[0]}
                lo, hi = min(r["ratio"] for r in rs), max(r["ratio"] for r in rs)
                results[(robot, phase, path)] = med
                print(
                    f"{robot:6s} {phase:7s} {path:9s}: raw_step_ratio {med['ratio']:.2f} "
                    f"({lo:.2f}-{hi:.2f} over {args.repeat}; in CPU time "
                    f"{med['ratio_cpu']:.2f})  "
                    f"{med['us_per_period']:6.1f} us/period vs raw mj_step "
                    f"{med['raw_us_per_step']:5.1f} us  rtf {med['rtf']:5.1f}x  "
                    f"(contacts {med['contacts']:.0f}, |F_z| {med['force_n']:.0f} N)",
                    flush=True,
                )
    for path in args.paths:
        for robot in ROBOTS:
            for phase in PHASES:
                r = results[(robot, phase, path)]
                print(f"{path}_{robot}_{phase}_raw_step_ratio={r['ratio']:.2f}")
    last = args.paths[-1]
    print(f"gantry_rtf={results[('gantry', 'free', last)]['rtf']:.1f}")
    print(f"iiwa_rtf={results[('iiwa', 'free', last)]['rtf']:.1f}")


if __name__ == "__main__":
    main()
