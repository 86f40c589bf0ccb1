"""``motiontree faults``: run every fault case of docs/safety.md in the MuJoCo simulator.

Each case drives the simulated robot (the KUKA iiwa and/or the fast gantry) with the motion
generator under the safety Supervisor — pressing 80 N on the engine block's deck or moving
freely — injects one fault (NaN/inf wrench, NaN pose, sensor dropout, a primitive raising,
a stalled or dead tree, an e-stop by SIGUSR1, a force spike) and measures from the
simulator's ground truth: stopped?, time to rest, max contact force, event logged.
With ``--piston`` every piston fault (``motiontree run piston --fault KIND``) is also
injected mid-push into a real insertion run (experiment A, 2.5 mm) and judged: the right
stop, detected in time, push relieved, tool held within 2 mm of where it was.
One line per case; the last line is ``faults_survived=<n>/<total>``.
Exit status: 0 every case survived, 1 otherwise.
"""

from __future__ import annotations

import argparse
import logging
from typing import Any

from motiontree.tasks.piston.drills import CASES, run_drill


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "faults",
        help="run every fault case in the simulator and report how the robot stopped",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--robot", choices=("gantry", "iiwa", "both"), default="both")
    p.add_argument(
        "--scenario",
        choices=("default", "push", "free", "all"),
        default="default",
        help="default: each case in its own scenario; all: every case in both",
    )
    p.add_argument("--case", action="append", choices=sorted(CASES), help="only these cases")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--piston",
        action="store_true",
        help="also inject every piston fault into a real insertion run (per robot)",
    )
    p.set_defaults(func=run)


def _plan(args: argparse.Namespace) -> list[tuple[str, str, str | None]]:
    robots = ("gantry", "iiwa") if args.robot == "both" else (args.robot,)
    cases = args.case or list(CASES)
    plan: list[tuple[str, str, str | None]] = []
    for robot in robots:
        for case in cases:
            own = CASES[case][1]
            if args.scenario == "default":
                scenarios: list[str | None] = [None]
            elif args.scenario == "all":
                scenarios = [s for s in ("push", "free") if case != "force_spike" or s == "push"]
            else:
                scenarios = (
                    [args.scenario] if case != "force_spike" or args.scenario == "push" else []
                )
            plan += [(robot, case, s if s != own else None) for s in scenarios]
    return plan


def run(args: argparse.Namespace) -> int:
    logging.getLogger("motiontree.safety").setLevel(logging.CRITICAL)  # the lines say it all
    survived = total = 0
    for robot, case, scenario in _plan(args):
        r = run_drill(case, robot=robot, scenario=scenario, seed=args.seed)  # type: ignore[arg-type]
        total += 1
        survived += r.survived
        print(r.line(), flush=True)
    if getattr(args, "piston", False):
        from motiontree.safety.faults import FAULTS
        from motiontree.tasks.piston.fault_runs import run_piston_fault

        robots = ("gantry", "iiwa") if args.robot == "both" else (args.robot,)
        for robot in robots:
            for kind in FAULTS:
                p = run_piston_fault(kind, robot=robot)
                total += 1
                survived += p.survived
                print(p.line(), flush=True)
    print(f"faults_survived={survived}/{total}")
    return 0 if survived == total else 1
