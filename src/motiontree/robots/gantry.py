"""A fast Cartesian gantry carrying the piston: three actuated slides and a compliant wrist.

Same gripper, piston and rod as the iiwa, behind the same :class:`~motiontree.robots.
interface.Robot` interface, for large sweeps (far fewer degrees of freedom to integrate).

Example::

    robot = GantrySim()
    robot.command(Reference(position=robot.state().position - [0, 0, 0.1]))
    robot.step(500)
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from motiontree.robots._backend import SimRobotBase, critical_damping
from motiontree.robots.interface import Vec
from motiontree.sim.errors import SimulationError
from motiontree.sim.params import PistonSceneParams
from motiontree.sim.scene import GANTRY_HOME_HEIGHT_M, PistonScene, RobotKind


@dataclass(frozen=True)
class GantryGains:
    """Impedance of the gantry's tracking controller (τ = Jᵀ(K e + D ė) + bias)."""

    stiffness_n_per_m: float = 4000.0
    wrist_stiffness_nm_per_rad: float = 300.0
    """Deliberately soft: the compliant wrist lets the piston tilt a little in contact."""
    damping_ratio: float = 1.0
    moving_mass_kg: float = 11.0
    wrist_inertia_kgm2: float = 0.02


class GantrySim(SimRobotBase):
    """Gantry backend: slides x, y, z with force motors, wrist hinges with torque motors."""

    kind: RobotKind = "gantry"

    def __init__(
        self,
        scene: PistonScene | None = None,
        params: PistonSceneParams | None = None,
        *,
        start_position: Vec | None = None,
        gains: GantryGains | None = None,
    ) -> None:
        self.gains = gains if gains is not None else GantryGains()
        g = self.gains
        kt, kr = g.stiffness_n_per_m, g.wrist_stiffness_nm_per_rad
        self._k = np.array([kt, kt, kt, kr, kr, kr])
        dt = critical_damping(kt, g.moving_mass_kg, g.damping_ratio)
        dr = critical_damping(kr, g.wrist_inertia_kgm2, g.damping_ratio)
        self._d = np.array([dt, dt, dt, dr, dr, dr])
        self._f = np.zeros(6)
        self._kerr = np.zeros(6)
        super().__init__(scene, params, start_position=start_position)

    def _init_controller(self) -> None:
        m = self.model
        self._dofs = np.array(
            [
                m.jnt_dofadr[m.joint(j).id]
                for j in ("gantry_x", "gantry_y", "gantry_z", "wrist_rx", "wrist_ry", "wrist_rz")
            ]
        )
        self._tau = np.zeros(m.nv)
        d = self.data
        self._jac_p, self._jac_r, self._jac_t = self._jac[:3], self._jac[3:], self._jac.T
        self._v_qvel, self._v_bias, self._v_ctrl = d.qvel, d.qfrc_bias, d.ctrl
        self._tau6 = self._tau[:6]
        if not np.array_equal(self._dofs, np.arange(6)):
            raise SimulationError("GantrySim: slides and wrist must be the first 6 dofs")
        self._lo = m.actuator_ctrlrange[:, 0].copy()
        self._hi = m.actuator_ctrlrange[:, 1].copy()

    def _place(self, position: Vec) -> None:
        m, d = self.model, self.data
        home = np.array(self.scene.nominal_target_position())
        home[2] += GANTRY_HOME_HEIGHT_M
        tool_below_flange = self.params.gripper_length_m + self.params.head_height_m / 2
        offset = np.asarray(position, dtype=float) - home + np.array([0, 0, tool_below_flange])
        for axis, name in enumerate(("gantry_x", "gantry_y", "gantry_z")):
            d.qpos[m.jnt_qposadr[m.joint(name).id]] = offset[axis]

    def _apply_control(self) -> None:
        # Hot path (1 kHz): cached MjData views, in-place numpy ops only.
        mujoco.mj_jacSite(self.model, self.data, self._jac_p, self._jac_r, self._tool)
        self._pose_error()
        f = self._f
        np.dot(self._jac, self._v_qvel, out=self._twist)
        np.subtract(self._ref_twist, self._twist, out=f)
        f *= self._d
        np.multiply(self._k, self._err, out=self._kerr)
        f += self._kerr
        tau = self._tau
        np.dot(self._jac_t, f, out=tau)
        tau += self._v_bias
        ctrl = self._v_ctrl
        np.minimum(self._tau6, self._hi, out=ctrl)
        np.maximum(ctrl, self._lo, out=ctrl)
