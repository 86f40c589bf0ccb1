"""Judging a run from the simulator's truth: success, failure, metrics, failure modes.

The judge keeps its own *truth world*: one object per truth point (a site or body of the
scene, at its true pose) and an object ``probe`` whose properties are the contact probes
(``<name>``: touching now, ``<name>_ever``: at some tick so far, ``<name>_n``: their normal
force now, N, ``<name>_max_n``: its largest value at a tick so far, ``<name>_s``: the time
touching so far, s, counted in ticks), the joint probes (angles, rad), the distance metrics
(m) and the run's facts (``time_s``; ``tree_finished``: the root answered SUCCESS or
FAILURE; ``tree_status``: ``RUNNING``, ``SUCCESS`` or ``FAILURE``). The task's ``success``,
``failure`` and ``modes`` are world conditions over it (docs/world.md), so they read as the
tree's do: ``{distance: [head_bottom, deck, z, "<=", -0.02]}``,
``{property: [probe, rod_block_ever, "==", true]}``. Nothing of it reaches the controller.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from motiontree.runtime.task import REF, TaskFileError, resolve
from motiontree.runtime.task_model import JudgeDecl, MetricDecl
from motiontree.sim.scene import TOOL_PREFIX, SimScene
from motiontree.sim.truth import TruthProbe
from motiontree.world import WorldModel, WorldObject
from motiontree.world.condition_spec import condition_from_spec
from motiontree.world.conditions import StaticContext

PROBE = "probe"
FACTS = ("tree_finished", "tree_status")
"""The run's facts the runtime passes to :meth:`Judge.observe` every tick."""
AXES = {"x": 0, "y": 1, "z": 2}


def _resolved(spec: Any, env: Mapping[str, Any], where: str, file: str) -> Any:
    """``spec`` with its ``$name`` / ``-$name`` replaced by the task's values (a judge has
    no params of its own: every reference is the task's)."""
    if isinstance(spec, dict):
        return {k: _resolved(v, env, where, file) for k, v in spec.items()}
    if isinstance(spec, list | tuple):
        return [_resolved(v, env, where, file) for v in spec]
    if isinstance(spec, str) and REF.match(spec):
        return resolve(spec, env, where=where, file=file)
    return spec


def _conditions(
    specs: Sequence[Any], field: str, file: str, env: Mapping[str, Any] | None = None
) -> list[Any]:
    out = []
    for i, spec in enumerate(specs):
        try:
            spec = _resolved(spec, env or {}, f"{field}[{i}]", file)
            out.append(condition_from_spec(spec))
        except TaskFileError:
            raise
        except Exception as e:  # ConditionSpecError: where inside the spec, and why
            where = str(getattr(e, "path", "") or "")
            sep = "" if not where or where.startswith("[") else "."
            raise TaskFileError(
                str(getattr(e, "reason", e)), file=file, field=f"{field}[{i}]{sep}{where}"
            ) from None
    return out


class Judge:
    """Observes the scene's truth once per tick and answers the task's questions."""

    def __init__(
        self,
        decl: JudgeDecl,
        scene: SimScene,
        *,
        file: str,
        env: Mapping[str, Any] | None = None,
    ) -> None:
        """``env``: what the conditions' ``$name`` references resolve to (the task's
        params, scene params and dimensions)."""
        self.decl = decl
        self.probe = TruthProbe(
            scene,
            points=dict(decl.points),
            contacts={k: (a, b) for k, (a, b) in decl.contacts.items()},
        )
        m = scene.model
        self._joints = {
            name: int(m.jnt_qposadr[scene.joint_id(ref if "/" in ref else TOOL_PREFIX + ref)])
            for name, ref in decl.joints.items()
        }
        self._data = scene.data
        wm = WorldModel()
        self._ids = {
            name: wm.add(WorldObject(wm.next_id(), "Point", name, {"position": (0.0, 0.0, 0.0)})).id
            for name in decl.points
        }
        self._probe_id = wm.add(WorldObject(wm.next_id(), "Probe", PROBE, {})).id
        self.world = wm
        self._bindings: dict[str, int | str | None] = {n: n for n in (*decl.points, PROBE)}
        self._ctx = StaticContext(wm, self._bindings)
        self.success = _conditions(decl.success, "judge.success", file, env)
        self.failure = _conditions(decl.failure, "judge.failure", file, env)
        self.modes = [
            (
                name,
                _conditions(
                    spec if isinstance(spec, list) else [spec],
                    f"judge.modes.{name}",
                    file,
                    env,
                ),
            )
            for name, spec in decl.modes
        ]
        for conds, fld in ((self.success, "success"), (self.failure, "failure")):
            self._check_names(conds, f"judge.{fld}", file)
        for name, conds in self.modes:
            self._check_names(conds, f"judge.modes.{name}", file)
        known = self.probe_properties()
        for m in decl.metrics:
            if m.truth is not None and m.truth not in known:
                raise TaskFileError(
                    f"{m.truth!r} is no probe property (known: {sorted(known)})",
                    file=file,
                    field=f"judge.metrics.{m.name}.truth",
                )
        self.ever = dict.fromkeys(decl.contacts, False)
        self.max_n = dict.fromkeys(decl.contacts, 0.0)
        self.touch_s = dict.fromkeys(decl.contacts, 0.0)
        self._last_t: float | None = None
        self._removed_seen = 0
        self.metrics: dict[str, float] = {}
        self._signal_values: dict[str, list[float]] = {
            m.name: [] for m in decl.metrics if m.distance is None
        }
        self._targets: dict[str, float] = {}
        for m in decl.metrics:
            if m.target is not None:
                where = f"judge.metrics.{m.name}.target"
                tv = resolve(m.target, env or {}, where=where, file=file)
                if isinstance(tv, bool) or not isinstance(tv, int | float) or not math.isfinite(tv):
                    raise TaskFileError(
                        f"must be a finite number, got {tv!r}", file=file, field=where
                    )
                self._targets[m.name] = float(tv)
        self.last: dict[str, Any] = {}

    def probe_properties(self) -> set[str]:
        """The properties of the ``probe`` object (module docstring)."""
        out = {"time_s", *FACTS, *self.decl.joints}
        for c in self.decl.contacts:
            out |= {c, f"{c}_ever", f"{c}_n", f"{c}_max_n", f"{c}_s"}
        out |= {m.name for m in self.decl.metrics}
        return out

    def _check_names(self, conds: Sequence[Any], field: str, file: str) -> None:
        known = {*self.decl.points, PROBE}
        for c in conds:
            unknown = sorted(c.param_names() - known)
            if unknown:
                raise TaskFileError(
                    f"names {unknown}, which are no judge points (known: {sorted(known)})",
                    file=file,
                    field=field,
                )

    # --- every tick ----------------------------------------------------------------------------
    def observe(self, t_s: float, facts: Mapping[str, Any]) -> dict[str, Any]:
        """Read the truth now, update the truth world; returns the truth of this tick (for
        the recording and the plots)."""
        wm, probe = self.world, self.probe
        if len(probe.scene.removed_bodies) != self._removed_seen:
            self._forget(probe.gone())
        positions = {}
        for name, oid in self._ids.items():
            p = probe.position(name)
            positions[name] = p
            wm.set_property(oid, "position", (float(p[0]), float(p[1]), float(p[2])))
        contacts = probe.contact_forces()
        dt = 0.0 if self._last_t is None else max(0.0, t_s - self._last_t)
        self._last_t = t_s
        props: dict[str, Any] = {"time_s": t_s, **facts}
        for name, (now, force_n) in contacts.items():
            self.ever[name] = self.ever[name] or now
            self.max_n[name] = max(self.max_n[name], force_n)
            if now:
                self.touch_s[name] += dt  # the tick before counts as touching too
            props[name] = now
            props[f"{name}_ever"] = self.ever[name]
            props[f"{name}_n"] = force_n
            props[f"{name}_max_n"] = self.max_n[name]
            props[f"{name}_s"] = self.touch_s[name]
        qpos = self._data.qpos
        for name, adr in self._joints.items():
            props[name] = float(qpos[adr])
        for m in self.decl.metrics:
            if m.distance is not None:
                a, b, axis = m.distance
                if a not in positions or b not in positions:  # a point whose body is gone
                    props[m.name] = None
                    self.metrics.pop(m.name, None)
                    continue
                i = AXES[axis]
                props[m.name] = float(positions[a][i] - positions[b][i])
                self.metrics[m.name] = props[m.name]
        for key, v in props.items():
            wm.set_property(self._probe_id, key, v)
        truth: dict[str, Any] = dict(props)
        del truth["time_s"]
        if self.decl.error is not None:
            a, b = self.decl.error
            if a in positions and b in positions:
                truth["error_to_true_target"] = [float(x) for x in positions[a] - positions[b]]
        truth["contact_force_n"] = self.probe.scene.tool_contact_force_n()
        self.last = truth
        return truth

    def _forget(self, gone: set[str]) -> None:
        """Points whose body was taken out of the physics are no longer judged: conditions
        naming them are false (an unbound object), distances to them are None."""
        self._removed_seen = len(self.probe.scene.removed_bodies)
        for name in gone:
            self._ids.pop(name, None)
            self._bindings.pop(name, None)

    def record_signal(self, active: Sequence[str], read: Any) -> None:
        """Collect the statistic metrics of this tick: controller signals (``read(object,
        property)`` gives the value the tree saw) and truth-probe properties."""
        for m in self.decl.metrics:
            if m.distance is not None:
                continue
            if m.while_skill is not None and m.while_skill not in active:
                continue
            v = read(*m.signal) if m.signal is not None else self.last.get(m.truth or "")
            if isinstance(v, int | float) and math.isfinite(v):
                values = self._signal_values[m.name]
                values.append(float(v) - self._targets.get(m.name, 0.0))
                # the statistic so far is a probe property: success may ask for it
                self.world.set_property(self._probe_id, m.name, _statistic(m, values))

    def holds(self, conds: Sequence[Any]) -> bool:
        return bool(conds) and all(c.evaluate(self._ctx) for c in conds)

    # --- at the end ------------------------------------------------------------------------------
    def failure_mode(self, succeeded: bool, outcome: str) -> str:
        """The run's failure mode: ``none`` on success, ``safety_stop`` when the supervisor
        stopped it, else the first of the task's modes that holds, else ``timeout``."""
        if succeeded:
            return "none"
        if outcome != "ok":
            return "safety_stop"
        for name, conds in self.modes:
            if self.holds(conds):
                return name
        return "timeout"

    def final_metrics(self) -> dict[str, float | None]:
        out: dict[str, float | None] = dict(self.metrics)
        for m in self.decl.metrics:
            if m.distance is not None:
                continue
            out[m.name] = _statistic(m, self._signal_values[m.name])
        return out


def _statistic(m: MetricDecl, values: Sequence[float]) -> float | None:
    if not values:
        return None
    a = np.asarray(values, dtype=float)
    if m.statistic == "mean":
        return float(a.mean())
    if m.statistic == "std":
        return float(a.std())
    if m.statistic == "rms":
        return float(np.sqrt(np.mean(a * a)))
    if m.statistic == "min":
        return float(a.min())
    return float(a.max())
