"""The robot interface: state in, reference out — the contract the MG and the tree code to.

Units: metres, seconds, newtons; quaternions are (w, x, y, z) and rotate tool → world.
The tool point (TCP) is the tool's declared centre point (the piston-head centre, the
polishing pad's centre). A backend steps its physics by one control period per
:meth:`Robot.step`, computing joint torques at 1 kHz from the latest :class:`Reference`.
This package knows no simulator: :mod:`motiontree.sim` implements the protocol in MuJoCo,
a real robot's driver would implement it on its fieldbus.

Example::

    robot = scene.robot          # any Robot
    s = robot.state()
    robot.command(Reference(position=s.position + [0, 0, 0.05], quaternion=s.quaternion))
    robot.step(1000)  # one second of simulated time
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motiontree._errors import TransportableError

Vec = NDArray[np.float64]


class RobotError(TransportableError):
    """Base of the errors of a robot backend (a simulator's or a driver's)."""


class ReferenceError(RobotError, ValueError):
    """A :class:`Reference` has the wrong shape or a non-finite value; names the field."""

    def __init__(self, field_name: str, reason: str) -> None:
        self.field = field_name
        self.reason = reason
        super().__init__(f"Reference: field '{field_name}': {reason}")


def _vec(name: str, value: ArrayLike, n: int) -> Vec:
    arr = np.array(value, dtype=float)
    if arr.shape != (n,):
        raise ReferenceError(name, f"needs {n} values, got shape {np.shape(value)}")
    # A NaN/inf (or an absurd 1e300) makes the plain-float sum non-finite. References are
    # built at 1 kHz, so the check avoids numpy's per-call overhead.
    if not math.isfinite(sum(arr.tolist())):
        raise ReferenceError(name, "contains a non-finite value")
    return arr


@dataclass(frozen=True, slots=True)
class RobotState:
    """What a real robot reports, once per control period.

    ``wrench`` is force (N) then torque (N m) that the ENVIRONMENT exerts on the tool,
    expressed at the tool point in the world frame, as measured by the flange
    force/torque sensor with the static weight of the held payload compensated: F_d of
    the MG's eq. (1). When the rod swings the sensor honestly sees its dynamics.
    """

    time_s: float
    position: Vec
    quaternion: Vec
    linear_velocity: Vec
    angular_velocity: Vec
    wrench: Vec

    @property
    def force(self) -> Vec:
        return self.wrench[:3]

    @property
    def torque(self) -> Vec:
        return self.wrench[3:]

    @property
    def force_norm_n(self) -> float:
        """The paper's WrenchNorm / ForceNorm condition input."""
        return float(np.linalg.norm(self.wrench[:3]))


def _frozen(values: list[float]) -> Vec:
    arr = np.array(values, dtype=float)
    arr.flags.writeable = False
    return arr


_UPRIGHT = _frozen([1.0, 0.0, 0.0, 0.0])
_ZERO3 = _frozen([0.0, 0.0, 0.0])


@dataclass(frozen=True, slots=True)
class Reference:
    """The pose and twist a backend tracks (from the MG at 1 kHz), world frame.

    Inputs are validated and copied; a bad one raises :class:`ReferenceError`.
    """

    position: Vec
    quaternion: Vec = field(default_factory=lambda: _UPRIGHT)
    linear_velocity: Vec = field(default_factory=lambda: _ZERO3)
    angular_velocity: Vec = field(default_factory=lambda: _ZERO3)

    def __post_init__(self) -> None:
        # The defaults are shared read-only arrays, so they need neither a copy nor a check
        # (a Reference is built at 1 kHz; every numpy call saved counts).
        object.__setattr__(self, "position", _vec("position", self.position, 3))
        if self.quaternion is not _UPRIGHT:
            self._set_quaternion()
        if self.linear_velocity is not _ZERO3:
            object.__setattr__(
                self, "linear_velocity", _vec("linear_velocity", self.linear_velocity, 3)
            )
        if self.angular_velocity is not _ZERO3:
            object.__setattr__(
                self, "angular_velocity", _vec("angular_velocity", self.angular_velocity, 3)
            )

    @classmethod
    def from_floats(
        cls,
        position: Sequence[float],
        quaternion: Sequence[float] = (1.0, 0.0, 0.0, 0.0),
        linear_velocity: Sequence[float] = (0.0, 0.0, 0.0),
        angular_velocity: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> Reference:
        """The same validated Reference from plain float sequences (what the MG emits).

        One allocation for all 13 values and one finiteness check on their sum, instead of
        four array copies and four checks: ~2.5 µs instead of ~5 µs (``np.asarray`` of four
        tuples + the constructor) per 1 kHz period. The same
        :class:`ReferenceError` (naming the field) for a wrong length or a non-finite
        value; the quaternion is normalised as in the constructor.
        """
        arr = np.array(
            reference_floats(position, quaternion, linear_velocity, angular_velocity), dtype=float
        )
        ref = object.__new__(cls)
        # a frozen dataclass: its own __init__ would re-validate; these are the same fields
        object.__setattr__(ref, "position", arr[0:3])
        object.__setattr__(ref, "quaternion", arr[3:7])
        object.__setattr__(ref, "linear_velocity", arr[7:10])
        object.__setattr__(ref, "angular_velocity", arr[10:13])
        return ref

    def _set_quaternion(self) -> None:
        q = _vec("quaternion", self.quaternion, 4)
        w, x, y, z = q.tolist()
        norm = math.sqrt(w * w + x * x + y * y + z * z)
        if norm < 1e-9:
            raise ReferenceError("quaternion", "has zero norm")
        if abs(norm - 1.0) > 1e-12:
            q /= norm
        object.__setattr__(self, "quaternion", q)


StateFloats = tuple[float, list[float], list[float], list[float], list[float]]
"""``(time_s, position[3], quaternion[4], twist[6], wrench[6])``: a state as plain floats
(the fast path of backends that offer ``state_floats()``)."""


def reference_floats(
    position: Sequence[float],
    quaternion: Sequence[float],
    linear_velocity: Sequence[float],
    angular_velocity: Sequence[float],
) -> tuple[float, ...]:
    """The 13 floats (position, unit quaternion, linear, angular velocity) of the
    :class:`Reference` these would build, checked as :meth:`Reference.from_floats` checks
    them: a wrong length or non-finite value raises :class:`ReferenceError` naming the
    field; the quaternion is normalised unless already unit to 1e-12.
    """
    try:
        ok = (
            len(position) == 3
            and len(quaternion) == 4
            and len(linear_velocity) == 3
            and len(angular_velocity) == 3
            and math.isfinite(
                sum(position) + sum(quaternion) + sum(linear_velocity) + sum(angular_velocity)
            )
        )
    except TypeError:
        ok = False
    if not ok:  # name the culprit with the constructor's per-field checks
        for name, value, n in (
            ("position", position, 3),
            ("quaternion", quaternion, 4),
            ("linear_velocity", linear_velocity, 3),
            ("angular_velocity", angular_velocity, 3),
        ):
            try:
                _vec(name, value, n)
            except ReferenceError:
                raise
            except (TypeError, ValueError) as e:
                raise ReferenceError(name, f"needs numbers: {e}") from None
    w, x, y, z = quaternion
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if norm < 1e-9:
        raise ReferenceError("quaternion", "has zero norm")
    if abs(norm - 1.0) > 1e-12:  # as the constructor: a unit quaternion is kept as is
        w, x, y, z = w / norm, x / norm, y / norm, z / norm
    return (*position, w, x, y, z, *linear_velocity, *angular_velocity)


@runtime_checkable
class Robot(Protocol):
    """A robot that tracks a Cartesian reference and reports its state (see module doc)."""

    control_dt_s: float

    def reset(self) -> None:
        """Return to the start configuration; time restarts at 0."""

    def state(self) -> RobotState:
        """The measured state now."""
        ...

    def command(self, ref: Reference) -> None:
        """Set the reference tracked from the next :meth:`step` on."""

    def step(self, n: int = 1) -> None:
        """Advance ``n`` control periods, applying the latest command."""
