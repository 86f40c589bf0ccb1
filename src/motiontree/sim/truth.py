"""Ground truth of the piston insertion: what only the simulator knows.

The controller side (tree, MG, robot backend) must never read this; the experiment
harness uses it to decide success and to plot the error to the TRUE target.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

INSERTION_SUCCESS_DEPTH_M = 0.020
"""The paper's success criterion as specified in issue 4: head >= 20 mm below the deck."""


@dataclass(frozen=True)
class Truth:
    """One snapshot of the true scene state.

    ``head_depth_m`` is how far the piston head's bottom face is below the true deck top
    (negative while above it); ``head_center_depth_m`` the same for the head centre (the
    tool point). Forces are magnitudes of the contact forces the block exerts on each part;
    the ``max_*`` fields are maxima since the last reset.
    """

    time_s: float
    target_position: NDArray[np.float64]
    """True bore opening centre on the deck top, world frame."""
    block_offset_m: NDArray[np.float64]
    """True minus nominal block position (the misalignment), world frame."""
    block_yaw_rad: float
    head_position: NDArray[np.float64]
    head_depth_m: float
    head_center_depth_m: float
    rod_angle_rad: float
    """Wrist-pin angle (the pin is along the piston's +y): positive turns the big end
    towards the piston's −x."""
    rod_rate_rad_s: float
    big_end_offset_m: NDArray[np.float64]
    """Big end bottom centre minus the true bore axis, horizontal (x, y)."""
    big_end_height_m: float
    """Big end bottom above the true deck top."""
    head_force_n: float
    rod_force_n: float
    gripper_force_n: float
    max_head_force_n: float
    max_rod_force_n: float
    max_contact_force_n: float
    max_penetration_m: float
    """Deepest current contact penetration of any piston part into the block."""
    head_bore_contact: bool
    """The piston head touches the block (bore, chamfer or deck)."""
    rod_block_contact: bool
    """The rod shaft or big end touches the block."""

    @property
    def inserted(self) -> bool:
        """The success criterion: head >= 20 mm below the deck."""
        return self.head_depth_m >= INSERTION_SUCCESS_DEPTH_M
