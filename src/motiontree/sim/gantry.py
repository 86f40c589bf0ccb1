"""A fast Cartesian gantry: three actuated slides and a compliant three-hinge wrist.

Behind the same :class:`~motiontree.robot.Robot` interface as the arm, for large sweeps
(far fewer degrees of freedom to integrate). Control law: τ = Jᵀ(K e + D ė) + bias with a
constant, critically damped D for the moving mass and the wrist inertia.

Example::

    robot = GantrySim(SimScene(environment, GANTRY, tool, Mount((0.5, 0.0, 0.7))))
    robot.command(Reference(position=robot.state().position - [0, 0, 0.1]))
    robot.step(500)
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from motiontree.robot.interface import Vec
from motiontree.sim.backend import SimRobot, critical_damping
from motiontree.sim.errors import SimulationError
from motiontree.sim.scene import ROBOT_PREFIX, SimScene


@dataclass(frozen=True)
class GantryGains:
    """Impedance of the gantry's tracking controller (τ = Jᵀ(K e + D ė) + bias)."""

    stiffness_n_per_m: float = 4000.0
    wrist_stiffness_nm_per_rad: float = 300.0
    """Deliberately soft: the compliant wrist lets a held part tilt a little in contact."""
    damping_ratio: float = 1.0
    moving_mass_kg: float = 11.0
    wrist_inertia_kgm2: float = 0.02


class GantrySim(SimRobot):
    """Gantry backend: slides x, y, z with force motors, wrist hinges with torque motors
    (the robot's six joints, in that order)."""

    def __init__(
        self,
        scene: SimScene,
        *,
        start_position: Vec | None = None,
        gains: GantryGains | None = None,
    ) -> None:
        if scene.robot_model.control != "gantry":
            raise SimulationError(
                f"GantrySim: robot {scene.robot_model.name!r} is a {scene.robot_model.control}"
            )
        self.gains = gains if gains is not None else GantryGains(**scene.robot_model.gains)
        g = self.gains
        kt, kr = g.stiffness_n_per_m, g.wrist_stiffness_nm_per_rad
        self._k = np.array([kt, kt, kt, kr, kr, kr])
        dt = critical_damping(kt, g.moving_mass_kg, g.damping_ratio)
        dr = critical_damping(kr, g.wrist_inertia_kgm2, g.damping_ratio)
        self._d = np.array([dt, dt, dt, dr, dr, dr])
        self._f = np.zeros(6)
        self._kerr = np.zeros(6)
        super().__init__(scene, start_position=start_position)

    def _init_controller(self) -> None:
        m, scene = self.model, self.scene
        dofs, act = scene.robot_dofs, scene.robot_actuators
        if len(dofs) != 6:
            raise SimulationError("GantrySim: the robot has six joints (x, y, z slides, wrist)")
        d0, a0 = int(dofs[0]), int(act[0])
        consecutive = np.array_equal(dofs, d0 + np.arange(6)) and np.array_equal(
            act, a0 + np.arange(6)
        )
        if not consecutive:
            raise SimulationError("GantrySim: slides and wrist must be consecutive dofs")
        self._tau = np.zeros(m.nv)
        d = self.data
        self._jac_p, self._jac_r, self._jac_t = self._jac[:3], self._jac[3:], self._jac.T
        self._v_qvel, self._v_bias = d.qvel, d.qfrc_bias
        self._v_ctrl = d.ctrl[a0 : a0 + 6]
        self._tau6 = self._tau[d0 : d0 + 6]
        self._lo = m.actuator_ctrlrange[act, 0].copy()
        self._hi = m.actuator_ctrlrange[act, 1].copy()
        # with every joint at zero: a slide's position is the TCP's offset from there
        zero = mujoco.MjData(m)
        mujoco.mj_kinematics(m, zero)
        flange = scene.body_id(ROBOT_PREFIX + scene.robot_model.flange)
        self._flange_at_zero = np.array(zero.xpos[flange])
        tool_data = scene.tool_model.tcp_offset_m
        if tool_data is None:  # the simulator's TCP
            tcp = np.array(zero.site_xpos[self._tool]) - self._flange_at_zero
        else:  # the tool data's TCP, turned into the world by the flange (nonzero terms only)
            r = zero.xmat[flange].tolist()
            rows = [
                [r[3 * i + j] * tool_data[j] for j in range(3) if tool_data[j] != 0.0]
                for i in range(3)
            ]
            tcp = np.array([sum(row[1:], row[0]) if row else 0.0 for row in rows])
        self._tcp_from_flange = tcp

    def _place(self, position: Vec) -> None:
        offset = (np.asarray(position, dtype=float) - self._flange_at_zero) - self._tcp_from_flange
        for axis in range(3):
            self.data.qpos[self.scene.robot_qpos[axis]] = offset[axis]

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
