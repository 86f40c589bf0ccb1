"""The simulated gantry: what only it has (its own scene).

The behaviour both robots share is tested in ``test_backend.py``."""

from __future__ import annotations

import pytest

from motiontree.robots.gantry import GantrySim
from motiontree.sim.errors import SimulationError
from motiontree.sim.scene import PistonScene


def test_scene_for_another_robot_is_rejected() -> None:
    with pytest.raises(SimulationError):
        GantrySim(PistonScene(robot="iiwa"))
