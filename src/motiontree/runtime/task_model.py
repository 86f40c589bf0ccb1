"""What a task is: the declarations a task file is read into (:mod:`motiontree.runtime.task`
reads and validates the file; docs/tasks.md).

Plain, frozen data: a :class:`Task` and the declarations of its sections (scene, robots,
world, signals, start, safety, end, judge, tree). Numeric fields may hold a ``$name``
reference (:data:`Num`), resolved when a run is built (:func:`motiontree.runtime.task.resolve`).

Example::

    from motiontree.runtime import load_task

    task = load_task("src/motiontree/tasks/polish/task.yaml")
    task.judge.metrics[0].name, task.robots["iiwa"].mount_m
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from motiontree.safety import SafetyLimits

Num = float | str
"""A number, or a ``$name`` reference resolved when the run is built."""


@dataclass(frozen=True)
class ParamDecl:
    """A task param: set per run (``--set NAME=VALUE``, a sweep factor), read as ``$name``."""

    name: str
    type: str
    default: Any
    description: str = ""
    minimum: float | None = None
    maximum: float | None = None
    nullable: bool = False
    """``null`` is a value (e.g. a direction drawn from the seed when not given)."""
    line: int = 0
    """Its line in the task file (a value given per run is refused there)."""

    def check(self, value: Any) -> str | None:
        """Why ``value`` is no value of this param (None: it is)."""
        if value is None:
            return None if self.nullable else "must be given (null is not allowed)"
        if self.type in ("float", "int"):
            if isinstance(value, bool) or not isinstance(value, int | float):
                return f"expected a number, got {type(value).__name__} {value!r}"
            if self.type == "int" and not isinstance(value, int):
                return f"expected an integer, got {value!r}"
            try:
                finite = math.isfinite(value)
            except OverflowError:
                finite = False
            if not finite:
                return f"non-finite number {value!r} (NaN and inf are not allowed)"
            if self.minimum is not None and value < self.minimum:
                return f"must be >= {self.minimum:g}, got {value!r}"
            if self.maximum is not None and value > self.maximum:
                return f"must be <= {self.maximum:g}, got {value!r}"
            return None
        if self.type == "bool":
            return None if isinstance(value, bool) else f"expected true or false, got {value!r}"
        return None if isinstance(value, str) else f"expected a string, got {value!r}"


@dataclass(frozen=True)
class Source:
    """An MJCF file (relative to the task file) or a Python factory ``module:function``
    taking the scene params and returning a ``mujoco.MjSpec``."""

    mjcf: Path | None = None
    factory: str | None = None


@dataclass(frozen=True)
class HangingDecl:
    body: str
    pivot_m: tuple[Num, Num, Num]


@dataclass(frozen=True)
class ToolDecl:
    source: Source
    root: str
    tcp: str
    ft: str
    hanging: tuple[HangingDecl, ...] = ()
    tcp_offset_m: tuple[Num, Num, Num] | None = None


@dataclass(frozen=True)
class RobotDecl:
    """One robot the task may run on: a built-in (``iiwa``, ``gantry``) or an MJCF arm."""

    name: str
    mount_m: tuple[Num, Num, Num] = (0.0, 0.0, 0.0)
    mount_quat: tuple[Num, Num, Num, Num] = (1.0, 0.0, 0.0, 0.0)
    mjcf: Path | None = None
    joints: tuple[str, ...] = ()
    flange: str = "flange"
    control: str = "arm"
    seed_postures: tuple[tuple[float, ...], ...] = ()
    gains: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class PlacementDecl:
    """The true pose of an environment body differs from its nominal one (what the
    controller's estimate says) by ``offset_m``, or by ``magnitude_m`` in the horizontal
    direction ``direction_deg`` (None: drawn from the run's seed) and ``height_mm`` up."""

    body: str
    offset_m: tuple[Num, Num, Num] | None = None
    magnitude_m: Num | None = None
    magnitude_mm: Num | None = None
    direction_deg: Num | None = None
    height_mm: Num | None = None
    """A vertical offset, mm, added to the horizontal one (None: none, or — when the
    ``$param`` it names is null — drawn uniformly from ``height_range_mm``)."""
    height_range_mm: tuple[Num, Num] | None = None


@dataclass(frozen=True)
class ObjectDecl:
    """An object of the controller's world model (docs/world.md), and how it is synced:
    ``tracks: tcp`` (its pose is the sensed TCP pose moved by ``offset_m`` in the TCP
    frame; ``tracks: start``: the same, once, at the first tick — where the run began),
    ``signals: wrench`` (the sensed wrench's signals as properties), ``estimate``
    (its pose is the nominal pose of an environment site or body: what a calibration or the
    CAD says, not where the part really is)."""

    label: str
    type: str
    parent: str | None = None
    relation: str = "contain"
    position_m: tuple[Num, Num, Num] | None = None
    orientation: tuple[Num, Num, Num, Num] | None = None
    size_m: tuple[Num, Num, Num] | None = None
    tracks: str | None = None
    offset_m: tuple[Num, Num, Num] = (0.0, 0.0, 0.0)
    signals: str | None = None
    estimate: tuple[str, str] | None = None
    properties: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class SignalDecl:
    """The wrench signals the tree may read: raw 1 kHz sample, mean over the tick, and (with
    ``lowpass_hz``) a first-order low-pass at the control rate."""

    lowpass_hz: float | None = None


@dataclass(frozen=True)
class StartDecl:
    """Start TCP position: ``relative_to`` an object's position (or the world origin) plus
    ``offset_m``, plus a random point of a horizontal disc of ``disc_radius_m`` and a random
    extra height in ``height_m`` (both from the run's seed), upright."""

    relative_to: str | None = None
    offset_m: tuple[Num, Num, Num] = (0.0, 0.0, 0.0)
    disc_radius_m: Num = 0.0
    height_m: tuple[Num, Num] = (0.0, 0.0)
    settle_below_m: Num = 0.0
    """Start in contact: before the run's clock starts, the robot's own impedance holds the
    reference this far below the start for ``settle_s`` (the tool lands and rests)."""
    settle_s: float = 0.0


@dataclass(frozen=True)
class SafetyDecl:
    """A task's ``safety:`` section; a limit it leaves out is the supervisor's own default
    (:class:`~motiontree.safety.SafetyLimits`)."""

    force_limit_n: float = SafetyLimits.force_limit_n
    torque_limit_nm: float = SafetyLimits.torque_limit_nm
    force_limit_samples: int = SafetyLimits.force_limit_samples
    stale_after_s: float = SafetyLimits.stale_after_s
    tree_deadline_ticks: float = 4.0
    min_tree_deadline_s: float = SafetyLimits.tree_deadline_s
    relief_time_constant_s: float = SafetyLimits.relief_time_constant_s
    torque_feedback: bool = False


@dataclass(frozen=True)
class EndDecl:
    """When the root finishes: ``hold`` the pose with bounded force, or go to ``config``
    (Table I fields from where the tool is); the run ends ``settle_s`` later."""

    action: str = "hold"
    fields: Mapping[str, Any] = field(default_factory=dict)
    settle_s: float = 0.5


@dataclass(frozen=True)
class MetricDecl:
    """A number of the run: ``distance`` of two truth points along an axis (a − b, at the
    end), or a statistic over the ticks a skill was active (``while``; default: every
    tick) of a controller signal (``signal: [object, property]``: what the tree read) or
    of a truth-probe property (``truth: NAME``, e.g. a contact probe's ``<probe>_n``; a
    touching flag gives the fraction of ticks in contact). ``statistic``: mean, std, rms,
    min or max, of the error to ``target`` when given. The statistic so far is a property
    of the probe while the run goes on, so success conditions may use it."""

    name: str
    distance: tuple[str, str, str] | None = None
    signal: tuple[str, str] | None = None
    truth: str | None = None
    target: Num | None = None
    """Subtracted from every value first: the statistic is of the error to it."""
    statistic: str = "mean"
    while_skill: str | None = None


@dataclass(frozen=True)
class JudgeDecl:
    """How a run is judged from the simulator's truth: truth ``points`` (sites, bodies),
    ``contacts`` (two groups of geoms/bodies touching), ``joints`` (angles), ``metrics``,
    then conditions over the truth world (points as objects, everything else as properties
    of the object ``probe``): ``success`` (the first tick it holds is the success time; the
    run goes on ``after_success_s``), ``failure`` (ends the run, failed) and ``modes``
    (the failure mode of a run that did not succeed: the first that holds at the end)."""

    points: Mapping[str, tuple[str, str]] = field(default_factory=dict)
    contacts: Mapping[str, tuple[tuple[str, ...], tuple[str, ...] | None]] = field(
        default_factory=dict
    )
    joints: Mapping[str, str] = field(default_factory=dict)
    metrics: tuple[MetricDecl, ...] = ()
    success: tuple[Any, ...] = ()
    failure: tuple[Any, ...] = ()
    after_success_s: float = 0.5
    modes: tuple[tuple[str, Any], ...] = ()
    error: tuple[str, str] | None = None


@dataclass(frozen=True)
class TreeDecl:
    file: Path
    params: Mapping[str, Any] = field(default_factory=dict)
    library: tuple[str, ...] = ()
    variants: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    default_variant: str | None = None
    variant_option: str = "variant"


@dataclass(frozen=True)
class Task:
    """A loaded, validated task file (see the module docstring)."""

    name: str
    file: Path
    description: str
    params: Mapping[str, ParamDecl]
    tree: TreeDecl
    environment: Source
    tool: ToolDecl
    scene_params: Mapping[str, Any]
    dimensions: str | None
    robots: Mapping[str, RobotDecl]
    default_robot: str
    ontology: tuple[tuple[str, str], ...]
    objects: tuple[ObjectDecl, ...]
    placement: tuple[PlacementDecl, ...]
    signals: SignalDecl
    start: StartDecl
    time_limit_s: float
    tick_hz: float
    safety: SafetyDecl
    platform: Mapping[str, float]
    end: EndDecl
    judge: JudgeDecl
    report_skills: tuple[str, ...]
    plot: str
    plot_options: Mapping[str, Any] = field(default_factory=dict)

    @property
    def dir(self) -> Path:
        return self.file.parent
