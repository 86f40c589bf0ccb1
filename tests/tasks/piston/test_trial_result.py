"""TrialResult.summary: the JSON ``motiontree run --json`` prints (no simulator needed)."""

from __future__ import annotations

import json
from dataclasses import asdict

from motiontree.tasks.piston import experiment
from motiontree.tasks.piston.trial_result import TrialResult
from motiontree.tasks.piston.trial_spec import TrialSpec


def _result(**kw: object) -> TrialResult:
    fields: dict[str, object] = {
        "spec": asdict(TrialSpec()),
        "success": True,
        "time_s": 1.234567,
        "max_force_n": 80.123456,
        "max_force_tick_n": 10.0,
        "max_contact_force_n": 99.99999,
        "skills": ["Insert", "Align"],
        "activations": {"Insert": 1, "Align": 1},
        "sim_time_s": 1.7,
        "wall_time_s": 0.1,
        "real_time_factor": 17.0,
        "raw_step_ratio": 0.0,
        "loop_steps_per_s": 17000.0,
        "raw_steps_per_s": 0.0,
        "misalignment_m": (0.00212132, 0.00212132),
        "final_head_depth_m": 0.05,
        "rod_block_contact": False,
    }
    fields.update(kw)
    return TrialResult(**fields)  # type: ignore[arg-type]


def test_summary_rounds_the_measurements_and_is_json() -> None:
    d = _result(safety_events=[{"t_s": 1.000049, "kind": "estop", "cause": "x"}]).summary()
    assert d["time_s"] == 1.2346 and d["max_contact_force_n"] == 100.0
    assert d["misalignment_m"] == [0.002121, 0.002121]
    assert d["safety_events"] == [{"t_s": 1.0, "kind": "estop", "cause": "x"}]
    assert d["outcome"] == "ok" and d["max_over_force_periods"] == 0
    json.dumps(d)


def test_a_failure_keeps_time_none() -> None:
    assert _result(success=False, time_s=None).summary()["time_s"] is None


def test_experiment_still_exports_the_result() -> None:
    assert experiment.TrialResult is TrialResult
