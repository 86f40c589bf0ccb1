"""The simulated robots' shared machinery: the 1 kHz step pipeline and the F/T sensor.

Pipeline per control period (MuJoCo's split step, so control uses the *current* state):
``mj_step1`` has already computed kinematics, the mass matrix factor and the pos/vel
sensors for the current (q, q̇); we compute joint torques from them and the latest
reference, then ``mj_step2`` integrates, then ``mj_step1`` prepares the next period.
The force/torque sensor is an acceleration-stage sensor, so it reads the interaction of
the last completed step: a 1 ms sensor latency, as on a real arm.

The sensed wrench is what a robot's F/T sensor reports with the tool's static weight
compensated from its load data (:class:`~motiontree.sim.scene.ToolModel`): every rigid tool
body at its centre of mass, every hanging part plumb below its pivot.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import mujoco
import numpy as np

from motiontree.robot.interface import Reference, RobotState, StateFloats, Vec, reference_floats
from motiontree.sim.errors import SimulationError
from motiontree.sim.scene import TOOL_PREFIX, SimScene


class SimRobot:
    """A robot backend on a :class:`SimScene`; subclasses supply the control law
    (``_init_controller``, ``_place``, ``_apply_control``). Implements
    :class:`~motiontree.robot.Robot`."""

    control_dt_s: float

    def __init__(self, scene: SimScene, *, start_position: Vec | None = None) -> None:
        self.scene = scene
        self.model, self.data = scene.model, scene.data
        self.control_dt_s = scene.control_dt_s
        self._substeps = scene.substeps
        self._nv = self.model.nv
        self._tool = scene.tcp_site
        self._alloc_buffers()
        self._locate_sensors()
        self._load_data()
        self._bind_views()
        self._init_controller()
        self._start = (
            np.asarray(start_position, dtype=float)
            if start_position is not None
            else self.default_start_position()
        )
        self.command(Reference(position=self._start))
        self.reset()

    def _alloc_buffers(self) -> None:
        """Scratch arrays of the per-period maths, allocated once."""
        nv = self._nv
        self._jac = np.zeros((6, nv))
        self._twist = np.zeros(6)
        self._err = np.zeros(6)
        self._rotvec = np.zeros(3)
        # one 13-array (position, quaternion, twist) so command_floats fills it in one copy
        self._ref_all = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        self._ref_pos = self._ref_all[0:3]
        self._ref_quat = self._ref_all[3:7]
        self._ref_twist = self._ref_all[7:13]

    def _locate_sensors(self) -> None:
        """Sensor addresses; the fast read path relies on their layout in sensordata."""
        adr = self.scene.sensor_adr
        self._s_force, self._s_pos = adr["ft_force"], adr["tcp_pos"]
        self._s_quat = adr["tcp_quat"]
        if not (
            adr["ft_torque"] == self._s_force + 3
            and self._s_quat == self._s_pos + 3
            and adr["tcp_linvel"] == self._s_pos + 7
            and adr["tcp_angvel"] == self._s_pos + 10
        ):
            raise SimulationError("scene sensors are not laid out as the backend expects")
        self._ft_site = self.scene.ft_site

    def _load_data(self) -> None:
        """The static load below the sensor for weight compensation (what a robot's "load
        data" holds): the rigid tool bodies at their centres of mass, each hanging part
        (mass of its subtree) plumb below its pivot."""
        m, scene = self.model, self.scene
        hanging = [
            (scene.body_id(TOOL_PREFIX + h.body), h.pivot_m) for h in scene.tool_model.hanging
        ]
        hung: set[int] = set()
        for b, _ in hanging:
            hung.update(i for i in scene.tool_bodies if scene._descends(i, b))
        rigid = [b for b in scene.tool_bodies if b not in hung and m.body_mass[b] > 0.0]
        if not rigid:
            raise SimulationError("the tool has no rigid body with mass below the sensor")
        self._rigid = rigid
        self._m_rigid = [float(m.body_mass[b]) for b in rigid]
        m_sum = self._m_rigid[0]
        for mass in self._m_rigid[1:]:
            m_sum += mass
        self._m_rigid_sum = m_sum
        gz = float(m.opt.gravity[2])
        if m.opt.gravity[0] != 0.0 or m.opt.gravity[1] != 0.0 or not gz < 0.0:
            raise SimulationError("the load compensation assumes gravity along -z")
        self._g = -gz
        # per hanging part: its weight and the nonzero components of its pivot (TCP frame)
        self._hanging = [
            (
                float(m.body_subtreemass[b]) * self._g,
                tuple((k, float(o)) for k, o in enumerate(pivot) if o != 0.0),
            )
            for b, pivot in hanging
        ]

    # --- configuration -------------------------------------------------------------------
    def default_start_position(self) -> Vec:
        """The TCP position at the robot's reference configuration."""
        d = mujoco.MjData(self.model)
        self._reference_configuration(d)
        mujoco.mj_kinematics(self.model, d)
        return np.array(d.site_xpos[self._tool])

    def _reference_configuration(self, d: mujoco.MjData) -> None:
        """Put the robot's joints in its reference configuration (zeros by default)."""

    def reset(
        self,
        start_position: Vec | None = None,
        *,
        tool_joints: Mapping[str, float] | None = None,
    ) -> None:
        """Start again at ``start_position`` (TCP, upright) with the tool at rest; time
        restarts at 0. ``tool_joints`` sets tool joints (name in the tool's MJCF -> value),
        e.g. a swinging part's initial angle."""
        if start_position is not None:
            self._start = np.asarray(start_position, dtype=float)
        mujoco.mj_resetData(self.model, self.data)
        self._place(self._start)
        for name, value in (tool_joints or {}).items():
            j = self.scene.joint_id(TOOL_PREFIX + name)
            self.data.qpos[self.model.jnt_qposadr[j]] = value
        mujoco.mj_forward(self.model, self.data)
        self.command(Reference(position=self._start.copy()))
        self.scene.reset_truth_stats()
        self._settle_sensor()

    def _settle_sensor(self) -> None:
        """Run one step so the acceleration-stage F/T sensor holds a valid reading."""
        mujoco.mj_step1(self.model, self.data)
        self._apply_control()
        mujoco.mj_step2(self.model, self.data)
        mujoco.mj_step1(self.model, self.data)
        self.data.time = 0.0

    def _bind_views(self) -> None:
        """Cache numpy views of the MjData rows read at 1 kHz (MjData never reallocates
        them), so each period does not pay for re-creating the views."""
        d = self.data
        self._v_state = d.sensordata[self._s_pos : self._s_pos + 13]
        self._v_ft = d.sensordata[self._s_force : self._s_force + 6]
        self._v_quat = d.sensordata[self._s_quat : self._s_quat + 4]
        self._v_ft_xmat = d.site_xmat[self._ft_site]
        self._v_ft_xpos = d.site_xpos[self._ft_site]
        self._v_tool_xpos = d.site_xpos[self._tool]
        self._v_tool_xmat = d.site_xmat[self._tool]
        self._v_rigid_com = [d.xipos[b] for b in self._rigid]
        self._v_err_pos = self._err[:3]
        self._v_err_rot = self._err[3:]

    def _init_controller(self) -> None:  # pragma: no cover - subclasses
        raise NotImplementedError

    def _place(self, position: Vec) -> None:  # pragma: no cover - subclasses
        raise NotImplementedError

    def _apply_control(self) -> None:  # pragma: no cover - subclasses
        raise NotImplementedError

    # --- the Robot protocol --------------------------------------------------------------
    def command(self, ref: Reference) -> None:
        self._ref: Reference | None = ref
        self._ref_pos[:] = ref.position
        self._ref_quat[:] = ref.quaternion
        self._ref_twist[:3] = ref.linear_velocity
        self._ref_twist[3:] = ref.angular_velocity

    def command_floats(
        self,
        position: Sequence[float],
        quaternion: Sequence[float],
        linear_velocity: Sequence[float],
        angular_velocity: Sequence[float],
    ) -> None:
        """:meth:`command` straight from float sequences, without building a Reference.

        The 1 kHz fast path of :class:`~motiontree.safety.Supervisor`: the same checks
        and quaternion normalisation as :meth:`Reference.from_floats` (a bad value raises
        the same :class:`~motiontree.robot.ReferenceError`), then one copy into the
        tracked reference. ``last_reference`` builds the Reference when asked.
        """
        vals = reference_floats(position, quaternion, linear_velocity, angular_velocity)
        self._ref = None
        self._ref_all[:] = vals

    @property
    def last_reference(self) -> Reference:
        """The reference tracked now (as commanded, or built from the fast path's floats)."""
        if self._ref is None:
            a = self._ref_all.tolist()
            self._ref = Reference.from_floats(a[0:3], a[3:7], a[7:10], a[10:13])
        return self._ref

    def step(self, n: int = 1) -> None:
        """Advance ``n`` control periods: torques computed once per period (1 kHz) and held
        over the period's physics substeps, as a real torque interface does."""
        m, d = self.model, self.data
        record = self.scene.record_step
        apply = self._apply_control
        step1, step2 = mujoco.mj_step1, mujoco.mj_step2
        if self._substeps == 1:
            for _ in range(n):
                apply()
                step2(m, d)
                step1(m, d)
                record()
            return
        for _ in range(n):
            apply()
            step2(m, d)
            for _ in range(self._substeps - 1):
                step1(m, d)
                step2(m, d)
            step1(m, d)
            record()

    def state(self) -> RobotState:
        # framepos, framequat, framelinvel, frameangvel are consecutive in sensordata.
        sd = self._v_state.copy()
        quat = sd[3:7]
        if quat[0] < 0.0:  # q and -q are the same rotation; report w >= 0
            np.negative(quat, out=quat)
        return RobotState(
            time_s=self.data.time,
            position=sd[0:3],
            quaternion=quat,
            linear_velocity=sd[7:10],
            angular_velocity=sd[10:13],
            wrench=np.array(self._wrench_floats()),
        )

    def state_floats(self) -> StateFloats:
        """:meth:`state` as plain floats: ``(time_s, position[3], quaternion[4],
        twist[6], wrench[6])`` (fresh lists; twist is linear then angular velocity).

        The same values as :meth:`state` bit for bit, without the six arrays and the
        dataclass: the supervisor reads this at 1 kHz when the robot offers it.
        """
        sd = self._v_state.tolist()
        q = sd[3:7]
        if q[0] < 0.0:  # q and -q are the same rotation; report w >= 0
            q = [-q[0], -q[1], -q[2], -q[3]]
        return (self.data.time, sd[0:3], q, sd[7:13], self._wrench_floats())

    # --- the F/T sensor --------------------------------------------------------------------
    def sensed_wrench(self) -> Vec:
        """Environment wrench on the tool at the TCP, world frame, weight removed."""
        return np.array(self._wrench_floats())

    def _wrench_floats(self) -> list[float]:
        """:meth:`sensed_wrench` as a fresh list of 6 floats.

        MuJoCo's force/torque sensor reads the force the parent (flange) exerts on the
        sensor's child subtree (the tool), in the site frame (hanging still it reads +m g
        upwards). Quasi-statically parent + environment + weight balance, so
        F_env = −F_sensed − W; the torque is first moved from the site to the TCP. The
        held weight is compensated as a robot's load data would (see the module docstring).
        Plain float arithmetic: this runs at 1 kHz and numpy's per-call overhead would
        dominate.
        """
        r = self._v_ft_xmat.tolist()
        fx, fy, fz, tx, ty, tz = self._v_ft.tolist()
        # rotate site → world (site_xmat is row-major 3x3)
        Fx = r[0] * fx + r[1] * fy + r[2] * fz
        Fy = r[3] * fx + r[4] * fy + r[5] * fz
        Fz = r[6] * fx + r[7] * fy + r[8] * fz
        Tx = r[0] * tx + r[1] * ty + r[2] * tz
        Ty = r[3] * tx + r[4] * ty + r[5] * tz
        Tz = r[6] * tx + r[7] * ty + r[8] * tz
        psx, psy, psz = self._v_ft_xpos.tolist()
        ptx, pty, ptz = self._v_tool_xpos.tolist()
        lx, ly, lz = psx - ptx, psy - pty, psz - ptz
        # torque of the parent's force about the TCP: T_site + lever × F
        Tx += ly * Fz - lz * Fy
        Ty += lz * Fx - lx * Fz
        Tz += lx * Fy - ly * Fx
        # weight torque about the TCP, (c × (0, 0, −m g)) = (−c_y m g, c_x m g, 0)
        coms, masses = self._v_rigid_com, self._m_rigid
        cx, cy, _ = coms[0].tolist()
        sx, sy = cx * masses[0], cy * masses[0]
        for com, mass in zip(coms[1:], masses[1:], strict=True):
            cx, cy, _ = com.tolist()
            sx = sx + cx * mass
            sy = sy + cy * mass
        m_sum = self._m_rigid_sum
        cgx = sx / m_sum - ptx
        cgy = sy / m_sum - pty
        g_rigid = m_sum * self._g
        wtx = cgy * g_rigid
        wty = cgx * g_rigid
        fz_w = -Fz + g_rigid
        if self._hanging:
            tm = self._v_tool_xmat.tolist()
            for weight, pivot in self._hanging:
                crx = cry = 0.0
                if pivot:  # pivot in the world, relative to the TCP: R · pivot (nonzero terms)
                    (k, o), *rest = pivot
                    crx, cry = tm[k] * o, tm[3 + k] * o
                    for k, o in rest:
                        crx += tm[k] * o
                        cry += tm[3 + k] * o
                wtx = wtx + cry * weight
                wty = wty + crx * weight
                fz_w = fz_w + weight
        return [-Fx, -Fy, fz_w, -Tx + wtx, -Ty - wty, -Tz]

    # --- helpers for subclasses --------------------------------------------------------------
    def _pose_error(self) -> None:
        """Fill ``self._err`` with (p_ref − p, rotation vector of q_ref·q⁻¹), world frame.

        ``mju_subQuat`` gives the rotation taking q to q_ref in q's frame; rotating it by q
        expresses it in the world frame (both shortest-path).
        """
        np.subtract(self._ref_pos, self._v_tool_xpos, out=self._v_err_pos)
        q = self._v_quat
        mujoco.mju_subQuat(self._rotvec, self._ref_quat, q)
        mujoco.mju_rotVecQuat(self._v_err_rot, self._rotvec, q)


def critical_damping(stiffness: float, mass: float, ratio: float = 1.0) -> float:
    """Damping giving ``ratio`` of critical damping for a mass on a spring."""
    return 2.0 * ratio * math.sqrt(stiffness * mass)
