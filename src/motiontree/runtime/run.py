"""The one closed-loop runtime: a task file run on a simulated robot, judged from physics.

A :class:`Run` builds, from a :class:`RunSpec` (the task and the per-run choices: robot,
variant, seed, params, a fault):

* the scene — the task's environment, the robot on its mount, the tool at its flange
  (MuJoCo MjSpec, :mod:`motiontree.sim`) — with the placement errors applied to the true
  poses (drawn from the seed where the task leaves the direction open);
* the controller side — the safety :class:`~motiontree.safety.Supervisor` with the task's
  limits (MG + guards at 1 kHz), the controller's world model (sensed TCP, sensor signals,
  *estimated* poses: the nominal ones), the tree with its params, publishing through the
  supervisor's link and ticked through a :class:`~motiontree.safety.TreeGuard`;
* the judge (:mod:`motiontree.runtime.judge`), which alone reads the simulator's truth;

and :meth:`Run.run` runs the loop: a tree tick every ``1 / tick_hz`` s (sense, sync the
world, tick, judge, emit a :class:`~motiontree.record.trace.TickSample`), between ticks the
control periods (supervisor step, robot step, signal filters). It ends at the time limit,
``after_success_s`` after success, at a failure condition, ``hold_after_stop_s`` after a
safety stop, or ``end.settle_s`` after the tree finished (then the robot holds, or goes to
the task's final config; a success at that time still gets its ``after_success_s``).
Faults are wrappers (:mod:`motiontree.safety.faults`).

Example::

    result = Run(RunSpec(task="polish", robot="gantry", seed=3)).run()
    result.success, result.outcome, result.metrics["sensed_press_n"]
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from motiontree.motion import MotionConfig, MotionContribution, Platform, superpose
from motiontree.robot.interface import Reference, Robot, RobotState
from motiontree.runtime.judge import Judge
from motiontree.runtime.signals import WrenchSignals, signal_keys
from motiontree.runtime.task import TaskFileError, import_factory, load_task, resolve
from motiontree.runtime.task_model import ParamDecl, Task
from motiontree.runtime.world import ControllerWorld
from motiontree.safety import (
    FAULTS,
    SENSOR_FAULTS,
    DyingTicks,
    EStopAt,
    FaultyRobot,
    FaultySink,
    SafetyLimits,
    StalledTicks,
    Supervisor,
    TreeGuard,
    TreeRunner,
    check_fault,
)
from motiontree.safety.faults import signals_to_estop
from motiontree.sim import (
    BUILTIN_ROBOTS,
    HangingPart,
    Mount,
    RobotModel,
    SimRobot,
    SimScene,
    ToolModel,
    make_robot,
)
from motiontree.sim.scene import ROBOT_PREFIX, TOOL_PREFIX
from motiontree.tree import Tree, TreeDefinitionError, TreeEvent
from motiontree.tree.status import RUNNING

TASKS_DIR = Path(__file__).resolve().parents[1] / "tasks"
HOLD_AFTER_STOP_S = 0.5
"""After a safety stop the run goes on this long in the safe hold (recorded), then ends."""
SampleSink = Callable[[Any], None]


def shipped_tasks() -> dict[str, Path]:
    """The tasks that come with motiontree: name -> task file."""
    return {p.parent.name: p for p in sorted(TASKS_DIR.glob("*/task.yaml"))}


def task_path(task: str | Path) -> Path:
    """A shipped task's name or a task file's path -> the task file."""
    shipped = shipped_tasks()
    if isinstance(task, str) and task in shipped:
        return shipped[task]
    p = Path(task)
    if p.is_dir():
        p = p / "task.yaml"
    if not p.is_file():
        raise TaskFileError(
            f"no such task: {task!r} (a task file, or one of {sorted(shipped)})",
            file=str(task),
            field="task",
        )
    return p


class RunSpecError(TaskFileError):
    """A run's choices are invalid; names the field (``robot``, ``params.x``, ...)."""


@dataclass(frozen=True)
class RunSpec:
    """What to run: the task (a shipped name or a task file) and the per-run choices.

    ``params`` are the task's params (``--set``), ``tree_params`` the tree's
    (``--param``), ``scene`` overrides of the scene params (``--scene``). Plain, frozen
    data: the same spec gives the same result (up to the machine's floating point).
    """

    task: str
    robot: str | None = None
    variant: str | None = None
    seed: int = 0
    params: Mapping[str, Any] = field(default_factory=dict)
    tree_params: Mapping[str, Any] = field(default_factory=dict)
    scene: Mapping[str, Any] = field(default_factory=dict)
    time_limit_s: float | None = None
    tick_hz: float | None = None
    fault: str | None = None
    fault_at_s: float = 1.0
    remove_at_s: Mapping[str, float] = field(default_factory=dict)
    """Environment body -> the simulated time it is taken out of the physics (its geoms
    stop colliding): a surface pulled away, a part falling out. A disturbance of the world,
    not a fault of the robot; the controller learns of it only through its sensors."""


TIMING_KEYS = (
    "wall_time_s",
    "real_time_factor",
    "raw_step_ratio",
    "loop_steps_per_s",
    "raw_steps_per_s",
    "cpu_time_s",
    "raw_step_ratio_cpu",
    "compiled",
)
"""The keys of :attr:`RunResult.timing` of every run (a watched run adds the monitor's)."""


@dataclass
class RunResult:
    """What a run measured. Everything but ``timing`` is the same for the same spec on the
    same machine, so two runs diff clean outside it."""

    spec: dict[str, Any]
    task: str
    robot: str
    variant: str | None
    success: bool
    time_s: float | None
    """Simulated time of success (None: no success)."""
    outcome: str
    """The safety layer's verdict: ``ok``, or ``stopped(<kind>)`` of the first fault."""
    ended: str
    """Why the run ended: ``success``, ``failure``, ``time_limit``, ``safety_stop``,
    ``tree_finished``."""
    failure_mode: str
    tree_status: str
    """The root's status at the end."""
    skills: list[str]
    """The reported skills, in order of first activation."""
    activations: dict[str, int]
    sim_time_s: float
    max_force_n: float
    """Largest sensed force norm at the control rate (impact peaks included), N."""
    max_force_tick_n: float
    """Largest sensed force norm at the tree ticks, N."""
    max_contact_force_n: float
    """Largest true contact force on the tool (ground truth), N."""
    max_over_force_periods: int
    safety_events: list[dict[str, Any]]
    events: list[dict[str, Any]]
    """Run events that are no faults (``tree_finished``), ``{t_s, kind, detail}``."""
    metrics: dict[str, Any]
    placement: dict[str, list[float]]
    """True minus nominal position of each displaced body (the error the controller does
    not know), m."""
    params: dict[str, Any]
    timing: dict[str, float]
    """Wall-clock figures (differ between runs): wall_time_s, real_time_factor, ..."""

    def summary(self) -> dict[str, Any]:
        """The JSON object ``motiontree run --json`` prints (floats rounded)."""
        d = asdict(self)
        for k in ("time_s", "sim_time_s", "max_force_n", "max_force_tick_n", "max_contact_force_n"):
            if d[k] is not None:
                d[k] = round(float(d[k]), 4)
        for e in (*d["safety_events"], *d["events"]):
            e["t_s"] = round(float(e["t_s"]), 4)
        d["timing"] = {k: round(float(v), 4) for k, v in d["timing"].items()}
        return d


@dataclass
class _Tally:
    success_t: float | None = None
    failed_t: float | None = None
    finished_t: float | None = None
    tick_fmax: float = 0.0


def _vec3(v: Any) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v)
    return (x, y, z)


def _check_params(
    decls: Mapping[str, ParamDecl], given: Mapping[str, Any], file: str
) -> dict[str, Any]:
    values = {n: d.default for n, d in decls.items()}
    for name, value in given.items():
        decl = decls.get(name)
        if decl is None:
            raise RunSpecError(
                f"unknown task param; declared: {sorted(decls)}", file=file, field=f"params.{name}"
            )
        bad = decl.check(value)
        if bad:
            raise RunSpecError(bad, file=file, line=decl.line, field=f"params.{name}")
        values[name] = value
    return values


def _check_tick_rate(tick_hz: float, control_dt_s: float, file: str) -> None:
    """The tree ticks every whole number of control periods: refuse a rate that is not one,
    rather than run at another rate than the spec (and the result) say."""
    periods = 1.0 / (tick_hz * control_dt_s)
    if (
        not math.isfinite(periods)
        or abs(periods - round(periods)) > 1e-6 * periods
        or round(periods) < 1
    ):
        raise RunSpecError(
            f"must divide the {1.0 / control_dt_s:g} Hz control rate (the tree ticks every "
            f"whole number of control periods); got {tick_hz:g} Hz",
            file=file,
            field="tick_hz",
        )


class Run:
    """A built run (see the module docstring); :meth:`run` runs it once."""

    def __init__(
        self,
        spec: RunSpec,
        *,
        task: Task | None = None,
        threaded: bool = False,
        compiled: bool | None = None,
    ) -> None:
        """``threaded``: the tree ticks in its own thread (a
        :class:`~motiontree.safety.TreeRunner`), in lock-step with the simulated clock —
        what the ``tree_death`` fault needs to kill a real thread. ``compiled``: the 1 kHz
        loop on the compiled path (:mod:`motiontree.runtime.compiled`, bit-identical to
        the reference loop; ``True`` raises where it is unavailable), or the reference
        Python loop (``False``); None: compiled where available, unless the environment
        says ``MOTIONTREE_COMPILED=0``."""
        self.spec = spec
        self._want_compiled = compiled
        self._loop: Any = None
        self.compiled_reason: str | None = None
        """Why the run's 1 kHz loop is the reference one (None: compiled, or not decided
        before the first control period)."""
        self.threaded = threaded or spec.fault == "tree_death"
        self.task = task if task is not None else load_task(task_path(spec.task))
        t = self.task
        file = str(t.file)
        self._file = file
        bad = check_fault(spec.fault, spec.fault_at_s)
        if bad is not None:
            raise RunSpecError(bad[1], file=file, field=bad[0])
        self.robot_name = spec.robot or t.default_robot
        if self.robot_name not in t.robots:
            raise RunSpecError(
                f"task {t.name!r} runs on {sorted(t.robots)}, not {self.robot_name!r}",
                file=file,
                field="robot",
            )
        self.variant = spec.variant if spec.variant is not None else t.tree.default_variant
        if self.variant is not None and self.variant not in t.tree.variants:
            raise RunSpecError(
                f"task {t.name!r} has the variants {sorted(t.tree.variants)}, not {self.variant!r}",
                file=file,
                field=t.tree.variant_option,
            )
        self.time_limit_s = spec.time_limit_s if spec.time_limit_s is not None else t.time_limit_s
        self.tick_hz = spec.tick_hz if spec.tick_hz is not None else t.tick_hz
        for name, v in (("time_limit_s", self.time_limit_s), ("tick_hz", self.tick_hz)):
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise RunSpecError(f"must be a finite number > 0, got {v!r}", file=file, field=name)
        self.params = _check_params(t.params, spec.params, file)
        self.scene_params = {**t.scene_params, **dict(spec.scene)}
        self.env = task_env(t, params=spec.params, scene=spec.scene)
        rng = np.random.default_rng(spec.seed)
        self._build_scene()
        self._removals = self._check_removals(spec.remove_at_s, file)
        self._place(rng)
        start = self._start_position(rng)
        self._build_robot(start)
        _check_tick_rate(self.tick_hz, self.robot.control_dt_s, file)
        self._build_controller()
        self.judge = Judge(t.judge, self.scene, file=file, env=self.env)
        self.activations: dict[str, int] = {}
        self.events: list[dict[str, Any]] = []
        self.control_steps = 0
        self.stop_t_s: float | None = None
        self.tree.add_listener(self._on_event)

    # --- building ---------------------------------------------------------------------------
    def _check_removals(self, removals: Mapping[str, float], file: str) -> list[tuple[float, str]]:
        """``remove_at_s`` checked: environment bodies (not the robot's or the tool's) at
        finite times >= 0; sorted by time."""
        out = []
        for body, at_s in dict(removals).items():
            fld = f"remove_at_s.{body}"
            if not isinstance(body, str) or body.startswith((ROBOT_PREFIX, TOOL_PREFIX)):
                raise RunSpecError("only environment bodies can be removed", file=file, field=fld)
            try:
                self.scene.body_id(body)
            except Exception:
                raise RunSpecError(f"no body {body!r} in the scene", file=file, field=fld) from None
            if isinstance(at_s, bool) or not isinstance(at_s, int | float):
                raise RunSpecError(f"expected a time in s, got {at_s!r}", file=file, field=fld)
            if not (math.isfinite(at_s) and at_s >= 0.0):
                raise RunSpecError(
                    f"must be a finite time >= 0 s, got {at_s!r}", file=file, field=fld
                )
            out.append((float(at_s), body))
        return sorted(out)

    def _r(self, value: Any, where: str) -> Any:
        return resolve(value, self.env, where=where, file=self._file)

    def _spec_of(self, source: Any, where: str) -> Callable[[], mujoco.MjSpec]:
        if source.mjcf is not None:
            path = str(source.mjcf)
            return lambda: mujoco.MjSpec.from_file(path)
        fn = import_factory(source.factory, where=where, file=self._file)
        params = self.scene_params
        return lambda: fn(params)

    def _build_scene(self) -> None:
        t = self.task
        decl = t.robots[self.robot_name]
        if decl.mjcf is not None:
            model = RobotModel.from_mjcf(
                decl.mjcf,
                joints=decl.joints,
                flange=decl.flange,
                control=decl.control,  # type: ignore[arg-type]
                seed_postures=decl.seed_postures,
                name=decl.name,
                gains=dict(decl.gains),
            )
        else:
            base = BUILTIN_ROBOTS[decl.name]
            model = dataclasses.replace(base, gains=dict(decl.gains)) if decl.gains else base
        tool = ToolModel(
            self._spec_of(t.tool.source, "scene.tool"),
            t.tool.root,
            t.tool.tcp,
            t.tool.ft,
            tuple(
                HangingPart(h.body, _vec3(self._r(h.pivot_m, "scene.tool.hanging")))
                for h in t.tool.hanging
            ),
            None
            if t.tool.tcp_offset_m is None
            else _vec3(self._r(t.tool.tcp_offset_m, "scene.tool.tcp_offset_m")),
        )
        mount = Mount(
            tuple(float(v) for v in self._r(decl.mount_m, f"robots.{decl.name}.mount_m")),  # type: ignore[arg-type]
            tuple(float(v) for v in self._r(decl.mount_quat, f"robots.{decl.name}.mount_quat")),  # type: ignore[arg-type]
        )
        environment = self._spec_of(t.environment, "scene.environment")()
        self.scene = SimScene(environment, model, tool, mount)
        mujoco.mj_kinematics(self.scene.model, self.scene.data)
        # the controller's estimates: the nominal poses, before any placement error
        self.estimates: dict[str, tuple[float, float, float]] = {}
        for o in t.objects:
            if o.estimate is not None:
                kind, name = o.estimate
                sc = self.scene
                d = sc.data
                p = d.site_xpos[sc.site_id(name)] if kind == "site" else d.xpos[sc.body_id(name)]
                self.estimates[o.label] = (float(p[0]), float(p[1]), float(p[2]))

    def _place(self, rng: np.random.Generator) -> None:
        """Move the displaced bodies to their true poses (drawing open directions first,
        in declaration order: a seed gives one placement and one start pose)."""
        self.placement: dict[str, list[float]] = {}
        m = self.scene.model
        for i, pl in enumerate(self.task.placement):
            where = f"placement[{i}]"
            if pl.offset_m is not None:
                off = tuple(float(v) for v in self._r(pl.offset_m, where))
            elif pl.magnitude_mm is not None or pl.magnitude_m is not None:
                if pl.magnitude_mm is not None:
                    mag = float(self._r(pl.magnitude_mm, where)) * 1e-3
                else:
                    mag = float(self._r(pl.magnitude_m, where))
                d = self._r(pl.direction_deg, where) if pl.direction_deg is not None else None
                direction = (
                    math.radians(d) if d is not None else float(rng.uniform(0.0, 2.0 * math.pi))
                )
                off = (mag * math.cos(direction), mag * math.sin(direction), 0.0)
            else:
                off = (0.0, 0.0, 0.0)
            if pl.height_mm is not None:
                h = self._r(pl.height_mm, where)
                if h is None:  # a null param: drawn (after the direction)
                    if pl.height_range_mm is None:
                        raise RunSpecError(
                            "height_mm is null and there is no height_range_mm to draw from",
                            file=self._file,
                            field=where,
                        )
                    lo, hi = (float(v) for v in self._r(pl.height_range_mm, where))
                    h = float(rng.uniform(lo, hi))
                off = (off[0], off[1], off[2] + float(h) * 1e-3)
            if not all(math.isfinite(v) for v in off):
                raise RunSpecError(
                    f"offset must be finite, got {off}", file=self._file, field=where
                )
            b = self.scene.body_id(pl.body)
            m.body_pos[b] = m.body_pos[b] + np.array(off)
            self.placement[pl.body] = list(off)
        mujoco.mj_kinematics(m, self.scene.data)

    def _start_position(self, rng: np.random.Generator) -> np.ndarray:
        st = self.task.start
        base = (0.0, 0.0, 0.0)
        if st.relative_to is not None:
            label = st.relative_to
            if label in self.estimates:
                base = self.estimates[label]
            else:
                o = next(o for o in self.task.objects if o.label == label)
                if o.position_m is not None:
                    base = tuple(float(v) for v in self._r(o.position_m, "start.relative_to"))  # type: ignore[assignment]
        ox, oy, oz = (float(v) for v in self._r(st.offset_m, "start.offset_m"))
        radius_max = float(self._r(st.disc_radius_m, "start.disc_radius_m"))
        lo, hi = (float(v) for v in self._r(st.height_m, "start.height_m"))
        # drawn here, in this order: a seed gives one start pose
        radius = radius_max * math.sqrt(float(rng.uniform()))
        phi = float(rng.uniform(0.0, 2.0 * math.pi))
        height = float(rng.uniform(lo, hi))
        tx, ty, tz = base
        return np.array(
            [tx + ox + radius * math.cos(phi), ty + oy + radius * math.sin(phi), tz + oz + height]
        )

    def _build_robot(self, start: np.ndarray) -> None:
        """The simulated robot at ``start``, and what the controller reads of it (behind a
        :class:`FaultyRobot` when a sensor fault is injected)."""
        spec = self.spec
        self.sim_robot: SimRobot = make_robot(self.scene, start_position=start)  # reset there
        settle = self.task.start
        if settle.settle_s > 0.0:  # start in contact: land on the robot's own impedance
            r = self.sim_robot
            below = float(self._r(settle.settle_below_m, "start.settle.below_m"))
            r.command(Reference(position=start - np.array([0.0, 0.0, below])))
            r.step(round(settle.settle_s / r.control_dt_s))
            self.scene.data.time = 0.0  # the run's clock starts in contact
        self.start_position = start
        self.robot: Robot = self.sim_robot
        if spec.fault in SENSOR_FAULTS:
            faulty = FaultyRobot(self.sim_robot)
            faulty.inject(spec.fault, spec.fault_at_s)
            self.robot = faulty

    def _build_controller(self) -> None:
        t, spec = self.task, self.spec
        s = t.safety
        limits = SafetyLimits(
            force_limit_n=s.force_limit_n,
            torque_limit_nm=s.torque_limit_nm,
            force_limit_samples=s.force_limit_samples,
            stale_after_s=s.stale_after_s,
            tree_deadline_s=max(s.min_tree_deadline_s, s.tree_deadline_ticks / self.tick_hz),
            relief_time_constant_s=s.relief_time_constant_s,
        )
        platform = Platform(**{k: float(v) for k, v in t.platform.items()})  # type: ignore[arg-type]
        self.supervisor = Supervisor(
            self.robot, platform, limits, torque_feedback=s.torque_feedback
        )
        self.world = controller_world(t, self.env, self.estimates)
        self.signals = WrenchSignals(lowpass_hz=t.signals.lowpass_hz, dt_s=self.robot.control_dt_s)
        self.tree = self._load_tree()
        link = self.supervisor.link
        sink: Any = link
        if spec.fault in ("primitive_raise", "force_spike"):
            sink = FaultySink(link, spec.fault, spec.fault_at_s)
        if "sink" not in self.tree.blackboard:
            raise TaskFileError(
                "the tree has no MotionCtrl (no 'sink' on its blackboard): nothing would move "
                "the robot",
                file=str(t.tree.file),
                field="tree",
            )
        self.tree.blackboard["sink"] = sink
        self.guard = TreeGuard(self.tree, link)
        self._tick_tree: Callable[..., Any] = self._sync_and_tick
        if spec.fault == "tree_stall":
            self._tick_tree = StalledTicks(self._sync_and_tick, spec.fault_at_s)
        elif spec.fault == "tree_death":
            self._tick_tree = DyingTicks(self._sync_and_tick, spec.fault_at_s)
        self.runner: TreeRunner | None = None
        self.stepper: Robot = self.robot
        if spec.fault == "estop":
            self.stepper = EStopAt(self.robot, self.supervisor, spec.fault_at_s)

    def _load_tree(self) -> Tree:
        params = {**self.task.tree.params, **dict(self.spec.tree_params)}
        return load_task_tree(self.task, self.world.model, self.variant, params, self.env)

    def _on_event(self, ev: TreeEvent) -> None:
        if ev.kind == "activate":
            name = ev.path.rsplit("/", 1)[-1]
            if name in self.task.report_skills:
                self.activations[name] = self.activations.get(name, 0) + 1

    def active_skills(self) -> tuple[str, ...]:
        names = self.task.report_skills
        return tuple(n.name for n in self.tree.nodes() if n.status is RUNNING and n.name in names)

    # --- running -----------------------------------------------------------------------------
    def run(
        self,
        *,
        on_sample: SampleSink | None = None,
        handle_signals: bool = False,
        control_log: Any = None,
        on_period: Callable[[float], None] | None = None,
        hold_after_stop_s: float = HOLD_AFTER_STOP_S,
    ) -> RunResult:
        """Run until one of the ends (module docstring). ``on_sample`` gets each tick's
        :class:`~motiontree.record.trace.TickSample`; ``handle_signals`` (main thread only)
        turns SIGINT / SIGTERM / SIGUSR1 into an e-stop; ``control_log`` (a
        :class:`~motiontree.sim.replay.ControlLog`) records every period's joint torques;
        ``on_period(t_s)`` is called after every control period (a harness watching the
        truth at 1 kHz, e.g. the fault drills); the run ends ``hold_after_stop_s`` after a
        safety stop."""
        steps_per_tick = max(1, round(1.0 / (self.tick_hz * self.robot.control_dt_s)))
        tally = _Tally()
        emit = self._sample_emitter(on_sample)
        self._hold_after_stop_s = hold_after_stop_s
        if self.threaded:
            self.runner = TreeRunner(_ThreadTicks(self))  # type: ignore[arg-type]  # a guard's shape
        self._compiled_loop()  # loading the kernels is no loop time either
        wall0, cpu0 = time.perf_counter(), time.process_time()
        t = 0.0
        try:
            with signals_to_estop(self.supervisor, handle_signals):
                while True:
                    t = self._tick(tally, emit)
                    if self._finished(t, tally):
                        break
                    self._control(steps_per_tick, control_log, on_period)
        finally:
            if self.runner is not None:
                self.runner.stop(1.0)
        wall = time.perf_counter() - wall0
        self._cpu_s = time.process_time() - cpu0
        return self._result(t, wall, tally, control_log)

    def _sample_emitter(self, on_sample: SampleSink | None) -> Callable[..., None] | None:
        """Built before the loop's clock starts: the sample module's first import must not
        count as loop time."""
        if on_sample is None:
            return None
        from motiontree.runtime.samples import make_sample

        def emit(s: RobotState, truth: dict[str, Any]) -> None:
            on_sample(make_sample(self, s, truth))

        return emit

    def _sync_and_tick(self, t: float, state: RobotState) -> None:
        self.world.sync(state, self.signals)
        self.guard.tick(t)

    def _tick(self, tally: _Tally, emit: Callable[..., None] | None) -> float:
        """One tree tick: sense, notice a safety stop, sync and tick the tree (unless
        stopped, stalled, blind or finished), judge from the truth, emit the sample."""
        t, s, usable = self._sense()
        good = s if usable else None
        if good is not None:
            tally.tick_fmax = max(tally.tick_fmax, good.force_norm_n)
        sup = self.supervisor
        if sup.stopped and self.stop_t_s is None:
            self._stop(t)
        if self.stop_t_s is None and good is not None and tally.finished_t is None:
            if self.runner is not None:  # lock-step: the simulated clock waits for the tick
                self._pending_state = good
                if self.runner.request_tick(t):
                    self.runner.wait_idle(10.0)
            else:
                self._tick_tree(t, good)
            status = self.guard.last_status
            if status is not None and status is not RUNNING and not self.guard.failed:
                self._tree_finished(t, tally, status.name)
        last = self.guard.last_status
        facts = {
            "tree_finished": tally.finished_t is not None,
            "tree_status": last.name if last is not None else RUNNING.name,
        }
        truth = self.judge.observe(t, facts)
        self.judge.record_signal(self.active_skills(), self._read_signal)
        if tally.success_t is None and self.judge.holds(self.judge.success):
            tally.success_t = t
        if tally.failed_t is None and self.judge.holds(self.judge.failure):
            tally.failed_t = t
        if emit is not None and s is not None:
            emit(s, truth)
        return t

    def _read_signal(self, label: str, prop: str) -> Any:
        wm = self.world.model
        return wm.get(self.world.ids[label]).properties.get(prop)

    def _tree_finished(self, t: float, tally: _Tally, status: str) -> None:
        """The root answered SUCCESS or FAILURE: the documented end state (module doc)."""
        tally.finished_t = t
        end = self.task.end
        self.events.append({"t_s": t, "kind": "tree_finished", "detail": {"status": status}})
        if end.action == "config":
            s = self.sim_robot.state()
            here = MotionConfig(
                x_g=tuple(float(v) for v in s.position),  # type: ignore[arg-type]
                q_g=tuple(float(v) for v in s.quaternion),  # type: ignore[arg-type]
            )
            fields = {k: tuple(v) if isinstance(v, list) else v for k, v in end.fields.items()}
            cfg = superpose([MotionContribution("end", fields)], here).config
            self.supervisor.finish(config=cfg)
        else:
            self.supervisor.finish()

    def _finished(self, t: float, tally: _Tally) -> bool:
        """The time limit, a failure, the hold after a stop, ``after_success_s`` after
        success while the tree runs on, or — once the tree finished — ``end.settle_s``
        after that (and not before ``after_success_s`` after a success). The same 1e-9
        slack everywhere: tick times accumulate float error."""
        if t >= self.time_limit_s - 1e-9:
            return True
        if tally.failed_t is not None:
            return True
        after = self.task.judge.after_success_s
        success_done = tally.success_t is not None and t - tally.success_t >= after - 1e-9
        if tally.finished_t is not None:
            settled = t - tally.finished_t >= self.task.end.settle_s - 1e-9
            if settled and (tally.success_t is None or success_done):
                return True
        elif success_done:
            return True
        hold = getattr(self, "_hold_after_stop_s", HOLD_AFTER_STOP_S)
        return self.stop_t_s is not None and t - self.stop_t_s >= hold - 1e-9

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

    def _control(
        self, n_steps: int, log: Any, on_period: Callable[[float], None] | None = None
    ) -> None:
        """``n_steps`` control periods: supervisor (guards + MG + reference), robot step,
        the signal filters (and the torque log, the harness's hook) — on the compiled path
        when the run has one (:meth:`_compiled_loop`), else this reference loop."""
        step, robot_step = self.supervisor.step_fast, self.stepper.step
        sup, add = self.supervisor, self.signals.add
        pending = self._removals
        if pending and pending[0][0] <= sup.now() + n_steps * self.robot.control_dt_s + 1e-9:
            on_period = self._removing(pending, on_period)
        loop = self._compiled_loop()
        if loop is not None:
            loop.control(n_steps, log, on_period)
        elif on_period is not None:
            for _ in range(n_steps):
                step()
                robot_step(1)
                add(*sup.last_force)
                if log is not None:
                    log.log()
                on_period(sup.now())
        elif log is not None:
            record = log.log
            for _ in range(n_steps):
                step()
                robot_step(1)
                add(*sup.last_force)
                record()
        else:
            for _ in range(n_steps):
                step()
                robot_step(1)
                add(*sup.last_force)
        self.control_steps += n_steps

    @property
    def compiled(self) -> bool:
        """Whether the 1 kHz loop runs on the compiled path (decided at the first period)."""
        return self._compiled_loop() is not None

    def _compiled_loop(self) -> Any:
        """The run's :class:`~motiontree.runtime.compiled.loop.CompiledLoop`, built at the
        first control period (the compiled library loads then, not when a run is only
        built), or None for the reference loop (``compiled_reason`` says why)."""
        if self._loop is not None or self.compiled_reason is not None:
            return self._loop
        from motiontree.runtime import compiled

        want = self._want_compiled
        if want is False or (want is None and not compiled.enabled_by_env()):
            self.compiled_reason = "switched off"
            return None
        self._loop, self.compiled_reason = compiled.loop_for(self)
        if self._loop is None and want:
            raise RuntimeError(f"the compiled 1 kHz path is unavailable: {self.compiled_reason}")
        return self._loop

    def _removing(
        self, pending: list[tuple[float, str]], inner: Callable[[float], None] | None
    ) -> Callable[[float], None]:
        """An ``on_period`` hook taking the due bodies out of the physics (a run event)."""

        def hook(t_s: float) -> None:
            while pending and t_s >= pending[0][0] - 1e-9:
                _, body = pending.pop(0)
                n = self.scene.remove_body(body)
                self.events.append(
                    {"t_s": t_s, "kind": "body_removed", "detail": {"body": body, "geoms": n}}
                )
            if inner is not None:
                inner(t_s)

        return hook

    def _result(self, t: float, wall: float, tally: _Tally, log: Any) -> RunResult:
        sup = self.supervisor
        substeps = self.scene.substeps
        loop_rate = self.control_steps * substeps / wall if wall > 0 else 0.0
        raw = log.replay_steps_per_s() if log is not None else 0.0
        cpu = getattr(self, "_cpu_s", 0.0)
        raw_cpu = log.replay_cpu_s if log is not None and raw > 0 else 0.0
        success = tally.success_t is not None
        if success:
            ended = "success"
        elif tally.failed_t is not None:
            ended = "failure"
        elif self.stop_t_s is not None:
            ended = "safety_stop"
        elif tally.finished_t is not None:
            ended = "tree_finished"
        else:
            ended = "time_limit"
        outcome = str(sup.outcome)
        return RunResult(
            spec=asdict(self.spec),
            task=self.task.name,
            robot=self.robot_name,
            variant=self.variant,
            success=success,
            time_s=tally.success_t,
            outcome=outcome,
            ended=ended,
            failure_mode=self.judge.failure_mode(success, outcome),
            tree_status=self.tree.status.name,
            skills=list(self.activations),  # in the order of first activation
            activations=dict(self.activations),
            sim_time_s=t,
            max_force_n=sup.max_force_n,
            max_force_tick_n=tally.tick_fmax,
            max_contact_force_n=self.scene.max_tool_contact_force_n,
            max_over_force_periods=sup.max_over_force_periods,
            safety_events=[{"t_s": e.t_s, "kind": e.kind, "cause": e.cause} for e in sup.events],
            events=list(self.events),
            metrics=self.judge.final_metrics(),
            placement=dict(self.placement),
            params=dict(self.params),
            timing={
                "wall_time_s": wall,
                "real_time_factor": t / wall if wall > 0 else 0.0,
                "raw_step_ratio": loop_rate / raw if raw > 0 else 0.0,
                "loop_steps_per_s": loop_rate,
                "raw_steps_per_s": raw,
                # the same ratio in process CPU time: what the loop costs, whatever else
                # the machine runs (a shared machine's load moves the wall-clock one)
                "cpu_time_s": cpu,
                "raw_step_ratio_cpu": raw_cpu / cpu if cpu > 0 and raw_cpu > 0 else 0.0,
                "compiled": 1.0 if self._loop is not None else 0.0,
            },
        )


class _ThreadTicks:
    """What a :class:`~motiontree.safety.TreeRunner` thread ticks in a threaded run: the
    world sync and the tree guard's tick (through the fault wrappers) with the state the
    run read at the tick."""

    def __init__(self, run: Run) -> None:
        self.run = run
        self.link = run.supervisor.link

    def tick(self, now_s: float) -> Any:
        return self.run._tick_tree(now_s, self.run._pending_state)

    @property
    def failed(self) -> bool:
        return self.run.guard.failed


def controller_world(
    task: Task, env: Mapping[str, Any], estimates: Mapping[str, tuple[float, float, float]]
) -> ControllerWorld:
    """The controller's world model of ``task``: its objects with every ``$name`` resolved
    from ``env`` and the estimated objects at ``estimates``."""
    file = str(task.file)

    def r(value: Any, where: str) -> Any:
        return resolve(value, env, where=where, file=file)

    objects = [
        {
            "label": o.label,
            "type": o.type,
            "parent": o.parent,
            "relation": o.relation,
            "position_m": r(o.position_m, f"world.objects.{o.label}.position_m"),
            "orientation": r(o.orientation, f"world.objects.{o.label}.orientation"),
            "size_m": r(o.size_m, f"world.objects.{o.label}.size_m"),
            "tracks": o.tracks,
            "offset_m": r(o.offset_m, f"world.objects.{o.label}.offset_m"),
            "signals": o.signals,
            "properties": o.properties,
        }
        for o in task.objects
    ]
    keys = signal_keys(lowpass=task.signals.lowpass_hz is not None)
    return ControllerWorld(objects, task.ontology, estimates=estimates, signal_keys=keys)


def task_env(
    task: Task, *, params: Mapping[str, Any] | None = None, scene: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """What a task file's ``$name`` resolves to: its params (defaults, then ``params``),
    its scene params (defaults, then ``scene``) and the scene dimensions they give."""
    file = str(task.file)
    values = _check_params(task.params, params or {}, file)
    scene_params = {**task.scene_params, **dict(scene or {})}
    dims: dict[str, Any] = {}
    if task.dimensions is not None:
        dims = dict(
            import_factory(task.dimensions, where="scene.dimensions", file=file)(scene_params)
        )
    return {**scene_params, **dims, **values}


def load_task_tree(
    task: Task,
    world: Any,
    variant: str | None,
    params: Mapping[str, Any],
    env: Mapping[str, Any],
) -> Tree:
    """The task's tree over ``world``: its variant's nodes removed, ``params`` (``$name``
    resolved from ``env``) over the tree params' defaults, validated as any tree file."""
    from motiontree.skills import standard_registry
    from motiontree.tree.loader import build_tree, parse_tree_text, read_tree_file

    file = str(task.file)
    path = task.tree.file
    registry = standard_registry()
    for lib in task.tree.library:
        got = import_factory(lib, where="tree.library", file=file)
        registry = registry.merged(got() if callable(got) else got)
    doc = parse_tree_text(read_tree_file(path), file=str(path))
    if variant is not None:
        for node_path in task.tree.variants[variant]:
            remove_node(doc, node_path, file=str(path))
    resolved = {k: resolve(v, env, where=f"tree.params.{k}", file=file) for k, v in params.items()}
    return build_tree(doc, registry, file=str(path), world=world, params=resolved)


def tree_of(
    task: str | Path | Task,
    *,
    variant: str | None = None,
    params: Mapping[str, Any] | None = None,
    estimates: Mapping[str, tuple[float, float, float]] | None = None,
) -> tuple[Tree, ControllerWorld]:
    """A task's tree over its controller world, without a simulator: for trying a tree by
    hand (sync the world, tick the tree). ``estimates`` places the estimated objects
    (default: the origin); ``variant`` defaults to the task's."""
    t = task if isinstance(task, Task) else load_task(task_path(task))
    env = task_env(t)
    est = {o.label: (0.0, 0.0, 0.0) for o in t.objects if o.estimate is not None}
    est.update(estimates or {})
    world = controller_world(t, env, est)
    v = variant if variant is not None else t.tree.default_variant
    return load_task_tree(t, world.model, v, {**t.tree.params, **dict(params or {})}, env), world


def remove_node(doc: Any, node_path: str, *, file: str) -> None:
    """Remove the node at ``node_path`` (names as the tree shows them: ``Insert/Config/
    Branch3``) from a parsed tree document: a task variant that ablates a branch."""
    parts = node_path.split("/")
    node = doc.get("tree") if isinstance(doc, dict) else None
    if _node_name(node) != parts[0]:
        raise TreeDefinitionError(
            f"variant: no node {node_path!r} (the root is {_node_name(node)!r})", file=file
        )
    for k, name in enumerate(parts[1:], start=1):
        kids = node.get("children") if isinstance(node, dict) else None
        if not isinstance(kids, list):
            raise TreeDefinitionError(f"variant: no node {node_path!r}", file=file)
        idx = next((i for i, c in enumerate(kids) if _node_name(c) == name), None)
        if idx is None:
            raise TreeDefinitionError(
                f"variant: no node {'/'.join(parts[: k + 1])!r} in {node_path!r}", file=file
            )
        if k == len(parts) - 1:
            del kids[idx]
            if hasattr(kids, "item_lines"):  # keep the loader's line bookkeeping consistent
                del kids.item_lines[idx]
            return
        node = kids[idx]
    raise TreeDefinitionError(f"variant: cannot remove the root {node_path!r}", file=file)


def _node_name(node: Any) -> str | None:
    if isinstance(node, str):
        return node
    if isinstance(node, dict):
        if isinstance(node.get("name"), str):
            return str(node["name"])
        for form in ("skill", "procedure", "processor", "decorator"):
            if isinstance(node.get(form), str):
                return str(node[form])
    return None


def run_task(spec: RunSpec, **kw: Any) -> RunResult:
    """Build and run ``spec`` once (see :class:`Run`)."""
    return Run(spec).run(**kw)


__all__ = [
    "FAULTS",
    "HOLD_AFTER_STOP_S",
    "Run",
    "RunResult",
    "RunSpec",
    "RunSpecError",
    "controller_world",
    "load_task_tree",
    "remove_node",
    "run_task",
    "shipped_tasks",
    "task_env",
    "task_path",
    "tree_of",
]
