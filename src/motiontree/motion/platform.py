"""Platform: what is intrinsic to the robot (apparent mass and inertia), not to a motion."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from motiontree.motion.config import MotionConfig
from motiontree.motion.errors import MotionConfigError


@dataclass(frozen=True, slots=True)
class Platform:
    """The robot's end effector as the motion generator sees it.

    ``mass_kg`` is the apparent mass m of eq. (1) and ``inertia_kgm2`` its rotational
    analogue (isotropic). Both are fixed per robot; the default suits a KUKA iiwa 7 with a
    ~1 kg piston in the gripper.
    """

    mass_kg: float = 10.0
    inertia_kgm2: float = 0.5
    name: str = "kuka_iiwa7"

    def __post_init__(self) -> None:
        for field_name in ("mass_kg", "inertia_kgm2"):
            value = getattr(self, field_name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise MotionConfigError("Platform", field_name, "expected a number")
            try:
                number = float(value)
            except OverflowError:  # an int such as 10**400: math.isfinite would raise too
                raise MotionConfigError(
                    "Platform", field_name, "number beyond the float range"
                ) from None
            if not math.isfinite(number) or number <= 0.0:
                raise MotionConfigError("Platform", field_name, f"must be > 0, got {value}")
            object.__setattr__(self, field_name, number)


class Derived(NamedTuple):
    """Quantities §II derives from the config and the platform (never set directly)."""

    force_max_n: float  # F_max = m·a_max/2
    damping_ns_per_m: float  # b = m·a_max/(2·v_max)
    stiffness_bound_n_per_m: float  # over-damped iff k < b²/4m
    torque_max_nm: float  # T_max = I·α_max/2
    damping_nms_per_rad: float  # b_r = I·α_max/(2·ω_max)
    stiffness_bound_nm_per_rad: float  # over-damped iff κ < b_r²/4I


def derive(config: MotionConfig, platform: Platform) -> Derived:
    """Derive F_max, b, T_max, b_r and the over-damped bounds (§II, after eq. (5))."""
    m = platform.mass_kg
    inertia = platform.inertia_kgm2
    f_max = m * config.a_max / 2.0
    b = f_max / config.v_max if config.v_max > 0.0 else math.inf
    t_max = inertia * config.alpha_max / 2.0
    b_r = t_max / config.omega_max if config.omega_max > 0.0 else math.inf
    return Derived(f_max, b, b * b / (4.0 * m), t_max, b_r, b_r * b_r / (4.0 * inertia))
