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

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from motiontree.motion import Platform
from motiontree.robots.interface import Robot, RobotState
from motiontree.safety import SENSOR_FAULTS, FaultyRobot, Supervisor, TreeGuard
from motiontree.tasks.piston.errors import ExperimentSpecError
from motiontree.tasks.piston.faults import FaultySink, raise_estop, signals_to_estop
from motiontree.tasks.piston.limits import piston_safety_limits
from motiontree.tasks.piston.scene_overrides import apply_scene_overrides
from motiontree.tasks.piston.tree import SKILL_NAMES, load_insert_tree
from motiontree.tasks.piston.trial_result import TrialResult
from motiontree.tasks.piston.trial_spec import ROBOTS, TrialSpec
from motiontree.tasks.piston.world import InsertGeometry, TaskWorld
from motiontree.tree import Tree, TreeEvent
from motiontree.tree.status import RUNNING

if TYPE_CHECKING:
    from motiontree.sim.truth import Truth

__all__ = [
    "HOLD_AFTER_STOP_S",
    "ROBOTS",
    "SUCCESS_DEPTH_M",
    "SampleSink",
    "Trial",
    "TrialResult",
    "TrialSpec",
    "misalignment_vector",
    "run_trial",
]

SUCCESS_DEPTH_M = 0.020
HOLD_AFTER_STOP_S = 0.5
"""After a safety stop the run goes on this long in the safe hold (recorded), then ends."""


def misalignment_vector(magnitude_m: float, direction_rad: float) -> tuple[float, float]:
    return (magnitude_m * math.cos(direction_rad), magnitude_m * math.sin(direction_rad))


SampleSink = Callable[[Any], None]
_Emit = Callable[[RobotState, "Truth"], None]


def _scene_params(spec: TrialSpec, scene_params: Any) -> Any:
    """The scene parameters: ``scene_params`` (default: the robot's), ``spec.scene`` on top."""
    from motiontree.sim.params import default_params

    if scene_params is None:
        scene_params = default_params(spec.robot)
    if spec.scene:
        try:
            scene_params = apply_scene_overrides(scene_params, spec.scene)
        except TypeError as e:
            raise ExperimentSpecError("scene", f"unknown scene parameter: {e}") from None
    return scene_params


def _check_tick_rate(tick_hz: float, control_dt_s: float) -> None:
    """The tree ticks every whole number of control periods: refuse a rate that is not one,
    rather than run at another rate than the spec (and the result) say."""
    periods = 1.0 / (tick_hz * control_dt_s)
    if abs(periods - round(periods)) > 1e-6 * periods:
        raise ExperimentSpecError(
            "tick_hz",
            f"must divide the {1.0 / control_dt_s:g} Hz control rate (the tree ticks every "
            f"whole number of control periods); got {tick_hz:g} Hz",
        )


@dataclass
class _Tally:
    """What a run has seen so far, tick by tick (what its :class:`TrialResult` reports)."""

    order: list[str] = field(default_factory=list)
    """Skills in order of first activation."""
    success_t: float | None = None
    rod_contact: bool = False
    tick_fmax: float = 0.0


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
        from motiontree.sim.scene import PistonScene

        self.spec = spec
        rng = np.random.default_rng(spec.seed)
        direction = (
            math.radians(spec.direction_deg)
            if spec.direction_deg is not None
            else float(rng.uniform(0.0, 2.0 * math.pi))
        )
        self.misalignment_m = misalignment_vector(spec.misalignment_mm * 1e-3, direction)
        # drawn here, in this order: the start pose comes after the direction draw, so a
        # seed gives one start pose with --direction-deg and another without it
        radius = spec.start_radius_m * math.sqrt(float(rng.uniform()))
        phi = float(rng.uniform(0.0, 2.0 * math.pi))
        height = float(rng.uniform(*spec.start_height_m))
        params = _scene_params(spec, scene_params)
        self.scene = PistonScene(params, robot=spec.robot)  # type: ignore[arg-type]
        self.scene.set_misalignment(self.misalignment_m)
        # the controller's belief: the nominal (CAD / calibration) pose of the cylinder
        self.target_estimate = tuple(float(v) for v in self.scene.nominal_target_position())
        tx, ty, tz = self.target_estimate
        start = np.array([tx + radius * math.cos(phi), ty + radius * math.sin(phi), tz + height])
        self._build_robot(start)
        _check_tick_rate(spec.tick_hz, self.robot.control_dt_s)
        self.geometry = InsertGeometry.from_scene(self.scene.params)
        self.task_world = TaskWorld(self.geometry, self.target_estimate)
        self.supervisor = Supervisor(
            self.robot,
            Platform(),
            piston_safety_limits(spec.tick_hz),
            torque_feedback=spec.torque_feedback,
        )
        self._build_tree()
        self.activations: dict[str, int] = {}
        self.control_log: Any = None
        self.control_steps = 0
        self.stop_t_s: float | None = None
        """Simulated time the safety stop was noticed at a tick (None: no stop)."""
        self.tree.add_listener(self._on_event)

    def _build_robot(self, start: np.ndarray) -> None:
        """The simulated robot at ``start``, and what the controller reads of it (behind a
        :class:`~motiontree.safety.FaultyRobot` when a sensor fault is injected)."""
        from motiontree.robots.gantry import GantrySim
        from motiontree.robots.iiwa import IiwaSim

        spec = self.spec
        cls = IiwaSim if spec.robot == "iiwa" else GantrySim
        self.sim_robot = cls(self.scene, start_position=start)
        self.sim_robot.reset(start)
        self.robot: Robot = self.sim_robot
        if spec.fault in SENSOR_FAULTS:
            faulty = FaultyRobot(self.sim_robot)
            faulty.inject(spec.fault, spec.fault_at_s)  # robot time = controller clock
            self.robot = faulty

    def _build_tree(self) -> None:
        """The Insert tree publishing to the supervisor's link (through a
        :class:`~motiontree.tasks.piston.faults.FaultySink` for the tree-side faults), and
        the guard that ticks it."""
        spec = self.spec
        link = self.supervisor.link
        sink: Any = link
        if spec.fault in ("primitive_raise", "force_spike"):
            sink = FaultySink(link, spec.fault, spec.fault_at_s)
        self.tree: Tree = load_insert_tree(
            spec.experiment, world=self.task_world.world, params=dict(spec.tree_params)
        )
        self.tree.blackboard["sink"] = sink
        self.guard = TreeGuard(self.tree, link)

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
        spec, robot, sup = self.spec, self.robot, self.supervisor
        steps_per_tick = max(1, round(1.0 / (spec.tick_hz * robot.control_dt_s)))
        tally = _Tally()
        log = self._open_control_log(raw_replay)
        hook = log.log if log is not None else None
        emit = self._sample_emitter(on_sample)
        stall_at = spec.fault_at_s if spec.fault == "tree_stall" else math.inf
        wall0 = time.perf_counter()
        t = 0.0
        with signals_to_estop(sup, handle_signals):
            while True:
                t = self._tick(tally, stall_at, emit)
                if self._finished(t, tally, settle_after_success_s):
                    break
                self._control(steps_per_tick, hook)
        wall = time.perf_counter() - wall0
        return self._result(t, wall, tally, log)

    def _open_control_log(self, raw_replay: bool) -> Any:
        """The joint-torque log the raw replay needs (None without ``raw_replay``)."""
        log = None
        if raw_replay:
            from motiontree.tasks.piston.replay import ControlLog

            n_steps = round(self.spec.time_limit_s / self.robot.control_dt_s) + 1
            log = ControlLog(self.scene, n_steps)
        self.control_log = log
        return log

    def _sample_emitter(self, on_sample: SampleSink | None) -> _Emit | None:
        """What gives ``on_sample`` a TickSample per tick (None without ``on_sample``).

        Built before the loop's clock starts: the sample module's first import (~40 ms,
        it loads the recorder) must not count as loop time."""
        if on_sample is None:
            return None
        from motiontree.tasks.piston.samples import make_sample

        def emit(s: RobotState, truth: Truth) -> None:
            on_sample(make_sample(self, s, truth))

        return emit

    def _tick(self, tally: _Tally, stall_at: float, emit: _Emit | None) -> float:
        """One tree tick: sense, notice a safety stop, tick the tree (unless stopped,
        stalled or blind), score from the truth, emit the sample. Returns the time."""
        t, s, usable = self._sense()
        good = s if usable else None
        if good is not None:
            tally.tick_fmax = max(tally.tick_fmax, good.force_norm_n)
        if self.supervisor.stopped and self.stop_t_s is None:
            self._stop(t)
        if self.stop_t_s is None and good is not None and t < stall_at:
            self.task_world.sync(
                position=good.position.tolist(),
                quaternion=good.quaternion.tolist(),
                force_norm_n=good.force_norm_n,
            )
            self.guard.tick(t)
        for name in self.activations:
            if name not in tally.order:
                tally.order.append(name)
        truth = self.scene.truth()
        tally.rod_contact = tally.rod_contact or truth.rod_block_contact
        if tally.success_t is None and truth.head_depth_m >= SUCCESS_DEPTH_M:
            tally.success_t = t
        if emit is not None and s is not None:
            emit(s, truth)
        return t

    def _finished(self, t: float, tally: _Tally, settle_after_success_s: float) -> bool:
        """The time limit, the settle time after success, or the hold after a stop is up."""
        if t >= self.spec.time_limit_s - 1e-9:
            return True
        # tick times accumulate float error: the same 1e-9 slack as the other two ends
        if tally.success_t is not None and t - tally.success_t >= settle_after_success_s - 1e-9:
            return True
        return self.stop_t_s is not None and t - self.stop_t_s >= HOLD_AFTER_STOP_S - 1e-9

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
        tally: _Tally,
        log: Any,
    ) -> TrialResult:
        sup = self.supervisor
        substeps = self.scene.params.substeps
        loop_rate = self.control_steps * substeps / wall if wall > 0 else 0.0
        raw = log.replay_steps_per_s() if log is not None else 0.0
        final = self.scene.truth()
        return TrialResult(
            spec=asdict(self.spec),
            success=tally.success_t is not None,
            time_s=tally.success_t,
            max_force_n=sup.max_force_n,
            max_force_tick_n=tally.tick_fmax,
            max_contact_force_n=final.max_contact_force_n,
            skills=tally.order,
            activations=dict(self.activations),
            sim_time_s=t,
            wall_time_s=wall,
            real_time_factor=t / wall if wall > 0 else 0.0,
            raw_step_ratio=loop_rate / raw if raw > 0 else 0.0,
            loop_steps_per_s=loop_rate,
            raw_steps_per_s=raw,
            misalignment_m=self.misalignment_m,
            final_head_depth_m=final.head_depth_m,
            rod_block_contact=tally.rod_contact,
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
