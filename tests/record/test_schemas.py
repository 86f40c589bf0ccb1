"""Topic messages: valid strict JSON matching their JSON Schemas, and back to samples exactly."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.record.errors import SampleFormatError
from motiontree.record.schemas import (
    SCHEMAS,
    TOPIC_CONFIG,
    TOPIC_STATE,
    TOPIC_TOOL_POSE,
    TOPIC_TRUTH,
    TOPICS,
    encode_json,
    finite_or_tag,
    messages_to_sample,
    sample_to_messages,
)
from motiontree.record.trace import TickSample

from ._synthetic import experiment_b

any_float = st.floats(width=64)  # NaN and +-inf included: faulty sensors produce them


def _strict_loads(data: bytes) -> Any:
    def reject(token: str) -> None:
        raise AssertionError(f"non-standard JSON token {token}")

    return json.loads(data, parse_constant=reject)


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


@given(
    wrench=st.tuples(*[any_float] * 6),
    position=st.tuples(any_float, any_float, any_float),
    quaternion=st.tuples(any_float, any_float, any_float, any_float),
)
def test_non_finite_values_survive_as_standard_json(
    wrench: tuple[float, ...], position: tuple[float, ...], quaternion: tuple[float, ...]
) -> None:
    sample = TickSample(t_s=1.0, wrench=wrench, position=position, quaternion=quaternion)  # type: ignore[arg-type]
    decoded = {
        topic: _strict_loads(encode_json(message, "test", topic))
        for topic, message in sample_to_messages(sample).items()
    }
    back = messages_to_sample(decoded, "test")
    for got, want in [
        (back.wrench, wrench),
        (back.position, position),
        (back.quaternion, quaternion),
    ]:
        assert all(_same(g, w) for g, w in zip(got, want, strict=True))


def test_every_topic_message_validates_against_its_schema() -> None:
    jsonschema = pytest.importorskip("jsonschema")
    sample = experiment_b(120)[110]
    nan_sample = TickSample(t_s=2.0, wrench=(math.nan, math.inf, -math.inf, 0.0, 0.0, 0.0))
    for s in (sample, nan_sample):
        for topic, message in sample_to_messages(s).items():
            name, schema = SCHEMAS[topic]
            jsonschema.validate(_strict_loads(encode_json(message, "t", topic)), schema)
            assert name


def test_topics_and_foxglove_pose_layout() -> None:
    messages = sample_to_messages(TickSample(t_s=2.25, quaternion=(0.5, 0.1, 0.2, 0.3)))
    assert set(TOPICS) <= set(messages)
    pose = messages[TOPIC_TOOL_POSE]
    assert pose["timestamp"] == {"sec": 2, "nsec": 250_000_000}
    # Foxglove orders quaternions x, y, z, w; ours are w, x, y, z.
    assert pose["pose"]["orientation"] == {"x": 0.1, "y": 0.2, "z": 0.3, "w": 0.5}
    assert SCHEMAS[TOPIC_TOOL_POSE][0] == "foxglove.PoseInFrame"
    assert messages[TOPIC_TRUTH]["ground_truth"] is True
    assert messages[TOPIC_STATE]["wrench"]["force"] == {"x": 0.0, "y": 0.0, "z": 0.0}


def test_foxglove_timestamp_nsec_stays_below_one_second() -> None:
    # Foxglove's Time needs 0 <= nsec < 1e9; a time accumulated tick by tick can sit a hair
    # below a whole second (0.001 added 2000 times is 1.9999999999998905).
    t_s = 0.0
    for _ in range(2000):
        t_s += 0.001
    assert t_s < 2.0
    stamp = sample_to_messages(TickSample(t_s=t_s))[TOPIC_TOOL_POSE]["timestamp"]
    assert 0 <= stamp["nsec"] < 1_000_000_000
    # the same instant as the message's log_time (round(t_s * 1e9) ns)
    assert stamp["sec"] * 1_000_000_000 + stamp["nsec"] == round(t_s * 1e9)


def test_numpy_values_in_free_form_mappings_are_encoded() -> None:
    sample = TickSample(
        t_s=0.0, blackboard={"k": np.array([1.0, np.nan])}, motion_config={"v": np.float32(2.5)}
    )
    data = _strict_loads(encode_json(sample_to_messages(sample)[TOPIC_CONFIG], "t", TOPIC_CONFIG))
    assert data["blackboard"]["k"] == [1.0, "NaN"]
    assert data["motion_config"]["v"] == 2.5


def test_unencodable_value_names_source_and_topic() -> None:
    sample = TickSample(t_s=0.0, blackboard={"obj": object()})
    with pytest.raises(SampleFormatError) as info:
        encode_json(sample_to_messages(sample)[TOPIC_CONFIG], "run.mcap#3", TOPIC_CONFIG)
    assert info.value.source == "run.mcap#3"
    assert info.value.field == TOPIC_CONFIG


def test_finite_or_tag_recurses() -> None:
    assert finite_or_tag({"a": [math.inf, (1.0, -math.inf)], "b": math.nan}) == {
        "a": ["Infinity", [1.0, "-Infinity"]],
        "b": "NaN",
    }


def test_missing_topic_or_bad_state_is_a_typed_error() -> None:
    messages = sample_to_messages(TickSample(t_s=0.0))
    partial = {k: v for k, v in messages.items() if k != TOPIC_TRUTH}
    with pytest.raises(SampleFormatError, match=TOPIC_TRUTH):
        messages_to_sample(partial, "f#0")
    broken = dict(messages)
    broken[TOPIC_STATE] = {**messages[TOPIC_STATE], "target_estimate": {"x": 1.0}}
    with pytest.raises(SampleFormatError, match="target_estimate"):
        messages_to_sample(broken, "f#0")
    broken[TOPIC_STATE] = {**messages[TOPIC_STATE], "pose": {"position": {}, "orientation": {}}}
    with pytest.raises(SampleFormatError, match="orientation"):
        messages_to_sample(broken, "f#0")
