"""The simulated iiwa: what only the arm has (inverse kinematics, its own scene).

The behaviour both robots share is tested in ``test_backend.py``."""

from __future__ import annotations

import numpy as np
import pytest

from motiontree.robots.iiwa import IiwaSim
from motiontree.sim.errors import IkError, SimulationError
from motiontree.sim.scene import PistonScene


def test_unreachable_start_is_a_typed_error() -> None:
    with pytest.raises(IkError):
        IiwaSim(start_position=np.array([2.0, 0.0, 0.5]))


def test_scene_for_another_robot_is_rejected() -> None:
    with pytest.raises(SimulationError):
        IiwaSim(PistonScene(robot="gantry"))
