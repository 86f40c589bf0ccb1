"""The compiled supervisor period (checks, MG step or safe hold, the reference) equals the
reference :class:`Supervisor` bit for bit, over random configs, states and faults.

Two supervisors on two robots reporting the same scripted samples: one runs every period in
Python, the other as the runtime's compiled loop runs it (compiled, or — for every period
that logs something — through the reference). After every period their whole state (the
MG's included, and the event log with its messages) and the commanded references must be
identical: not within 1e-12 but the same bits (``exact``). The script mixes ordinary
samples with every fault and NaN path: non-finite poses and wrenches (NaN, inf, sums that
overflow), stale and NaN timestamps, forces and torques over the limits for a few periods
(the debounce), e-stops, tree heartbeats, stalls, errors and deaths, configs changing and
unsafe, the end-of-tree hold and config.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motiontree.motion import MotionConfig, Sinusoid
from motiontree.safety import SafetyLimits, Supervisor
from tests.runtime.compiled_helpers import (
    START,
    CompiledSupervisorPeriod,
    SampleRobot,
    configs,
    needs_compiled,
    supervisor_snapshot,
)

pytestmark = [needs_compiled]
floats = st.floats


SAMPLES = st.sampled_from(
    ["ok"] * 10 + ["push"] * 2 + ["stale"] * 2 + ["twist", "nan_time", "nan_pose"]
    + ["inf_pose", "nan_wrench", "inf_wrench", "huge"]
)  # fmt: skip
"""Kinds of samples; a script is bursts of them (``ok`` for most periods)."""
EVENTS = st.sampled_from(
    [
        "publish", "set_config", "estop", "clear_estop", "finish", "finish_config",
        "report_error", "die", "stall", "stall",
    ]
)  # fmt: skip


def sample(kind: str, t: float, prev: list[float], rng: np.random.Generator) -> list[float]:
    """The next sample after ``prev`` (time ``t``) of the given kind: ``ok`` is calm (|F|
    under the limits), ``push`` and ``twist`` press over the force / torque limit."""

    def u(lo: float, hi: float, n: int) -> list[float]:
        return rng.uniform(lo, hi, n).tolist()

    s = list(prev)
    s[0] = t
    s[1:4] = [p + d for p, d in zip(prev[1:4], u(-1e-3, 1e-3, 3), strict=True)]
    qx, qy = u(-0.05, 0.05, 2)
    n = math.sqrt(1.0 + qx * qx + qy * qy)
    s[4:8] = [1.0 / n, qx / n, qy / n, 0.0]
    s[8:14] = u(-0.3, 0.3, 6)
    s[14:17] = u(60.0, 150.0, 3) if kind == "push" else u(-25.0, 25.0, 3)
    s[17:20] = u(12.0, 30.0, 3) if kind == "twist" else u(-5.0, 5.0, 3)
    i = int(rng.integers(0, 13))
    if kind == "stale":  # the sample of the period before again: its time does not advance
        s = list(prev)
    elif kind == "nan_time":
        s[0] = math.nan
    elif kind == "nan_pose":
        s[1 + i] = math.nan
    elif kind == "inf_pose":
        s[1 + i] = -math.inf
    elif kind == "nan_wrench":
        s[14 + i % 6] = math.nan
    elif kind == "inf_wrench":
        s[14 + i % 6] = math.inf
    elif kind == "huge":  # finite values whose sum overflows: as non-finite as inf
        s[14], s[15] = 1.5e308, 1.5e308
    return s


def apply(event: str | None, sup: Supervisor, cfg: MotionConfig, alive: list[bool]) -> None:
    if event == "beat":
        sup.link.beat()
    elif event == "publish":
        sup.link.publish(cfg)
    elif event == "set_config":
        sup.set_config(cfg)
    elif event == "estop":
        sup.estop("the test's e-stop")
    elif event == "clear_estop":
        sup.clear_estop()
    elif event == "finish":
        sup.finish()
    elif event == "finish_config":
        sup.finish(config=cfg)
    elif event == "report_error":
        sup.link.report_error("primitive_error", "a primitive raised", {"node": "X"})
    elif event == "die":
        alive[0] = False
    # "stall": the heartbeats stop (the script's business)


@pytest.mark.slow  # 100 hypothesis examples, each run on both paths: ~8 s
@settings(
    max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
@given(data=st.data())
def test_compiled_period_equals_the_reference_over_random_configs_states_and_faults(
    data: Any,
) -> None:
    draw = data.draw
    limits = SafetyLimits(
        force_limit_n=draw(floats(50, 100)),
        torque_limit_nm=draw(floats(10, 12)),
        force_limit_samples=draw(st.integers(1, 4)),
        stale_after_s=draw(floats(0.002, 0.02)),
        tree_deadline_s=draw(floats(0.01, 0.1)),
        relief_time_constant_s=draw(floats(0.01, 0.2)),
    )
    watch = draw(st.booleans())
    feedback = draw(st.booleans())
    cfgs = [draw(configs()) for _ in range(3)]
    pair = []
    for _ in range(2):
        robot = SampleRobot(START)
        sup = Supervisor(robot, limits=limits, watch_tree=watch, torque_feedback=feedback)  # type: ignore[arg-type]
        alive = [True]
        sup.link.attach_liveness(lambda alive=alive: alive[0])
        sup.set_config(cfgs[0])
        pair.append((sup, robot, alive))
    (ref_sup, ref_robot, ref_alive), (c_sup, c_robot, c_alive) = pair
    compiled = CompiledSupervisorPeriod(c_sup, c_robot)
    prev = ref_robot.sample
    # the script: bursts of samples, events at given periods, a heartbeat every few periods
    bursts = draw(st.lists(st.tuples(SAMPLES, st.integers(1, 30)), min_size=2, max_size=20))
    bursts.insert(0, ("ok", draw(st.integers(5, 60))))
    kinds = [kind for kind, n in bursts for _ in range(3 * n if kind == "ok" else n)]
    at = dict(draw(st.lists(st.tuples(st.integers(0, len(kinds) - 1), EVENTS), max_size=6)))
    beat_every = draw(st.integers(1, 9))  # within every deadline, until the tree stalls
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))  # the sample values
    stalled = False
    for k, kind in enumerate(kinds):
        stalled = stalled or at.get(k) == "stall"
        events = ["beat"] if k % beat_every == 0 and not stalled else []
        events += [at[k]] if k in at else []
        cfg = cfgs[int(rng.integers(0, 3))]
        for event in events:
            apply(event, ref_sup, cfg, ref_alive)
            apply(event, c_sup, cfg, c_alive)
        prev = sample(kind, (k + 1) * 0.001, prev, rng)
        ref_robot.sample = c_robot.sample = prev
        ref_sup.step_fast()
        compiled.step()
        assert supervisor_snapshot(c_sup) == supervisor_snapshot(ref_sup), f"period {k + 1}"
        assert c_robot.references == ref_robot.references, f"period {k + 1}"


@pytest.mark.parametrize("watch_tree", [False, True])
def test_ordinary_periods_run_compiled_and_a_fault_runs_through_the_reference(
    watch_tree: bool,
) -> None:
    """The comparison above is not vacuous: without faults every period is compiled (here
    a moving MG with excitations, the tree beating), and the period that faults is the
    reference's — its event and message included."""
    cfg = MotionConfig(
        x_g=(0.55, 0.02, 0.28),
        c_F=(0.0, 0.0, -20.0),
        force_excitation=(Sinusoid(1, 10.0, 2.0), Sinusoid(2, 10.0, 2.0, math.pi / 2)),
    )
    pair = []
    for _ in range(2):
        robot = SampleRobot(START)
        sup = Supervisor(robot, watch_tree=watch_tree)  # type: ignore[arg-type]
        sup.link.publish(cfg)
        pair.append((sup, robot))
    (ref_sup, ref_robot), (c_sup, c_robot) = pair
    compiled = CompiledSupervisorPeriod(c_sup, c_robot)
    for k in range(300):
        if k % 20 == 0:
            ref_sup.link.beat()
            c_sup.link.beat()
        s = list(ref_robot.sample)
        s[0] = (k + 1) * 0.001
        s[16] = 15.0 + 0.01 * k
        if k == 250:
            s[16] = math.nan  # the fault
        ref_robot.sample = c_robot.sample = s
        ref_sup.step_fast()
        compiled.step()
        assert supervisor_snapshot(c_sup) == supervisor_snapshot(ref_sup)
    assert c_robot.references == ref_robot.references
    assert str(c_sup.outcome) == "stopped(non_finite_wrench)"
    assert c_sup.events[0].cause == ref_sup.events[0].cause
    # all but the faulting period compiled, the 49 hold periods after it included
    assert compiled.compiled_periods == 299
