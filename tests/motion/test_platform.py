"""The platform carries the robot's intrinsic mass; F_max and b are derived, not set."""

from __future__ import annotations

import math

import pytest

from motiontree.motion import (
    MotionConfig,
    MotionConfigError,
    Platform,
    derive,
)


def test_f_max_and_damping_are_derived_from_mass_a_max_and_v_max() -> None:
    cfg = MotionConfig(v_max=0.25, a_max=20.0, omega_max=1.0, alpha_max=8.0)
    d = derive(cfg, Platform(mass_kg=4.0, inertia_kgm2=0.2))
    assert d.force_max_n == 4.0 * 20.0 / 2  # F_max = m·a_max/2
    assert d.damping_ns_per_m == 4.0 * 20.0 / (2 * 0.25)  # b = m·a_max/(2·v_max)
    assert d.damping_ns_per_m * 0.25 == d.force_max_n  # b·v_max = F_max
    assert d.stiffness_bound_n_per_m == d.damping_ns_per_m**2 / (4 * 4.0)
    assert d.torque_max_nm == 0.2 * 8.0 / 2
    assert d.damping_nms_per_rad == 0.2 * 8.0 / 2
    assert d.stiffness_bound_nm_per_rad == d.damping_nms_per_rad**2 / (4 * 0.2)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_non_positive_or_non_finite_mass_is_rejected(bad: float) -> None:
    with pytest.raises(MotionConfigError) as err:
        Platform(mass_kg=bad)
    assert err.value.field == "mass_kg"


@pytest.mark.parametrize("field_name", ["mass_kg", "inertia_kgm2"])
def test_an_int_beyond_the_float_range_is_a_config_error_naming_the_field(
    field_name: str,
) -> None:
    with pytest.raises(MotionConfigError) as err:
        Platform(**{field_name: 10**400})
    assert err.value.field == field_name
    assert "float range" in str(err.value)
