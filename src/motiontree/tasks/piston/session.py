"""A trial with its outputs: the MCAP recording, the Fig. 8 plot, the JSON summary.

Used by ``motiontree run piston`` and ``motiontree demo``. Samples are collected every tree
tick; the recorder (when asked for) gets each one as it is made, so a crash loses at most
the recorder's flush interval.
"""

from __future__ import annotations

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
) -> tuple[TrialResult, list[TickSample]]:
    """Run ``spec``; write the recording / plot when paths are given."""
    trial = Trial(spec, scene_params=scene_params)
    samples: list[TickSample] = []
    if record_path is None:
        result = trial.run(on_sample=samples.append, raw_replay=raw_replay)
    else:
        from motiontree.record import McapRecorder, terminate_gracefully

        meta = {
            "task": "piston",
            "experiment": spec.experiment,
            "robot": spec.robot,
            "seed": str(spec.seed),
            "misalignment_mm": str(spec.misalignment_mm),
        }
        with terminate_gracefully(), McapRecorder(record_path, metadata=meta) as rec:

            def sink(sample: TickSample) -> None:
                samples.append(sample)
                rec.write(sample)

            result = trial.run(on_sample=sink, raw_replay=raw_replay)
    if plot_path is not None:
        from motiontree.record import plot_fig8

        title = (
            f"experiment {spec.experiment}, {spec.misalignment_mm:g} mm, {spec.robot}, "
            f"seed {spec.seed}: {'success' if result.success else 'failure'}"
        )
        threshold = float(trial.tree.blackboard.data.get("force_threshold_n") or 10.0)
        plot_fig8(samples, plot_path, title=title, force_limit_n=threshold)
    return result, samples
