"""A joint-torque controlled serial arm at 1 kHz: the built-in iiwa, or a user's MJCF arm.

Control law (operational-space impedance with gravity compensation):

    τ = Jᵀ [K e + D (v_ref − J q̇)] + c(q, q̇) + (I − Jᵀ J̄ᵀ) τ₀,
    J̄ = M⁻¹ Jᵀ Λ,   Λ = (J M⁻¹ Jᵀ)⁻¹,   τ₀ = K_q (q_home − q) − D_q q̇,

where e is the pose error to the reference (position, rotation vector), c the Coriolis
and gravity torques (MuJoCo's ``qfrc_bias``, tool included) and τ₀ a null-space posture
task keeping the elbow near the start posture. D is chosen from the diagonal of Λ for the
requested damping ratio, so the tracking behaves the same across the workspace; Λ, D and
the null-space projector are refreshed every ``ArmGains.dynamics_refresh_steps`` control
periods (10), J, the pose error and the torques every period. A tool's free joints (a
swinging part) are unactuated degrees of freedom of M, so Λ is the true task inertia with
them free to move.

Example::

    scene = SimScene(environment, IIWA, tool)
    robot = ArmSim(scene, start_position=[0.55, 0.05, 0.5])
    robot.command(Reference(position=[0.55, 0.0, 0.45]))
    robot.step(2000)
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from motiontree.robot.interface import Vec
from motiontree.sim.backend import SimRobot
from motiontree.sim.errors import IkError, SimulationError
from motiontree.sim.robot_models import IIWA, IIWA_JOINT_LIMITS_RAD
from motiontree.sim.scene import SimScene

IK_RESTARTS = 64
"""Postures drawn inside the joint limits when no seed posture reaches the start."""
IK_RESTART_SEED = 0
IK_SOLUTIONS_COMPARED = 8
"""Of the restarts' solutions, the first this many are compared (closest to home wins)."""


@dataclass(frozen=True)
class ArmGains:
    """Cartesian impedance of an arm (the KUKA allows up to 5000 N/m and 300 N m/rad)."""

    stiffness_n_per_m: float = 4000.0
    rotational_stiffness_nm_per_rad: float = 250.0
    damping_ratio: float = 0.9
    nullspace_stiffness_nm_per_rad: float = 10.0
    nullspace_damping_nms_per_rad: float = 1.0
    dynamics_refresh_steps: int = 10
    """Control periods between refreshes of Λ, the damping and the null-space projector."""


def _contiguous(ids: np.ndarray, what: str) -> int:
    """The first of consecutive ids (the 1 kHz law works on slices), else an error."""
    if len(ids) == 0 or not np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids))):
        raise SimulationError(f"the arm's {what} must be consecutive in the model, got {ids}")
    return int(ids[0])


class ArmSim(SimRobot):
    """An arm backend: track a :class:`Reference`, report a :class:`RobotState`."""

    def __init__(
        self,
        scene: SimScene,
        *,
        start_position: Vec | None = None,
        gains: ArmGains | None = None,
    ) -> None:
        if scene.robot_model.control != "arm":
            raise SimulationError(
                f"ArmSim: robot {scene.robot_model.name!r} is a {scene.robot_model.control}"
            )
        self.gains = gains if gains is not None else ArmGains(**scene.robot_model.gains)
        super().__init__(scene, start_position=start_position)

    def _init_controller(self) -> None:
        m, g, scene = self.model, self.gains, self.scene
        n = len(scene.robot_joints)
        self._n = n
        self._arm = scene.robot_dofs
        self._arm_q = scene.robot_qpos
        d0 = _contiguous(self._arm, "joint dofs")
        q0 = _contiguous(self._arm_q, "joint positions")
        a0 = _contiguous(scene.robot_actuators, "actuators")
        nv = m.nv
        kt, kr = g.stiffness_n_per_m, g.rotational_stiffness_nm_per_rad
        self._k = np.array([kt, kt, kt, kr, kr, kr])
        self._minv_jt = np.zeros((6, nv))
        self._lam = np.zeros((6, 6))
        self._f = np.zeros(6)
        self._kerr = np.zeros(6)
        self._dvec = np.zeros(6)
        self._tau = np.zeros(nv)
        self._tau0 = np.zeros(n)
        self._dqv = np.zeros(n)
        self._tau_null = np.zeros(n)
        self._null_t = np.eye(n)
        self._kq = g.nullspace_stiffness_nm_per_rad
        self._dq = g.nullspace_damping_nms_per_rad
        self._refresh = max(1, int(g.dynamics_refresh_steps))
        self._countdown = 0
        seeds = scene.robot_model.seed_postures or (tuple(0.0 for _ in range(n)),)
        self._seeds = tuple(np.array(s, dtype=float) for s in seeds)
        if any(len(s) != n for s in self._seeds):
            raise SimulationError(f"ArmSim: seed postures must have {n} joint values")
        self._q_home = self._seeds[0].copy()
        if scene.robot_model is IIWA:  # the data sheet's limits (the MJCF holds them rounded)
            self._ik_limits = np.array(IIWA_JOINT_LIMITS_RAD)
        else:
            rng = m.jnt_range[scene.robot_joints]
            self._ik_limits = np.minimum(np.abs(rng[:, 0]), np.abs(rng[:, 1]))
        act = scene.robot_actuators
        self._lo = m.actuator_ctrlrange[act, 0].copy()
        self._hi = m.actuator_ctrlrange[act, 1].copy()
        self._two_zeta = 2.0 * g.damping_ratio
        d = self.data
        self._jac_p, self._jac_r, self._jac_t = self._jac[:3], self._jac[3:], self._jac.T
        self._v_qvel, self._v_bias = d.qvel, d.qfrc_bias
        self._v_ctrl = d.ctrl[a0 : a0 + n]
        self._v_qpos_arm, self._v_qvel_arm = d.qpos[q0 : q0 + n], d.qvel[d0 : d0 + n]
        self._tau_arm = self._tau[d0 : d0 + n]
        self._d0 = d0

    def _reference_configuration(self, d: mujoco.MjData) -> None:
        d.qpos[self._arm_q] = self._seeds[0]

    # --- start posture ------------------------------------------------------------------
    def _place(self, position: Vec) -> None:
        q = self.solve_ik(position)
        self.data.qpos[self._arm_q] = q
        self._q_home = q.copy()
        self._countdown = 0

    def solve_ik(
        self, position: Vec, quaternion: Vec | None = None, *, iterations: int = 200
    ) -> Vec:
        """Joint angles putting the TCP at ``position`` (upright unless ``quaternion``).

        Damped least squares from each seed posture in turn, within the joint limits. When
        none of them converges (a user's arm whose seed is far from the working posture),
        from up to :data:`IK_RESTARTS` postures drawn uniformly inside the limits with a
        fixed generator — so a start is found the same way on every run — taking, of the
        first few solutions, the one closest to the first seed posture (the arm's "home":
        elbow up rather than a folded wrist). Raises :class:`IkError` if none converges.
        """
        for seed in self._seeds:
            q = self._ik_from(seed, position, quaternion, iterations)
            if q is not None:
                return q
        home = self._seeds[0]
        draws = np.random.default_rng(IK_RESTART_SEED)
        lim = self._ik_limits * 0.9
        found: list[Vec] = []
        for _ in range(IK_RESTARTS):
            q = self._ik_from(draws.uniform(-lim, lim), position, quaternion, iterations)
            if q is not None:
                found.append(q)
                if len(found) >= IK_SOLUTIONS_COMPARED:
                    break
        if found:
            return min(found, key=lambda q: float(np.linalg.norm(q - home)))
        raise IkError(
            f"{self.scene.robot_model.name}: no IK solution for TCP position "
            f"{[float(v) for v in position]} (from its {len(self._seeds)} seed posture(s) "
            f"and {IK_RESTARTS} restarts; give a seed posture near the working one)"
        )

    def _ik_from(
        self,
        seed: Vec,
        position: Vec,
        quaternion: Vec | None,
        iterations: int,
    ) -> Vec | None:
        m = self.model
        d = mujoco.MjData(m)
        d.qpos[self._arm_q] = seed
        target_q = np.array([1.0, 0.0, 0.0, 0.0] if quaternion is None else quaternion, float)
        target_p = np.asarray(position, dtype=float)
        jac = np.zeros((6, m.nv))
        err = np.zeros(6)
        qn, qe = np.zeros(4), np.zeros(4)
        lim = self._ik_limits * 0.98
        for _ in range(iterations):
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            err[:3] = target_p - d.site_xpos[self._tool]
            cur = np.zeros(4)
            mujoco.mju_mat2Quat(cur, d.site_xmat[self._tool])
            mujoco.mju_negQuat(qn, cur)
            mujoco.mju_mulQuat(qe, target_q, qn)
            if qe[0] < 0:
                qe = -qe
            rv = np.zeros(3)
            mujoco.mju_quat2Vel(rv, qe, 1.0)
            err[3:] = rv
            if np.linalg.norm(err[:3]) < 1e-7 and np.linalg.norm(err[3:]) < 1e-6:
                return np.array(d.qpos[self._arm_q])
            mujoco.mj_jacSite(m, d, jac[:3], jac[3:], self._tool)
            ja = jac[:, self._arm]
            dq = ja.T @ np.linalg.solve(ja @ ja.T + 1e-4 * np.eye(6), err)
            q = np.clip(d.qpos[self._arm_q] + dq, -lim, lim)
            d.qpos[self._arm_q] = q
        return None

    # --- 1 kHz control --------------------------------------------------------------------
    def _refresh_dynamics(self) -> None:
        """Λ, the per-axis damping and the null-space projector (posture-dependent terms).

        Refreshed every ``dynamics_refresh_steps`` control periods: the arm moves well under
        a millimetre in that time at MG speeds, and skipping the 6x6 inverse on the other
        steps is what keeps the 1 kHz loop close to MuJoCo's own step cost.
        """
        m, d = self.model, self.data
        jac, minv_jt, lam = self._jac, self._minv_jt, self._lam
        mujoco.mj_solveM(m, d, minv_jt, jac)  # rows of J M⁻¹
        lam[:] = np.linalg.inv(jac @ minv_jt.T)  # Λ = (J M⁻¹ Jᵀ)⁻¹
        # D = 2ζ sqrt(K Λ_ii): the requested damping ratio whatever the arm's posture.
        self._dvec[:] = self._two_zeta * np.sqrt(self._k * np.diagonal(lam))
        # Dynamically consistent Nᵀ = I − Jᵀ J̄ᵀ with J̄ᵀ = Λ J M⁻¹ (restricted to the arm).
        nt = np.eye(m.nv) - jac.T @ (lam @ minv_jt)
        a, n = self._d0, self._n
        self._null_t[:] = nt[a : a + n, a : a + n]

    def _apply_control(self) -> None:
        # Hot path (1 kHz): cached MjData views, in-place numpy ops only.
        mujoco.mj_jacSite(self.model, self.data, self._jac_p, self._jac_r, self._tool)
        self._countdown -= 1
        if self._countdown <= 0:
            self._refresh_dynamics()
            self._countdown = self._refresh
        self._pose_error()
        f = self._f
        np.dot(self._jac, self._v_qvel, out=self._twist)
        np.subtract(self._ref_twist, self._twist, out=f)
        f *= self._dvec
        np.multiply(self._k, self._err, out=self._kerr)
        f += self._kerr
        tau = self._tau
        np.dot(self._jac_t, f, out=tau)
        tau += self._v_bias
        # Null-space posture task τ₀ = K_q (q_home − q) − D_q q̇ on the arm's joints.
        tau0 = self._tau0
        np.subtract(self._q_home, self._v_qpos_arm, out=tau0)
        tau0 *= self._kq
        np.multiply(self._v_qvel_arm, self._dq, out=self._dqv)
        tau0 -= self._dqv
        np.dot(self._null_t, tau0, out=self._tau_null)
        arm_tau = self._tau_arm
        arm_tau += self._tau_null
        ctrl = self._v_ctrl
        np.minimum(arm_tau, self._hi, out=ctrl)
        np.maximum(ctrl, self._lo, out=ctrl)
