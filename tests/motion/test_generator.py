"""The MG against closed-form solutions, its limits as invariants, and its fault handling."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from motiontree.motion import (
    MotionConfig,
    MotionContribution,
    MotionGenerator,
    Platform,
    Sinusoid,
    attitude_error,
    check_config,
    circular_search,
    derive,
    errors,
    superpose,
)
from motiontree.motion.mg_output import quat_multiply

PLATFORM = Platform(mass_kg=10.0, inertia_kgm2=0.5)
DT = 0.001
ZERO = (0.0,) * 6


def quat_about(axis: int, angle_rad: float) -> tuple[float, float, float, float]:
    q = [math.cos(angle_rad / 2), 0.0, 0.0, 0.0]
    q[axis] = math.sin(angle_rad / 2)
    return (q[0], q[1], q[2], q[3])


def run(mg: MotionGenerator, cfg: MotionConfig, steps: int, wrench=ZERO):  # type: ignore[no-untyped-def]
    return [mg.step(cfg, wrench) for _ in range(steps)]


def overdamped_free_response(m: float, b: float, k: float, e0: float, t: float) -> float:
    """Closed form of m·ë + b·ė + k·e = 0, e(0) = e0, ė(0) = 0 (over-damped)."""
    disc = math.sqrt(b * b - 4 * m * k)
    r1, r2 = (-b + disc) / (2 * m), (-b - disc) / (2 * m)
    return e0 * (r2 * math.exp(r1 * t) - r1 * math.exp(r2 * t)) / (r2 - r1)


# ---- translation, eqs. (1)-(4) -------------------------------------------------------------
def test_small_signal_step_response_equals_closed_form_of_linear_system() -> None:
    cfg = MotionConfig(x_g=(0.0, 0.0, 0.0))
    d = derive(cfg, PLATFORM)
    e0 = 0.01  # 20 N at k = 2000 N/m: far below F_max, so the system stays linear
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((e0, 0.0, 0.0), (1, 0, 0, 0))
    outs = run(mg, cfg, 2000)
    worst = 0.0
    for n, out in enumerate(outs, start=1):
        exact = overdamped_free_response(10.0, d.damping_ns_per_m, 2000.0, e0, n * DT)
        worst = max(worst, abs(out.position[0] - exact))
    # exact damper step + semi-implicit position at 1 kHz: stated tolerance 1 % of e0
    assert worst < 0.01 * e0


def test_terminal_velocity_under_saturated_force_equals_v_max() -> None:
    cfg = MotionConfig(x_g=(10.0, 0.0, 0.0))  # k·10 m >> F_max: saturated for the whole run
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    outs = run(mg, cfg, 500)
    assert outs[-1].wrench_cmd[0] == pytest.approx(derive(cfg, PLATFORM).force_max_n)
    assert outs[-1].velocity[0] == pytest.approx(cfg.v_max, rel=1e-6)
    assert max(o.velocity[0] for o in outs) <= cfg.v_max * (1 + 1e-12)


def test_terminal_velocity_under_constant_force_is_force_over_damping() -> None:
    cfg = MotionConfig(k=(2000.0, 2000.0, 0.0), c_F=(0.0, 0.0, -75.0))
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    outs = run(mg, cfg, 500)
    b = derive(cfg, PLATFORM).damping_ns_per_m
    assert outs[-1].velocity[2] == pytest.approx(-75.0 / b, rel=1e-6)


def test_contact_force_balancing_push_stops_the_reference() -> None:
    cfg = MotionConfig(k=(2000.0, 2000.0, 0.0), c_F=(0.0, 0.0, -80.0))
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    outs = run(mg, cfg, 500, wrench=(0.0, 0.0, 80.0, 0.0, 0.0, 0.0))
    assert abs(outs[-1].velocity[2]) < 1e-12


def steady_state_amplitude(samples: list[float]) -> float:
    return (max(samples) - min(samples)) / 2.0


def test_sinusoidal_steady_state_amplitude_matches_transfer_function() -> None:
    f = 2.0
    cfg = MotionConfig(force_excitation=(Sinusoid(1, 10.0, f, 0.0),))
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    outs = run(mg, cfg, 4000)
    measured = steady_state_amplitude([o.position[0] for o in outs[-1000:]])
    w = 2 * math.pi * f
    b = derive(cfg, PLATFORM).damping_ns_per_m
    expected = 10.0 * abs(1.0 / complex(2000.0 - 10.0 * w * w, b * w))
    assert measured == pytest.approx(expected, rel=0.01)


# ---- rotation -----------------------------------------------------------------------------
def test_rotational_small_signal_step_response_equals_closed_form() -> None:
    cfg = MotionConfig()
    d = derive(cfg, PLATFORM)
    e0 = 0.05  # κ·e0 = 1.5 N·m < T_max = 10 N·m: linear
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), quat_about(3, e0))
    outs = run(mg, cfg, 2000)
    worst = 0.0
    for n, out in enumerate(outs, start=1):
        angle = attitude_error(out.quaternion, (1, 0, 0, 0))[2]
        exact = overdamped_free_response(0.5, d.damping_nms_per_rad, 30.0, e0, n * DT)
        worst = max(worst, abs(angle - exact))
    assert worst < 0.01 * e0


def test_terminal_angular_velocity_under_saturated_torque_equals_omega_max() -> None:
    cfg = MotionConfig()
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), quat_about(1, 3.0))  # κ·3 rad = 90 N·m >> T_max
    outs = run(mg, cfg, 600)  # 24 time constants I/b_r, still saturated (error > 2.7 rad)
    assert outs[-1].angular_velocity[0] == pytest.approx(-cfg.omega_max, rel=1e-6)
    assert abs(outs[-1].wrench_cmd[3]) == pytest.approx(derive(cfg, PLATFORM).torque_max_nm)


def test_rotational_sinusoidal_steady_state_matches_transfer_function() -> None:
    f = 1.0
    cfg = MotionConfig(torque_excitation=(Sinusoid(3, 1.0, f, 0.0),))
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    outs = run(mg, cfg, 5000)
    angles = [attitude_error(o.quaternion, (1, 0, 0, 0))[2] for o in outs[-1000:]]
    w = 2 * math.pi * f
    b_r = derive(cfg, PLATFORM).damping_nms_per_rad
    expected = abs(1.0 / complex(30.0 - 0.5 * w * w, b_r * w))
    assert steady_state_amplitude(angles) == pytest.approx(expected, rel=0.01)


def test_attitude_error_takes_the_shortest_path() -> None:
    err = attitude_error(quat_about(3, math.radians(350.0)), (1, 0, 0, 0))
    assert err[2] == pytest.approx(math.radians(-10.0))
    q = quat_about(2, 0.3)
    neg = (-q[0], -q[1], -q[2], -q[3])
    assert attitude_error(neg, (1, 0, 0, 0)) == pytest.approx(attitude_error(q, (1, 0, 0, 0)))


def test_attitude_offset_is_applied_in_the_task_frame() -> None:
    q_g = quat_about(1, 0.5)
    q_off = quat_about(3, 0.2)
    cfg = MotionConfig(q_g=q_g, q_off=q_off)
    mg = MotionGenerator(PLATFORM, DT)
    target = quat_multiply(q_off, q_g)
    mg.reset((0.0, 0.0, 0.0), target)
    out = run(mg, cfg, 50)[-1]
    assert max(map(abs, out.angular_velocity)) < 1e-12


# ---- invariants ---------------------------------------------------------------------------
limits = st.fixed_dictionaries(
    {
        "v_max": st.floats(0.05, 0.5),
        "omega_max": st.floats(0.2, 2.0),
        "a_max": st.floats(5.0, 60.0),
        "alpha_max": st.floats(5.0, 60.0),
    }
)


@st.composite
def configs_and_contributions(draw: st.DrawFn) -> tuple[MotionConfig, list[MotionContribution]]:
    lim = draw(limits)
    probe = MotionConfig(**lim)  # type: ignore[arg-type]
    d = derive(probe, PLATFORM)
    frac = st.floats(0.0, 0.95)
    k = tuple(draw(frac) * d.stiffness_bound_n_per_m for _ in range(3))
    kappa = tuple(draw(frac) * d.stiffness_bound_nm_per_rad for _ in range(3))
    goal = tuple(draw(st.floats(-0.5, 0.5)) for _ in range(3))
    base = MotionConfig(x_g=goal, k=k, kappa=kappa, **lim)  # type: ignore[arg-type]
    pool = [
        MotionContribution("Align", {"k_3": 0.0}),
        MotionContribution("Push", {"c_F3": -draw(frac) * d.force_max_n}),
        circular_search(draw(frac) * d.force_max_n, draw(st.floats(0.1, 5.0))),
        MotionContribution("Twist", {"A_T3": draw(frac) * d.torque_max_nm, "f_T3": 1.5}),
        MotionContribution("Lift", {"x_off": (0.0, 0.0, draw(st.floats(0.0, 0.3)))}),
        MotionContribution("Turn", {"q_g": quat_about(draw(st.integers(1, 3)), 2.5)}),
    ]
    chosen = draw(st.lists(st.sampled_from(pool), max_size=4))
    return base, chosen


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    setup=configs_and_contributions(),
    disturbance=st.lists(
        st.tuples(*[st.floats(-400.0, 400.0)] * 3, *[st.floats(-30.0, 30.0)] * 3),
        min_size=1,
        max_size=8,
    ),
)
def test_reference_never_exceeds_v_a_omega_alpha_and_wrench_never_exceeds_max(
    setup: tuple[MotionConfig, list[MotionContribution]],
    disturbance: list[tuple[float, ...]],
) -> None:
    base, chosen = setup
    cfg = superpose(chosen, base).config
    assume(not errors(check_config(cfg, PLATFORM)))  # e.g. two pushes summing past F_max
    d = derive(cfg, PLATFORM)
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.1, -0.2, 0.3), quat_about(2, 1.0))
    tol = 1e-9  # relative: float rounding of the norm projections only
    prev = mg.step(cfg, ZERO)
    for n in range(400):
        out = mg.step(cfg, disturbance[n % len(disturbance)])
        assert out.fault is None
        norm = math.hypot
        assert norm(*out.velocity) <= cfg.v_max * (1 + tol)
        assert norm(*out.angular_velocity) <= cfg.omega_max * (1 + tol)
        acc = [(a - b) / DT for a, b in zip(out.velocity, prev.velocity, strict=True)]
        alpha = [
            (a - b) / DT for a, b in zip(out.angular_velocity, prev.angular_velocity, strict=True)
        ]
        assert norm(*acc) <= cfg.a_max * (1 + 1e-6)
        assert norm(*alpha) <= cfg.alpha_max * (1 + 1e-6)
        assert norm(*out.wrench_cmd[:3]) <= d.force_max_n * (1 + tol)
        assert norm(*out.wrench_cmd[3:]) <= d.torque_max_nm * (1 + tol)
        prev = out


def test_lowering_v_max_mid_motion_brakes_at_a_max_instead_of_jumping() -> None:
    fast = MotionConfig(x_g=(10.0, 0.0, 0.0), v_max=0.2)
    slow = MotionConfig(x_g=(10.0, 0.0, 0.0), v_max=0.05)
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    prev = run(mg, fast, 300)[-1]
    for out in run(mg, slow, 300):
        assert abs(out.velocity[0] - prev.velocity[0]) <= slow.a_max * DT * (1 + 1e-9)
        prev = out
    assert prev.velocity[0] == pytest.approx(0.05)


# ---- time base, hold, faults -----------------------------------------------------------------
def test_shake_switched_on_mid_run_joins_the_continuous_clock() -> None:
    free = MotionConfig(k=(0.0, 0.0, 2000.0))  # no stiffness on x, y: wrench_cmd = F_e there
    shake = superpose([circular_search(10.0, 2.0)], free).config
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0), t_s=0.0)
    run(mg, free, 337)
    out = mg.step(shake, ZERO)
    t = 337 * DT
    assert out.t_s == pytest.approx(t)
    # the phase at switch-on is 2π·f·t + φ (global clock), not φ (a restarted clock)
    assert out.wrench_cmd[0] == pytest.approx(10.0 * math.sin(2 * math.pi * 2.0 * t))
    assert out.wrench_cmd[1] == pytest.approx(10.0 * math.sin(2 * math.pi * 2.0 * t + math.pi / 2))


def test_clock_advances_by_dt_across_config_changes_without_drift() -> None:
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0), t_s=5.0)
    cfgs = [MotionConfig(), MotionConfig(x_g=(0.1, 0, 0))]
    for n in range(10000):
        mg.step(cfgs[n % 2], ZERO)
    assert mg.t_s == 5.0 + 10000 * DT


def test_nan_wrench_makes_the_mg_hold_with_zero_velocity_and_report_a_fault() -> None:
    cfg = MotionConfig(x_g=(1.0, 0.0, 0.0))
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    moving = run(mg, cfg, 100)[-1]
    assert moving.velocity[0] > 0.0
    out = mg.step(cfg, (0.0, math.nan, 0.0, 0.0, 0.0, 0.0))
    assert out.holding and out.fault is not None and out.fault.code == "non_finite_wrench"
    assert out.velocity == (0.0, 0.0, 0.0) and out.angular_velocity == (0.0, 0.0, 0.0)
    assert all(math.isfinite(v) for v in (*out.position, *out.quaternion, *out.wrench_cmd))
    later = run(mg, cfg, 10)[-1]  # the hold is latched even once the wrench is clean again
    assert later.holding and later.position == out.position


@pytest.mark.parametrize("bad", [math.inf, -math.inf, math.nan])
def test_non_finite_torque_is_a_fault_too(bad: float) -> None:
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    out = mg.step(MotionConfig(), (0.0, 0.0, 0.0, 0.0, 0.0, bad))
    assert out.fault is not None and out.holding


def test_malformed_wrench_is_a_fault_not_an_exception() -> None:
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    out = mg.step(MotionConfig(), (0.0, 1.0))
    assert out.fault is not None and out.fault.code == "bad_wrench"


def test_hold_freezes_pose_and_turns_excitation_off_until_release() -> None:
    cfg = superpose([circular_search(10.0, 2.0)], MotionConfig(x_g=(0.2, 0, 0))).config
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    run(mg, cfg, 50)
    mg.hold()
    held = run(mg, cfg, 20)
    assert all(o.holding and o.fault is None for o in held)
    assert all(o.position == held[0].position and o.wrench_cmd == ZERO for o in held)
    mg.release()
    resumed = mg.step(cfg, ZERO)
    assert not resumed.holding and resumed.velocity[0] > 0.0


def test_unsafe_config_at_run_time_holds_with_a_fault_naming_the_axis() -> None:
    bound = derive(MotionConfig(), PLATFORM).stiffness_bound_n_per_m
    cfg = MotionConfig(k=(2000.0, bound * 1.5, 2000.0))
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    out = mg.step(cfg, ZERO)
    assert out.holding and out.fault is not None and out.fault.code == "unsafe_config"
    assert "k_2" in out.fault.reason


def test_numpy_wrench_is_accepted() -> None:
    np = pytest.importorskip("numpy")
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset(np.zeros(3), np.array([1.0, 0, 0, 0]))
    out = mg.step(MotionConfig(), np.array([1.0, 0, 0, 0, 0, 0]))
    assert out.velocity[0] > 0.0 and out.fault is None


def test_invalid_dt_is_rejected() -> None:
    with pytest.raises(ValueError, match="dt_s"):
        MotionGenerator(PLATFORM, dt_s=0.0)


def test_two_sinusoids_on_one_axis_both_reach_the_commanded_wrench() -> None:
    slow = MotionContribution("Slow", {"A_F1": 5.0, "f_F1": 1.0})
    fast = MotionContribution("Fast", {"A_F1": 3.0, "f_F1": 7.0, "phi_F1": 0.4})
    cfg = superpose([slow, fast], MotionConfig(k=(0.0, 0.0, 2000.0))).config
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    for out in run(mg, cfg, 500):
        t = out.t_s
        expected = 5.0 * math.sin(2 * math.pi * t) + 3.0 * math.sin(2 * math.pi * 7.0 * t + 0.4)
        assert out.wrench_cmd[0] == pytest.approx(expected, abs=1e-9)


def test_weight_feedforward_cancels_the_workpiece_weight() -> None:
    cfg = MotionConfig(k=(2000.0, 2000.0, 0.0), F_w=(0.0, 0.0, 9.81))
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    out = run(mg, cfg, 200, wrench=(0.0, 0.0, -9.81, 0.0, 0.0, 0.0))[-1]
    assert out.velocity == (0.0, 0.0, 0.0) and out.position == (0.0, 0.0, 0.0)


def test_clock_keeps_running_while_holding() -> None:
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    mg.hold()
    run(mg, MotionConfig(), 250)
    assert mg.t_s == pytest.approx(0.25)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    setup=configs_and_contributions(),
    switches=st.lists(st.lists(st.integers(0, 5), max_size=4), min_size=2, max_size=5),
)
def test_limits_hold_while_the_superposition_switches_mid_motion(
    setup: tuple[MotionConfig, list[MotionContribution]], switches: list[list[int]]
) -> None:
    base, pool = setup
    assume(pool)
    configs = [superpose([pool[i % len(pool)] for i in s], base).config for s in switches]
    configs = [c for c in configs if not errors(check_config(c, PLATFORM))]
    assume(configs)
    d = derive(base, PLATFORM)
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    prev = mg.step(configs[0], ZERO)
    for n in range(600):
        out = mg.step(configs[(n // 100) % len(configs)], ZERO)
        assert math.hypot(*out.velocity) <= base.v_max * (1 + 1e-9)
        acc = math.hypot(*((a - b) / DT for a, b in zip(out.velocity, prev.velocity, strict=True)))
        assert acc <= base.a_max * (1 + 1e-6)
        assert math.hypot(*out.wrench_cmd[:3]) <= d.force_max_n * (1 + 1e-9)
        prev = out


def test_per_step_dt_changes_the_period_and_keeps_the_clock_continuous() -> None:
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    run(mg, MotionConfig(), 100)
    for _ in range(100):
        mg.step(MotionConfig(), ZERO, dt_s=0.002)
    assert mg.t_s == pytest.approx(0.1 + 0.2)
    assert mg.dt_s == 0.002
    with pytest.raises(ValueError, match="dt_s"):
        mg.step(MotionConfig(), ZERO, dt_s=math.nan)


def test_a_wrench_int_beyond_the_float_range_is_a_fault_not_an_exception() -> None:
    # docs/motion.md: a wrench whose sum overflows is non_finite_wrench; the MG never raises
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    out = mg.step(MotionConfig(), (10**400, 0, 0, 0, 0, 0))
    assert out.holding and out.fault is not None and out.fault.code == "non_finite_wrench"


def test_a_wrench_int_too_long_to_print_still_makes_the_mg_hold() -> None:
    # Python refuses str() of an int with > 4300 digits: the fault message must not raise
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    out = mg.step(MotionConfig(), (10**5000, 0, 0, 0, 0, 0))
    assert out.holding and out.fault is not None and out.fault.code == "non_finite_wrench"
    assert "<int with 5001 digits>" in out.fault.reason
    assert out.fault.reason.endswith("<int with 5001 digits>, 0, 0, 0, 0, 0)")


def test_a_malformed_wrench_holding_a_huge_int_is_a_fault_not_an_exception() -> None:
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    out = mg.step(MotionConfig(), [-(10**5000) + 1, 0.5])
    assert out.fault is not None and out.fault.code == "bad_wrench"
    assert out.fault.reason == "wrench must be 6 numbers, got [<int with 5000 digits>, 0.5]"


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_reset_rejects_a_non_finite_clock(bad: float) -> None:
    # a NaN clock would make every sinusoid NaN: the MG must never output NaN
    mg = MotionGenerator(PLATFORM, DT)
    with pytest.raises(ValueError, match="t_s"):
        mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0), t_s=bad)


# ---- discretisation: stable for any b·dt/m (slow configs) -----------------------------------
@pytest.mark.parametrize("v_max", [0.05, 0.01, 0.005, 0.001])
def test_slow_configs_reach_the_goal_without_oscillating(v_max: float) -> None:
    # b·dt/m = a_max·dt/(2·v_max): 0.3, 1.5, 3 and 15 at the default a_max (30 m/s²); an
    # explicit damper flips the velocity sign every step from 2 on and never arrives
    b = derive(MotionConfig(v_max=v_max), PLATFORM).damping_ns_per_m
    k = 2.0 * b  # far below b²/4m; the slow pole is ~k/b = 2/s
    cfg = MotionConfig(x_g=(0.001, 0.0, 0.0), v_max=v_max, k=(k, k, k))
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    steps = 5000  # 10 slow time constants
    outs = run(mg, cfg, steps)
    vx = [o.velocity[0] for o in outs]
    assert all(v >= 0.0 for v in vx)  # approaches from one side: no sign flips
    assert max(vx) <= v_max * (1 + 1e-12)
    assert outs[-1].position[0] == pytest.approx(0.001, rel=1e-3)


def test_damper_step_is_exact_for_a_constant_force() -> None:
    # v(t) = (F/b)(1 - exp(-b t/m)) from rest, sampled at every step, to round-off
    cfg = MotionConfig(k=(2000.0, 2000.0, 0.0), c_F=(0.0, 0.0, -75.0))
    b = derive(cfg, PLATFORM).damping_ns_per_m
    mg = MotionGenerator(PLATFORM, DT)
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    for n, out in enumerate(run(mg, cfg, 200), start=1):
        exact = -75.0 / b * -math.expm1(-b * n * DT / 10.0)
        assert out.velocity[2] == pytest.approx(exact, rel=1e-9, abs=1e-15)
