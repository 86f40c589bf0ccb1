"""Faults injected into real piston runs: each ends in the matching safety stop, in time,
logged, with the pressing force relieved; plus the fault sink on its own (no physics)."""

from __future__ import annotations

import logging
from collections.abc import Iterator
from typing import Any

import pytest

from motiontree.motion import MotionConfig, superpose
from motiontree.runtime import HOLD_AFTER_STOP_S, Run, RunSpec, RunSpecError
from motiontree.safety import TreeLink
from motiontree.safety.faults import EXTRA_PUSH_N, FAULTS, FaultySink, LinkLostError, check_fault

DEBOUNCE_PERIODS = 10
"""The piston task's force_limit_samples (task.yaml, safety)."""
FAULT_AT_S = 2.2
"""Mid-push: in this run (A, 2.5 mm at 30°, seed 0) the head lands on the deck at ~1.75 s
and presses ~78 N from ~2.1 s on; it cannot enter (A has no Shake)."""
PUSH_SPEC = RunSpec(
    task="piston",
    variant="A",
    params={"misalignment_mm": 2.5, "direction_deg": 30.0},
    seed=0,
    robot="gantry",
    time_limit_s=4.0,
)
DETECT_WITHIN_S = {"tree_stall": 0.30, "force_spike": 0.10, "dropout": 0.02}
"""Detection bounds: the watchdog's 0.2 s deadline after the last completed tick; the mis-set
push must first build up past 120 N, then 10 ms debounce; the 10 ms stale-sample deadline.
Every other fault is caught within 2 control periods."""
RELIEVED_N = 10.0


@pytest.fixture(autouse=True)
def _quiet_safety_log() -> Iterator[None]:
    logger = logging.getLogger("motiontree.safety")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    yield
    logger.setLevel(level)


@pytest.mark.parametrize("kind", list(FAULTS))
def test_a_fault_mid_push_stops_the_run_with_its_kind_and_relieves_the_push(kind: str) -> None:
    from dataclasses import replace

    run = Run(replace(PUSH_SPEC, fault=kind, fault_at_s=FAULT_AT_S))
    r = run.run()
    assert r.outcome == f"stopped({FAULTS[kind]})" and r.ended == "safety_stop"
    first = r.safety_events[0]
    assert first["kind"] == FAULTS[kind] and first["cause"]
    bound = DETECT_WITHIN_S.get(kind, 0.0025 if kind != "tree_death" else 0.0525)
    assert 0.0 <= first["t_s"] - FAULT_AT_S <= bound
    assert run.stop_t_s is not None
    assert r.sim_time_s == pytest.approx(run.stop_t_s + HOLD_AFTER_STOP_S, abs=1e-6)
    assert not r.success and r.failure_mode == "safety_stop"  # physics: still on the deck
    # the safe hold: the 80 N (or 145 N) push has decayed by the end (simulator truth)
    assert run.scene.tool_contact_force_n() < RELIEVED_N


def test_force_spike_is_stopped_by_the_debounced_force_limit_not_by_an_impact() -> None:
    from dataclasses import replace

    r = Run(replace(PUSH_SPEC, fault="force_spike", fault_at_s=FAULT_AT_S)).run()
    assert r.outcome == "stopped(force_limit)"
    assert r.max_over_force_periods == DEBOUNCE_PERIODS  # it took the whole window
    assert "periods" in r.safety_events[0]["cause"]


def test_without_a_fault_the_touchdown_impacts_ride_through() -> None:
    r = Run(PUSH_SPEC).run()
    assert r.outcome == "ok" and r.safety_events == []
    assert r.max_force_n > 300.0  # the impact spikes were there ...
    assert r.max_over_force_periods < DEBOUNCE_PERIODS  # ... and shorter than the window


class _Link(TreeLink):
    def __init__(self) -> None:
        self.t = 0.0
        super().__init__(lambda: self.t)


def _push() -> Any:
    return superpose([], MotionConfig(x_g=(0.5, 0.0, 0.3), c_F=(0.0, 0.0, -80.0)))


def test_faulty_sink_forwards_until_the_fault_time() -> None:
    link = _Link()
    sink = FaultySink(link, "primitive_raise", at_s=1.0)
    sink.publish(_push())
    assert link.config is not None and link.beats == 1  # publishing beats
    link.t = 1.0
    with pytest.raises(LinkLostError, match=r"t=1\.000 s"):
        sink.publish(_push())


def test_faulty_sink_force_spike_adds_the_extra_push_and_keeps_the_rest() -> None:
    link = _Link()
    sink = FaultySink(link, "force_spike", at_s=0.5)
    sink.publish(_push())
    assert link.config is not None and link.config.c_F[2] == -80.0
    link.t = 0.5
    sink.publish(_push())
    assert link.config.c_F[2] == pytest.approx(-80.0 - EXTRA_PUSH_N)
    assert link.config.x_g == (0.5, 0.0, 0.3)


@pytest.mark.parametrize(
    ("kind", "at_s", "field", "needle"),
    [
        ("bogus", 1.0, "fault", "unknown fault"),
        ("estop", float("nan"), "fault_at_s", "finite"),
        ("estop", -1.0, "fault_at_s", ">= 0"),
    ],
)
def test_bad_fault_specs_are_typed_errors(kind: str, at_s: float, field: str, needle: str) -> None:
    assert check_fault(kind, at_s) is not None
    from dataclasses import replace

    with pytest.raises(RunSpecError) as e:
        Run(replace(PUSH_SPEC, fault=kind, fault_at_s=at_s))
    assert e.value.field == field and needle in e.value.reason
    assert check_fault(None, float("nan")) is None  # no fault: the time is not used
