"""The piston fault runs of ``motiontree faults --piston``: the verdict and its criteria."""

from __future__ import annotations

import dataclasses

import pytest

from motiontree.runtime import RunSpecError
from motiontree.tasks.piston.fault_runs import (
    HELD_WITHIN_M,
    RELIEVED_N,
    PistonFaultResult,
    run_piston_fault,
)

pytestmark = pytest.mark.slow

GOOD = PistonFaultResult(
    kind="estop",
    robot="gantry",
    expected="estop",
    outcome="stopped(estop)",
    logged=True,
    cause="emergency stop: SIGUSR1 received",
    detect_delay_s=0.001,
    detect_bound_s=0.0025,
    final_force_n=0.5,
    final_speed_m_per_s=0.001,
    drift_m=0.0003,
)


@pytest.mark.parametrize(
    "change",
    [
        {"outcome": "stopped(tree_stall)"},
        {"outcome": "ok"},
        {"logged": False},
        {"detect_delay_s": 0.01},
        {"detect_delay_s": -0.001},
        {"final_force_n": RELIEVED_N},
        {"drift_m": HELD_WITHIN_M},
    ],
)
def test_each_criterion_alone_fails_the_case(change: dict[str, object]) -> None:
    assert GOOD.survived
    bad = dataclasses.replace(GOOD, **change)  # type: ignore[arg-type]
    assert not bad.survived and "survived=NO" in bad.line()


def test_an_estop_in_the_push_run_is_survived_and_measured_from_the_simulator() -> None:
    pytest.importorskip("mujoco")
    r = run_piston_fault("estop", robot="gantry")
    assert r.survived, r.line()
    assert r.cause == "emergency stop: SIGUSR1 received"
    assert r.line().startswith("piston:estop") and "survived=yes" in r.line()


def test_an_unknown_kind_names_the_field() -> None:
    with pytest.raises(RunSpecError) as e:
        run_piston_fault("meteor")
    assert e.value.field == "fault"
