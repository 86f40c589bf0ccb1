"""Unit tests of the guards on a kinematic robot; the in-simulator drills are test_drills.py."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.motion import MotionConfig
from motiontree.safety.events import (
    ESTOP,
    FORCE_LIMIT,
    MG_FAULT,
    NON_FINITE_POSE,
    NON_FINITE_WRENCH,
    PRIMITIVE_ERROR,
    SENSOR_ERROR,
    STALE_SENSOR,
    TREE_DIED,
    TREE_STALL,
)
from motiontree.safety.limits import SafetyLimits
from motiontree.safety.supervisor import Supervisor

from ._fakes import PointRobot

GOAL = MotionConfig(x_g=(0.6, 0.0, 0.3))


def make(gain: float = 1.0, **limits: float) -> tuple[Supervisor, PointRobot]:
    robot = PointRobot(gain=gain)
    sup = Supervisor(robot, limits=SafetyLimits(**limits), watch_tree=False)  # type: ignore[arg-type]
    sup.set_config(GOAL)
    return sup, robot


def run(sup: Supervisor, robot: PointRobot, n: int) -> None:
    for _ in range(n):
        sup.step()
        robot.step(1)


def test_without_faults_the_mg_drives_the_robot_and_the_outcome_stays_ok() -> None:
    sup, robot = make()
    run(sup, robot, 200)
    assert sup.outcome.ok and sup.events == []
    assert robot.position[0] > 0.51  # moving to the goal at up to v_max
    assert sup.last_output is not None and not sup.last_output.holding


@pytest.mark.parametrize(
    ("value", "word"), [(math.nan, "NaN"), (math.inf, "inf"), (-math.inf, "inf")]
)
def test_non_finite_wrench_stops_in_the_same_period(value: float, word: str) -> None:
    sup, robot = make()
    run(sup, robot, 50)
    robot.wrench[4] = value
    sup.step()
    assert str(sup.outcome) == "stopped(non_finite_wrench)"
    (event,) = sup.events
    assert event.kind == NON_FINITE_WRENCH and word in event.cause
    assert event.t_s == pytest.approx(0.051)
    assert sup.mg.holding and sup.mg.fault is not None


def test_non_finite_pose_holds_at_the_last_trusted_pose() -> None:
    sup, robot = make()
    run(sup, robot, 100)
    assert sup.last_state is not None
    trusted = sup.last_state.position.copy()  # the last sample that passed every check
    robot.position[:] = np.nan
    ref = sup.step()
    assert str(sup.outcome) == "stopped(non_finite_pose)"
    assert sup.events[0].kind == NON_FINITE_POSE
    assert np.all(np.isfinite(ref.position)) and np.all(ref.linear_velocity == 0)
    robot.position = trusted.copy()  # the robot does not move by NaN
    for _ in range(400):  # 8 time constants
        ref = sup.step()
    assert np.allclose(ref.position, trusted, atol=1e-6)


def test_stale_sample_runs_on_until_the_deadline_then_stops() -> None:
    sup, robot = make(stale_after_s=0.010)
    run(sup, robot, 20)
    sup.step()  # the sample of t = 20 ms is fresh; from here on time stands still
    for _ in range(10):  # 10 ms of the same sample are still allowed
        sup.step()
        assert sup.outcome.ok
    sup.step()
    assert str(sup.outcome) == "stopped(stale_sensor)"
    assert sup.events[0].kind == STALE_SENSOR and "11.0 ms" in sup.events[0].cause


def test_a_state_read_that_raises_stops_at_once() -> None:
    sup, robot = make()
    run(sup, robot, 5)
    robot.raise_on_state = OSError("fieldbus timeout")
    ref = sup.step()
    assert str(sup.outcome) == "stopped(sensor_error)"
    assert sup.events[0].kind == SENSOR_ERROR and "fieldbus timeout" in sup.events[0].cause
    assert np.all(np.isfinite(ref.position))


def test_force_limit_needs_consecutive_samples_over_the_limit() -> None:
    sup, robot = make(force_limit_n=100.0, force_limit_samples=3)
    robot.wrench[:3] = (0.0, 0.0, 101.0)
    run(sup, robot, 2)
    robot.wrench[2] = 50.0  # a 2 ms spike does not trip (debounce)
    run(sup, robot, 1)
    assert sup.outcome.ok
    robot.wrench[2] = -101.0
    run(sup, robot, 3)
    assert str(sup.outcome) == "stopped(force_limit)"
    assert sup.events[0].detail["force_n"] == pytest.approx(101.0)


def test_torque_limit_stops_as_force_limit() -> None:
    sup, robot = make(torque_limit_nm=5.0, force_limit_samples=1)
    robot.wrench[3:] = (0.0, 6.0, 0.0)
    sup.step()
    assert sup.events[0].kind == FORCE_LIMIT and "|T|" in sup.events[0].cause


def test_estop_from_the_api_acts_next_period_and_is_logged_during_a_hold() -> None:
    sup, robot = make()
    run(sup, robot, 10)
    sup.estop("operator pressed stop")
    sup.step()
    assert str(sup.outcome) == "stopped(estop)"
    assert sup.events[0].cause == "operator pressed stop"

    sup2, robot2 = make()
    robot2.wrench[0] = math.nan
    sup2.step()
    sup2.estop()
    sup2.step()
    assert [e.kind for e in sup2.events] == [NON_FINITE_WRENCH, ESTOP]
    assert str(sup2.outcome) == "stopped(non_finite_wrench)"  # the first fault is the cause


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def test_tree_watchdog_runs_on_the_last_config_then_holds_past_the_deadline() -> None:
    robot, clock = PointRobot(), Clock()
    sup = Supervisor(robot, limits=SafetyLimits(tree_deadline_s=0.2), clock=clock)
    sup.link.publish(GOAL)  # heartbeat at t = 0
    x0 = robot.position[0]
    for n in range(200):  # 0.2 s without a tick: still running on the last config
        clock.t = (n + 1) * 0.001
        sup.step()
        robot.step(1)
    assert sup.outcome.ok and robot.position[0] > x0 + 0.01
    clock.t = 0.2011
    sup.step()
    assert str(sup.outcome) == "stopped(tree_stall)"
    assert sup.events[0].kind == TREE_STALL and sup.events[0].detail["deadline_s"] == 0.2
    out = sup.mg.step(GOAL, (0.0,) * 6)
    assert out.holding and out.velocity == (0.0, 0.0, 0.0) and out.wrench_cmd == (0.0,) * 6


def test_heartbeat_keeps_the_watchdog_quiet() -> None:
    robot = PointRobot()
    sup = Supervisor(robot)
    for n in range(1000):
        if n % 50 == 0:
            sup.link.beat()
        sup.step()
        robot.step(1)
    assert sup.outcome.ok


def test_tree_problem_and_tree_death_stop_the_robot() -> None:
    robot = PointRobot()
    sup = Supervisor(robot)
    sup.link.report_error(PRIMITIVE_ERROR, "primitive Push raised ValueError: x", {"node": "Push"})
    sup.step()
    assert str(sup.outcome) == "stopped(primitive_error)"
    assert sup.events[0].detail == {"node": "Push"}

    sup2 = Supervisor(PointRobot())
    sup2.link.attach_liveness(lambda: False)
    sup2.step()
    assert str(sup2.outcome) == "stopped(tree_died)" and sup2.events[0].kind == TREE_DIED


def test_an_unsafe_config_caught_by_the_mg_is_a_logged_stop() -> None:
    sup, _ = make()
    sup.set_config(MotionConfig(x_g=(0.6, 0.0, 0.3), k=(20000.0, 2000.0, 2000.0)))
    sup.step()
    assert str(sup.outcome) == "stopped(mg_fault)"
    assert sup.events[0].kind == MG_FAULT and "unsafe_config" in sup.events[0].cause


def test_hold_reference_decays_exponentially_to_the_trusted_pose_with_zero_twist() -> None:
    sup, robot = make(gain=0.05, relief_time_constant_s=0.05)
    run(sup, robot, 100)
    mg_ref = np.array(sup.mg.position)
    anchor = robot.position.copy()  # what the e-stop period reads and trusts
    gap0 = np.linalg.norm(mg_ref - anchor)
    assert gap0 > 1e-4
    sup.estop()
    t0 = None
    for _ in range(50):
        ref = sup.step()
        t0 = sup.fault_t_s if t0 is None else t0
        assert np.all(ref.linear_velocity == 0) and np.all(ref.angular_velocity == 0)
    assert t0 is not None
    elapsed = sup.now() - t0
    gap = np.linalg.norm(ref.position - anchor)
    assert gap == pytest.approx(gap0 * math.exp(-elapsed / 0.05), rel=1e-6)


def test_reset_clears_the_outcome_and_keeps_the_log() -> None:
    sup, _ = make()
    sup.estop()
    sup.step()
    sup.clear_estop()  # the operator released the button
    sup.reset()
    assert sup.outcome.ok and len(sup.events) == 1 and not sup.mg.holding


def test_reset_alone_does_not_clear_a_pending_estop() -> None:
    sup, _ = make()
    sup.estop()
    sup.step()
    sup.reset()  # button still pressed: the next period stops again
    sup.step()
    assert sup.stopped and not sup.outcome.ok
    sup.clear_estop()
    sup.reset()
    sup.step()
    assert not sup.stopped and sup.outcome.ok


finite = st.floats(-1e3, 1e3)
anything = st.one_of(
    finite,
    st.just(math.nan),
    st.just(math.inf),
    st.just(-math.inf),
    st.floats(allow_nan=True, allow_infinity=True),
)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.lists(anything, min_size=6, max_size=6),
            st.lists(anything, min_size=3, max_size=3),
            st.booleans(),
        ),
        min_size=1,
        max_size=40,
    )
)
def test_any_sensor_garbage_gives_finite_references_and_a_latched_outcome(
    samples: list[tuple[list[float], list[float], bool]],
) -> None:
    sup, robot = make()
    first = None
    for wrench, pos, advance in samples:
        robot.wrench = np.array(wrench)
        robot.position = np.array(pos)
        ref = sup.step()
        assert np.all(np.isfinite(ref.position)) and np.all(np.isfinite(ref.linear_velocity))
        if first is None and sup.stopped:
            first = str(sup.outcome)
        if first is not None:
            assert str(sup.outcome) == first  # latched: nothing un-stops the robot
        if advance:
            robot.t_s += 0.001


@settings(max_examples=40, deadline=None)
@given(
    st.integers(5, 300), st.sampled_from(["estop", "nan", "stale", "tree"]), st.floats(0.01, 0.2)
)
def test_after_any_fault_the_hold_only_closes_in_on_the_anchor_with_zero_twist(
    fault_at: int, kind: str, tau: float
) -> None:
    robot, clock = PointRobot(gain=0.1), Clock()
    sup = Supervisor(robot, limits=SafetyLimits(relief_time_constant_s=tau), clock=clock)
    sup.link.publish(GOAL)
    last_gap = first_gap = math.inf
    for n in range(fault_at + 600):  # the tree case stops 200 ms after the last beat
        clock.t = (n + 1) * 0.001
        if n < fault_at:
            sup.link.beat()
        elif kind == "estop":
            sup.estop()
        elif kind == "nan":
            robot.wrench[1] = math.nan
        ref = sup.step()
        if kind != "stale" or n < fault_at:
            robot.step(1)  # "stale": the robot's clock stops at the fault
        if sup.stopped:
            anchor = np.array(sup._anchor)
            gap = float(np.linalg.norm(ref.position - anchor))
            assert gap <= last_gap + 1e-12
            assert not ref.linear_velocity.any() and not ref.angular_velocity.any()
            first_gap = min(first_gap, gap) if first_gap == math.inf else first_gap
            last_gap = gap
    assert sup.stopped
    assert last_gap <= first_gap * math.exp(-0.35 / tau) + 1e-12  # >= 350 ms of hold


def test_an_inline_tree_guard_drives_and_stops_the_loop() -> None:
    from motiontree.safety.tree_guard import TreeGuard
    from motiontree.tree import Primitive, Status, TickContext, Tree

    robot = PointRobot()
    sup = Supervisor(robot)

    class Publish(Primitive):
        def on_tick(self, ctx: TickContext) -> Status:
            if ctx.now >= 0.3:
                raise RuntimeError("lost the part")
            sup.link.publish(GOAL)
            return Status.RUNNING

    guard = TreeGuard(Tree(Publish("Push")), sup.link)
    for n in range(500):
        if n % 50 == 0:
            guard.tick(sup.now())
        sup.step()
        robot.step(1)
    assert str(sup.outcome) == "stopped(primitive_error)"
    assert sup.events[0].detail["node"] == "Push" and sup.fault_t_s == pytest.approx(0.301)


def test_reset_refuses_a_robot_without_a_finite_pose() -> None:
    from motiontree.safety.errors import SafetyError

    robot = PointRobot()
    sup = Supervisor(robot)
    robot.position[:] = math.nan
    with pytest.raises(SafetyError, match="non-finite pose"):
        sup.reset()


def test_the_longest_run_over_the_force_limit_is_kept() -> None:
    sup, robot = make(force_limit_n=100.0, force_limit_samples=5)
    for run_length in (2, 4, 1):  # impacts shorter than the 5-period window
        robot.wrench[2] = 300.0
        run(sup, robot, run_length)
        robot.wrench[2] = 80.0
        run(sup, robot, 3)
    assert sup.outcome.ok and sup.max_over_force_periods == 4
    robot.wrench[2] = 130.0  # a sustained overload
    run(sup, robot, 5)
    assert str(sup.outcome) == "stopped(force_limit)" and sup.max_over_force_periods == 5


def test_torque_feedback_off_ignores_the_sensed_torque() -> None:
    outputs = []
    for feedback in (False, True):
        robot = PointRobot()
        robot.wrench[3:] = (0.0, 2.0, 0.0)
        sup = Supervisor(robot, watch_tree=False, torque_feedback=feedback)
        sup.set_config(MotionConfig(x_g=(0.5, 0.0, 0.3)))
        run(sup, robot, 200)
        assert sup.outcome.ok and sup.last_output is not None
        outputs.append(sup.last_output.quaternion)
    assert outputs[0] == pytest.approx((1.0, 0.0, 0.0, 0.0))  # the spring holds the attitude
    assert abs(outputs[1][2]) > 1e-4  # the sensed torque turns the tool


def test_hold_anchor_is_the_last_trusted_position_once_stopped() -> None:
    sup, robot = make()
    run(sup, robot, 50)
    assert sup.hold_anchor is None  # nothing stopped
    trusted = tuple(robot.position)
    sup.step()  # the last good sample: read at ``trusted``
    robot.step(1)
    robot.wrench[2] = math.nan
    sup.step()
    assert sup.stopped and sup.hold_anchor == pytest.approx(trusted)
    assert tuple(robot.position) != pytest.approx(trusted)  # the robot had moved on since


def test_step_fast_is_step_bit_for_bit_on_a_simulated_robot() -> None:
    from tests.sim.scenes import robot_at

    a, b = robot_at("gantry"), robot_at("gantry")
    x, y, z = a.state().position.tolist()
    goal = MotionConfig(x_g=(x + 0.02, y, z - 0.03))
    sups = []
    for robot in (a, b):
        sup = Supervisor(robot, watch_tree=False)
        sup.set_config(goal)
        sups.append(sup)
    for _ in range(300):
        ref = sups[0].step()
        sups[1].step_fast()
        a.step(1)
        b.step(1)
    assert a.data.qpos.tolist() == b.data.qpos.tolist()
    assert b.last_reference.position.tolist() == ref.position.tolist()
    sa, sb = sups[0].last_state, sups[1].last_state  # the fast path builds it on demand
    assert sa is not None and sb is not None
    for f in ("position", "quaternion", "linear_velocity", "angular_velocity", "wrench"):
        assert getattr(sa, f).tolist() == getattr(sb, f).tolist(), f
    assert sups[0].max_force_n == sups[1].max_force_n and sups[1].outcome == sups[0].outcome


def test_step_fast_commands_a_plain_robot_through_its_reference() -> None:
    sup, robot = make()
    for _ in range(50):
        sup.step_fast()
        robot.step(1)
    assert len(robot.commands) == 50
    assert robot.commands[-1].position.tolist() == list(sup.mg.position)
    assert sup.last_state is not None and sup.last_state.time_s == pytest.approx(0.049)
