"""Safety verdicts come back as data: severity, code, field, axis, value and bound."""

from __future__ import annotations

import pytest

from motiontree.motion import (
    MotionConfig,
    MotionGenerator,
    Platform,
    Sinusoid,
    UnsafeMotionConfig,
    check_config,
    derive,
    ensure_safe,
    errors,
)

P = Platform()
D = derive(MotionConfig(), P)


def codes(cfg: MotionConfig) -> list[tuple[str, str, str]]:
    return [(i.severity, i.code, i.field) for i in check_config(cfg, P)]


def test_default_config_has_no_issues() -> None:
    assert check_config(MotionConfig(), P) == []
    assert MotionConfig().validate(P) == []


def test_under_damped_axis_is_an_error_naming_axis_and_bound() -> None:
    cfg = MotionConfig(k=(2000.0, 2000.0, D.stiffness_bound_n_per_m))
    (issue,) = check_config(cfg, P)
    assert (issue.severity, issue.code, issue.field, issue.axis) == (
        "error",
        "underdamped",
        "k_3",
        3,
    )
    assert issue.bound == pytest.approx(D.stiffness_bound_n_per_m)
    assert "b²/4m" in issue.message


def test_under_damped_rotational_axis_is_an_error() -> None:
    cfg = MotionConfig(kappa=(D.stiffness_bound_nm_per_rad * 2, 1.0, 1.0))
    assert codes(cfg) == [("error", "underdamped", "kappa_1")]
    # the rotational bound is b_r²/4I, not the translational b²/4m
    (issue,) = check_config(cfg, P)
    assert "b_r²/4I" in issue.message and "b²/4m" not in issue.message


def test_just_below_the_bound_is_accepted() -> None:
    cfg = MotionConfig(k=(D.stiffness_bound_n_per_m * 0.999,) * 3)
    assert errors(check_config(cfg, P)) == []


def test_constant_force_beyond_f_max_is_an_error() -> None:
    cfg = MotionConfig(c_F=(0.0, 0.0, -(D.force_max_n + 1.0)))
    assert ("error", "constant_beyond_limit", "c_F3") in codes(cfg)


def test_excitation_peak_beyond_f_max_is_a_warning() -> None:
    cfg = MotionConfig(c_F=(100.0, 0.0, 0.0), force_excitation=(Sinusoid(1, 60.0, 2.0),))
    assert codes(cfg) == [("warning", "excitation_beyond_limit", "A_F1")]


def test_combined_peak_over_several_axes_beyond_f_max_is_a_warning() -> None:
    terms = tuple(Sinusoid(i, 100.0, 1.0) for i in (1, 2, 3))
    assert codes(MotionConfig(force_excitation=terms)) == [
        ("warning", "excitation_beyond_limit", "A_F")
    ]


def test_torque_constant_beyond_t_max_is_an_error() -> None:
    cfg = MotionConfig(c_T=(0.0, 0.0, D.torque_max_nm * 2))
    assert ("error", "constant_beyond_limit", "c_T3") in codes(cfg)


def test_zero_stiffness_with_constant_force_is_a_drift_warning() -> None:
    cfg = MotionConfig(k=(2000.0, 2000.0, 0.0), c_F=(0.0, 0.0, -80.0))
    assert codes(cfg) == [("warning", "drift", "k_3")]


@pytest.mark.parametrize("name", ["v_max", "omega_max", "a_max", "alpha_max"])
def test_non_positive_limit_is_an_error(name: str) -> None:
    cfg = MotionConfig(**{name: 0.0})  # type: ignore[arg-type]
    assert codes(cfg) == [("error", "non_positive_limit", name)]


def test_ensure_safe_raises_unsafe_motion_config_naming_the_field() -> None:
    with pytest.raises(UnsafeMotionConfig) as err:
        ensure_safe(MotionConfig(k=(1e9, 1.0, 1.0)), P, source="Align")
    assert err.value.field == "k_1" and err.value.source == "Align"
    ensure_safe(MotionConfig(), P)  # clean config: no exception


def test_weight_feedforward_beyond_f_max_is_a_warning() -> None:
    cfg = MotionConfig(F_w=(0.0, 0.0, D.force_max_n * 1.1))
    assert codes(cfg) == [("warning", "weight_beyond_limit", "F_w")]


@pytest.mark.parametrize(
    ("name", "value", "field"),
    [
        ("v_max", 1e-308, "v_max"),  # b = F_max/v_max overflows
        ("a_max", 1e308, "a_max"),  # F_max = m·a_max/2 overflows
        ("omega_max", 1e-308, "omega_max"),
    ],
)
def test_limits_whose_derived_quantities_overflow_are_an_error(
    name: str, value: float, field: str
) -> None:
    # an infinite F_max or b makes the MG compute inf·0 = NaN: such a config is not safe
    cfg = MotionConfig(**{name: value})
    assert ("error", "limit_out_of_range", field) in codes(cfg)
    mg = MotionGenerator(P)
    mg.reset((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
    out = mg.step(cfg, (0.0,) * 6)
    assert out.holding and out.fault is not None and out.fault.code == "unsafe_config"
    assert all(v == v for v in (*out.position, *out.velocity, *out.angular_velocity))


@pytest.mark.parametrize(("speed", "accel"), [("v_max", "a_max"), ("omega_max", "alpha_max")])
def test_a_speed_limit_leaving_no_over_damped_stiffness_is_blamed_itself(
    speed: str, accel: str
) -> None:
    # b = m·a_max/(2·v_max) ~ 1e-306: b²/4m underflows to 0 and even k = 0 is under-damped;
    # the limit is the cause, so the verdict names it (not every gain)
    cfg = MotionConfig(**{speed: 1e308})  # type: ignore[arg-type]
    [issue] = check_config(cfg, P)
    assert (issue.severity, issue.code, issue.field) == ("error", "limit_out_of_range", speed)
    assert accel in issue.message and "underflows to 0" in issue.message


def test_an_under_damped_message_names_the_speed_limit_behind_its_bound() -> None:
    issues = check_config(MotionConfig(v_max=50.0), P)
    assert [i.field for i in issues] == ["k_1", "k_2", "k_3"]
    assert all(i.code == "underdamped" and "with v_max = 50 m/s" in i.message for i in issues)
