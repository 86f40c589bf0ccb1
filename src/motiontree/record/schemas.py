"""The MCAP topics of a motiontree recording, their JSON Schemas, and sample <-> message codecs.

One :class:`~motiontree.record.trace.TickSample` becomes one JSON message on each of
:data:`TOPICS`, all with the same ``log_time`` (simulation time in ns) and ``sequence`` (tick
index), so a reader can put the sample back together and Foxglove can plot each field.

JSON has no NaN or infinity, yet a faulty sensor produces them (issue 6). Like the proto3 JSON
mapping, we write them as the strings ``"NaN"``, ``"Infinity"`` and ``"-Infinity"``; the typed
vector fields read back as floats, the free-form mappings keep the strings (``float()`` accepts
them).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any, Final

from motiontree.record.errors import SampleFormatError
from motiontree.record.trace import TickSample

TOPIC_STATUS: Final = "/tree/status"
TOPIC_CONFIG: Final = "/motion/config"
TOPIC_STATE: Final = "/robot/state"
TOPIC_TRUTH: Final = "/truth"
TOPIC_TOOL_POSE: Final = "/robot/tool_pose"
# Name of the file-level metadata record holding the recorder's ``metadata=`` mapping.
METADATA_NAME: Final = "motiontree"
# The topics one sample is split into, in the order they are written.
TOPICS: Final = (TOPIC_STATUS, TOPIC_CONFIG, TOPIC_STATE, TOPIC_TRUTH)

_NONFINITE: Final = ("NaN", "Infinity", "-Infinity")
_NUMBER: Final[dict[str, Any]] = {"anyOf": [{"type": "number"}, {"enum": list(_NONFINITE)}]}
_T_S: Final[dict[str, Any]] = {"type": "number", "description": "simulation time, s"}


def _xyz(description: str) -> dict[str, Any]:
    return {
        "type": "object",
        "description": description,
        "properties": {"x": _NUMBER, "y": _NUMBER, "z": _NUMBER},
        "required": ["x", "y", "z"],
    }


def _quat() -> dict[str, Any]:
    return {
        "type": "object",
        "description": "orientation quaternion (Foxglove order x, y, z, w)",
        "properties": {"x": _NUMBER, "y": _NUMBER, "z": _NUMBER, "w": _NUMBER},
        "required": ["x", "y", "z", "w"],
    }


def _schema(title: str, properties: dict[str, Any]) -> dict[str, Any]:
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        "type": "object",
        "properties": {"t_s": _T_S, **properties},
        "required": ["t_s", *properties],
    }


_STRINGS: Final = {"type": "array", "items": {"type": "string"}}
_OBJECT: Final = {"type": "object"}

# (schema name, JSON Schema) per topic; names are stable identifiers for tools.
SCHEMAS: Final[dict[str, tuple[str, dict[str, Any]]]] = {
    TOPIC_STATUS: (
        "motiontree.TreeStatus",
        _schema(
            "Status of every tree node and the skills active this tick",
            {
                "statuses": {
                    "type": "object",
                    "description": "node path -> status name",
                    "additionalProperties": {"type": "string"},
                },
                "active": {**_STRINGS, "description": "skills RUNNING this tick"},
            },
        ),
    ),
    TOPIC_CONFIG: (
        "motiontree.MotionConfigTick",
        _schema(
            "Superposed MotionConfig, its conflicts, and the blackboard",
            {"motion_config": _OBJECT, "conflicts": _STRINGS, "blackboard": _OBJECT},
        ),
    ),
    TOPIC_STATE: (
        "motiontree.RobotState",
        _schema(
            "Sensed tool pose and wrench, motion-generator reference, target estimate (SI)",
            {
                "pose": {
                    "type": "object",
                    "properties": {"position": _xyz("tool position, m"), "orientation": _quat()},
                    "required": ["position", "orientation"],
                },
                "wrench": {
                    "type": "object",
                    "properties": {"force": _xyz("force, N"), "torque": _xyz("torque, N m")},
                    "required": ["force", "torque"],
                },
                "reference_position": _xyz("motion-generator reference position, m"),
                "target_estimate": _xyz("controller's target estimate, m"),
                "signals": {
                    "type": "object",
                    "description": "the force signals the tree read this tick: sensor object "
                    "-> property (WrenchNorm, ForceZMean, ...) -> value, N",
                    "additionalProperties": {"type": "object", "additionalProperties": _NUMBER},
                },
            },
        ),
    ),
    TOPIC_TRUTH: (
        "motiontree.GroundTruth",
        _schema(
            "GROUND TRUTH from the simulation harness; never seen by the controller",
            {"ground_truth": {"const": True}, "truth": _OBJECT},
        ),
    ),
    # Standard Foxglove schema so the 3D panel shows the tool pose without configuration.
    TOPIC_TOOL_POSE: (
        "foxglove.PoseInFrame",
        {
            "title": "foxglove.PoseInFrame",
            "type": "object",
            "properties": {
                "timestamp": {
                    "type": "object",
                    "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}},
                },
                "frame_id": {"type": "string"},
                "pose": {
                    "type": "object",
                    "properties": {"position": _xyz("m"), "orientation": _quat()},
                },
            },
        },
    ),
}

CHANNEL_METADATA: Final[dict[str, dict[str, str]]] = {
    TOPIC_TRUTH: {
        "ground_truth": "true",
        "note": "harness-only ground truth for plots; never fed back to the controller",
    },
}


def encode_json(message: Mapping[str, Any], source: str, topic: str) -> bytes:
    """Serialize one message as compact, standard JSON (non-finite floats tagged as strings).

    NumPy arrays and scalars become lists / numbers. Raises :class:`SampleFormatError` naming
    ``source`` and ``topic`` when a value is not JSON-able.
    """
    try:
        try:
            text = _dumps(message)
        except ValueError:
            # A NaN or inf somewhere (a faulty sensor): tag them. Only then do we pay for the
            # recursive walk; the common case stays in the C encoder.
            text = _dumps(finite_or_tag(message))
    except (TypeError, ValueError, RecursionError) as exc:
        raise SampleFormatError(source, topic, f"not JSON-able: {exc}") from exc
    return text.encode("utf-8")


def _dumps(message: Any) -> str:
    return json.dumps(message, allow_nan=False, separators=(",", ":"), default=_to_plain)


def _to_plain(value: Any) -> Any:
    # Mappings that are not dicts (MappingProxyType ...) and NumPy arrays / scalars reach us
    # from the tree, the MG and the simulator.
    if isinstance(value, Mapping):
        return {str(k): v for k, v in value.items()}
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return finite_or_tag(tolist())
    raise TypeError(f"{type(value).__name__} is not JSON-able")


def finite_or_tag(value: Any) -> Any:
    """Replace non-finite floats anywhere inside ``value`` by their proto3-JSON string."""
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("Infinity" if value > 0 else "-Infinity")
    if isinstance(value, Mapping):
        return {str(k): finite_or_tag(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [finite_or_tag(v) for v in value]
    return value


def _untag(value: Any) -> Any:
    return float(value) if isinstance(value, str) and value in _NONFINITE else value


def _xyz_msg(v: tuple[float, ...]) -> dict[str, Any]:
    return {"x": v[0], "y": v[1], "z": v[2]}


def _xyz_list(msg: Any, source: str, name: str) -> list[Any]:
    if not isinstance(msg, Mapping) or not all(k in msg for k in "xyz"):
        raise SampleFormatError(source, name, "expected an object with x, y, z")
    return [_untag(msg[k]) for k in "xyz"]


def sample_to_messages(sample: TickSample) -> dict[str, dict[str, Any]]:
    """Split a sample into one message per topic in :data:`TOPICS` (+ tool pose).

    The free-form mappings are passed through as they are; :func:`encode_json` makes them
    JSON.
    """
    w, x, y, z = sample.quaternion
    orientation = {"x": x, "y": y, "z": z, "w": w}
    position = _xyz_msg(sample.position)
    t_s = sample.t_s
    # Split the log time (ns), not t_s itself: a t_s a hair below a whole second would
    # otherwise round to nsec = 1e9, which Foxglove's Time (0 <= nsec < 1e9) rejects.
    sec, nsec = divmod(round(t_s * 1e9), 1_000_000_000)
    return {
        TOPIC_STATUS: {
            "t_s": t_s,
            "statuses": dict(sample.statuses),
            "active": list(sample.active),
        },
        TOPIC_CONFIG: {
            "t_s": t_s,
            "motion_config": sample.motion_config,
            "conflicts": list(sample.conflicts),
            "blackboard": sample.blackboard,
        },
        TOPIC_STATE: {
            "t_s": t_s,
            "pose": {"position": position, "orientation": orientation},
            "wrench": {"force": _xyz_msg(sample.wrench[:3]), "torque": _xyz_msg(sample.wrench[3:])},
            "reference_position": _xyz_msg(sample.reference_position),
            "target_estimate": _xyz_msg(sample.target_estimate),
            "signals": sample.signals,
        },
        TOPIC_TRUTH: {"t_s": t_s, "ground_truth": True, "truth": sample.truth},
        TOPIC_TOOL_POSE: {
            "timestamp": {"sec": sec, "nsec": nsec},
            "frame_id": "world",
            "pose": {"position": position, "orientation": orientation},
        },
    }


def messages_to_sample(messages: Mapping[str, Mapping[str, Any]], source: str) -> TickSample:
    """Rebuild a sample from its decoded messages on :data:`TOPICS`; validates every field."""
    for topic in TOPICS:
        if topic not in messages:
            raise SampleFormatError(source, topic, "message missing")
    status = messages[TOPIC_STATUS]
    config = messages[TOPIC_CONFIG]
    state = messages[TOPIC_STATE]
    pose = state.get("pose", {})
    wrench = state.get("wrench", {})
    if not isinstance(pose, Mapping) or not isinstance(wrench, Mapping):
        raise SampleFormatError(source, TOPIC_STATE, "expected pose and wrench objects")
    q = pose.get("orientation")
    if not isinstance(q, Mapping) or not all(k in q for k in "wxyz"):
        raise SampleFormatError(source, "pose.orientation", "expected an object with x, y, z, w")
    return TickSample.from_json_dict(
        {
            "t_s": status.get("t_s"),
            "statuses": status.get("statuses", {}),
            "active": status.get("active", []),
            "blackboard": config.get("blackboard", {}),
            "motion_config": config.get("motion_config", {}),
            "conflicts": config.get("conflicts", []),
            "position": _xyz_list(pose.get("position"), source, "pose.position"),
            "quaternion": [_untag(q[k]) for k in "wxyz"],
            "wrench": _xyz_list(wrench.get("force"), source, "wrench.force")
            + _xyz_list(wrench.get("torque"), source, "wrench.torque"),
            "reference_position": _xyz_list(
                state.get("reference_position"), source, "reference_position"
            ),
            "target_estimate": _xyz_list(state.get("target_estimate"), source, "target_estimate"),
            "truth": messages[TOPIC_TRUTH].get("truth", {}),
            "signals": _untag_signals(state.get("signals", {})),
        },
        source=source,
    )


def _untag_signals(value: Any) -> Any:
    if not isinstance(value, Mapping):
        return value  # TickSample.from_json_dict names the bad field
    return {
        k: {p: _untag(v) for p, v in props.items()} if isinstance(props, Mapping) else props
        for k, props in value.items()
    }
