"""TickSample: the data contract between the run loop, the recorder and the plot."""

from __future__ import annotations

import dataclasses
import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.record.errors import SampleFormatError
from motiontree.record.trace import TickSample

from ._synthetic import experiment_b

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
names = st.text(min_size=1, max_size=12)
json_leaf = st.none() | st.booleans() | st.integers(-(10**6), 10**6) | finite | st.text(max_size=8)
json_obj = st.dictionaries(st.text(max_size=6), json_leaf, max_size=4)


@st.composite
def samples(draw: st.DrawFn) -> TickSample:
    return TickSample(
        t_s=draw(finite),
        statuses=draw(st.dictionaries(names, st.sampled_from(["RUNNING", "SUCCESS"]))),
        active=tuple(draw(st.lists(names, max_size=4))),
        blackboard=draw(json_obj),
        motion_config=draw(json_obj),
        conflicts=tuple(draw(st.lists(st.text(max_size=10), max_size=2))),
        position=draw(st.tuples(finite, finite, finite)),
        quaternion=draw(st.tuples(finite, finite, finite, finite)),
        wrench=draw(st.tuples(*[finite] * 6)),
        reference_position=draw(st.tuples(finite, finite, finite)),
        target_estimate=draw(st.tuples(finite, finite, finite)),
        truth=draw(json_obj),
        signals=draw(
            st.dictionaries(names, st.dictionaries(names, finite, max_size=3), max_size=2)
        ),
    )


@given(samples())
def test_json_round_trip_is_exact(sample: TickSample) -> None:
    text = json.dumps(sample.to_json_dict())
    assert TickSample.from_json_dict(json.loads(text)) == sample


def test_defaults_need_only_time() -> None:
    sample = TickSample.from_json_dict({"t_s": 1.5})
    assert sample.t_s == 1.5
    assert sample.quaternion == (1.0, 0.0, 0.0, 0.0)
    assert sample.wrench == (0.0,) * 6
    assert dict(sample.statuses) == {}


def test_tuples_inside_free_form_mappings_come_back_as_lists() -> None:
    sample = experiment_b(2)[1]
    back = TickSample.from_json_dict(json.loads(json.dumps(sample.to_json_dict())))
    assert back.truth["error_to_true_target"] == list(sample.truth["error_to_true_target"])


def test_sample_is_frozen() -> None:
    sample = TickSample(t_s=0.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sample.t_s = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("data", "field"),
    [
        ({}, "t_s"),
        ({"t_s": "0.1"}, "t_s"),
        ({"t_s": True}, "t_s"),
        ({"t_s": 0.0, "position": [1.0, 2.0]}, "position"),
        ({"t_s": 0.0, "wrench": [0.0] * 5 + ["x"]}, "wrench[5]"),
        ({"t_s": 0.0, "quaternion": "1 0 0 0"}, "quaternion"),
        ({"t_s": 0.0, "statuses": {"root": 3}}, "statuses"),
        ({"t_s": 0.0, "active": ["Push", 7]}, "active"),
        ({"t_s": 0.0, "truth": [1, 2, 3]}, "truth"),
    ],
)
def test_bad_fields_raise_typed_error_naming_source_and_field(
    data: dict[str, object], field: str
) -> None:
    with pytest.raises(SampleFormatError) as info:
        TickSample.from_json_dict(data, source="run.mcap#7")
    assert info.value.field == field
    assert info.value.source == "run.mcap#7"
    assert "run.mcap#7" in str(info.value)


def test_non_mapping_root_is_rejected() -> None:
    with pytest.raises(SampleFormatError, match="<root>"):
        TickSample.from_json_dict([1, 2])  # type: ignore[arg-type]


def test_signals_must_be_numbers_per_sensor() -> None:
    with pytest.raises(SampleFormatError) as err:
        TickSample.from_json_dict({"t_s": 0.0, "signals": {"ft": {"ForceZMean": "high"}}})
    assert err.value.field == "signals.ft.ForceZMean"
    with pytest.raises(SampleFormatError, match="expected an object"):
        TickSample.from_json_dict({"t_s": 0.0, "signals": [1, 2]})
