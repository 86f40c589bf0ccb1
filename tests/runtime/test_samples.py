"""Tick samples: JSON-able blackboard, readable conflicts, truth kept apart."""

from __future__ import annotations

import json

import pytest

from motiontree.motion import Conflict, MotionContribution
from motiontree.record.trace import TickSample
from motiontree.runtime.samples import blackboard_json, conflict_text


def test_blackboard_json_drops_the_controller_and_flattens_contributions() -> None:
    data = {
        "sink": object(),
        "force_threshold_n": 10.0,
        "nan": float("nan"),
        "contributions": [MotionContribution("Insert/Push", {"c_F3": -80.0})],
        "base": {"v_max": 0.5},
        "target": "target",
    }
    out = blackboard_json(data)
    assert "sink" not in out and out["nan"] is None
    assert out["contributions"] == [{"source": "Insert/Push", "fields": {"c_F3": -80.0}}]
    json.dumps(out)  # plain JSON


def test_conflict_text_names_field_sources_and_verdict() -> None:
    c = Conflict("k_3", ("a/Push", "b/Lift"), (0.0, 900.0), "b/Lift")
    assert conflict_text(c) == "k_3: a/Push, b/Lift (b/Lift wins)"
    same = Conflict("k_3", ("a/Align", "a/Push"), (0.0, 0.0), "a/Push")
    assert conflict_text(same).endswith("(agrees)")


def test_samples_of_a_run_carry_truth_separately() -> None:
    from motiontree.runtime import Run, RunSpec

    samples: list[TickSample] = []
    Run(
        RunSpec(
            task="piston",
            variant="C",
            params={"misalignment_mm": 2.0, "direction_deg": 0.0},
            seed=0,
            robot="gantry",
            time_limit_s=0.2,
        )
    ).run(on_sample=samples.append)
    s = samples[0]
    assert s.t_s == 0.0 and s.active == ("Insert", "Align")
    assert s.target_estimate != tuple(s.truth["error_to_true_target"])
    # the estimate is 2 mm off on x: error to the TRUE target differs from error to estimate
    err_est = s.position[0] - s.target_estimate[0]
    assert s.truth["error_to_true_target"][0] == pytest.approx(err_est - 0.002, abs=1e-9)
    assert json.dumps(s.to_json_dict())
