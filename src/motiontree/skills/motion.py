"""Motion skills: primitives that contribute partial MotionConfigs, and MotionCtrl.

Every motion skill of a tree is a :class:`MotionSkill`: while it is ticked it adds its
:class:`~motiontree.motion.MotionContribution`s to the tick's ``motion`` channel
(:meth:`~motiontree.tree.TickContext.contribute`) and answers RUNNING — it never finishes by
itself; its skill ends when a processor stops ticking it. :class:`MotionCtrl`, the rightmost
leaf of the motion Parallel, superposes what was contributed before it in this tick onto the
task's base config (§III-D) and hands the result to the controller side (a
:class:`ConfigSink`). The channel lives exactly one tick, so a branch that fails before
MotionCtrl ran leaves nothing for the next tick.

:class:`ConfigMotion` takes any Table I fields (``$params`` allowed inside them); the
presets (:class:`GuardedMotion`, :class:`Aligning`, :class:`Screwing`, :class:`CircularSearch`,
:class:`SpiralSearch`, :class:`LissajousSearch`, :class:`Withdrawal`) are the §II motions of
:mod:`motiontree.motion.presets` with typed params. Example, without a robot::

    push = ConfigMotion("Push", params={"fields": {"k_3": 0.0, "c_F3": -80.0}})
    push.motion_contributions()[0].fields["c_F3"]   # -80.0
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import Any, ClassVar, Protocol, runtime_checkable

from motiontree.motion import (
    MotionConfig,
    MotionConfigError,
    MotionContribution,
    Superposition,
    presets,
    superpose,
)
from motiontree.skills.errors import SkillConfigError
from motiontree.tree import ParamSpec, Primitive, Status, TickContext
from motiontree.tree.status import RUNNING

MOTION_CHANNEL = "motion"
"""The per-tick channel motion skills contribute to and MotionCtrl reads."""


@runtime_checkable
class ConfigSink(Protocol):
    """The controller side as MotionCtrl sees it: it takes a superposed config and never
    blocks (the 1 kHz loop keeps using the last config it got)."""

    def publish(self, superposition: Superposition) -> None: ...


def _tuples(fields: Mapping[str, Any]) -> dict[str, Any]:
    # YAML gives lists; MotionContribution wants numbers or 3/4-tuples.
    return {k: tuple(v) if isinstance(v, list) else v for k, v in fields.items()}


class MotionSkill(Primitive):
    """Base of the motion skills: subclasses say which contributions their params give
    (:meth:`contributions_for`); this class validates them at load time, contributes them
    every tick and rebuilds them only when a param value changes (``$params`` may change
    between ticks). ``motion_contributions`` is what ``motiontree check`` reads."""

    tick_statuses: ClassVar[frozenset[Status]] = frozenset({RUNNING})  # never finishes
    motion_params: ClassVar[tuple[str, ...]] = ()
    """The params the contributions are built from (their values are the cache key)."""

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        raise NotImplementedError

    @classmethod
    def validate_params(cls, values: Mapping[str, Any]) -> Iterator[tuple[str, str]]:
        """``(field, reason)`` for params that cannot give a contribution (load time)."""
        if any(values.get(p) is None for p in cls.motion_params if cls._required(p)):
            return  # a required param bound to the blackboard: checked when ticked
        try:
            cls.contributions_for(cls.__name__, values)
        except MotionConfigError as e:
            yield cls._field_of(e.field), e.reason
        except ValueError as e:
            yield "-", str(e)

    @classmethod
    def _required(cls, name: str) -> bool:
        return any(s.name == name and s.required for s in cls.params)

    @classmethod
    def _field_of(cls, key: str) -> str:
        return key

    def motion_contributions(
        self, params: Mapping[str, Any] | None = None
    ) -> tuple[MotionContribution, ...]:
        """What this node contributes every tick, from ``params`` (default: its own values).

        Raises :class:`SkillConfigError` naming the node and the field when a value is bad.
        """
        # the declared defaults, the literals until bound, then the pulled values
        values = {
            **{p.name: p.default for p in self.params if p.default is not None},
            **self.consts,
            **self.values,
        }
        if params:
            values.update(params)
        try:
            return self.contributions_for(self.path, values)
        except MotionConfigError as e:
            raise SkillConfigError(self.path, self._field_of(e.field), e.reason) from None
        except ValueError as e:
            raise SkillConfigError(self.path, "-", str(e)) from None

    def on_start(self, ctx: TickContext) -> None:
        self._refresh()

    def _refresh(self) -> None:
        values = self.values
        key = tuple(values.get(p) for p in self.motion_params)
        seen = getattr(self, "_seen", None)
        # built once per distinct set of param values: superpose memoises on the identity
        # of its inputs, so an unchanged set of active skills costs a dict lookup per tick
        if seen is None or any(a is not b for a, b in zip(seen, key, strict=True)):
            self._contributions = self.motion_contributions()
            self._seen = key

    def on_tick(self, ctx: TickContext) -> Status:
        self._refresh()
        channel = self.values.get("channel") or MOTION_CHANNEL
        for c in self._contributions:
            ctx.contribute(c, channel)
        return RUNNING


_CHANNEL = ParamSpec("channel", "str", default=MOTION_CHANNEL, description="per-tick channel")


class ConfigMotion(MotionSkill):
    """Contributes the Table I fields in ``fields`` for as long as it is ticked.

    ``fields`` maps Table I keys to numbers or 3-vectors, ``$params`` allowed in place of
    any number (``{k_3: 0.0, c_F3: $push_n}``). Every motion skill of the paper's Fig. 6
    (Align, Push, Done, Shake, CheckCollision's Lift) is one ConfigMotion.
    """

    params = (
        ParamSpec(
            "fields",
            "mapping",
            required=True,
            description="Table I keys -> values, e.g. {k_3: 0.0, c_F3: -80.0}",
        ),
        _CHANNEL,
    )
    motion_params = ("fields",)

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        fields = values.get("fields")
        if not isinstance(fields, Mapping):
            raise MotionConfigError(source, "fields", "ConfigMotion needs a mapping 'fields'")
        return (MotionContribution(source, _tuples(fields)),)

    @classmethod
    def _field_of(cls, key: str) -> str:
        return key if key == "fields" else f"fields.{key}"


def _axis(values: Mapping[str, Any]) -> int:
    return int(values.get("axis") or 3)


def _axes(values: Mapping[str, Any]) -> tuple[int, int]:
    a = values.get("axes") or (1, 2)
    if len(a) != 2:
        raise ValueError(f"axes needs two axes, got {list(a)}")
    return (int(a[0]), int(a[1]))


_AXIS = ParamSpec("axis", "int", default=3, description="task-frame axis 1, 2 or 3 (z)")
_AXES = ParamSpec("axes", "vector[2]", default=(1, 2), description="the two task-frame axes")


class GuardedMotion(MotionSkill):
    """Guarded motion (§II): along ``axis`` the spring is off and ``force_n`` (signed, task
    frame: down is negative) drives the tool — k_axis = 0, c_F = force — at most at
    ``speed_m_s`` (v_max) when given. It approaches a surface and then presses on it with
    that force; pair it with a WaitUntil on the contact force to know when it touched.

    The MG's damping is b = m a_max / (2 v_max) (§II), so in free space the force drives
    the tool at v_max · |force_n| / F_max, F_max = m a_max / 2: a 20 N approach with
    ``speed_m_s: 0.05`` on the default platform (F_max 150 N) moves at ~7 mm/s."""

    params = (
        ParamSpec("force_n", "float", required=True, description="approach force, N (signed)"),
        ParamSpec("speed_m_s", "float", description="approach speed limit (v_max), m/s"),
        _AXIS,
        _CHANNEL,
    )
    motion_params = ("force_n", "speed_m_s", "axis")

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        c = presets.guarded_motion(values["force_n"], axis=_axis(values), source=source)
        speed = values.get("speed_m_s")
        if speed is None:
            return (c,)
        if not speed > 0:
            raise MotionConfigError(source, "speed_m_s", f"must be > 0 m/s, got {speed}")
        return (MotionContribution(source, {**c.fields, "v_max": speed}),)

    @classmethod
    def _field_of(cls, key: str) -> str:
        return {"v_max": "speed_m_s"}.get(key, "force_n" if key.startswith("c_F") else key)


class Aligning(MotionSkill):
    """Frees ``axis`` so the part aligns itself with the hole: k_axis = 0 (§II)."""

    params = (_AXIS, _CHANNEL)
    motion_params = ("axis",)

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        return (presets.aligning(axis=_axis(values), source=source),)


class Screwing(MotionSkill):
    """Screwing (§II): along ``axis`` spring and rotational spring off, ``force_n`` and
    ``torque_nm`` applied (k = κ = 0, c_F, c_T)."""

    params = (
        ParamSpec("force_n", "float", required=True, description="axial force, N (signed)"),
        ParamSpec("torque_nm", "float", required=True, description="torque, N m (signed)"),
        _AXIS,
        _CHANNEL,
    )
    motion_params = ("force_n", "torque_nm", "axis")

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        return (
            presets.screwing(
                values["force_n"], values["torque_nm"], axis=_axis(values), source=source
            ),
        )


class CircularSearch(MotionSkill):
    """A force rotating on two axes: A·(sin ωt, sin(ωt + π/2)) (§II; the paper's Shake)."""

    params = (
        ParamSpec("amplitude_n", "float", required=True, description="force amplitude, N"),
        ParamSpec("frequency_hz", "float", required=True, description="turns per second"),
        _AXES,
        _CHANNEL,
    )
    motion_params = ("amplitude_n", "frequency_hz", "axes")

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        return (
            presets.circular_search(
                values["amplitude_n"], values["frequency_hz"], axes=_axes(values), source=source
            ),
        )

    @classmethod
    def _field_of(cls, key: str) -> str:
        return "amplitude_n" if key.startswith("A_") else "frequency_hz"


class SpiralSearch(MotionSkill):
    """A force spiralling out to ``amplitude_n`` and back every ``sweep_period_s`` (two
    circles beating, :func:`motiontree.motion.spiral_search`): covers a whole disc."""

    params = (
        ParamSpec("amplitude_n", "float", required=True, description="outer amplitude, N"),
        ParamSpec("frequency_hz", "float", required=True, description="turns per second"),
        ParamSpec("sweep_period_s", "float", default=5.0, description="out-and-in period, s"),
        _AXES,
        _CHANNEL,
    )
    motion_params = ("amplitude_n", "frequency_hz", "sweep_period_s", "axes")

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        return presets.spiral_search(
            values["amplitude_n"],
            values["frequency_hz"],
            sweep_period_s=values.get("sweep_period_s") or 5.0,
            axes=_axes(values),
            source=source,
        )

    @classmethod
    def _field_of(cls, key: str) -> str:
        return "amplitude_n" if key.startswith("A_") else "frequency_hz"


class LissajousSearch(MotionSkill):
    """A force Lissajous figure: ``frequency_hz`` on the first axis, ``ratio``·f on the
    second with ``phase_deg`` between them (a polishing or search pattern)."""

    params = (
        ParamSpec("amplitude_n", "float", required=True, description="force amplitude, N"),
        ParamSpec("frequency_hz", "float", required=True, description="first-axis frequency"),
        ParamSpec("ratio", "float", default=1.5, description="second / first frequency"),
        ParamSpec("phase_deg", "float", default=90.0, description="phase of the second axis"),
        ParamSpec("amplitude2_n", "float", description="second-axis amplitude (default: same)"),
        _AXES,
        _CHANNEL,
    )
    motion_params = ("amplitude_n", "frequency_hz", "ratio", "phase_deg", "amplitude2_n", "axes")

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        ratio = values.get("ratio")
        phase = values.get("phase_deg")
        return (
            presets.lissajous_search(
                values["amplitude_n"],
                values["frequency_hz"],
                ratio=1.5 if ratio is None else ratio,
                phase_rad=math.radians(90.0 if phase is None else phase),
                amplitude2_n=values.get("amplitude2_n"),
                axes=_axes(values),
                source=source,
            ),
        )

    @classmethod
    def _field_of(cls, key: str) -> str:
        return "amplitude_n" if key.startswith("A_") else "frequency_hz"


class Withdrawal(MotionSkill):
    """Retreats to ``offset_m`` over the goal (x_off, §II); ``stiffness_n_per_m`` restores
    the springs of the axes an Align or Push freed (they keep running in other branches)."""

    params = (
        ParamSpec("offset_m", "vector[3]", required=True, description="offset over the goal"),
        ParamSpec("stiffness_n_per_m", "float", description="k_1..k_3 while withdrawing"),
        _CHANNEL,
    )
    motion_params = ("offset_m", "stiffness_n_per_m")

    @classmethod
    def contributions_for(
        cls, source: str, values: Mapping[str, Any]
    ) -> tuple[MotionContribution, ...]:
        fields: dict[str, Any] = {"x_off": tuple(values["offset_m"])}
        k = values.get("stiffness_n_per_m")
        if k is not None:
            fields.update({"k_1": k, "k_2": k, "k_3": k})
        return (MotionContribution(source, fields),)

    @classmethod
    def _field_of(cls, key: str) -> str:
        return "offset_m" if key.startswith("x_off") else "stiffness_n_per_m"


class MotionCtrl(Primitive):
    """Sends the superposed motion to the controller side, once per tick (§III-D).

    Superposes what the motion skills contributed to ``channel`` so far in this tick (left
    to right, docs/motion.md) onto the base config — ``base`` fields (Table I keys, e.g.
    ``v_max``; ``$params`` allowed) with the goal ``x_g`` at the world position of
    ``target`` (the controller's ESTIMATE of the object, from the world model) — and
    publishes the result to ``sink``. Put it rightmost in the motion Parallel: it sees only
    what was contributed before it. Answers RUNNING.
    """

    tick_statuses: ClassVar[frozenset[Status]] = frozenset({RUNNING})
    params = (
        ParamSpec(
            "target",
            "object",
            default="target",
            description="the goal object; its world position becomes x_g",
        ),
        ParamSpec("base", "mapping", description="Table I fields of the task's base config"),
        ParamSpec("sink", "any", description="the ConfigSink of the controller side"),
        _CHANNEL,
    )

    @classmethod
    def validate_params(cls, values: Mapping[str, Any]) -> Iterator[tuple[str, str]]:
        base = values.get("base")
        if isinstance(base, Mapping):
            try:
                MotionContribution("base", _tuples(base))
            except MotionConfigError as e:
                yield f"base.{e.field}", e.reason

    def on_start(self, ctx: TickContext) -> None:
        self._base_key: tuple[Any, ...] | None = None
        self._base: MotionConfig | None = None

    def base_config(self, world: Any) -> MotionConfig:
        """The base config with x_g at the target's current (estimated) world position."""
        target = self.resolve("target")
        if target is None or world is None:
            raise SkillConfigError(self.path, "target", "target object is not in the world")
        p = world.world_pose(target.id)[0]
        pos = (float(p[0]), float(p[1]), float(p[2]))
        base = self["base"]
        key = (pos, id(base) if base is not None else None)
        if self._base is None or key != self._base_key:
            goal = MotionConfig(x_g=pos)
            if base:  # None or empty: the goal alone
                try:
                    goal = superpose([MotionContribution("base", _tuples(base))], goal).config
                except MotionConfigError as e:
                    raise SkillConfigError(self.path, f"base.{e.field}", e.reason) from None
            self._base, self._base_key = goal, key
        return self._base

    def on_tick(self, ctx: TickContext) -> Status:
        sink = self["sink"]
        if not isinstance(sink, ConfigSink):
            raise SkillConfigError(self.path, "sink", "no ConfigSink on the blackboard")
        channel = self["channel"] or MOTION_CHANNEL
        sink.publish(superpose(ctx.contributions(channel), self.base_config(ctx.world)))
        return RUNNING


MOTION_SKILLS: tuple[type[Primitive], ...] = (
    ConfigMotion,
    GuardedMotion,
    Aligning,
    Screwing,
    CircularSearch,
    SpiralSearch,
    LissajousSearch,
    Withdrawal,
    MotionCtrl,
)
