"""A trial with its outputs: the MCAP recording, the Fig. 8 plot, the JSON summary.

Used by ``motiontree run piston`` and ``motiontree demo``. Samples are collected every tree
tick; the recorder (when asked for) gets each one as it is made, so a crash loses at most
the recorder's flush interval.

With ``handle_signals`` (the CLI) Ctrl-C, SIGTERM or SIGUSR1 during the trial is an e-stop:
the supervisor holds the robot, the run records the hold for
:data:`~motiontree.tasks.piston.experiment.HOLD_AFTER_STOP_S` and ends with outcome
``stopped(estop)``, and the recording is finished normally. A signal outside the trial
(while the file is opened or the plot drawn) raises
:class:`~motiontree.record.TerminationRequested` via ``terminate_gracefully``, and the
recorder's context manager still writes the footer. A second Ctrl-C raises
``KeyboardInterrupt`` (same clean close).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path
from typing import Any

from motiontree.record.trace import TickSample
from motiontree.tasks.piston.experiment import Trial, TrialResult, TrialSpec


def run_with_outputs(
    spec: TrialSpec,
    *,
    record_path: str | Path | None = None,
    plot_path: str | Path | None = None,
    scene_params: Any = None,
    raw_replay: bool = True,
    handle_signals: bool = False,
    on_sample: Callable[[TickSample], None] | None = None,
) -> tuple[TrialResult, list[TickSample]]:
    """Run ``spec``; write the recording / plot when paths are given. ``on_sample`` is
    called with each sample after it is kept (and recorded)."""
    trial = Trial(spec, scene_params=scene_params)
    samples: list[TickSample] = []
    run = functools.partial(trial.run, raw_replay=raw_replay, handle_signals=handle_signals)
    if record_path is None:
        result = run(on_sample=_keeper(samples, None, on_sample))
    else:
        from motiontree.record import McapRecorder, terminate_gracefully

        meta = _recording_metadata(spec)
        with terminate_gracefully(), McapRecorder(record_path, metadata=meta) as rec:
            result = run(on_sample=_keeper(samples, rec.write, on_sample))
    if plot_path is not None:
        _plot(trial, result, samples, plot_path)
    return result, samples


def _recording_metadata(spec: TrialSpec) -> dict[str, str]:
    """The MCAP file's metadata record: what was run."""
    return {
        "task": "piston",
        "experiment": spec.experiment,
        "robot": spec.robot,
        "seed": str(spec.seed),
        "misalignment_mm": str(spec.misalignment_mm),
        "fault": f"{spec.fault} at {spec.fault_at_s:g} s" if spec.fault else "none",
    }


def _keeper(
    samples: list[TickSample],
    write: Callable[[TickSample], None] | None,
    on_sample: Callable[[TickSample], None] | None,
) -> Callable[[TickSample], None]:
    """The trial's sample sink: keep, then record (``write``), then tell ``on_sample``."""

    def keep(sample: TickSample) -> None:
        samples.append(sample)
        if write is not None:
            write(sample)
        if on_sample is not None:
            on_sample(sample)

    return keep


def _plot(trial: Trial, result: TrialResult, samples: list[TickSample], path: str | Path) -> None:
    """The Fig. 8 plot of the run, titled with the spec and the outcome."""
    from motiontree.record import plot_fig8

    spec = trial.spec
    title = (
        f"experiment {spec.experiment}, {spec.misalignment_mm:g} mm, {spec.robot}, "
        f"seed {spec.seed}: {'success' if result.success else 'failure'}"
        + ("" if result.outcome == "ok" else f", {result.outcome}")
    )
    threshold = float(trial.tree.blackboard.data.get("force_threshold_n") or 10.0)
    plot_fig8(samples, path, title=title, force_limit_n=threshold)
