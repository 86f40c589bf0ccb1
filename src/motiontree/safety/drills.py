"""Fault drills: each fault case of docs/safety.md run in the MuJoCo piston scene.

A drill puts the simulated robot (:class:`~motiontree.robots.gantry.GantrySim` or
:class:`~motiontree.robots.iiwa.IiwaSim`) either pressing 80 N on the engine block's deck
(``"push"``) or moving freely at up to v_max (``"free"``), with a one-primitive tree ticked
at 20 Hz in a :class:`TreeRunner` thread and the :class:`Supervisor` in the 1 kHz loop;
then injects one fault and measures, from the simulator's ground truth (never shown to the
controller), how fast the robot came to rest and the largest contact force afterwards.

Example::

    r = run_drill("wrench_nan", robot="gantry")
    print(r.line())          # wrench_nan stopped=yes rest=0.08s max_force=79.9N logged=yes
    assert r.survived

The tree thread runs in lock-step with the simulated clock (the loop waits for each tick to
end, which only a simulation may do: the sim runs faster than real time). A tick that
raises or kills the thread ends too, so those cases stay deterministic; in the stall case
the loop stops waiting at the fault, so the stalled tick really stalls while the
controller keeps running.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from typing import Final, Literal

import numpy as np

from motiontree.motion import MotionConfig, circular_search, guarded_motion, superpose
from motiontree.robots.interface import Reference, Robot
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
from motiontree.safety.inject import FaultyRobot
from motiontree.safety.limits import SafetyLimits
from motiontree.safety.link import TreeLink
from motiontree.safety.supervisor import Supervisor
from motiontree.safety.tree_guard import TreeGuard, TreeRunner
from motiontree.tree import Primitive, Status, TickContext, Tree

Scenario = Literal["push", "free"]
RobotName = Literal["gantry", "iiwa"]

CASES: Final[dict[str, tuple[str, Scenario]]] = {
    "wrench_nan": (NON_FINITE_WRENCH, "push"),
    "wrench_inf": (NON_FINITE_WRENCH, "push"),
    "pose_nan": (NON_FINITE_POSE, "free"),
    "sensor_dropout": (STALE_SENSOR, "free"),
    "primitive_raising": (PRIMITIVE_ERROR, "push"),
    "tree_stall": (TREE_STALL, "push"),
    "tree_death": (TREE_DIED, "free"),
    "estop": (ESTOP, "free"),
    "force_spike": (FORCE_LIMIT, "push"),
}
"""case → (the SafetyEvent kind it must produce, its default scenario)."""

PUSH_N: Final = 80.0
SPIKE_PUSH_N: Final = 145.0
"""The force_spike case: a mis-set Push asks for 145 N (inside the MG's F_max = 150 N, so
only the supervisor's 120 N limit can stop it)."""
FREE_CIRCLE_N: Final = 130.0
PRE_SETTLE_STEPS: Final = 500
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


class _Press(Primitive):
    """The drill's whole tree: publish a push (or a free move) every tick; misbehave on cue."""

    def __init__(self, drill: _Drill) -> None:
        super().__init__("Press")
        self.drill = drill

    def on_tick(self, ctx: TickContext) -> Status:
        d = self.drill
        faulty = ctx.now >= d.inject_t_s
        if faulty and d.case == "primitive_raising":
            raise RuntimeError("gripper driver lost the piston")
        if faulty and d.case == "tree_stall":
            d.stall_entered.set()
            d.gate.wait(30.0)  # a tick that does not return on time (freed at drill end)
        if faulty and d.case == "tree_death":
            raise SystemExit("tree process exiting")
        d.link.publish(d.config(faulty))
        return Status.RUNNING


class _Drill:
    def __init__(
        self, case: str, robot: RobotName, scenario: Scenario, seed: int, limits: SafetyLimits
    ) -> None:
        from motiontree.robots.gantry import GantrySim
        from motiontree.robots.iiwa import IiwaSim
        from motiontree.sim.scene import PistonScene

        rng = np.random.default_rng(seed)
        self.case, self.scenario = case, scenario
        self.gate = threading.Event()
        self.stall_entered = threading.Event()
        cls = GantrySim if robot == "gantry" else IiwaSim
        self.scene = PistonScene(robot=cls.kind)
        target = self.scene.nominal_target_position()
        half = self.scene.params.head_height_m / 2
        if scenario == "push":
            # a few mm off the bore: the head's rim rests on the deck edge, the rod hangs
            # in the bore, the head cannot enter — it can only press
            self.scene.set_misalignment((0.0, 0.010 + 0.005 * rng.random()))
            start = target + np.array([0.0, 0.0, half + 0.001])
        else:  # 25 cm up: the rod's big end clears the block while the arm cruises
            start = target + np.array([0.0, 0.0, 0.25])
        self.sim: Robot = cls(self.scene, start_position=start)
        if scenario == "push":  # land softly on the robot's own impedance (~8 N preload)
            self.sim.command(Reference(position=start - np.array([0.0, 0.0, 0.003])))
        self.sim.step(PRE_SETTLE_STEPS)  # the rod and the contacts settle from the reset
        self.sim_t0_s = float(self.sim.state().time_s)  # robot time when the loop starts
        self.robot = FaultyRobot(self.sim)
        self.inject_t_s = SETTLE_S + 0.2 * float(rng.random())
        self.limits = limits
        self.sup = Supervisor(self.robot, limits=limits)
        self.link: TreeLink = self.sup.link
        s = self.sim.state()
        p = s.position.tolist()
        if scenario == "push":
            base = MotionConfig(x_g=(p[0], p[1], p[2]))
            self._normal = superpose([guarded_motion(-PUSH_N)], base).config
            self._faulty = superpose([guarded_motion(-SPIKE_PUSH_N)], base).config
        else:  # a circular search in the air: ~3 cm circle at 1 Hz, ~0.17 m/s throughout
            base = MotionConfig(x_g=(p[0], p[1], p[2]))
            self._normal = superpose([circular_search(FREE_CIRCLE_N, 1.0)], base).config
            self._faulty = self._normal

    def config(self, faulty: bool) -> MotionConfig:
        return self._faulty if faulty and self.case == "force_spike" else self._normal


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
    expected, default_scenario = CASES[case]
    scen: Scenario = scenario or default_scenario
    if scen not in ("push", "free"):
        raise SafetyConfigError("run_drill", "scenario", f"must be push or free, got {scen!r}")
    if case == "force_spike" and scen != "push":
        raise SafetyConfigError(
            "run_drill",
            "scenario",
            "force_spike is a push case: in free space there is no contact force to limit",
        )
    d = _Drill(case, robot, scen, seed, limits or SafetyLimits())
    runner = TreeRunner(TreeGuard(Tree(_Press(d)), d.link))
    try:
        return _run(d, runner, expected)
    finally:
        d.gate.set()
        runner.stop()


def _run(d: _Drill, runner: TreeRunner, expected: str) -> DrillResult:
    """The drill's 1 kHz loop: tick the tree every 50 ms, inject at ``inject_t_s``, and
    watch the true speed and the holding force after the stop."""
    sup, sim, dt = d.sup, d.sim, d.sim.control_dt_s
    _arm_sensor_fault(d)
    tree_every = round(TREE_PERIOD_S / dt)
    n_total = round((d.inject_t_s + AFTER_S) / dt)
    lockstep = True
    injected = False
    hold_force = 0.0
    last_moving_t = -math.inf
    for n in range(n_total):
        now = sup.now()
        if not injected and now >= d.inject_t_s:
            injected = True
            lockstep = _inject(d)
        if n % tree_every == 0:
            runner.request_tick(now)
            if lockstep:
                runner.wait_idle(10.0)
        sup.step()
        sim.step(1)
        if injected:
            truth = sim.state()
            speed = float(np.linalg.norm(truth.linear_velocity))
            if sup.stopped and speed >= REST_SPEED_M_PER_S:
                last_moving_t = now
        if sup.stopped and sup.fault_t_s is not None and hold_force == 0.0:
            hold_force = d.scene.truth().head_force_n
    return _result(d, expected, last_moving_t, hold_force)


def _arm_sensor_fault(d: _Drill) -> None:
    """Arm the sensor-side cases on the robot (they fire on robot time, at the inject time)."""
    at_s = d.sim_t0_s + d.inject_t_s
    if d.case in ("wrench_nan", "wrench_inf", "pose_nan"):
        d.robot.inject(d.case, at_s)
    elif d.case == "sensor_dropout":
        d.robot.inject("dropout", at_s)


def _inject(d: _Drill) -> bool:
    """At the inject time: restart the truth statistics, raise the e-stop signal (estop
    case). Whether the loop keeps waiting for each tick (not once the tree stalls)."""
    d.scene.reset_truth_stats()
    if d.case == "estop":
        import signal

        from motiontree.safety.signals import stop_on_signals

        with stop_on_signals(d.sup):
            signal.raise_signal(signal.SIGUSR1)  # what `kill -USR1 <pid>` does
    # the stalled tick never returns: from now on never wait
    return d.case != "tree_stall"


def _result(d: _Drill, expected: str, last_moving_t: float, hold_force: float) -> DrillResult:
    """What the drill measured, from the simulator's truth and the supervisor's log."""
    sup, sim = d.sup, d.sim
    t = d.scene.truth()
    fault_t = sup.fault_t_s
    detect = (fault_t - d.inject_t_s) if fault_t is not None else math.inf
    rest = max(0.0, last_moving_t - fault_t) if fault_t is not None else math.inf
    events = [e for e in sup.events if e.kind == expected]
    return DrillResult(
        case=d.case,
        robot=sim_kind(d),
        scenario=d.scenario,
        expected_kind=expected,
        outcome=str(sup.outcome),
        stopped=sup.stopped,
        logged=bool(events),
        cause=events[0].cause if events else (str(sup.events[0]) if sup.events else ""),
        inject_t_s=d.inject_t_s,
        detect_delay_s=detect,
        time_to_rest_s=rest,
        max_force_n=t.max_contact_force_n,
        force_bound_n=_force_bound(d),
        final_force_n=max(t.head_force_n, t.rod_force_n, t.gripper_force_n),
        hold_force_n=hold_force,
        final_speed_m_per_s=float(np.linalg.norm(sim.state().linear_velocity)),
    )


def sim_kind(d: _Drill) -> str:
    return str(d.scene.robot_kind)


def _force_bound(d: _Drill) -> float:
    """The stated contact-force bound after the fault (docs/safety.md, "guarantees")."""
    if d.scenario == "free":
        return FREE_FORCE_BOUND_N
    if d.case == "force_spike":
        return d.limits.force_limit_n + PUSH_MARGIN_N
    return PUSH_N + PUSH_MARGIN_N
