"""``motiontree run piston``: one insertion trial in MuJoCo (experiment A, B or C).

With ``--json`` the last line printed is one JSON object: success, time_s, max_force_n,
skills, sim_time_s, wall_time_s, real_time_factor, raw_step_ratio, outcome ("ok" or
"stopped(<kind>)"), safety_events ([{t_s, kind, cause}]), and more.

The loop runs under the safety supervisor (docs/safety.md): Ctrl-C / SIGTERM is an e-stop
(the robot holds, the recording is finished). ``--fault KIND --fault-at S`` injects a fault
into the run. Exit status: 0 success, 1 failure, 2 bad input, 3 stopped by the safety layer.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from motiontree.sim.errors import SimulationError
from motiontree.tasks.piston.errors import PistonTaskError
from motiontree.tree import TreeDefinitionError

TASKS = ("piston",)


def add_trial_arguments(p: argparse.ArgumentParser) -> None:
    """The trial options shared by ``run`` and ``demo``."""
    p.add_argument(
        "--experiment",
        choices=("A", "B", "C"),
        default="C",
        help="A = Branch 1, B = Branches 1+2, C = Branches 1+2+3 (default C)",
    )
    p.add_argument(
        "--misalignment-mm",
        type=float,
        default=3.0,
        help="error of the cylinder estimate, mm (default 3)",
    )
    p.add_argument(
        "--direction-deg",
        type=float,
        default=None,
        help="direction of the misalignment (default: drawn from the seed)",
    )
    p.add_argument("--seed", type=int, default=1, help="seed of every random choice")
    p.add_argument("--robot", choices=("iiwa", "gantry"), default="iiwa")
    p.add_argument("--time-limit-s", type=float, default=60.0, help="simulated seconds")
    p.add_argument(
        "--tick-hz",
        type=float,
        default=20.0,
        help="eBT tick rate, a divisor of the 1 kHz control rate",
    )
    add_param_argument(p)


def add_param_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=JSON",
        help="override a tree param of insert.yaml, e.g. force_threshold_n=12 or "
        "base='{\"v_max\": 0.5}' (repeatable)",
    )
    p.add_argument(
        "--scene",
        action="append",
        default=[],
        metavar="NAME=JSON",
        help="override a scene dimension (PistonSceneParams field), e.g. "
        "chamfer_width_m=0.0005 (repeatable)",
    )


def parse_params(items: list[str]) -> dict[str, Any]:
    """``NAME=JSON`` items as a dict; :class:`ExperimentSpecError` names a bad one."""
    from motiontree.tasks.piston.errors import ExperimentSpecError

    out: dict[str, Any] = {}
    for item in items:
        name, sep, raw = item.partition("=")
        if not sep or not name.isidentifier():
            raise ExperimentSpecError("param", f"expected NAME=JSON, got {item!r}")
        try:
            out[name] = json.loads(raw)
        except json.JSONDecodeError as e:
            raise ExperimentSpecError(f"param.{name}", f"not JSON: {e.msg}") from None
    return out


def spec_from_args(args: argparse.Namespace) -> Any:
    from motiontree.tasks.piston.experiment import TrialSpec

    return TrialSpec(
        experiment=args.experiment,
        misalignment_mm=args.misalignment_mm,
        direction_deg=args.direction_deg,
        seed=args.seed,
        robot=args.robot,
        time_limit_s=args.time_limit_s,
        tick_hz=args.tick_hz,
        tree_params=parse_params(args.param),
        scene=parse_params(args.scene),
        fault=getattr(args, "fault", None),
        fault_at_s=getattr(args, "fault_at", 1.0),
    )


def add_fault_arguments(p: argparse.ArgumentParser) -> None:
    from motiontree.tasks.piston.faults import PISTON_FAULTS

    p.add_argument(
        "--fault",
        choices=tuple(PISTON_FAULTS),
        default=None,
        help="inject this fault into the run (docs/safety.md, 'faults in a piston run')",
    )
    p.add_argument(
        "--fault-at",
        type=float,
        default=1.0,
        metavar="S",
        help="simulated time of the fault, s (default 1)",
    )


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "run",
        help="run one task trial in simulation",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("task", choices=TASKS, help="the task (piston)")
    add_trial_arguments(p)
    add_fault_arguments(p)
    p.add_argument("--plot", metavar="FILE.png", help="write a Fig. 8-style plot")
    p.add_argument("--record", metavar="FILE.mcap", help="write an MCAP recording")
    p.add_argument("--json", action="store_true", help="print the result as JSON last")
    p.set_defaults(func=handler)


SAFETY_STOP = 3
"""Exit status of a run the safety layer stopped (e-stop, fault)."""


def handler(args: argparse.Namespace) -> int:
    from motiontree.record import TerminationRequested
    from motiontree.tasks.piston.session import run_with_outputs

    try:
        spec = spec_from_args(args)
        spec.validate()
        result, _ = run_with_outputs(
            spec, record_path=args.record, plot_path=args.plot, handle_signals=True
        )
    except (PistonTaskError, TreeDefinitionError, SimulationError) as e:
        print(f"motiontree run: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # --record / --plot cannot be written (RecordingFileError included)
        print(f"motiontree run: cannot write an output: {e}", file=sys.stderr)
        return 2
    except (TerminationRequested, KeyboardInterrupt) as e:
        what = "interrupted" if isinstance(e, KeyboardInterrupt) else str(e) or "terminated"
        print(f"motiontree run: {what}; outputs closed", file=sys.stderr)
        return 130 if isinstance(e, KeyboardInterrupt) else 143
    s = result.summary()
    verdict = "SUCCESS" if result.success else "FAILURE"
    t = f"{result.time_s:.2f} s" if result.time_s is not None else "-"
    print(
        f"experiment {spec.experiment} on {spec.robot}, misalignment "
        f"{spec.misalignment_mm:g} mm, seed {spec.seed}: {verdict} (time {t}, max force "
        f"{result.max_force_n:.0f} N, skills {', '.join(result.skills)})"
    )
    print(
        f"sim {result.sim_time_s:.2f} s in {result.wall_time_s:.2f} s wall: "
        f"{result.real_time_factor:.1f}x real time, raw_step_ratio "
        f"{result.raw_step_ratio:.2f}"
    )
    if args.json:
        print(json.dumps(s))
    if result.outcome != "ok":
        first = result.safety_events[0] if result.safety_events else {"cause": "?", "t_s": t}
        print(
            f"motiontree run: safety stop, {result.outcome} at t={first['t_s']:.3f} s: "
            f"{first['cause']} (robot held; "
            f"{'recording ' + str(args.record) + ' finished' if args.record else 'no recording'})",
            file=sys.stderr,
        )
        return SAFETY_STOP
    return 0 if result.success else 1
