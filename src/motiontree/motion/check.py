"""Safety verdicts on a MotionConfig, as data (used at run time and by static analysis)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from motiontree.motion.config import MotionConfig, Sinusoid
from motiontree.motion.errors import UnsafeMotionConfig
from motiontree.motion.platform import Platform, derive

Severity = Literal["error", "warning"]


@dataclass(frozen=True, slots=True)
class Issue:
    """One verdict: ``code`` is stable for programs, ``message`` is for people.

    ``field`` is the Table I key (``k_2``, ``c_F3``, ``v_max``); ``axis`` is 1..3 where
    the verdict is per axis; ``value`` and ``bound`` are the offending number and limit.
    """

    severity: Severity
    code: str
    field: str
    message: str
    axis: int | None = None
    value: float | None = None
    bound: float | None = None


def check_config(config: MotionConfig, platform: Platform) -> list[Issue]:
    """Return every safety issue of ``config`` on ``platform`` (empty list = clean).

    Errors: a non-positive limit; an under-damped axis (k_i >= b²/4m, κ_i >= b_r²/4I,
    §II); a constant force/torque beyond F_max/T_max (it can never be delivered).
    Warnings: an excitation whose peak exceeds F_max/T_max (saturation will clip it);
    a weight feed-forward F_w beyond F_max;
    zero stiffness on an axis with a constant force/torque (the reference drifts at
    c/b until contact — intended for guarded motion, dangerous otherwise).
    """
    issues: list[Issue] = []
    for name in ("v_max", "omega_max", "a_max", "alpha_max"):
        value = getattr(config, name)
        if value <= 0.0:
            issues.append(
                Issue(
                    "error",
                    "non_positive_limit",
                    name,
                    f"{name} must be > 0, got {value}",
                    value=value,
                    bound=0.0,
                )
            )
    if issues:
        return issues
    d = derive(config, platform)
    weight = math.sqrt(sum(f * f for f in config.F_w))
    if weight > d.force_max_n:
        # F_w bypasses the saturation of eq. (3): beyond F_max only the a_max clamp holds it
        issues.append(
            Issue(
                "warning",
                "weight_beyond_limit",
                "F_w",
                f"|F_w| = {weight:.6g} N exceeds F_max = {d.force_max_n:.6g} N",
                value=weight,
                bound=d.force_max_n,
            )
        )
    _axis_checks(
        issues,
        "k",
        "F",
        config.k,
        config.c_F,
        config.force_excitation,
        d.stiffness_bound_n_per_m,
        d.force_max_n,
        "N/m",
        "N",
    )
    _axis_checks(
        issues,
        "kappa",
        "T",
        config.kappa,
        config.c_T,
        config.torque_excitation,
        d.stiffness_bound_nm_per_rad,
        d.torque_max_nm,
        "N·m/rad",
        "N·m",
    )
    return issues


def _axis_checks(
    issues: list[Issue],
    stiff: str,
    kind: str,
    gains: tuple[float, float, float],
    constants: tuple[float, float, float],
    terms: tuple[Sinusoid, ...],
    bound: float,
    limit: float,
    stiff_unit: str,
    unit: str,
) -> None:
    peaks = [abs(c) for c in constants]
    for t in terms:
        peaks[t.axis - 1] += t.amplitude
    for i in range(3):
        axis = i + 1
        if gains[i] >= bound:
            issues.append(
                Issue(
                    "error",
                    "underdamped",
                    f"{stiff}_{axis}",
                    f"{stiff}_{axis} = {gains[i]:.6g} {stiff_unit} is under-damped: must be "
                    f"< {bound:.6g} {stiff_unit} (b²/4m)",
                    axis,
                    gains[i],
                    bound,
                )
            )
        if abs(constants[i]) > limit:
            issues.append(
                Issue(
                    "error",
                    "constant_beyond_limit",
                    f"c_{kind}{axis}",
                    f"|c_{kind}{axis}| = {abs(constants[i]):.6g} {unit} exceeds the saturation "
                    f"{limit:.6g} {unit}; raise a_max/alpha_max",
                    axis,
                    constants[i],
                    limit,
                )
            )
        elif peaks[i] > limit:
            issues.append(
                Issue(
                    "warning",
                    "excitation_beyond_limit",
                    f"A_{kind}{axis}",
                    f"peak excitation {peaks[i]:.6g} {unit} on axis {axis} exceeds "
                    f"{limit:.6g} {unit}: it will be clipped",
                    axis,
                    peaks[i],
                    limit,
                )
            )
        if gains[i] == 0.0 and constants[i] != 0.0:
            issues.append(
                Issue(
                    "warning",
                    "drift",
                    f"{stiff}_{axis}",
                    f"{stiff}_{axis} = 0 with c_{kind}{axis} = {constants[i]:.6g} {unit}: the "
                    f"reference drifts until contact",
                    axis,
                    constants[i],
                    0.0,
                )
            )
    norm = math.sqrt(sum(p * p for p in peaks))
    if norm > limit and all(p <= limit for p in peaks):
        issues.append(
            Issue(
                "warning",
                "excitation_beyond_limit",
                f"A_{kind}",
                f"combined peak excitation {norm:.6g} {unit} exceeds {limit:.6g} {unit}",
                None,
                norm,
                limit,
            )
        )


def errors(issues: list[Issue]) -> list[Issue]:
    """The issues of severity ``error``."""
    return [i for i in issues if i.severity == "error"]


def ensure_safe(config: MotionConfig, platform: Platform, *, source: str = "MotionConfig") -> None:
    """Raise :class:`UnsafeMotionConfig` naming the first error issue, if any."""
    bad = errors(check_config(config, platform))
    if bad:
        raise UnsafeMotionConfig(source, bad[0].field, "; ".join(i.message for i in bad))
