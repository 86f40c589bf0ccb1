"""MotionConfig: the Table I parameters of the motion generator as plain immutable data.

Every vector is in the task frame; quaternions are ``(w, x, y, z)``; SI units throughout.
Axis numbers follow the paper (1, 2, 3 = x, y, z of the task frame).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from motiontree.motion.errors import MotionConfigError

if TYPE_CHECKING:
    from motiontree.motion.check import Issue
    from motiontree.motion.platform import Platform

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]

# Defaults for a KUKA iiwa holding a ~1 kg piston (see docs/motion.md for the reasoning):
# F_max = m·a_max/2 = 10·30/2 = 150 N covers an 80 N push + 10 N shake + weight with margin;
# b = m·a_max/(2·v_max) = 750 N·s/m, so the over-damped bound b²/4m is 14 062 N/m and the
# default stiffness 2000 N/m sits at damping ratio ≈ 2.7.
DEFAULT_STIFFNESS_N_PER_M = 2000.0
DEFAULT_V_MAX_M_PER_S = 0.2
DEFAULT_A_MAX_M_PER_S2 = 30.0
# Rotation with the default inertia 0.5 kg·m²: T_max = 10 N·m, b_r = 20 N·m·s/rad,
# bound b_r²/4I = 200 N·m/rad, default κ = 30 N·m/rad (damping ratio ≈ 2.6).
DEFAULT_STIFFNESS_NM_PER_RAD = 30.0
DEFAULT_OMEGA_MAX_RAD_PER_S = 0.5
DEFAULT_ALPHA_MAX_RAD_PER_S2 = 40.0

ZERO3: Vec3 = (0.0, 0.0, 0.0)
IDENTITY_Q: Quat = (1.0, 0.0, 0.0, 0.0)


def as_float(source: str, name: str, value: Any) -> float:
    """Return ``value`` as a finite float or raise MotionConfigError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        try:
            import numpy as np  # numpy scalars are accepted, nothing else

            if isinstance(value, np.generic) and np.isrealobj(value) and value.ndim == 0:
                value = float(value)
            else:
                raise TypeError
        except TypeError:
            raise MotionConfigError(
                source, name, f"expected a number, got {_kind(value)} {_shown(value)}"
            ) from None
    try:
        out = float(value)
    except OverflowError:  # an int beyond the float range (e.g. 10**400 from a YAML file)
        raise MotionConfigError(source, name, "number beyond the float range") from None
    if not math.isfinite(out):
        raise MotionConfigError(source, name, f"must be finite, got {out}")
    return out


def _kind(value: Any) -> str:
    """The kind of a value for messages: ``list`` / ``mapping`` for any list or dict (the
    loaders' line-keeping subclasses included), else its type's name."""
    if isinstance(value, list | tuple):
        return "list"
    if isinstance(value, dict):
        return "mapping"
    return type(value).__name__


def _shown(value: Any) -> str:
    """``repr(value)``, shortened for messages (a 5000-character string is not quoted whole)."""
    text = repr(list(value) if isinstance(value, tuple) else value)
    return text if len(text) <= 60 else f"{text[:40]}... ({len(text)} characters)"


def as_vector(source: str, name: str, value: Any, size: int) -> tuple[float, ...]:
    """Return ``value`` as a tuple of ``size`` finite floats or raise MotionConfigError."""
    if isinstance(value, str | bytes) or not hasattr(value, "__len__"):
        raise MotionConfigError(source, name, f"expected {size} numbers, got {_shown(value)}")
    items = list(value.tolist() if hasattr(value, "tolist") else value)
    if len(items) != size:
        raise MotionConfigError(source, name, f"expected {size} numbers, got {len(items)}")
    return tuple(as_float(source, f"{name}[{i}]", v) for i, v in enumerate(items))


def as_quaternion(source: str, name: str, value: Any) -> Quat:
    """Return a unit quaternion (w, x, y, z); rejects the zero quaternion."""
    w, x, y, z = as_vector(source, name, value, 4)
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if norm < 1e-9:
        raise MotionConfigError(source, name, "quaternion (w, x, y, z) has zero norm")
    if abs(norm - 1.0) > 1e-3:
        raise MotionConfigError(
            source, name, f"quaternion (w, x, y, z) must be unit, norm is {norm:.6g}"
        )
    return (w / norm, x / norm, y / norm, z / norm)


def require_non_negative(source: str, name: str, value: float) -> float:
    if value < 0.0:
        raise MotionConfigError(source, name, f"must be >= 0, got {value}")
    return value


def require_positive(source: str, name: str, value: float) -> float:
    """A limit (v_max, a_max, ...) of a motion someone *wrote*: zero allows no motion, and
    its derived damping b = m·a_max/(2·v_max) is infinite."""
    if value <= 0.0:
        raise MotionConfigError(source, name, f"must be > 0, got {value}")
    return value


@dataclass(frozen=True, slots=True)
class Sinusoid:
    """One excitation term ``amplitude·sin(2π·frequency_hz·t + phase_rad)`` on one axis.

    Terms from different contributions are kept apart and summed (eq. (5) per term), so
    two sinusoids on one axis keep their own frequencies. ``axis`` is 1, 2 or 3.
    """

    axis: int
    amplitude: float
    frequency_hz: float
    phase_rad: float = 0.0
    source: str = ""
    # (axis index 0..2, amplitude, 2π·f, phase): the MG's per-step form, built once
    compiled: tuple[int, float, float, float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        src = self.source or "Sinusoid"
        if self.axis not in (1, 2, 3) or isinstance(self.axis, bool):
            raise MotionConfigError(src, "axis", f"must be 1, 2 or 3, got {self.axis!r}")
        # 1.0 or numpy's 1 pass the test above; the MG indexes a list with it
        object.__setattr__(self, "axis", int(self.axis))
        amp = require_non_negative(src, "amplitude", as_float(src, "amplitude", self.amplitude))
        freq = require_non_negative(
            src, "frequency_hz", as_float(src, "frequency_hz", self.frequency_hz)
        )
        object.__setattr__(self, "amplitude", amp)
        object.__setattr__(self, "frequency_hz", freq)
        object.__setattr__(self, "phase_rad", as_float(src, "phase_rad", self.phase_rad))
        compiled = (self.axis - 1, amp, 2.0 * math.pi * freq, self.phase_rad)
        object.__setattr__(self, "compiled", compiled)


_VEC3_FIELDS = ("x_g", "x_off", "k", "kappa", "F_w", "c_F", "c_T")
_QUAT_FIELDS = ("q_g", "q_off")
_LIMIT_FIELDS = ("v_max", "omega_max", "a_max", "alpha_max")


@dataclass(frozen=True)  # no slots: _trusted fills __dict__ in one update (hot path)
class MotionConfig:
    """The complete parameter set the motion generator integrates (Table I).

    Build it directly for a fixed motion, or let :func:`superpose` build it from the
    partial contributions of the active primitives. It is validated for shape and range
    on construction (``MotionConfigError``); :meth:`validate` gives the safety verdicts.

    >>> cfg = MotionConfig(x_g=(0.5, 0.0, 0.3), k=(2000.0, 2000.0, 0.0), c_F=(0, 0, -20))
    >>> cfg.k[2]
    0.0
    """

    x_g: Vec3 = ZERO3
    q_g: Quat = IDENTITY_Q
    x_off: Vec3 = ZERO3
    q_off: Quat = IDENTITY_Q
    k: Vec3 = (DEFAULT_STIFFNESS_N_PER_M,) * 3
    kappa: Vec3 = (DEFAULT_STIFFNESS_NM_PER_RAD,) * 3
    F_w: Vec3 = ZERO3
    c_F: Vec3 = ZERO3  # noqa: N815 - the paper's name
    c_T: Vec3 = ZERO3  # noqa: N815
    force_excitation: tuple[Sinusoid, ...] = ()
    torque_excitation: tuple[Sinusoid, ...] = ()
    v_max: float = DEFAULT_V_MAX_M_PER_S
    omega_max: float = DEFAULT_OMEGA_MAX_RAD_PER_S
    a_max: float = DEFAULT_A_MAX_M_PER_S2
    alpha_max: float = DEFAULT_ALPHA_MAX_RAD_PER_S2
    _derived: dict[str, Any] = field(
        default_factory=dict, init=False, repr=False, compare=False, hash=False
    )

    def __post_init__(self) -> None:
        src = "MotionConfig"
        for name in _VEC3_FIELDS:
            object.__setattr__(self, name, as_vector(src, name, getattr(self, name), 3))
        for name in _QUAT_FIELDS:
            object.__setattr__(self, name, as_quaternion(src, name, getattr(self, name)))
        for name in ("k", "kappa"):
            for i, v in enumerate(getattr(self, name)):
                require_non_negative(src, f"{name}_{i + 1}", v)
        for name in _LIMIT_FIELDS:
            # zero is representable (check_config reports it); negative is meaningless
            value = as_float(src, name, getattr(self, name))
            object.__setattr__(self, name, require_non_negative(src, name, value))
        for name in ("force_excitation", "torque_excitation"):
            terms = tuple(getattr(self, name))
            for t in terms:
                if not isinstance(t, Sinusoid):
                    raise MotionConfigError(src, name, f"expected Sinusoid, got {t!r}")
            object.__setattr__(self, name, terms)

    @classmethod
    def _trusted(cls, values: dict[str, Any]) -> MotionConfig:
        """Build from already validated values without re-checking (superpose hot path)."""
        self = object.__new__(cls)
        values["_derived"] = {}
        self.__dict__.update(values)
        return self

    def validate(self, platform: Platform) -> list[Issue]:
        """Safety verdicts for this config on ``platform`` (see :func:`check_config`)."""
        from motiontree.motion.check import check_config

        return check_config(self, platform)

    def as_dict(self) -> dict[str, Any]:
        """Plain, YAML/JSON-friendly view (for logs and recordings)."""
        out: dict[str, Any] = {}
        for name in (*_VEC3_FIELDS, *_QUAT_FIELDS, *_LIMIT_FIELDS):
            value = getattr(self, name)
            out[name] = list(value) if isinstance(value, tuple) else value
        for name in ("force_excitation", "torque_excitation"):
            out[name] = [
                {
                    "axis": t.axis,
                    "amplitude": t.amplitude,
                    "frequency_hz": t.frequency_hz,
                    "phase_rad": t.phase_rad,
                    "source": t.source,
                }
                for t in getattr(self, name)
            ]
        return out


def vec3(values: Sequence[float]) -> Vec3:
    """Tuple-ify three floats (helper for callers holding lists or arrays)."""
    a, b, c = values
    return (float(a), float(b), float(c))
