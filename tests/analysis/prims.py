"""Test doubles for the analysis tests: motion primitives, a flag condition and a local
Insert-shaped tree (the shape of the paper's Fig. 6) built from them."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from motiontree.motion import MotionContribution
from motiontree.tree import ParamSpec, Primitive, Registry, Status, TickContext
from motiontree.world.conditions import Condition

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING

#: per-tick truth of the flag conditions (set by the dynamic tests before each tick)
FLAGS: dict[str, bool] = {}
#: per-tick status each scripted primitive answers, by node path (default RUNNING)
SCRIPT: dict[str, Status] = {}
#: (path, status) of every scripted on_tick this tick
RAN: list[tuple[str, Status]] = []


@dataclass(frozen=True)
class FlagCond(Condition):
    """An opaque condition reading :data:`FLAGS` (what the analyser cannot look into)."""

    key: str

    def evaluate(self, ctx: Any) -> bool:
        return FLAGS.get(self.key, False)

    def param_names(self) -> frozenset[str]:
        return frozenset()

    def to_spec(self) -> object:
        return {"flag": self.key}

    def __str__(self) -> str:
        return f"flag({self.key})"


class Motion(Primitive):
    """A ConfigMotion stand-in: contributes its literal ``fields`` and runs forever."""

    params = (
        ParamSpec("fields", "mapping", required=True),
        ParamSpec("gain", "float", description="unused: a port bound to the blackboard"),
    )
    tick_statuses: ClassVar[frozenset[Status]] = frozenset({R})

    def motion_contributions(self, params: Mapping[str, Any]) -> tuple[MotionContribution, ...]:
        fields = params.get("fields")
        if not fields:
            return ()
        return (
            MotionContribution(
                self.path, {k: tuple(v) if isinstance(v, list) else v for k, v in fields.items()}
            ),
        )

    def on_tick(self, ctx: TickContext) -> Status:
        return R


class Scripted(Motion):
    """A motion primitive whose status each tick is ``SCRIPT[path]``; logs into :data:`RAN`."""

    tick_statuses = None  # type: ignore[assignment]  # undeclared: any of the three

    def on_tick(self, ctx: TickContext) -> Status:
        s = SCRIPT.get(self.path, R)
        RAN.append((self.path, s))
        return s


class Wait(Primitive):
    """Runs, then succeeds (never fails)."""

    params = (ParamSpec("duration_s", "float", default=5.0),)
    tick_statuses = frozenset({R, S})

    def on_tick(self, ctx: TickContext) -> Status:
        return R


class Ctrl(Primitive):
    """A MotionCtrl stand-in: reads the motion channel, never moves anything here."""

    tick_statuses = frozenset({R})

    def on_tick(self, ctx: TickContext) -> Status:
        return R


def registry() -> Registry:
    lib = Registry()
    for cls in (Motion, Wait, Ctrl):
        lib.register(cls)
    return lib


INSERT_YAML = """\
params:
  force_threshold_n: {type: float, default: 10.0}
  src: {type: object, default: ft_sensor}
  piston: {type: object, default: piston}
  target: {type: object, default: target}
  gain: {type: float}
skills:
  Done:
    primitive: Motion
    params: {fields: {k_3: 2000.0}}
    pre:
      - {allen: [piston, during, target, x]}
      - {allen: [piston, during, target, y]}
      - {distance: [piston, target, z, "<=", 0.0]}
  Push:
    primitive: Motion
    params: {fields: {k_3: 0.0, c_F3: -80.0}}
    pre:
      - {allen: [piston, during, target, x]}
      - {allen: [piston, during, target, y]}
  Align:
    primitive: Motion
    params: {fields: {k_3: 0.0}}
  Shake:
    primitive: Motion
    params: {fields: {A_F1: 10.0, A_F2: 10.0, f_F1: 2.0, f_F2: 2.0, phi_F2_deg: 90.0}}
    pre:
      - {property: [src, WrenchNorm, ">", "$force_threshold_n"]}
      - {abs_distance: [piston, target, z, "<", 0.04]}
  CheckCollision:
    processor: ParallelFs
    pre:
      - {property: [src, WrenchNorm, ">", "$force_threshold_n"]}
      - {abs_distance: [piston, target, z, ">", 0.08]}
    children:
      - {skill: Motion, name: Retreat, params: {fields: {x_off: [0.0, 0.0, 0.2]}}}
      - {skill: Wait, params: {duration_s: 5.0}}
tree:
  processor: ParallelFf
  name: Insert
  children:
    - processor: ParallelFf
      name: Config
      children:
        - {processor: Selector, name: Branch1, children: [Done, Push, Align]}
        - {decorator: ForceSuccess, name: Branch2, child: Shake}
        - {decorator: ForceSuccess, name: Branch3, child: CheckCollision}
    - Ctrl
"""
