"""``motiontree run TASK``: one closed-loop run of a task in MuJoCo (docs/tasks.md).

TASK is a shipped task's name (``piston``, ``polish``) or a task file. The task's own params
become options (``--misalignment-mm 3`` for the piston's ``misalignment_mm``; also
``--set NAME=JSON``), and its variants too (``--experiment C`` for the piston's, also
``--variant C``); ``--param NAME=JSON`` sets a tree param, ``--scene NAME=JSON`` a scene
param. ``motiontree run TASK --task-help`` lists them.

With ``--json`` the last line printed is one JSON object: success, time_s, outcome ("ok" or
"stopped(<kind>)"), ended, failure_mode, skills, metrics, safety_events, ..., and every
wall-clock figure under ``timing`` (two runs of one spec print the same JSON outside it).

The loop runs under the safety supervisor (docs/safety.md): Ctrl-C / SIGTERM is an e-stop
(the robot holds, the recording is finished). ``--fault KIND --fault-at S`` injects a fault.
Exit status: 0 success, 1 failure, 2 bad input, 3 stopped by the safety layer.

``--serve`` shows the run live in a local web page (docs/monitor.md): the tree coloured by
status, the superposed MotionConfig, the task's plot as it happens, the safety events, an
e-stop. It prints the page's address (127.0.0.1, ``--port``; a per-run token in it) and
starts the run when a page has connected (or after ``--wait-s``, default 60 s).
``--foxglove`` serves the recording's channels live over the Foxglove WebSocket protocol
(``--foxglove-port``). A watched run is paced to ``--speed`` (1: real time; 0: as fast as
it goes).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from motiontree.runtime.task import TaskFileError
from motiontree.sim.errors import SimulationError
from motiontree.tree import TreeDefinitionError

WAIT_FOR_VIEWER_S = 60.0
"""How long a watched run waits for its first viewer before it starts anyway."""
SAFETY_STOP = 3
"""Exit status of a run the safety layer stopped (e-stop, fault)."""
BAD_INPUT = 2


def parse_assignments(items: list[str], what: str) -> dict[str, Any]:
    """``NAME=JSON`` items as a dict; :class:`TaskFileError` names a bad one.

    ``NaN`` / ``Infinity`` / ``1e999`` parse (as JSON's extensions do) and are refused by
    the declaration they are given for — a ParamSpec may allow them (``finite=False``)."""
    out: dict[str, Any] = {}
    for item in items:
        name, sep, raw = item.partition("=")
        if not sep or not name.isidentifier():
            raise TaskFileError(
                f"expected NAME=JSON, got {_short(item)}", file="<command line>", field=what
            )
        try:
            out[name] = json.loads(raw)
        except RecursionError:
            raise TaskFileError(
                "JSON nested too deeply", file="<command line>", field=f"{what}.{name}"
            ) from None
        except json.JSONDecodeError as e:
            # a bare word is a string (--set mode=fast); anything else that is no JSON is an error
            if raw.replace("_", "").replace("-", "").isalnum() and not raw[:1].isdigit():
                out[name] = raw
                continue
            raise TaskFileError(
                f"not JSON: {e.msg}: {_short(raw)}", file="<command line>", field=f"{what}.{name}"
            ) from None
        except ValueError:  # Python refuses int strings of > 4300 digits
            raise TaskFileError(
                f"a number of more than 4300 digits: {_short(raw)}",
                file="<command line>",
                field=f"{what}.{name}",
            ) from None
    return out


def _short(text: str) -> str:
    return repr(text) if len(text) <= 60 else f"{text[:30]!r}... ({len(text)} characters)"


def check_scene_assignments(given: dict[str, Any], declared: Any) -> None:
    """``--scene`` values: a number is finite, and a number where the task file declares
    one (the scene factory refuses them too, but without saying where the value came from;
    a task whose scene is built by a factory declares no names, so they are not checked
    here). :class:`TaskFileError` names ``scene.NAME``."""
    for name, value in given.items():
        fld = f"scene.{name}"
        default = declared.get(name)
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if (isinstance(default, int | float) and not isinstance(default, bool)) or number:
            if not number:
                raise TaskFileError(
                    f"expected a number, got {type(value).__name__} {_short(repr(value))}",
                    file="<command line>",
                    field=fld,
                )
            try:
                finite = math.isfinite(value)
            except OverflowError:  # an int beyond the float range
                finite = False
            if not finite:
                raise TaskFileError(
                    f"non-finite number {value!r} (NaN and inf are not allowed)",
                    file="<command line>",
                    field=fld,
                )


def add_run_arguments(p: argparse.ArgumentParser) -> None:
    """The options every run takes (``run``, ``demo``); a task adds its own."""
    p.add_argument("--robot", default=None, help="one of the task's robots (default: the task's)")
    p.add_argument("--variant", default=None, help="one of the task's variants")
    p.add_argument("--seed", type=int, default=1, help="seed of every random choice (default 1)")
    p.add_argument("--time-limit-s", type=float, default=None, help="simulated seconds")
    p.add_argument(
        "--tick-hz",
        type=float,
        default=None,
        help="eBT tick rate, a divisor of the 1 kHz control rate",
    )
    p.add_argument(
        "--set", action="append", default=[], metavar="NAME=JSON", help="a task param (repeatable)"
    )
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=JSON",
        help="a tree param, e.g. force_threshold_n=12 or base='{\"v_max\": 0.5}' (repeatable)",
    )
    p.add_argument(
        "--scene",
        action="append",
        default=[],
        metavar="NAME=JSON",
        help="a scene param, e.g. chamfer_width_m=0.0005 (repeatable)",
    )
    p.add_argument("--task-help", action="store_true", help="list the task's params and variants")
    p.add_argument(
        "--remove",
        action="append",
        metavar="BODY@S",
        help="take an environment body out of the physics at S seconds, e.g. table@8 "
        "(a disturbance of the world; repeatable)",
    )


def add_fault_arguments(p: argparse.ArgumentParser) -> None:
    from motiontree.safety.faults import FAULTS

    p.add_argument(
        "--fault",
        choices=tuple(FAULTS),
        default=None,
        help="inject this fault into the run (docs/safety.md, 'faults in a run')",
    )
    p.add_argument(
        "--fault-at",
        type=float,
        default=1.0,
        metavar="S",
        help="simulated time of the fault, s (default 1)",
    )


def parse_removals(items: list[str] | None) -> dict[str, float]:
    """``--remove BODY@S`` items as ``{body: time}`` (:class:`TaskFileError` naming the
    bad item)."""
    out: dict[str, float] = {}
    for item in items or []:
        body, sep, at = item.rpartition("@")
        try:
            t = float(at)
        except ValueError:
            t = math.nan
        if not sep or not body or not math.isfinite(t):
            raise TaskFileError(
                f"expected BODY@SECONDS (e.g. table@8.0), got {item!r}",
                file="<command line>",
                field="remove",
            )
        out[body] = t
    return out


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "run",
        help="run one task in simulation (a shipped task's name or a task file)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("task", help="piston, polish, or a task file")
    add_run_arguments(p)
    add_fault_arguments(p)
    p.add_argument("--plot", metavar="FILE.png", help="write the task's plot")
    p.add_argument("--record", metavar="FILE.mcap", help="write an MCAP recording")
    p.add_argument("--json", action="store_true", help="print the result as JSON last")
    add_monitor_arguments(p)
    p.set_defaults(func=handler, takes_task_options=True)


def add_monitor_arguments(p: argparse.ArgumentParser) -> None:
    """``--serve`` / ``--foxglove`` and their options (docs/monitor.md)."""
    g = p.add_argument_group("watching the run (docs/monitor.md)")
    g.add_argument("--serve", action="store_true", help="show the run live in a web page")
    g.add_argument("--port", type=int, default=0, help="the page's port (default 0: any free port)")
    g.add_argument(
        "--bind",
        default="127.0.0.1",
        metavar="ADDR",
        help="address to listen on (default 127.0.0.1; another needs --allow-remote)",
    )
    g.add_argument(
        "--allow-remote",
        action="store_true",
        help="allow --bind on an address other machines reach (anyone with the token "
        "can e-stop the run)",
    )
    g.add_argument(
        "--foxglove", action="store_true", help="serve the run live to Foxglove (WebSocket)"
    )
    g.add_argument(
        "--foxglove-port", type=int, default=8765, help="Foxglove WebSocket port (default 8765)"
    )
    g.add_argument(
        "--speed",
        type=float,
        default=1.0,
        help="pace of a watched run, simulated s per wall s (default 1: real time; 0: unpaced)",
    )
    g.add_argument(
        "--wait-s",
        type=float,
        default=WAIT_FOR_VIEWER_S,
        metavar="S",
        help="the run starts when a page connects (or a Foxglove client subscribes), or "
        f"after S s (default {WAIT_FOR_VIEWER_S:g}; 0: at once)",
    )


def _task_parser(task: Any) -> argparse.ArgumentParser:
    """The options a task adds: one per task param, and its variant option."""
    p = argparse.ArgumentParser(prog=f"motiontree run {task.name}", add_help=False)
    for name, d in task.params.items():
        kinds: dict[str, Any] = {
            "float": float,
            "int": int,
            "str": str,
            "bool": lambda v: v.lower() in ("1", "true", "yes"),
        }
        flag = "--" + name.replace("_", "-")
        p.add_argument(
            flag, dest=f"task_{name}", type=kinds[d.type], default=None, help=d.description
        )
    if task.tree.variants and task.tree.variant_option != "variant":
        p.add_argument(
            "--" + task.tree.variant_option.replace("_", "-"),
            dest="task_variant",
            choices=sorted(task.tree.variants),
            default=None,
        )
    return p


def task_help(task: Any) -> str:
    lines = [
        f"task {task.name}: {task.description}",
        f"  file: {task.file}",
        f"  robots: {', '.join(task.robots)} (default {task.default_robot})",
    ]
    if task.tree.variants:
        lines.append(
            f"  --{task.tree.variant_option.replace('_', '-')} / --variant: "
            f"{', '.join(task.tree.variants)} (default {task.tree.default_variant})"
        )
    for name, d in task.params.items():
        lines.append(
            f"  --{name.replace('_', '-')} ({d.type}, default {d.default!r}): {d.description}"
        )
    return "\n".join(lines)


def spec_from_args(args: argparse.Namespace, extra: list[str]) -> Any:
    """The :class:`~motiontree.runtime.RunSpec` of the command line (the task loaded to
    read its own options out of ``extra``)."""
    from motiontree.runtime import RunSpec, load_task, task_path

    task = load_task(task_path(args.task))
    if getattr(args, "task_help", False):
        print(task_help(task))
        raise SystemExit(0)
    targs, rest = _task_parser(task).parse_known_args(extra)
    if rest:
        raise TaskFileError(
            f"unknown option(s) {rest}; this task's: see --task-help",
            file="<command line>",
            field="options",
        )
    params = parse_assignments(args.set, "set")
    for name in task.params:
        v = getattr(targs, f"task_{name}", None)
        if v is not None:
            params[name] = v
    variant = getattr(targs, "task_variant", None) or args.variant
    scene = parse_assignments(args.scene, "scene")
    check_scene_assignments(scene, task.scene_params)
    return RunSpec(
        task=args.task,
        robot=args.robot,
        variant=variant,
        seed=args.seed,
        params=params,
        tree_params=parse_assignments(args.param, "param"),
        scene=scene,
        time_limit_s=args.time_limit_s,
        tick_hz=args.tick_hz,
        fault=getattr(args, "fault", None),
        fault_at_s=getattr(args, "fault_at", 1.0),
        remove_at_s=parse_removals(getattr(args, "remove", None)),
    ), task


def describe(result: Any) -> str:
    verdict = "SUCCESS" if result.success else "FAILURE"
    t = f"{result.time_s:.2f} s" if result.time_s is not None else "-"
    params = ", ".join(
        f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
        for k, v in result.params.items()
        if v is not None
    )
    variant = f" {result.variant}," if result.variant else ""
    return (
        f"{result.task}{variant} on {result.robot}, {params or 'defaults'}, "
        f"seed {result.spec['seed']}: "
        f"{verdict} (time {t}, ended {result.ended}, max force {result.max_force_n:.0f} N, "
        f"skills {', '.join(result.skills) or '-'})"
    )


def handler(args: argparse.Namespace) -> int:
    from motiontree.monitor.errors import MonitorError
    from motiontree.record import TerminationRequested
    from motiontree.runtime.outputs import run_with_outputs

    extra: list[str] = getattr(args, "task_options", [])
    try:
        spec, _ = spec_from_args(args, extra)
        if args.serve or args.foxglove:
            result = _watched(args, spec)
        else:
            result, _, _ = run_with_outputs(
                spec, record_path=args.record, plot_path=args.plot, handle_signals=True
            )
    except (TaskFileError, TreeDefinitionError, SimulationError, MonitorError) as e:
        print(f"motiontree run: {e}", file=sys.stderr)
        return BAD_INPUT
    except OSError as e:  # --record / --plot cannot be written (RecordingFileError included)
        print(f"motiontree run: cannot write an output: {e}", file=sys.stderr)
        return BAD_INPUT
    except (TerminationRequested, KeyboardInterrupt) as e:
        what = "interrupted" if isinstance(e, KeyboardInterrupt) else str(e) or "terminated"
        print(f"motiontree run: {what}; outputs closed", file=sys.stderr)
        return 130 if isinstance(e, KeyboardInterrupt) else 143
    print(describe(result))
    if "monitor_hub_offered" in result.timing:
        tm = result.timing
        print(
            f"monitor: {tm['monitor_hub_offered']:.0f} ticks handed over, dropped "
            f"{tm['monitor_hub_dropped']:.0f} in the hand-off, "
            f"{tm.get('monitor_page_dropped', 0.0):.0f} by slow pages; "
            f"{tm.get('monitor_refused', 0.0):.0f} requests refused"
        )
    tm = result.timing
    print(
        f"sim {result.sim_time_s:.2f} s in {tm['wall_time_s']:.2f} s wall: "
        f"{tm['real_time_factor']:.1f}x real time, raw_step_ratio {tm['raw_step_ratio']:.2f}"
    )
    if args.json:
        print(json.dumps(result.summary()))
    if result.outcome != "ok":
        first = result.safety_events[0] if result.safety_events else {"cause": "?", "t_s": 0.0}
        print(
            f"motiontree run: safety stop, {result.outcome} at t={first['t_s']:.3f} s: "
            f"{first['cause']} (robot held; "
            f"{'recording ' + str(args.record) + ' finished' if args.record else 'no recording'})",
            file=sys.stderr,
        )
        return SAFETY_STOP
    return 0 if result.success else 1


def _watched(args: argparse.Namespace, spec: Any) -> Any:
    """A run with ``--serve`` / ``--foxglove``: the monitor started before the run (its
    address printed), the run paced, the pages told how it ended."""
    from motiontree.monitor import LiveMonitor, MonitorOptions
    from motiontree.runtime import Run
    from motiontree.runtime.outputs import run_with_outputs

    if not (math.isfinite(args.wait_s) and args.wait_s >= 0):
        raise TaskFileError(
            f"must be a finite number >= 0, got {args.wait_s}",
            file="<command line>",
            field="wait-s",
        )
    options = MonitorOptions(
        serve=args.serve,
        port=args.port,
        bind=args.bind,
        allow_remote=args.allow_remote,
        foxglove=args.foxglove,
        foxglove_port=args.foxglove_port,
        speed=args.speed,
    )
    run = Run(spec)
    with LiveMonitor(run, options) as mon:
        if mon.url is not None:
            print(f"monitor: open {mon.url}", flush=True)
        if mon.foxglove is not None:
            print(f"monitor: Foxglove WebSocket at {mon.foxglove.url}", flush=True)
        if args.wait_s > 0 and not mon.wait_for_viewer(args.wait_s):
            print(f"monitor: no viewer after {args.wait_s:g} s; starting anyway", flush=True)
        result, _, _ = run_with_outputs(
            run,
            record_path=args.record,
            plot_path=args.plot,
            handle_signals=True,
            on_sample=mon.on_sample,
        )
        mon.finish(result)
    return result
