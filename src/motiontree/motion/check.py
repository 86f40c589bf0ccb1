"""Safety verdicts on a MotionConfig, as data (used at run time and by static analysis)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from motiontree.motion.config import MotionConfig, Sinusoid
from motiontree.motion.errors import UnsafeMotionConfig
from motiontree.motion.platform import Derived, Platform, derive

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

    Errors: a non-positive limit, or one so extreme that F_max, b, T_max or b_r
    overflows; an under-damped axis (k_i >= b²/4m, κ_i >= b_r²/4I,
    §II); a constant force/torque beyond F_max/T_max (it can never be delivered).
    Warnings: an excitation whose peak exceeds F_max/T_max (saturation will clip it);
    a weight feed-forward F_w beyond F_max;
    zero stiffness on an axis with a constant force/torque (the reference drifts at
    c/b until contact — intended for guarded motion, dangerous otherwise).
    """
    issues = _limit_issues(config)
    if issues:
        # Without positive limits the derived bounds are meaningless.
        return issues
    d = derive(config, platform)
    issues = _overflow_issues(config, d) or _no_damping_bound_issues(config, d)
    if issues:
        # an infinite F_max or b makes the MG compute inf·0 = NaN; a zero bound makes every
        # axis under-damped, which is the limit's doing, not the gains'
        return issues
    issues.extend(_weight_issues(config, d))
    translation = _Family(
        "k",
        "F",
        config.k,
        config.c_F,
        d.stiffness_bound_n_per_m,
        d.force_max_n,
        "N/m",
        "N",
        f"b²/4m, b = m·a_max/(2·v_max) with v_max = {config.v_max:.6g} m/s",
    )
    rotation = _Family(
        "kappa",
        "T",
        config.kappa,
        config.c_T,
        d.stiffness_bound_nm_per_rad,
        d.torque_max_nm,
        "N·m/rad",
        "N·m",
        f"b_r²/4I, b_r = I·alpha_max/(2·omega_max) with omega_max = {config.omega_max:.6g} rad/s",
    )
    _axis_checks(issues, translation, config.force_excitation)
    _axis_checks(issues, rotation, config.torque_excitation)
    return issues


def _limit_issues(config: MotionConfig) -> list[Issue]:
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
    return issues


def _overflow_issues(config: MotionConfig, d: Derived) -> list[Issue]:
    """Limits so extreme for the platform that F_max, b, T_max or b_r is not a float."""
    issues: list[Issue] = []
    for saturation, damping, accel, speed in (
        (d.force_max_n, d.damping_ns_per_m, "a_max", "v_max"),
        (d.torque_max_nm, d.damping_nms_per_rad, "alpha_max", "omega_max"),
    ):
        if not math.isfinite(saturation):
            name, what = accel, "the saturation m·a_max/2"
        elif not math.isfinite(damping):
            name, what = speed, "the damping m·a_max/(2·v_max)"
        else:
            continue
        value = getattr(config, name)
        issues.append(
            Issue(
                "error",
                "limit_out_of_range",
                name,
                f"{name} = {value:.6g} makes {what} overflow the float range",
                value=value,
            )
        )
    return issues


def _no_damping_bound_issues(config: MotionConfig, d: Derived) -> list[Issue]:
    """A speed limit so large for its acceleration limit that b²/4m (b_r²/4I) underflows
    to 0: no stiffness, not even 0, is over-damped — blame the limit (issue 14: v_max =
    1e308 read as "k_3 = 0 N/m is under-damped: must be < 0 N/m")."""
    issues: list[Issue] = []
    for bound, speed, accel, what in (
        (d.stiffness_bound_n_per_m, "v_max", "a_max", "b²/4m"),
        (d.stiffness_bound_nm_per_rad, "omega_max", "alpha_max", "b_r²/4I"),
    ):
        if bound > 0.0:
            continue
        value = getattr(config, speed)
        issues.append(
            Issue(
                "error",
                "limit_out_of_range",
                speed,
                f"{speed} = {value:.6g} is too large for {accel} = {getattr(config, accel):.6g}: "
                f"the over-damping bound {what} underflows to 0, so no stiffness is over-damped",
                value=value,
            )
        )
    return issues


def _weight_issues(config: MotionConfig, d: Derived) -> list[Issue]:
    weight = math.sqrt(sum(f * f for f in config.F_w))
    if weight <= d.force_max_n:
        return []
    # F_w bypasses the saturation of eq. (3): beyond F_max only the a_max clamp holds it
    return [
        Issue(
            "warning",
            "weight_beyond_limit",
            "F_w",
            f"|F_w| = {weight:.6g} N exceeds F_max = {d.force_max_n:.6g} N",
            value=weight,
            bound=d.force_max_n,
        )
    ]


@dataclass(frozen=True, slots=True)
class _Family:
    """The three axes of one kind: translation (k, c_F, F_max) or rotation (κ, c_T, T_max)."""

    stiff: str
    kind: str
    gains: tuple[float, float, float]
    constants: tuple[float, float, float]
    bound: float
    limit: float
    stiff_unit: str
    unit: str
    bound_text: str  # the formula of ``bound``, for messages


def _axis_checks(issues: list[Issue], fam: _Family, terms: tuple[Sinusoid, ...]) -> None:
    peaks = [abs(c) for c in fam.constants]
    for t in terms:
        peaks[t.axis - 1] += t.amplitude
    for i in range(3):
        issues.extend(_axis_issues(fam, i + 1, peaks[i]))
    norm = math.sqrt(sum(p * p for p in peaks))
    if norm > fam.limit and all(p <= fam.limit for p in peaks):
        issues.append(
            Issue(
                "warning",
                "excitation_beyond_limit",
                f"A_{fam.kind}",
                f"combined peak excitation {norm:.6g} {fam.unit} exceeds "
                f"{fam.limit:.6g} {fam.unit}",
                None,
                norm,
                fam.limit,
            )
        )


def _axis_issues(fam: _Family, axis: int, peak: float) -> list[Issue]:
    """The issues of one axis, in a stable order: damping, force/torque, drift."""
    gain, constant = fam.gains[axis - 1], fam.constants[axis - 1]
    issues: list[Issue] = []
    if gain >= fam.bound:
        issues.append(_underdamped(fam, axis, gain))
    if abs(constant) > fam.limit:
        issues.append(_constant_beyond_limit(fam, axis, constant))
    elif peak > fam.limit:
        issues.append(_excitation_beyond_limit(fam, axis, peak))
    if gain == 0.0 and constant != 0.0:
        issues.append(_drift(fam, axis, constant))
    return issues


def _underdamped(fam: _Family, axis: int, gain: float) -> Issue:
    name, unit = f"{fam.stiff}_{axis}", fam.stiff_unit
    return Issue(
        "error",
        "underdamped",
        name,
        f"{name} = {gain:.6g} {unit} is under-damped: must be < {fam.bound:.6g} {unit} "
        f"({fam.bound_text})",
        axis,
        gain,
        fam.bound,
    )


def _constant_beyond_limit(fam: _Family, axis: int, constant: float) -> Issue:
    name, unit = f"c_{fam.kind}{axis}", fam.unit
    return Issue(
        "error",
        "constant_beyond_limit",
        name,
        f"|{name}| = {abs(constant):.6g} {unit} exceeds the saturation "
        f"{fam.limit:.6g} {unit}; raise a_max/alpha_max",
        axis,
        constant,
        fam.limit,
    )


def _excitation_beyond_limit(fam: _Family, axis: int, peak: float) -> Issue:
    unit = fam.unit
    return Issue(
        "warning",
        "excitation_beyond_limit",
        f"A_{fam.kind}{axis}",
        f"peak excitation {peak:.6g} {unit} on axis {axis} exceeds "
        f"{fam.limit:.6g} {unit}: it will be clipped",
        axis,
        peak,
        fam.limit,
    )


def _drift(fam: _Family, axis: int, constant: float) -> Issue:
    return Issue(
        "warning",
        "drift",
        f"{fam.stiff}_{axis}",
        f"{fam.stiff}_{axis} = 0 with c_{fam.kind}{axis} = {constant:.6g} {fam.unit}: the "
        f"reference drifts until contact",
        axis,
        constant,
        0.0,
    )


def errors(issues: list[Issue]) -> list[Issue]:
    """The issues of severity ``error``."""
    return [i for i in issues if i.severity == "error"]


def ensure_safe(config: MotionConfig, platform: Platform, *, source: str = "MotionConfig") -> None:
    """Raise :class:`UnsafeMotionConfig` naming the first error issue, if any."""
    bad = errors(check_config(config, platform))
    if bad:
        raise UnsafeMotionConfig(source, bad[0].field, "; ".join(i.message for i in bad))
