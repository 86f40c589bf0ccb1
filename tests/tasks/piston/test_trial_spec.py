"""TrialSpec: validation names the bad field (no simulator needed)."""

from __future__ import annotations

import pytest

from motiontree.tasks.piston import experiment
from motiontree.tasks.piston.errors import ExperimentSpecError
from motiontree.tasks.piston.trial_spec import ROBOTS, TrialSpec


@pytest.mark.parametrize(
    ("field", "kwargs"),
    [
        ("experiment", {"experiment": "D"}),
        ("robot", {"robot": "ur5"}),
        ("misalignment_mm", {"misalignment_mm": -1.0}),
        ("tick_hz", {"tick_hz": 0.0}),
        ("start_height_m", {"start_height_m": (0.1, 0.2)}),
        ("direction_deg", {"direction_deg": float("nan")}),
    ],
)
def test_bad_specs_name_the_field(field: str, kwargs: dict[str, object]) -> None:
    with pytest.raises(ExperimentSpecError) as e:
        TrialSpec(**kwargs).validate()  # type: ignore[arg-type]
    assert e.value.field == field


def test_the_defaults_are_valid_and_cover_both_robots() -> None:
    for robot in ROBOTS:
        TrialSpec(robot=robot).validate()
    assert set(ROBOTS) == {"iiwa", "gantry"}


def test_a_bad_fault_names_its_field() -> None:
    with pytest.raises(ExperimentSpecError) as e:
        TrialSpec(fault="meteor").validate()
    assert e.value.field == "fault"
    with pytest.raises(ExperimentSpecError) as e:
        TrialSpec(fault="estop", fault_at_s=-1.0).validate()
    assert e.value.field == "fault_at_s"


def test_experiment_still_exports_the_spec() -> None:
    assert experiment.TrialSpec is TrialSpec and experiment.ROBOTS is ROBOTS
