"""MotionConfig is plain, immutable, validated data with the §II defaults."""

from __future__ import annotations

import dataclasses
import math

import pytest

from motiontree.motion import MotionConfig, MotionConfigError, Platform, Sinusoid, derive


def test_defaults_follow_section_ii() -> None:
    cfg = MotionConfig()
    assert all(k > 0 for k in cfg.k) and all(k > 0 for k in cfg.kappa)
    assert min(cfg.v_max, cfg.omega_max, cfg.a_max, cfg.alpha_max) > 0
    assert cfg.x_off == (0.0, 0.0, 0.0) and cfg.c_F == (0.0, 0.0, 0.0)
    assert cfg.force_excitation == () and cfg.q_g == (1.0, 0.0, 0.0, 0.0)


def test_default_f_max_covers_an_80_n_push_plus_10_n_shake_plus_weight() -> None:
    d = derive(MotionConfig(), Platform())
    assert d.force_max_n >= 80.0 + 10.0 * math.sqrt(2) + 10.0 + 30.0  # 30 N margin


def test_default_stiffness_is_well_inside_the_over_damped_bound() -> None:
    d = derive(MotionConfig(), Platform())
    assert MotionConfig().k[0] < 0.25 * d.stiffness_bound_n_per_m
    assert MotionConfig().kappa[0] < 0.25 * d.stiffness_bound_nm_per_rad


def test_config_is_immutable() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        MotionConfig().v_max = 1.0  # type: ignore[misc]


def test_lists_and_arrays_become_float_tuples() -> None:
    np = pytest.importorskip("numpy")
    cfg = MotionConfig(x_g=np.array([1, 2, 3]), k=[1, 2, 3])  # type: ignore[arg-type]
    assert cfg.x_g == (1.0, 2.0, 3.0) and isinstance(cfg.k[0], float)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"x_g": (0.0, math.nan, 0.0)}, "x_g[1]"),
        ({"v_max": math.inf}, "v_max"),
        ({"v_max": 10**400}, "v_max"),
        ({"k": (1.0, -1.0, 1.0)}, "k_2"),
        ({"a_max": -3.0}, "a_max"),
        ({"q_g": (0.0, 0.0, 0.0, 0.0)}, "q_g"),
        ({"F_w": (1.0, 2.0)}, "F_w"),
        ({"force_excitation": ("not a term",)}, "force_excitation"),
    ],
)
def test_nan_inf_wrong_shape_or_out_of_range_is_rejected_with_a_typed_error(
    kwargs: dict,
    field: str,
) -> None:
    with pytest.raises(MotionConfigError) as err:
        MotionConfig(**kwargs)
    assert err.value.source == "MotionConfig" and err.value.field == field


def test_sinusoid_rejects_bad_axis_and_negative_frequency() -> None:
    with pytest.raises(MotionConfigError, match="axis"):
        Sinusoid(4, 1.0, 1.0)
    with pytest.raises(MotionConfigError, match="frequency_hz"):
        Sinusoid(1, 1.0, -1.0, source="Shake")


def test_as_dict_is_plain_data() -> None:
    d = MotionConfig(force_excitation=(Sinusoid(2, 1.0, 3.0, 0.5, "Shake"),)).as_dict()
    assert d["x_g"] == [0.0, 0.0, 0.0]
    assert d["force_excitation"] == [
        {"axis": 2, "amplitude": 1.0, "frequency_hz": 3.0, "phase_rad": 0.5, "source": "Shake"}
    ]


def test_sinusoid_axis_given_as_a_float_is_an_int_the_mg_can_index_with() -> None:
    # 1.0 passes "in (1, 2, 3)"; kept as a float it made check_config and the MG step
    # raise TypeError (a list index) instead of running or rejecting the config
    from motiontree.motion import MotionGenerator, check_config

    t = Sinusoid(1.0, 5.0, 2.0)  # type: ignore[arg-type]
    assert type(t.axis) is int and t.compiled[0] == 0
    cfg = MotionConfig(force_excitation=(t,))
    assert check_config(cfg, Platform()) == []
    mg = MotionGenerator(Platform())
    mg.reset((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
    assert mg.step(cfg, (0.0,) * 6).fault is None
    with pytest.raises(MotionConfigError):
        Sinusoid(1.5, 5.0, 2.0)  # type: ignore[arg-type]
