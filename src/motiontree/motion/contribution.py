"""MotionContribution: the partial Table I parameter set one primitive contributes."""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from motiontree.motion.config import (
    Sinusoid,
    Vec3,
    as_float,
    as_quaternion,
    as_vector,
    require_non_negative,
    require_positive,
)
from motiontree.motion.errors import MotionConfigError

AXES = (1, 2, 3)
VECTOR_KEYS = {"x_g": 3, "x_off": 3, "F_w": 3}
QUATERNION_KEYS = ("q_g", "q_off")
STIFFNESS_KEYS = tuple(f"k_{i}" for i in AXES) + tuple(f"kappa_{i}" for i in AXES)
LIMIT_KEYS = ("v_max", "omega_max", "a_max", "alpha_max")
# Non-additive keys: two contributions setting one of these is a conflict (rightmost wins).
NON_ADDITIVE_KEYS = (*VECTOR_KEYS, *QUATERNION_KEYS, *STIFFNESS_KEYS, *LIMIT_KEYS)
EXCITATION_KEYS = tuple(
    f"{p}_{kind}{i}" for kind in ("F", "T") for i in AXES for p in ("A", "f", "phi", "c")
)
DEGREE_ALIASES = {f"phi_{kind}{i}_deg": f"phi_{kind}{i}" for kind in ("F", "T") for i in AXES}
KNOWN_KEYS = frozenset((*NON_ADDITIVE_KEYS, *EXCITATION_KEYS, *DEGREE_ALIASES))


class MotionContribution:
    """A primitive's subset of motion parameters, keyed by the paper's names.

    Validated once on construction, then immutable: the tree can hand the same object to
    :func:`superpose` every tick at no cost. Keys: ``x_g x_off F_w`` (3 numbers),
    ``q_g q_off`` (w, x, y, z), ``k_i kappa_i`` (N/m, N·m/rad), ``v_max omega_max a_max
    alpha_max``, and per axis i = 1..3 the excitation ``A_Fi f_Fi phi_Fi c_Fi`` /
    ``A_Ti f_Ti phi_Ti c_Ti`` (``phi_Fi_deg`` is accepted and converted to radians).
    One contribution's ``A_Fi, f_Fi, phi_Fi`` form one sinusoid term.

    >>> push = MotionContribution("Push", {"k_3": 0.0, "c_F3": -80.0})
    >>> push.fields["c_F3"]
    -80.0
    """

    __slots__ = (
        "_c_F",
        "_c_T",
        "_force_terms",
        "_plan",
        "_torque_terms",
        "assignments",
        "fields",
        "source",
    )

    def __init__(self, source: str, fields: Mapping[str, Any]) -> None:
        if not isinstance(source, str) or not source:
            raise MotionConfigError(str(source), "source", "must be a non-empty string")
        if not isinstance(fields, Mapping):
            raise MotionConfigError(source, "fields", "expected a mapping of parameter keys")
        clean: dict[str, Any] = {}
        written: dict[str, str] = {}  # canonical key -> the alias the user wrote
        for key, value in fields.items():
            if key not in KNOWN_KEYS:
                raise MotionConfigError(source, str(key), "unknown motion parameter key")
            if key in DEGREE_ALIASES:
                target = DEGREE_ALIASES[key]
                if target in fields:
                    raise MotionConfigError(source, key, f"given together with '{target}'")
                clean[target] = math.radians(as_float(source, key, value))
                written[target] = key
            else:
                clean[key] = _validate_value(source, key, value)
        self.source = source
        self.fields: Mapping[str, Any] = MappingProxyType(clean)
        self.assignments: tuple[tuple[str, Any], ...] = tuple(
            (k, clean[k]) for k in NON_ADDITIVE_KEYS if k in clean
        )
        self._c_F, self._force_terms = _excitation(source, clean, "F", written)
        self._c_T, self._torque_terms = _excitation(source, clean, "T", written)
        # everything superpose needs, in one attribute read
        self._plan = (
            self.assignments,
            self._c_F,
            self._c_T,
            self._force_terms,
            self._torque_terms,
            source,
        )

    @property
    def constant_force(self) -> Vec3 | None:
        """Summed constant force c_F of this contribution, None when it sets none."""
        return self._c_F

    @property
    def constant_torque(self) -> Vec3 | None:
        return self._c_T

    @property
    def force_terms(self) -> tuple[Sinusoid, ...]:
        return self._force_terms

    @property
    def torque_terms(self) -> tuple[Sinusoid, ...]:
        return self._torque_terms

    def __setattr__(self, name: str, value: Any) -> None:
        if hasattr(self, "_plan"):
            raise AttributeError("MotionContribution is immutable")
        object.__setattr__(self, name, value)

    def __repr__(self) -> str:
        return f"MotionContribution({self.source!r}, {dict(self.fields)!r})"


def _validate_value(source: str, key: str, value: Any) -> Any:
    if key in VECTOR_KEYS:
        return as_vector(source, key, value, VECTOR_KEYS[key])
    if key in QUATERNION_KEYS:
        return as_quaternion(source, key, value)
    number = as_float(source, key, value)
    if key in LIMIT_KEYS:  # parameter validity, a load error; check_config judges the rest
        require_positive(source, key, number)
    elif key in STIFFNESS_KEYS or key[:2] in ("A_", "f_"):
        require_non_negative(source, key, number)
    return number


def _excitation(
    source: str, clean: Mapping[str, Any], kind: str, written: Mapping[str, str]
) -> tuple[Vec3 | None, tuple[Sinusoid, ...]]:
    constants = [clean.get(f"c_{kind}{i}", 0.0) for i in AXES]
    has_constant = any(f"c_{kind}{i}" in clean for i in AXES)
    terms: list[Sinusoid] = []
    for i in AXES:
        amp, freq, phase = (f"{p}_{kind}{i}" for p in ("A", "f", "phi"))
        if amp not in clean:
            for orphan in (freq, phase):
                if orphan in clean:
                    key = written.get(orphan, orphan)  # phi_F2_deg, not phi_F2
                    raise MotionConfigError(source, key, f"given without '{amp}'")
            continue
        if freq not in clean:
            raise MotionConfigError(source, amp, f"sinusoid needs its frequency '{freq}'")
        terms.append(Sinusoid(i, clean[amp], clean[freq], clean.get(phase, 0.0), source))
    c: Vec3 | None = (constants[0], constants[1], constants[2]) if has_constant else None
    return c, tuple(terms)
