"""Presets: the §II motions (and two search patterns) as ready MotionContributions.

Forces are signed in the task frame: in the piston task (world frame, z up) pushing down
is a negative ``c_F3``. Each preset validates its arguments through MotionContribution.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from motiontree.motion.contribution import MotionContribution


def _axis(axis: int) -> int:
    if axis not in (1, 2, 3) or isinstance(axis, bool):
        raise ValueError(f"axis must be 1, 2 or 3, got {axis!r}")
    return axis


def guarded_motion(
    force_n: float, *, axis: int = 3, source: str = "guarded_motion"
) -> MotionContribution:
    """Compliant motion towards a surface: k_axis ← 0, c_F,axis ← force_n (§II)."""
    a = _axis(axis)
    if force_n == 0:
        raise ValueError("guarded_motion needs a non-zero force (‖F*‖ > 0)")
    return MotionContribution(source, {f"k_{a}": 0.0, f"c_F{a}": force_n})


def aligning(*, axis: int = 3, source: str = "aligning") -> MotionContribution:
    """Free the axis so the part aligns itself with the hole: only k_axis ← 0 (§II)."""
    return MotionContribution(source, {f"k_{_axis(axis)}": 0.0})


def screwing(
    force_n: float, torque_nm: float, *, axis: int = 3, source: str = "screwing"
) -> MotionContribution:
    """k ← 0, κ ← 0, c_F ← force_n, c_T ← torque_nm on one axis (§II)."""
    a = _axis(axis)
    return MotionContribution(
        source, {f"k_{a}": 0.0, f"kappa_{a}": 0.0, f"c_F{a}": force_n, f"c_T{a}": torque_nm}
    )


def withdrawal(offset_m: Sequence[float], *, source: str = "withdrawal") -> MotionContribution:
    """Retreat to an offset over the goal: x_off ← offset_m (§II, CheckCollision)."""
    return MotionContribution(source, {"x_off": offset_m})


def circular_search(
    amplitude_n: float,
    frequency_hz: float,
    *,
    axes: tuple[int, int] = (1, 2),
    source: str = "circular_search",
) -> MotionContribution:
    """A rotating force A·(sin ωt, sin(ωt + π/2)) on two axes (§II; Shake in the paper)."""
    a, b = _axis(axes[0]), _axis(axes[1])
    return MotionContribution(
        source,
        {
            f"A_F{a}": amplitude_n,
            f"f_F{a}": frequency_hz,
            f"phi_F{a}": 0.0,
            f"A_F{b}": amplitude_n,
            f"f_F{b}": frequency_hz,
            f"phi_F{b}": math.pi / 2.0,
        },
    )


def lissajous_search(
    amplitude_n: float,
    frequency_hz: float,
    *,
    ratio: float = 1.5,
    phase_rad: float = 0.0,
    amplitude2_n: float | None = None,
    axes: tuple[int, int] = (1, 2),
    source: str = "lissajous_search",
) -> MotionContribution:
    """Force Lissajous figure: f on the first axis, ``ratio``·f on the second."""
    a, b = _axis(axes[0]), _axis(axes[1])
    return MotionContribution(
        source,
        {
            f"A_F{a}": amplitude_n,
            f"f_F{a}": frequency_hz,
            f"phi_F{a}": 0.0,
            f"A_F{b}": amplitude_n if amplitude2_n is None else amplitude2_n,
            f"f_F{b}": frequency_hz * ratio,
            f"phi_F{b}": phase_rad,
        },
    )


def spiral_search(
    amplitude_n: float,
    frequency_hz: float,
    *,
    sweep_period_s: float = 5.0,
    axes: tuple[int, int] = (1, 2),
    source: str = "spiral_search",
) -> tuple[MotionContribution, MotionContribution]:
    """A force that spirals out to ``amplitude_n`` and back in, every ``sweep_period_s``.

    Eq. (5) has constant amplitudes, so the spiral is made of two circles of half the
    amplitude at f and f + 1/T (T = ``sweep_period_s``), the second shifted by π: their
    sum is a circle at ≈ f whose radius breathes as A·|sin(π·t/T)| — 0 → A → 0 — so the
    beat covers the whole disc. That needs two terms per axis, hence two contributions
    (the superposition keeps both terms). Add both to the tree's contributions.
    """
    if not (sweep_period_s > 0.0 and math.isfinite(sweep_period_s)):
        raise ValueError(f"sweep_period_s must be > 0, got {sweep_period_s}")
    half = amplitude_n / 2.0
    inner = circular_search(half, frequency_hz, axes=axes, source=f"{source}/a")
    # phase π on the second circle: the radius starts at zero (spiral out first)
    a, b = _axis(axes[0]), _axis(axes[1])
    f2 = frequency_hz + 1.0 / sweep_period_s
    outer = MotionContribution(
        f"{source}/b",
        {
            f"A_F{a}": half,
            f"f_F{a}": f2,
            f"phi_F{a}": math.pi,
            f"A_F{b}": half,
            f"f_F{b}": f2,
            f"phi_F{b}": math.pi * 1.5,
        },
    )
    return inner, outer
