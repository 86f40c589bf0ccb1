"""One insertion trial in MuJoCo: the Insert tree at 20 Hz, the MG and robot at 1 kHz.

The harness (this module) is the only place that touches ground truth: it places the
block at the true pose (nominal + misalignment), gives the controller the NOMINAL pose as
its target estimate, and judges success from the simulator (head >= 20 mm below the true
deck within the time limit). Everything random (misalignment direction when not given,
start pose) comes from one seeded generator: the same :class:`TrialSpec` gives the same
:class:`TrialResult`.

Example::

    result = run_trial(TrialSpec(experiment="C", misalignment_mm=3.0, direction_deg=45.0,
                                 seed=1, robot="gantry"))
    result.success, result.time_s, result.skills
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from motiontree.motion import Platform
from motiontree.robots.interface import Robot, RobotState
from motiontree.safety import SENSOR_FAULTS, FaultyRobot, Supervisor, TreeGuard
from motiontree.tasks.piston.errors import ExperimentSpecError
from motiontree.tasks.piston.faults import FaultySink, check_fault, raise_estop, signals_to_estop
from motiontree.tasks.piston.limits import piston_safety_limits
from motiontree.tasks.piston.tree import SKILL_NAMES, check_experiment, load_insert_tree
from motiontree.tasks.piston.world import InsertGeometry, TaskWorld
from motiontree.tree import Tree, TreeEvent
from motiontree.tree.status import RUNNING

ROBOTS = ("iiwa", "gantry")
SUCCESS_DEPTH_M = 0.020
HOLD_AFTER_STOP_S = 0.5
"""After a safety stop the run goes on this long in the safe hold (recorded), then ends."""


@dataclass(frozen=True)
class TrialSpec:
    """What to run. ``direction_deg`` None draws the direction from ``seed``.

    The start pose is random (seeded): the tool starts ``start_height_m`` (a range) above
    the estimated deck, offset horizontally by up to ``start_radius_m`` from it, so the
    Align motion differs per trial and so does the rod swing it excites.
    """

    experiment: str = "C"
    misalignment_mm: float = 0.0
    direction_deg: float | None = None
    seed: int = 0
    robot: str = "iiwa"
    time_limit_s: float = 60.0
    tick_hz: float = 20.0
    start_radius_m: float = 0.05
    start_height_m: tuple[float, float] = (0.20, 0.24)
    tree_params: Mapping[str, Any] = field(default_factory=dict)
    scene: Mapping[str, Any] = field(default_factory=dict)
    """Overrides of :class:`motiontree.sim.params.PistonSceneParams` fields (documented
    dimensions, e.g. ``{"chamfer_width_m": 0.0005}``) on top of the robot's defaults."""
    torque_feedback: bool = False
    fault: str | None = None
    """A fault to inject (:data:`motiontree.tasks.piston.faults.PISTON_FAULTS`), or None."""
    fault_at_s: float = 1.0
    """Simulated time of the injected fault, s."""

    def validate(self) -> None:
        check_experiment(self.experiment)
        if self.robot not in ROBOTS:
            raise ExperimentSpecError("robot", f"must be one of {ROBOTS}; got {self.robot!r}")
        checks = [
            ("misalignment_mm", 0.0 <= self.misalignment_mm <= 20.0, "must be in [0, 20] mm"),
            ("time_limit_s", 0.0 < self.time_limit_s <= 600.0, "must be in (0, 600] s"),
            ("tick_hz", 0.0 < self.tick_hz <= 1000.0, "must be in (0, 1000] Hz"),
            ("start_radius_m", 0.0 <= self.start_radius_m <= 0.2, "must be in [0, 0.2] m"),
            (
                "start_height_m",
                0.17 <= self.start_height_m[0] <= self.start_height_m[1] <= 0.4,
                "needs 0.17 <= low <= high <= 0.4 m (the rod must start clear of the deck)",
            ),
        ]
        if self.direction_deg is not None and not math.isfinite(self.direction_deg):
            checks.append(("direction_deg", False, "must be finite"))
        bad_fault = check_fault(self.fault, self.fault_at_s)
        if bad_fault is not None:
            checks.append((bad_fault[0], False, bad_fault[1]))
        for name, ok, reason in checks:
            if not ok:
                raise ExperimentSpecError(name, reason)


@dataclass
class TrialResult:
    """What happened. ``skills`` lists the Fig. 6 skills activated, in order of first
    activation; ``activations`` counts activations per skill."""

    spec: dict[str, Any]
    success: bool
    time_s: float | None
    """Simulated time to success (None on failure)."""
    max_force_n: float
    """Largest sensed force norm at the 1 kHz control rate (impact peaks included), N."""
    max_force_tick_n: float
    """Largest sensed force norm at the tree ticks (what a 20 Hz recording shows), N."""
    max_contact_force_n: float
    """Largest true contact force on the payload (ground truth), N."""
    skills: list[str]
    activations: dict[str, int]
    sim_time_s: float
    wall_time_s: float
    real_time_factor: float
    raw_step_ratio: float
    loop_steps_per_s: float
    raw_steps_per_s: float
    misalignment_m: tuple[float, float]
    final_head_depth_m: float
    rod_block_contact: bool
    """The rod or big end touched the block at some tick."""
    outcome: str = "ok"
    """The safety layer's verdict: ``ok``, or ``stopped(<kind>)`` of the first fault."""
    safety_events: list[dict[str, Any]] = field(default_factory=list)
    """Every logged fault: ``{"t_s", "kind", "cause"}`` (controller clock)."""
    max_over_force_periods: int = 0
    """Longest run of consecutive 1 kHz periods over the force limit (the stop needs
    :data:`~motiontree.tasks.piston.limits.DEBOUNCE_PERIODS`)."""

    def summary(self) -> dict[str, Any]:
        """The JSON object ``motiontree run --json`` prints."""
        d = asdict(self)
        for k in (
            "time_s",
            "max_force_n",
            "max_force_tick_n",
            "max_contact_force_n",
            "sim_time_s",
            "wall_time_s",
            "real_time_factor",
            "raw_step_ratio",
            "loop_steps_per_s",
            "raw_steps_per_s",
            "final_head_depth_m",
        ):
            if d[k] is not None:
                d[k] = round(float(d[k]), 4)
        d["misalignment_m"] = [round(v, 6) for v in self.misalignment_m]
        for e in d["safety_events"]:
            e["t_s"] = round(float(e["t_s"]), 4)
        return d


def misalignment_vector(magnitude_m: float, direction_rad: float) -> tuple[float, float]:
    return (magnitude_m * math.cos(direction_rad), magnitude_m * math.sin(direction_rad))


SampleSink = Callable[[Any], None]


class Trial:
    """A built trial: scene, robot, safety supervisor, world model, tree; :meth:`run` runs it.

    The closed loop is the safety layer's (docs/safety.md): MotionCtrl publishes to the
    :class:`~motiontree.safety.Supervisor`'s :class:`~motiontree.safety.TreeLink`, the tree
    is ticked through a :class:`~motiontree.safety.TreeGuard`, and every 1 kHz period is a
    ``Supervisor.step`` (guards + MG + reference) and one robot step. ``sim_robot`` is the
    simulated robot; ``robot`` is what the controller reads (the same object, or a
    :class:`~motiontree.safety.FaultyRobot` over it when a sensor fault is injected).
    """

    def __init__(self, spec: TrialSpec, *, scene_params: Any = None) -> None:
        spec.validate()
        from motiontree.robots.gantry import GantrySim
        from motiontree.robots.iiwa import IiwaSim
        from motiontree.sim.params import default_params
        from motiontree.sim.scene import PistonScene

        self.spec = spec
        rng = np.random.default_rng(spec.seed)
        direction = (
            math.radians(spec.direction_deg)
            if spec.direction_deg is not None
            else float(rng.uniform(0.0, 2.0 * math.pi))
        )
        self.misalignment_m = misalignment_vector(spec.misalignment_mm * 1e-3, direction)
        radius = spec.start_radius_m * math.sqrt(float(rng.uniform()))
        phi = float(rng.uniform(0.0, 2.0 * math.pi))
        height = float(rng.uniform(*spec.start_height_m))
        if scene_params is None:
            scene_params = default_params(spec.robot)
        if spec.scene:
            try:
                scene_params = dataclasses.replace(scene_params, **dict(spec.scene))
            except TypeError as e:
                raise ExperimentSpecError("scene", f"unknown scene parameter: {e}") from None
        self.scene = PistonScene(scene_params, robot=spec.robot)  # type: ignore[arg-type]
        self.scene.set_misalignment(self.misalignment_m)
        # the controller's belief: the nominal (CAD / calibration) pose of the cylinder
        self.target_estimate = tuple(float(v) for v in self.scene.nominal_target_position())
        tx, ty, tz = self.target_estimate
        start = np.array([tx + radius * math.cos(phi), ty + radius * math.sin(phi), tz + height])
        cls = IiwaSim if spec.robot == "iiwa" else GantrySim
        self.sim_robot = cls(self.scene, start_position=start)
        self.sim_robot.reset(start)
        self.robot: Robot = self.sim_robot
        if spec.fault in SENSOR_FAULTS:
            faulty = FaultyRobot(self.sim_robot)
            faulty.inject(spec.fault, spec.fault_at_s)  # robot time = controller clock
            self.robot = faulty
        self.geometry = InsertGeometry.from_scene(self.scene.params)
        self.task_world = TaskWorld(self.geometry, self.target_estimate)
        self.supervisor = Supervisor(
            self.robot,
            Platform(),
            piston_safety_limits(spec.tick_hz),
            torque_feedback=spec.torque_feedback,
        )
        link = self.supervisor.link
        sink: Any = link
        if spec.fault in ("primitive_raise", "force_spike"):
            sink = FaultySink(link, spec.fault, spec.fault_at_s)
        params = {"sink": sink, **dict(spec.tree_params)}
        self.tree: Tree = load_insert_tree(
            spec.experiment, world=self.task_world.world, params=params
        )
        self.guard = TreeGuard(self.tree, link)
        self.activations: dict[str, int] = {}
        self.control_log: Any = None
        self.control_steps = 0
        self.stop_t_s: float | None = None
        """Simulated time the safety stop was noticed at a tick (None: no stop)."""
        self.tree.add_listener(self._on_event)

    def _on_event(self, ev: TreeEvent) -> None:
        if ev.kind == "activate":
            name = ev.path.rsplit("/", 1)[-1]
            if name in SKILL_NAMES:
                self.activations[name] = self.activations.get(name, 0) + 1

    def active_skills(self) -> tuple[str, ...]:
        return tuple(
            n.name for n in self.tree.nodes() if n.status is RUNNING and n.name in SKILL_NAMES
        )

    def run(
        self,
        *,
        on_sample: SampleSink | None = None,
        raw_replay: bool = True,
        settle_after_success_s: float = 0.5,
        handle_signals: bool = False,
    ) -> TrialResult:
        """Tick until success (+ ``settle_after_success_s``), the time limit, or
        :data:`HOLD_AFTER_STOP_S` after a safety stop.

        ``raw_replay`` measures ``raw_step_ratio`` by replaying the run's joint torques with
        raw ``mj_step`` afterwards (:mod:`motiontree.tasks.piston.replay`); it costs about
        the physics time of the run again, so sweeps turn it off (ratio reported as 0).
        ``handle_signals`` (main thread only) turns SIGINT / SIGTERM / SIGUSR1 during the run
        into an e-stop: the robot holds, the run ends normally and says ``stopped(estop)``.
        """
        from motiontree.tasks.piston.samples import make_sample

        spec, robot, sup = self.spec, self.robot, self.supervisor
        steps_per_tick = max(1, round(1.0 / (spec.tick_hz * robot.control_dt_s)))
        order: list[str] = []
        success_t: float | None = None
        rod_contact = False
        tick_fmax = 0.0
        log = None
        if raw_replay:
            from motiontree.tasks.piston.replay import ControlLog

            log = ControlLog(self.scene, round(spec.time_limit_s / robot.control_dt_s) + 1)
        self.control_log = log
        hook = log.log if log is not None else None
        stall_at = spec.fault_at_s if spec.fault == "tree_stall" else math.inf
        wall0 = time.perf_counter()
        t = 0.0
        with signals_to_estop(sup, handle_signals):
            while True:
                t, s, usable = self._sense()
                good = s if usable else None
                if good is not None:
                    tick_fmax = max(tick_fmax, good.force_norm_n)
                if sup.stopped and self.stop_t_s is None:
                    self._stop(t)
                if self.stop_t_s is None and good is not None and t < stall_at:
                    self.task_world.sync(
                        position=good.position.tolist(),
                        quaternion=good.quaternion.tolist(),
                        force_norm_n=good.force_norm_n,
                    )
                    self.guard.tick(t)
                for name in self.activations:
                    if name not in order:
                        order.append(name)
                truth = self.scene.truth()
                rod_contact = rod_contact or truth.rod_block_contact
                if success_t is None and truth.head_depth_m >= SUCCESS_DEPTH_M:
                    success_t = t
                if on_sample is not None and s is not None:
                    on_sample(make_sample(self, s, truth))
                if t >= spec.time_limit_s - 1e-9:
                    break
                if success_t is not None and t - success_t >= settle_after_success_s:
                    break
                if self.stop_t_s is not None and t - self.stop_t_s >= HOLD_AFTER_STOP_S - 1e-9:
                    break
                self._control(steps_per_tick, hook)
        wall = time.perf_counter() - wall0
        return self._result(t, wall, success_t, order, tick_fmax, rod_contact, log)

    def _sense(self) -> tuple[float, RobotState | None, bool]:
        """(simulated time, what the controller reads, whether the tree may use it) at a
        tick. The reading is None when it raised; it is not usable when not finite — the
        supervisor stops on it, the tree does not see it, the recording does."""
        if self.robot is self.sim_robot:  # no injected sensor fault: one read
            s = self.sim_robot.state()
            return float(s.time_s), s, True
        t = float(self.sim_robot.state().time_s)
        try:
            s = self.robot.state()
        except Exception:  # a sensor_raise fault: the supervisor logs it
            return t, None, False
        values = s.position.tolist() + s.quaternion.tolist() + s.wrench.tolist()
        return t, s, math.isfinite(sum(values))

    def _stop(self, t: float) -> None:
        """The supervisor stopped the robot: halt the tree (no more ticks, its primitives
        end), keep recording the hold."""
        self.stop_t_s = t
        if not self.guard.failed:  # a failed guard has halted the tree already
            self.tree.halt()

    def _control(self, n_steps: int, hook: Callable[[], None] | None) -> None:
        """``n_steps`` control periods: supervisor (guards + MG + reference), robot step."""
        sup, robot = self.supervisor, self.robot
        spec = self.spec
        if spec.fault == "estop":
            estop_at = spec.fault_at_s
            for _ in range(n_steps):
                if sup.now() >= estop_at and not sup.stopped:
                    raise_estop(sup)
                    estop_at = math.inf
                sup.step_fast()
                robot.step(1)
                if hook is not None:
                    hook()
        else:  # the same loop without the e-stop drill's clock check (hoisted: 1 kHz)
            step, robot_step = sup.step_fast, robot.step
            if hook is not None:
                for _ in range(n_steps):
                    step()
                    robot_step(1)
                    hook()
            else:
                for _ in range(n_steps):
                    step()
                    robot_step(1)
        self.control_steps += n_steps

    def _result(
        self,
        t: float,
        wall: float,
        success_t: float | None,
        order: list[str],
        tick_fmax: float,
        rod_contact: bool,
        log: Any,
    ) -> TrialResult:
        sup = self.supervisor
        substeps = self.scene.params.substeps
        loop_rate = self.control_steps * substeps / wall if wall > 0 else 0.0
        raw = log.replay_steps_per_s() if log is not None else 0.0
        final = self.scene.truth()
        return TrialResult(
            spec=asdict(self.spec),
            success=success_t is not None,
            time_s=success_t,
            max_force_n=sup.max_force_n,
            max_force_tick_n=tick_fmax,
            max_contact_force_n=final.max_contact_force_n,
            skills=order,
            activations=dict(self.activations),
            sim_time_s=t,
            wall_time_s=wall,
            real_time_factor=t / wall if wall > 0 else 0.0,
            raw_step_ratio=loop_rate / raw if raw > 0 else 0.0,
            loop_steps_per_s=loop_rate,
            raw_steps_per_s=raw,
            misalignment_m=self.misalignment_m,
            final_head_depth_m=final.head_depth_m,
            rod_block_contact=rod_contact,
            outcome=str(sup.outcome),
            safety_events=[{"t_s": e.t_s, "kind": e.kind, "cause": e.cause} for e in sup.events],
            max_over_force_periods=sup.max_over_force_periods,
        )


def run_trial(
    spec: TrialSpec,
    *,
    on_sample: SampleSink | None = None,
    raw_replay: bool = True,
    scene_params: Any = None,
) -> TrialResult:
    """Build and run one trial (see module docstring)."""
    return Trial(spec, scene_params=scene_params).run(on_sample=on_sample, raw_replay=raw_replay)
