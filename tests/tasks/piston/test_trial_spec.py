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


@pytest.mark.parametrize(
    ("scene", "field", "needle"),
    [
        ({"head_radius_m": "x"}, "scene.head_radius_m", "must be a number"),
        ({"n_segments": 64.5}, "scene.n_segments", "must be an integer"),
        ({"n_segments": True}, "scene.n_segments", "must be an integer"),
        ({"deck_center_m": [0.5, 0.0]}, "scene.deck_center_m", "3 numbers"),
        ({"contact": 0.1}, "scene.contact", "mapping of ContactParams fields"),
        ({"contact": {"friction": "x"}}, "scene.contact", "friction: must be a number"),
        ({"contact": {"fricton": 0.1}}, "scene.contact", "unknown ContactParams field"),
        ({"contact": {"multiccd": 1}}, "scene.contact", "multiccd: must be true or false"),
    ],
)
def test_a_scene_override_of_the_wrong_type_names_its_field(
    scene: dict[str, object], field: str, needle: str
) -> None:
    # these crashed in the simulator build (TypeError, AttributeError) or were reported as
    # "unknown scene parameter"
    with pytest.raises(ExperimentSpecError, match=needle) as e:
        TrialSpec(scene=scene).validate()
    assert e.value.field == field


def test_scene_overrides_of_the_right_types_are_valid() -> None:
    TrialSpec(
        scene={
            "chamfer_width_m": 0.0005,
            "n_segments": 96,
            "head_mass_kg": 1,  # an int is a number
            "deck_center_m": [0.5, 0.0, 0.25],
            "contact": {"friction": 0.1, "solimp": [0.9, 0.95, 0.001], "multiccd": False},
        }
    ).validate()
