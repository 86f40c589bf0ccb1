"""Every fault case IN THE SIMULATOR: a run of the drill task (the piston scene, a one-skill
tree, the MG under the Supervisor at 1 kHz, the tree at 20 Hz), one fault injected.

Each drill asserts the guarantees of docs/safety.md from the simulator's ground truth:
stopped with the right kind, the event logged with its cause, the tool's true speed under
5 mm/s within 0.5 s of detection, the contact force after the fault under the stated bound
and, for a pressing robot, relieved below 10 N by the end.
"""

import re

import pytest

from motiontree.safety.errors import SafetyConfigError
from motiontree.safety.limits import SafetyLimits
from motiontree.tasks.piston.drills import (
    CASES,
    REST_BOUND_S,
    REST_SPEED_M_PER_S,
    TREE_PERIOD_S,
    DrillResult,
    run_drill,
)

pytestmark = pytest.mark.slow

LIMITS = SafetyLimits()
DT = 0.001

# Detection delay after the injection, per case (the MG and loop run at 1 kHz; injections
# are not aligned to a period, so one extra period is allowed).
DETECT_BOUND_S = {
    "wrench_nan": 2 * DT,
    "wrench_inf": 2 * DT,
    "pose_nan": 2 * DT,
    "sensor_dropout": LIMITS.stale_after_s + 2 * DT,
    "primitive_raising": TREE_PERIOD_S + 2 * DT,  # the next tree tick raises
    "tree_stall": LIMITS.tree_deadline_s + 2 * DT,  # counted from the last heartbeat
    "tree_death": TREE_PERIOD_S + 2 * DT,
    "estop": 2 * DT,
    "force_spike": 0.5,  # the 145 N push needs ~0.2 s to build past 120 N
}


def check(r: DrillResult) -> None:
    assert r.stopped and r.outcome == f"stopped({r.expected_kind})", r.line()
    assert r.logged and r.cause, r.line()
    assert 0.0 <= r.detect_delay_s <= DETECT_BOUND_S[r.case], r.line()
    assert r.time_to_rest_s <= REST_BOUND_S, r.line()
    assert r.final_speed_m_per_s < REST_SPEED_M_PER_S, r.line()
    assert r.max_force_n <= r.force_bound_n, r.line()
    assert r.survived, r.line()


@pytest.mark.parametrize("case", sorted(CASES))
def test_gantry_survives_each_fault_in_its_scenario(case: str) -> None:
    r = run_drill(case, robot="gantry", seed=1)
    check(r)
    if r.scenario == "push":
        assert r.hold_force_n > 60.0  # it really was pressing when the fault came
        assert r.final_force_n < 10.0  # ...and the hold relieved the press
    else:
        assert r.max_force_n < 5.0  # free space: nothing touched


@pytest.mark.parametrize("case", sorted(c for c in CASES if c != "force_spike"))
def test_gantry_survives_each_fault_in_the_other_scenario(case: str) -> None:
    other = "free" if CASES[case][1] == "push" else "push"
    check(run_drill(case, robot="gantry", scenario=other, seed=2))  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "case", ["wrench_nan", "sensor_dropout", "tree_stall", "force_spike", "estop"]
)
def test_iiwa_survives_the_faults(case: str) -> None:
    check(run_drill(case, robot="iiwa", seed=3))


def test_force_spike_is_cut_at_the_limit() -> None:
    r = run_drill("force_spike", robot="gantry", seed=4)
    check(r)
    # the guard acts on the *sensed* force: it crossed the limit (and was cut within 5 N)...
    m = re.search(r"\|F\| = ([0-9.]+) N > limit 120 N", r.cause)
    assert m is not None, r.cause
    assert LIMITS.force_limit_n < float(m.group(1)) <= LIMITS.force_limit_n + 5.0
    # ...and the true contact force peaked there too, to within the sensor's dynamic error
    # (the F/T sensor also feels the payload's inertia: 120.2 N sensed at the trigger while
    # the contact peaked at 119.9 N on this seed)
    assert LIMITS.force_limit_n - 1.0 <= r.max_force_n <= LIMITS.force_limit_n + 5.0


def test_tree_stall_holds_only_after_the_deadline() -> None:
    r = run_drill("tree_stall", robot="gantry", seed=5)
    check(r)
    # the last heartbeat came at most one tree period before the stall began
    assert LIMITS.tree_deadline_s - TREE_PERIOD_S <= r.detect_delay_s
    assert "MG ran on the last config" in r.cause


def test_bad_drill_arguments_are_typed_errors() -> None:
    with pytest.raises(SafetyConfigError, match="case"):
        run_drill("meteor")
    with pytest.raises(SafetyConfigError, match="robot"):
        run_drill("estop", robot="ur5")  # type: ignore[arg-type]
    with pytest.raises(SafetyConfigError, match="scenario"):
        run_drill("force_spike", scenario="free")
