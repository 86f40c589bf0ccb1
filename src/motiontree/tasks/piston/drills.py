"""Fault drills: each fault case of docs/safety.md run in the MuJoCo piston scene.

A drill is a run of ``drill.yaml`` (:mod:`motiontree.runtime`) with one fault injected
(:mod:`motiontree.safety.faults`): the robot (gantry or iiwa) either presses 80 N on the
engine block's deck (``"push"``: the block 10-15 mm off, so the head rests on the deck
edge and cannot enter) or draws a 130 N circle in the air (``"free"``). The drill watches
the simulator's truth at every control period — never shown to the controller — and
measures how fast the robot came to rest after the stop and the largest contact force.

Example::

    r = run_drill("wrench_nan", robot="gantry")
    print(r.line())          # wrench_nan robot=gantry scenario=push stopped=yes ...
    assert r.survived
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Final, Literal

import numpy as np

from motiontree.runtime import Run, RunSpec
from motiontree.safety.errors import SafetyConfigError
from motiontree.safety.events import (
    ESTOP,
    FORCE_LIMIT,
    NON_FINITE_POSE,
    NON_FINITE_WRENCH,
    PRIMITIVE_ERROR,
    STALE_SENSOR,
    TREE_DIED,
    TREE_STALL,
)
from motiontree.safety.limits import SafetyLimits

Scenario = Literal["push", "free"]
RobotName = Literal["gantry", "iiwa"]
DRILL_TASK = Path(__file__).with_name("drill.yaml")

CASES: Final[dict[str, tuple[str, Scenario, str]]] = {
    "wrench_nan": (NON_FINITE_WRENCH, "push", "wrench_nan"),
    "wrench_inf": (NON_FINITE_WRENCH, "push", "wrench_inf"),
    "pose_nan": (NON_FINITE_POSE, "free", "pose_nan"),
    "sensor_dropout": (STALE_SENSOR, "free", "dropout"),
    "primitive_raising": (PRIMITIVE_ERROR, "push", "primitive_raise"),
    "tree_stall": (TREE_STALL, "push", "tree_stall"),
    "tree_death": (TREE_DIED, "free", "tree_death"),
    "estop": (ESTOP, "free", "estop"),
    "force_spike": (FORCE_LIMIT, "push", "force_spike"),
}
"""case → (the SafetyEvent kind it must produce, its default scenario, the run's fault)."""

PUSH_N: Final = 80.0
HEAD_HALF_HEIGHT_M: Final = 0.025
TREE_PERIOD_S: Final = 0.05
SETTLE_S: Final = 1.0
AFTER_S: Final = 0.8
REST_SPEED_M_PER_S: Final = 0.005
REST_BOUND_S: Final = 0.5
"""Guarantee: the tool's true speed stays under 5 mm/s from at most 0.5 s after the fault
is detected (docs/safety.md)."""
FREE_FORCE_BOUND_N: Final = 5.0
PUSH_MARGIN_N: Final = 10.0
RELIEVED_FORCE_N: Final = 10.0
"""Guarantee: at the end of the drill (0.8 s after the fault) a pressing force has decayed
below this."""


@dataclass(frozen=True)
class DrillResult:
    """What one drill measured (truth from the simulator) and what the supervisor logged."""

    case: str
    robot: str
    scenario: str
    expected_kind: str
    outcome: str
    stopped: bool
    logged: bool
    cause: str
    inject_t_s: float
    detect_delay_s: float
    time_to_rest_s: float
    max_force_n: float
    force_bound_n: float
    final_force_n: float
    hold_force_n: float
    final_speed_m_per_s: float

    @property
    def survived(self) -> bool:
        """Stopped with the expected kind, logged, at rest in time, force in bound."""
        return (
            self.stopped
            and self.logged
            and self.outcome == f"stopped({self.expected_kind})"
            and self.time_to_rest_s <= REST_BOUND_S
            and self.max_force_n <= self.force_bound_n
            and self.final_force_n <= max(RELIEVED_FORCE_N, FREE_FORCE_BOUND_N)
            and self.final_speed_m_per_s < REST_SPEED_M_PER_S
        )

    def line(self) -> str:
        return (
            f"{self.case:<18} robot={self.robot:<6} scenario={self.scenario:<4} "
            f"stopped={'yes' if self.stopped else 'NO '} outcome={self.outcome:<26} "
            f"detect={self.detect_delay_s * 1e3:6.1f}ms rest={self.time_to_rest_s:5.3f}s "
            f"max_force={self.max_force_n:6.1f}N (bound {self.force_bound_n:5.1f}N) "
            f"final_force={self.final_force_n:5.1f}N logged={'yes' if self.logged else 'NO'} "
            f"survived={'yes' if self.survived else 'NO'}"
        )


class _Watch:
    """The drill's 1 kHz look at the truth: from the injection on, the largest contact
    force; after the stop, the last time the tool still moved and the holding force."""

    def __init__(self, run: Run, inject_t_s: float) -> None:
        self.run = run
        self.inject_t_s = inject_t_s
        self.injected = False
        self.last_moving_t = -math.inf
        self.hold_force_n = 0.0

    def __call__(self, now: float) -> None:
        run = self.run
        if not self.injected and now >= self.inject_t_s:
            self.injected = True
            run.scene.reset_truth_stats()
        if not self.injected:
            return
        sup = run.supervisor
        if sup.stopped:
            speed = float(np.linalg.norm(run.sim_robot.state().linear_velocity))
            if speed >= REST_SPEED_M_PER_S:
                self.last_moving_t = now
            if self.hold_force_n == 0.0:
                self.hold_force_n = run.scene.tool_contact_force_n()


def run_drill(
    case: str,
    *,
    robot: RobotName = "gantry",
    scenario: Scenario | None = None,
    seed: int = 0,
    limits: SafetyLimits | None = None,
) -> DrillResult:
    """Run one fault case in the simulator and measure it (see module doc)."""
    if case not in CASES:
        raise SafetyConfigError("run_drill", "case", f"unknown {case!r}; known: {', '.join(CASES)}")
    if robot not in ("gantry", "iiwa"):
        raise SafetyConfigError("run_drill", "robot", f"must be gantry or iiwa, got {robot!r}")
    expected, default_scenario, fault = CASES[case]
    scen: Scenario = scenario or default_scenario
    if scen not in ("push", "free"):
        raise SafetyConfigError("run_drill", "scenario", f"must be push or free, got {scen!r}")
    if case == "force_spike" and scen != "push":
        raise SafetyConfigError(
            "run_drill",
            "scenario",
            "force_spike is a push case: in free space there is no contact force to limit",
        )
    rng = np.random.default_rng(seed)
    params: dict[str, float] = {}
    tree_params: dict[str, object] = {}
    if scen == "push":
        # a few mm off the bore: the head's rim rests on the deck edge, the rod hangs in the
        # bore, the head cannot enter — it can only press. The robot lands softly on its own
        # impedance before the run (a preload of ~4 N measured), then the tree presses.
        params = {
            "offset_y_m": 0.010 + 0.005 * float(rng.random()),
            "start_above_deck_m": HEAD_HALF_HEIGHT_M + 0.001,
            "settle_below_m": 0.003,
        }
        tree_params = {"push_n": -PUSH_N, "goal": "start"}
    else:  # 25 cm up: the rod's big end clears the block while the arm cruises
        tree_params = {"goal": "home"}
    inject_t_s = SETTLE_S + 0.2 * float(rng.random())
    spec = RunSpec(
        task=str(DRILL_TASK),
        robot=robot,
        variant=scen,
        seed=seed,
        params=params,
        tree_params=tree_params,
        time_limit_s=inject_t_s + AFTER_S,
        fault=fault,
        fault_at_s=inject_t_s,
    )
    run = Run(spec)
    if limits is not None:
        run.supervisor.limits = limits
    watch = _Watch(run, inject_t_s)
    logger = logging.getLogger("motiontree.safety")
    level = logger.level
    logger.setLevel(logging.CRITICAL)  # the result line says it
    try:
        run.run(on_period=watch, hold_after_stop_s=math.inf)
    finally:
        logger.setLevel(level)
    return _result(run, case, scen, expected, watch, limits or run.supervisor.limits)


def _result(
    run: Run, case: str, scenario: str, expected: str, watch: _Watch, limits: SafetyLimits
) -> DrillResult:
    sup = run.supervisor
    fault_t = sup.fault_t_s
    detect = (fault_t - watch.inject_t_s) if fault_t is not None else math.inf
    rest = max(0.0, watch.last_moving_t - fault_t) if fault_t is not None else math.inf
    events = [e for e in sup.events if e.kind == expected]
    if scenario == "free":
        bound = FREE_FORCE_BOUND_N
    elif case == "force_spike":
        bound = limits.force_limit_n + PUSH_MARGIN_N
    else:
        bound = PUSH_N + PUSH_MARGIN_N
    return DrillResult(
        case=case,
        robot=run.robot_name,
        scenario=scenario,
        expected_kind=expected,
        outcome=str(sup.outcome),
        stopped=sup.stopped,
        logged=bool(events),
        cause=events[0].cause if events else (str(sup.events[0]) if sup.events else ""),
        inject_t_s=watch.inject_t_s,
        detect_delay_s=detect,
        time_to_rest_s=rest,
        max_force_n=run.scene.max_tool_contact_force_n,
        force_bound_n=bound,
        final_force_n=run.scene.tool_contact_force_n(),
        hold_force_n=watch.hold_force_n,
        final_speed_m_per_s=float(np.linalg.norm(run.sim_robot.state().linear_velocity)),
    )
