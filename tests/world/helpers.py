"""The condition tests' context: the piston world with the paper's bindings and thresholds."""

from __future__ import annotations

from motiontree.world.conditions import StaticContext
from tests.world.piston_scene import build_piston_world

BINDINGS = {"gripper": "gripper", "piston": "piston", "target": "target", "src": "ft_sensor"}


def ctx_for(**world_kw: object) -> StaticContext:
    wm = build_piston_world(**world_kw)  # type: ignore[arg-type]
    return StaticContext(wm, dict(BINDINGS), {"force_max": 10.0, "near_m": 0.04})
