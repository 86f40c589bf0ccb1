"""The three skill primitives of the piston task (§IV-A): ConfigMotion, MotionCtrl, Wait.

Every motion skill of Fig. 6 (Align, Push, Done, Shake, CheckCollision) is one
:class:`ConfigMotion` with different ``fields``; :class:`MotionCtrl`, the rightmost leaf of
Insert, folds what they contributed this tick onto the task's base config and hands it to
the controller side through a :class:`ConfigSink`; :class:`Wait` keeps CheckCollision
active while the rod settles.

Example (a Push that contributes ``k_3 = 0, c_F3 = -80`` every tick it is ticked)::

    push = ConfigMotion("Push", params={"fields": {"k_3": 0.0, "c_F3": -80.0}})
    push.motion_contribution().fields["c_F3"]   # -80.0, no robot needed
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol, runtime_checkable

from motiontree.motion import MotionConfig, MotionContribution, Superposition, superpose
from motiontree.motion.errors import MotionConfigError
from motiontree.tasks.piston.errors import SkillConfigError
from motiontree.tree import ParamSpec, Primitive, Registry, Status, TickContext
from motiontree.tree.status import RUNNING, SUCCESS


@runtime_checkable
class ConfigSink(Protocol):
    """The controller side as MotionCtrl sees it: it takes a superposed config and never
    blocks (the 1 kHz loop keeps using the last config it got, see docs/piston.md)."""

    def publish(self, superposition: Superposition) -> None: ...


def _to_contribution_fields(fields: Mapping[str, Any]) -> dict[str, Any]:
    # YAML gives lists; MotionContribution wants numbers or 3/4-tuples.
    return {k: tuple(v) if isinstance(v, list) else v for k, v in fields.items()}


class ConfigMotion(Primitive):
    """Contributes a partial MotionConfig (Table I keys in ``fields``) for as long as it is
    ticked: every tick it appends its :class:`MotionContribution` (source = its node path)
    to the ``contributions`` list and answers RUNNING. It never finishes by itself; its
    skill ends when a processor stops ticking it (a Selector switching, a ParallelFs whose
    Wait finished).

    ``motion_contribution(params)`` gives the same contribution without a tree or robot,
    for the static analysis (``motiontree check``).
    """

    tick_statuses = frozenset({RUNNING})  # never finishes by itself (analysis protocol)
    params = (
        ParamSpec(
            "fields",
            "mapping",
            required=True,
            description="Table I keys -> values, e.g. {k_3: 0.0, c_F3: -80.0}",
        ),
        ParamSpec("contributions", "list", description="motion contributions of this tick"),
    )

    def motion_contribution(self, params: Mapping[str, Any] | None = None) -> MotionContribution:
        """The contribution this node adds every tick, from ``params`` (default: its own).

        Raises :class:`SkillConfigError` naming the node and the field when ``fields``
        holds an unknown key or a bad value.
        """
        fields = (params or {}).get("fields", self.consts.get("fields"))
        if fields is None and self.values:
            fields = self.values.get("fields")
        if not isinstance(fields, Mapping):
            raise SkillConfigError(self.path, "fields", "ConfigMotion needs a mapping 'fields'")
        try:
            return MotionContribution(self.path, _to_contribution_fields(fields))
        except MotionConfigError as e:
            raise SkillConfigError(self.path, f"fields.{e.field}", e.reason) from None

    def on_start(self, ctx: TickContext) -> None:
        fields = self["fields"]
        cached = getattr(self, "_contribution", None)
        # immutable and cached: superpose memoises on identity, so an unchanged set of
        # active skills costs nothing at 20 Hz (docs/motion.md, "Cost")
        if cached is None or getattr(self, "_fields_seen", None) is not fields:
            self._contribution = self.motion_contribution({"fields": fields})
            self._fields_seen = fields

    def on_tick(self, ctx: TickContext) -> Status:
        lst = self["contributions"]
        if lst is None:
            lst = []
            self["contributions"] = lst
        lst.append(self._contribution)
        return RUNNING


class Wait(Primitive):
    """Succeeds once ``duration_s`` seconds of tick-clock time passed since activation."""

    tick_statuses = frozenset({RUNNING, SUCCESS})
    params = (ParamSpec("duration_s", "float", default=5.0, description="how long to wait, s"),)

    def on_start(self, ctx: TickContext) -> None:
        self._t0 = ctx.now

    def on_tick(self, ctx: TickContext) -> Status:
        # half a microsecond of slack: tick times are start + n·period in floating point
        return SUCCESS if ctx.now - self._t0 >= self["duration_s"] - 5e-7 else RUNNING


class MotionCtrl(Primitive):
    """Sends the superposed motion to the controller side, once per tick (§III-D).

    Pulls this tick's ``contributions``, superposes them (left to right, docs/motion.md)
    onto the base config — ``base`` fields (Table I keys, e.g. ``v_max``) with the goal
    ``x_g`` at the world pose of ``target`` (the ESTIMATED cylinder, from the world model)
    — publishes the result to ``sink``, clears the list and answers RUNNING.
    """

    tick_statuses = frozenset({RUNNING})
    params = (
        ParamSpec("contributions", "list"),
        ParamSpec(
            "target",
            "object",
            default="target",
            object_class="Cylinder",
            description="the goal object; its world position becomes x_g",
        ),
        ParamSpec("base", "mapping", description="Table I fields of the task's base config"),
        ParamSpec("sink", "any", description="the ConfigSink of the controller side"),
    )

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
        base = self["base"] or {}
        key = (pos, id(base))
        if self._base is None or key != self._base_key:
            goal = MotionConfig(x_g=pos)
            if base:
                try:
                    goal = superpose(
                        [MotionContribution("base", _to_contribution_fields(base))], goal
                    ).config
                except MotionConfigError as e:
                    raise SkillConfigError(self.path, f"base.{e.field}", e.reason) from None
            self._base, self._base_key = goal, key
        return self._base

    def on_tick(self, ctx: TickContext) -> Status:
        sink = self["sink"]
        if not isinstance(sink, ConfigSink):
            raise SkillConfigError(self.path, "sink", "no ConfigSink on the blackboard")
        contributions = self["contributions"] or []
        sink.publish(superpose(tuple(contributions), self.base_config(ctx.world)))
        self["contributions"] = []
        return RUNNING


def piston_registry() -> Registry:
    """The skill library of the piston task: ConfigMotion, MotionCtrl, Wait."""
    lib = Registry()
    lib.register(ConfigMotion)
    lib.register(MotionCtrl)
    lib.register(Wait)
    return lib
