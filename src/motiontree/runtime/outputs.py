"""A run with its outputs: the MCAP recording, the plot, the JSON summary.

Used by ``motiontree run`` and ``motiontree demo``. Samples are collected every tree tick;
the recorder (when asked for) gets each one as it is made, so a crash loses at most the
recorder's flush interval.

With ``handle_signals`` (the CLI) Ctrl-C, SIGTERM or SIGUSR1 during the run is an e-stop:
the supervisor holds the robot, the run records the hold for
:data:`~motiontree.runtime.run.HOLD_AFTER_STOP_S` and ends with outcome ``stopped(estop)``,
and the recording is finished normally. A signal outside the run (while the file is opened
or the plot drawn) raises :class:`~motiontree.record.TerminationRequested` via
``terminate_gracefully``, and the recorder's context manager still writes the footer. A
second Ctrl-C raises ``KeyboardInterrupt`` (same clean close).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from motiontree.record.trace import TickSample
from motiontree.runtime.run import Run, RunResult, RunSpec


def run_with_outputs(
    spec: RunSpec | Run,
    *,
    record_path: str | Path | None = None,
    plot_path: str | Path | None = None,
    raw_replay: bool = True,
    handle_signals: bool = False,
    on_sample: Callable[[TickSample], None] | None = None,
) -> tuple[RunResult, list[TickSample], Run]:
    """Run ``spec``; write the recording / plot when paths are given. ``on_sample`` is
    called with each sample after it is kept (and recorded). ``raw_replay`` measures
    ``timing.raw_step_ratio`` by replaying the run's joint torques with raw ``mj_step``
    afterwards (:mod:`motiontree.sim.replay`); it costs about the physics time again."""
    run = spec if isinstance(spec, Run) else Run(spec)
    samples: list[TickSample] = []
    log = None
    if raw_replay:
        from motiontree.sim.replay import ControlLog

        log = ControlLog(run.scene, round(run.time_limit_s / run.robot.control_dt_s) + 1)
    kw: dict[str, Any] = {"handle_signals": handle_signals, "control_log": log}
    if record_path is None:
        result = run.run(on_sample=_keeper(samples, None, on_sample), **kw)
    else:
        from motiontree.record import McapRecorder, terminate_gracefully

        with terminate_gracefully(), McapRecorder(record_path, metadata=metadata(run)) as rec:
            result = run.run(on_sample=_keeper(samples, rec.write, on_sample), **kw)
    if plot_path is not None:
        plot(run, result, samples, plot_path)
    return result, samples, run


def metadata(run: Run) -> dict[str, str]:
    """The MCAP file's metadata record: what was run."""
    spec = run.spec
    return {
        "task": run.task.name,
        "task_file": str(run.task.file),
        "robot": run.robot_name,
        "variant": str(run.variant),
        "seed": str(spec.seed),
        "params": ", ".join(f"{k}={v}" for k, v in sorted(run.params.items())),
        "fault": f"{spec.fault} at {spec.fault_at_s:g} s" if spec.fault else "none",
    }


def _keeper(
    samples: list[TickSample],
    write: Callable[[TickSample], None] | None,
    on_sample: Callable[[TickSample], None] | None,
) -> Callable[[TickSample], None]:
    """The run's sample sink: keep, then record (``write``), then tell ``on_sample``."""

    def keep(sample: TickSample) -> None:
        samples.append(sample)
        if write is not None:
            write(sample)
        if on_sample is not None:
            on_sample(sample)

    return keep


def title(run: Run, result: RunResult) -> str:
    """The plot's title: what ran (the params set away from their defaults) and how it
    ended."""
    decls = run.task.params
    params = ", ".join(
        f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}"
        for k, v in run.params.items()
        if v is not None and (k not in decls or v != decls[k].default)
    )
    variant = f" {run.task.tree.variant_option} {run.variant}," if run.variant else ""
    return (
        f"{run.task.name}:{variant}{' ' + params + ',' if params else ''} {run.robot_name}, "
        f"seed {run.spec.seed}: {'success' if result.success else 'failure'}"
        + ("" if result.outcome == "ok" else f", {result.outcome}")
    )


def plot(run: Run, result: RunResult, samples: list[TickSample], path: str | Path) -> None:
    """The task's plot of the run (``report.plot``: ``fig8`` or ``press``)."""
    opts = dict(run.task.plot_options)
    if run.task.plot == "press":
        from motiontree.record.plot import plot_press

        target = opts.pop("force_param", None)
        if target is not None:
            opts["force_target_n"] = float(run.params.get(target) or 0.0)
        plot_press(samples, path, title=title(run, result), **opts)
        return
    from motiontree.record import plot_fig8

    limit = opts.pop("force_limit_param", None)
    if limit is not None:
        opts["force_limit_n"] = float(run.tree.blackboard.data.get(limit) or 0.0)
    plot_fig8(samples, path, title=title(run, result), **opts)
