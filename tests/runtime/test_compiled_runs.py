"""Whole runs on the compiled 1 kHz path are the reference runs bit for bit: every tick's
sample (pose, wrench, reference, statuses, truth), the result (outcome, events with their
messages, forces, metrics) and the simulator's final state — on both robots, piston and
polish, and through every fault the runtime injects (each is a wrapper or a tree-side
fault the compiled loop meets: FaultyRobot samples read through the wrapper, EStopAt
after every period, a threaded tree, a body removed by an ``on_period`` hook)."""

from __future__ import annotations

import dataclasses
import logging
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motiontree.runtime import Run, RunSpec
from motiontree.runtime.compiled import ENV
from motiontree.safety import FAULTS
from motiontree.sim.replay import ControlLog
from tests.runtime.compiled_helpers import exact, needs_compiled


def _trace(spec: RunSpec, *, compiled: bool, log: bool = False) -> tuple[Any, Run]:
    run = Run(spec, compiled=compiled)
    samples: list[Any] = []

    def keep(s: Any) -> None:
        samples.append(exact([getattr(s, f.name) for f in dataclasses.fields(s)]))

    control_log = ControlLog(run.scene, 20000) if log else None
    logger = logging.getLogger("motiontree.safety")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        r = run.run(on_sample=keep, control_log=control_log)
    finally:
        logger.setLevel(level)
    summary = r.summary()
    summary.pop("timing")
    d = run.scene.data
    physics = exact((d.time, d.qpos, d.qvel, d.ctrl, d.qacc_warmstart))
    extra = exact((r.max_force_n, r.max_contact_force_n, r.time_s, run.supervisor.mg._p))
    logged = exact(control_log._ctrl[: control_log.steps]) if control_log is not None else ()
    return (samples, exact(summary), physics, extra, logged), run


def _same(spec: RunSpec, *, log: bool = False) -> Run:
    ref, _ = _trace(spec, compiled=False, log=log)
    got, run = _trace(spec, compiled=True, log=log)
    assert run.compiled, run.compiled_reason
    for name, a, b in zip(("samples", "summary", "physics", "extra", "log"), got, ref, strict=True):
        assert a == b, f"{name} differ"
    return run


def _piston(robot: str, variant: str, mm: float, **kw: Any) -> RunSpec:
    direction = kw.pop("direction_deg", None)
    return RunSpec(
        task="piston",
        robot=robot,
        variant=variant,
        params={"misalignment_mm": mm, "direction_deg": direction},
        **kw,
    )


@needs_compiled
@pytest.mark.parametrize(
    "spec",
    [
        # the demo's situation: lifts the rod off the deck, waits, inserts (9.25 s)
        _piston("iiwa", "C", 3.0, direction_deg=45.0, seed=1, time_limit_s=10.0),
        _piston("gantry", "B", 2.0, seed=3, time_limit_s=4.0),
        _piston("gantry", "C", 3.5, seed=4, time_limit_s=9.0),
    ],
    ids=["iiwa-C-demo", "gantry-B-shake", "gantry-C-rod-hit"],
)
def test_piston_runs_are_bit_identical(spec: RunSpec) -> None:
    run = _same(spec)
    if spec.robot == "iiwa":
        assert run.judge.holds(run.judge.success)


@needs_compiled
def test_the_torque_log_and_the_raw_replay_see_the_same_torques() -> None:
    _same(_piston("gantry", "A", 0.3, seed=0, time_limit_s=2.0), log=True)


@needs_compiled
@pytest.mark.parametrize("fault", sorted(FAULTS))
@pytest.mark.parametrize("robot", ["gantry", "iiwa"])
def test_every_fault_run_is_bit_identical(fault: str, robot: str) -> None:
    # the piston fault runs' push: the head presses 80 N on the deck, the fault mid-push
    spec = _piston(robot, "A", 2.5, direction_deg=30.0, seed=0, time_limit_s=3.0)
    run = _same(dataclasses.replace(spec, fault=fault, fault_at_s=2.2))
    assert str(run.supervisor.outcome) == f"stopped({FAULTS[fault]})"


@needs_compiled
@pytest.mark.parametrize("robot", ["gantry", "iiwa"])
def test_polish_runs_with_a_body_removed_mid_press_are_bit_identical(robot: str) -> None:
    _same(RunSpec(task="polish", robot=robot, seed=5, time_limit_s=5.0, remove_at_s={"table": 3.0}))


@needs_compiled
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    robot=st.sampled_from(["gantry", "iiwa"]),
    variant=st.sampled_from(["A", "B", "C"]),
    mm=st.floats(0.0, 5.0),
    direction=st.floats(0.0, 360.0),
    seed=st.integers(0, 2**31 - 1),
)
def test_random_piston_trials_are_bit_identical(
    robot: str, variant: str, mm: float, direction: float, seed: int
) -> None:
    _same(_piston(robot, variant, mm, direction_deg=direction, seed=seed, time_limit_s=2.5))


def test_the_environment_switch_runs_the_reference_loop(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(ENV, "0")
    run = Run(_piston("gantry", "A", 0.3, seed=0, time_limit_s=0.05))
    r = run.run()
    assert not run.compiled and run.compiled_reason == "switched off"
    assert r.timing["compiled"] == 0.0


@needs_compiled
def test_the_compiled_path_is_the_default() -> None:
    run = Run(_piston("gantry", "A", 0.3, seed=0, time_limit_s=0.05))
    assert run.run().timing["compiled"] == 1.0 and run.compiled


@needs_compiled
def test_a_loop_the_kernels_do_not_know_runs_the_reference(monkeypatch: pytest.MonkeyPatch) -> None:
    """An injected controller clock (a real-time loop's) is not the compiled loop's period
    count: the run falls back to the reference loop and says why."""
    run = Run(_piston("gantry", "A", 0.3, seed=0, time_limit_s=0.05))
    sup = run.supervisor
    monkeypatch.setattr(sup, "_clock", lambda: sup._steps * sup.dt_s)
    run.run()
    assert not run.compiled
    assert run.compiled_reason is not None and "clock" in run.compiled_reason


@needs_compiled
def test_limits_changed_between_ticks_are_the_ones_enforced() -> None:
    """The compiled loop reads the supervisor's limits in force at every call: lowering the
    force limit mid-press stops both paths in the same period, with the same message."""
    from motiontree.motion import MotionConfig, guarded_motion, superpose
    from motiontree.safety import SafetyLimits

    outcomes = []
    for compiled in (False, True):
        run = Run(_piston("gantry", "A", 3.0, direction_deg=0.0, seed=1), compiled=compiled)
        sup = run.supervisor
        tx, ty, tz = run.estimates["target"]
        run.sim_robot.reset([tx, ty, tz + run.env["head_half_height_m"] + 0.001])
        sup.reset()
        sup.watch_tree = False
        s = run.sim_robot.state()
        base = MotionConfig(x_g=tuple(s.position.tolist()))
        sup.set_config(superpose([guarded_motion(-80.0)], base).config)
        run._control(400, None)  # pressing ~80 N on the deck
        sup.limits = SafetyLimits(force_limit_n=40.0, force_limit_samples=3)
        run._control(50, None)
        outcomes.append(exact([(e.t_s, e.kind, e.cause) for e in sup.events]))
        assert run.compiled is compiled
    assert outcomes[0] == outcomes[1] and "force_limit" in str(outcomes[0])
