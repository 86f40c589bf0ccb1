"""One tick of a run, as plain immutable data: what the tree did and what the robot felt.

A :class:`TickSample` is what a recorder writes and a plot reads. It carries the tree side
(node statuses, active skills, blackboard, superposed MotionConfig, conflicts), the robot side
(sensed pose and wrench, MG reference, the controller's target estimate) and, separately, the
harness-only ground truth that plots compare against but the controller never sees.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from motiontree.record.errors import SampleFormatError

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
Wrench = tuple[float, float, float, float, float, float]


def _empty() -> Mapping[str, Any]:
    return MappingProxyType({})


@dataclass(frozen=True, slots=True)
class TickSample:
    """Everything recorded at one tree tick, at simulation time ``t_s`` (seconds).

    Fields:
        t_s: simulation time of the tick in seconds.
        statuses: node path -> status name (``"RUNNING"``, ``"SUCCESS"``, ...).
        active: names of the skills RUNNING this tick (``("Align", "Push")``).
        blackboard: JSON-able snapshot of the blackboard.
        motion_config: JSON-able snapshot of the superposed MotionConfig.
        conflicts: descriptions of superposition conflicts found this tick.
        position: sensed tool position (m), world frame.
        quaternion: sensed tool orientation (w, x, y, z).
        wrench: sensed wrench, force (N) then torque (N m).
        reference_position: the motion generator's reference position (m).
        target_estimate: the controller's estimate of the target position (m).
        truth: harness-only ground truth, e.g. ``"error_to_true_target"`` (3 floats, m),
            ``"head_depth_m"``, ``"contact_force_n"``, ``"rod_angle_rad"``. For plots and
            evaluation only; never fed back to the controller.
        signals: the force signals the tree read this tick, per sensor object:
            ``{"ft_sensor": {"ForceZMean": 14.6, "WrenchNorm": 15.2, ...}}`` (docs/tasks.md,
            "Signals"); a non-finite reading is ``inf``.

    Example::

        s = TickSample(t_s=0.05, statuses={"root": "RUNNING"}, active=("Align",),
                       position=(0.5, 0.0, 0.3))
        assert TickSample.from_json_dict(s.to_json_dict()) == s

    Round trips are exact for every field; inside the free-form mappings (``blackboard``,
    ``motion_config``, ``truth``) tuples come back as lists, as JSON has no tuple.
    """

    t_s: float
    statuses: Mapping[str, str] = field(default_factory=_empty)
    active: tuple[str, ...] = ()
    blackboard: Mapping[str, Any] = field(default_factory=_empty)
    motion_config: Mapping[str, Any] = field(default_factory=_empty)
    conflicts: tuple[str, ...] = ()
    position: Vec3 = (0.0, 0.0, 0.0)
    quaternion: Quat = (1.0, 0.0, 0.0, 0.0)
    wrench: Wrench = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    reference_position: Vec3 = (0.0, 0.0, 0.0)
    target_estimate: Vec3 = (0.0, 0.0, 0.0)
    truth: Mapping[str, Any] = field(default_factory=_empty)
    signals: Mapping[str, Mapping[str, float]] = field(default_factory=_empty)

    def to_json_dict(self) -> dict[str, Any]:
        """Return a dict of plain JSON types (lists for tuples) that round-trips exactly."""
        return {
            "t_s": self.t_s,
            "statuses": dict(self.statuses),
            "active": list(self.active),
            "blackboard": _plain(self.blackboard),
            "motion_config": _plain(self.motion_config),
            "conflicts": list(self.conflicts),
            "position": list(self.position),
            "quaternion": list(self.quaternion),
            "wrench": list(self.wrench),
            "reference_position": list(self.reference_position),
            "target_estimate": list(self.target_estimate),
            "truth": _plain(self.truth),
            "signals": _plain(self.signals),
        }

    @classmethod
    def from_json_dict(cls, data: Mapping[str, Any], *, source: str = "<dict>") -> TickSample:
        """Build a sample from :meth:`to_json_dict` output, validating every field.

        Missing optional fields take their defaults; ``t_s`` is required. Raises
        :class:`SampleFormatError` naming ``source`` and the field on bad input.
        """
        if not isinstance(data, Mapping):
            raise SampleFormatError(source, "<root>", f"expected an object, got {_kind(data)}")
        if "t_s" not in data:
            raise SampleFormatError(source, "t_s", "missing")
        return cls(
            t_s=_number(data["t_s"], source, "t_s"),
            statuses=_str_map(data.get("statuses", {}), source, "statuses"),
            active=_str_tuple(data.get("active", []), source, "active"),
            blackboard=_obj(data.get("blackboard", {}), source, "blackboard"),
            motion_config=_obj(data.get("motion_config", {}), source, "motion_config"),
            conflicts=_str_tuple(data.get("conflicts", []), source, "conflicts"),
            position=_vec(data.get("position", [0.0] * 3), 3, source, "position"),  # type: ignore[arg-type]
            quaternion=_vec(data.get("quaternion", [1.0, 0.0, 0.0, 0.0]), 4, source, "quaternion"),  # type: ignore[arg-type]
            wrench=_vec(data.get("wrench", [0.0] * 6), 6, source, "wrench"),  # type: ignore[arg-type]
            reference_position=_vec(  # type: ignore[arg-type]
                data.get("reference_position", [0.0] * 3), 3, source, "reference_position"
            ),
            target_estimate=_vec(  # type: ignore[arg-type]
                data.get("target_estimate", [0.0] * 3), 3, source, "target_estimate"
            ),
            truth=_obj(data.get("truth", {}), source, "truth"),
            signals=_signals(data.get("signals", {}), source),
        )


def _signals(value: Any, source: str) -> dict[str, dict[str, float]]:
    if not isinstance(value, Mapping):
        raise SampleFormatError(source, "signals", f"expected an object, got {_kind(value)}")
    out: dict[str, dict[str, float]] = {}
    for sensor, props in value.items():
        if not isinstance(sensor, str) or not isinstance(props, Mapping):
            raise SampleFormatError(source, f"signals.{sensor}", "expected an object of numbers")
        out[sensor] = {
            str(k): _number(v, source, f"signals.{sensor}.{k}") for k, v in props.items()
        }
    return out


def _kind(value: object) -> str:
    return type(value).__name__


def _plain(value: Any) -> Any:
    """Deep-copy mappings to dicts and tuples to lists so ``json.dumps`` accepts them."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def _number(value: Any, source: str, name: str) -> float:
    # bool is an int subclass; a True where a time belongs is a bug upstream, not a 1.0.
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SampleFormatError(source, name, f"expected a number, got {_kind(value)}")
    return float(value)


def _vec(value: Any, n: int, source: str, name: str) -> tuple[float, ...]:
    if not isinstance(value, list | tuple) or len(value) != n:
        got = f"{len(value)} items" if isinstance(value, list | tuple) else _kind(value)
        raise SampleFormatError(source, name, f"expected {n} numbers, got {got}")
    return tuple(_number(v, source, f"{name}[{i}]") for i, v in enumerate(value))


def _str_tuple(value: Any, source: str, name: str) -> tuple[str, ...]:
    if not isinstance(value, list | tuple) or not all(isinstance(v, str) for v in value):
        raise SampleFormatError(source, name, "expected a list of strings")
    return tuple(value)


def _str_map(value: Any, source: str, name: str) -> Mapping[str, str]:
    if not isinstance(value, Mapping) or not all(
        isinstance(k, str) and isinstance(v, str) for k, v in value.items()
    ):
        raise SampleFormatError(source, name, "expected an object of string -> string")
    return dict(value)


def _obj(value: Any, source: str, name: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise SampleFormatError(source, name, f"expected an object, got {_kind(value)}")
    return dict(value)
