"""The piston-insertion scene: generated MJCF, the MuJoCo model/data and the ground truth.

A :class:`PistonScene` owns exactly one ``MjModel``/``MjData`` pair with one robot in it
(``"iiwa"`` or ``"gantry"``); the robot backends in :mod:`motiontree.robots` drive it.

Example::

    scene = PistonScene(PistonSceneParams(radial_clearance_m=0.0003), robot="gantry")
    scene.set_misalignment((0.003, 0.0))   # the true block pose; the controller never sees it
    truth = scene.truth()
"""

from __future__ import annotations

import math
import time
from typing import Literal

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from motiontree.sim.errors import ModelBuildError, SceneParameterError
from motiontree.sim.mjcf_block import BLOCK_CONTACT_CLASS, _f, block_asset_xml, block_body_xml
from motiontree.sim.mjcf_payload import PAYLOAD_CONTACT_CLASS, payload_xml
from motiontree.sim.mjcf_robots import gantry_xml, iiwa_xml
from motiontree.sim.params import PistonSceneParams, default_params
from motiontree.sim.truth import Truth

RobotKind = Literal["iiwa", "gantry"]
ROBOT_KINDS: tuple[RobotKind, ...] = ("iiwa", "gantry")
GANTRY_HOME_HEIGHT_M = 0.45
"""Gantry flange height above the deck at zero slide positions."""


def scene_xml(params: PistonSceneParams, robot: RobotKind) -> str:
    """The complete MJCF document of the scene with ``robot`` holding the piston."""
    c = params.contact
    payload = payload_xml(params)
    if robot == "iiwa":
        body, actuators = iiwa_xml(payload)
    elif robot == "gantry":
        dx, dy, dz = params.deck_center_m
        body, actuators = gantry_xml(payload, (dx, dy, dz + GANTRY_HOME_HEIGHT_M))
    else:
        raise SceneParameterError("PistonScene", "robot", f"unknown robot {robot!r}")
    flags = '<flag multiccd="enable"/>' if c.multiccd else ""
    solref = _f(c.solref_timeconst_s, c.solref_dampratio)
    solimp = _f(*c.solimp)
    # Contact classes: the block (contype 0, conaffinity 1) collides with anything whose
    # contype has bit 1 (payload and arm); payload and arm never collide with each other or
    # themselves, which the task does not need and which would only cost time.
    return f"""<mujoco model="piston_insertion_{robot}">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{params.timestep_s}" integrator="implicitfast" cone="elliptic"
          impratio="{params.contact.impratio}">
    {flags}
  </option>
  <default>
    <default class="{BLOCK_CONTACT_CLASS}">
      <geom contype="0" conaffinity="1" friction="{c.friction} 0.005 0.0001"
            solref="{solref}" solimp="{solimp}" margin="{c.margin_m}" rgba="0.55 0.6 0.65 1"/>
    </default>
    <default class="{PAYLOAD_CONTACT_CLASS}">
      <geom contype="1" conaffinity="0" friction="{c.friction} 0.005 0.0001"
            solref="{solref}" solimp="{solimp}" margin="{c.margin_m}"/>
    </default>
    <default class="arm">
      <joint type="hinge" damping="0.5" armature="0.1" limited="true"/>
    </default>
    <default class="arm_collision">
      <geom contype="1" conaffinity="0" rgba="1 0.5 0.1 1" mass="0"/>
    </default>
    <default class="gantry">
      <joint damping="5" armature="0.5"/>
    </default>
    <default class="wrist">
      <joint damping="0.2" armature="0.01" range="-0.5 0.5" limited="true"/>
    </default>
  </default>
  <asset>
    {block_asset_xml(params)}
  </asset>
  <worldbody>
    <light pos="0.5 0 2" dir="0 0 -1"/>
    {block_body_xml(params)}
{body}
  </worldbody>
  <actuator>
{actuators}
  </actuator>
  <sensor>
    <force name="ft_force" site="ft"/>
    <torque name="ft_torque" site="ft"/>
    <framepos name="tool_pos" objtype="site" objname="tool"/>
    <framequat name="tool_quat" objtype="site" objname="tool"/>
    <framelinvel name="tool_linvel" objtype="site" objname="tool"/>
    <frameangvel name="tool_angvel" objtype="site" objname="tool"/>
  </sensor>
</mujoco>
"""


class PistonScene:
    """The MuJoCo model of the piston insertion with one robot, plus its ground truth.

    The block's true pose is nominal + misalignment (:meth:`set_misalignment`); what a
    controller may know is :meth:`nominal_target_position` only.
    """

    def __init__(self, params: PistonSceneParams | None = None, robot: RobotKind = "iiwa") -> None:
        self.params = params if params is not None else default_params(robot)
        self.robot_kind: RobotKind = robot
        self.xml = scene_xml(self.params, robot)
        try:
            self.model = mujoco.MjModel.from_xml_string(self.xml)
        except ValueError as exc:  # MuJoCo reports XML/compile errors as ValueError
            raise ModelBuildError(f"generated MJCF for robot {robot!r} rejected: {exc}") from exc
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.block_body = m.body("block").id
        self.piston_body = m.body("piston").id
        self.rod_body = m.body("rod").id
        self.gripper_body = m.body("gripper").id
        self.tool_site = m.site("tool").id
        self.big_end_site = m.site("big_end_bottom").id
        self.pin_qpos = int(m.jnt_qposadr[m.joint("pin").id])
        self.pin_dof = int(m.jnt_dofadr[m.joint("pin").id])
        if not (
            self.piston_body == self.gripper_body + 1 and self.rod_body == self.gripper_body + 2
        ):
            raise ModelBuildError("payload bodies must be gripper, piston, rod in this order")
        self._v_ext = self.data.cfrc_ext[self.gripper_body : self.gripper_body + 3]
        self._nominal = np.array(self.params.deck_center_m, dtype=float)
        self._offset = np.zeros(3)
        self._yaw = 0.0
        self.reset_truth_stats()

    # --- the block's true pose ---------------------------------------------------------------
    def set_misalignment(self, offset_m: ArrayLike, yaw_rad: float = 0.0) -> None:
        """Place the block at nominal + ``offset_m`` (2 or 3 components), turned by ``yaw_rad``."""
        off = np.asarray(offset_m, dtype=float).ravel()
        if off.shape not in ((2,), (3,)) or not np.all(np.isfinite(off)):
            raise SceneParameterError("PistonScene", "offset_m", "needs 2 or 3 finite values")
        self._offset = np.zeros(3)
        self._offset[: off.size] = off
        self._yaw = float(yaw_rad)
        self.model.body_pos[self.block_body] = self._nominal + self._offset
        self.model.body_quat[self.block_body] = (
            math.cos(yaw_rad / 2),
            0.0,
            0.0,
            math.sin(yaw_rad / 2),
        )
        mujoco.mj_kinematics(self.model, self.data)

    def nominal_target_position(self) -> NDArray[np.float64]:
        """The cylinder opening centre as the controller believes it (world frame)."""
        return self._nominal.copy()

    def true_target_position(self) -> NDArray[np.float64]:
        return self._nominal + self._offset

    # --- per-step bookkeeping ----------------------------------------------------------------
    def reset_truth_stats(self) -> None:
        self._max_head = 0.0
        self._max_rod = 0.0
        self._max_any = 0.0

    def record_step(self) -> None:
        """Update the force maxima from this step's contact forces (cheap: no contact loop).

        ``cfrc_ext`` holds each body's external (contact) wrench; it is filled because the
        scene has a force sensor (MuJoCo then runs ``mj_rnePostConstraint``).
        """
        # gripper, piston, rod are consecutive bodies (depth-first order): one tolist().
        (_, _, _, gx, gy, gz), (_, _, _, hx, hy, hz), (_, _, _, rx, ry, rz) = self._v_ext.tolist()
        h = hx * hx + hy * hy + hz * hz
        r = rx * rx + ry * ry + rz * rz
        g = gx * gx + gy * gy + gz * gz
        if h > self._max_head:
            self._max_head = h
        if r > self._max_rod:
            self._max_rod = r
        top = max(h, r, g)
        if top > self._max_any:
            self._max_any = top

    def _contacts(self) -> tuple[bool, bool, float]:
        d, m = self.data, self.model
        head_geom, rod_geoms = m.geom("head").id, (m.geom("rod").id, m.geom("big_end").id)
        head = rod = False
        depth = 0.0
        for i in range(d.ncon):
            c = d.contact[i]
            if c.dist > 0.0:
                continue
            depth = max(depth, -float(c.dist))
            pair = (int(c.geom1), int(c.geom2))
            if head_geom in pair:
                head = True
            if rod_geoms[0] in pair or rod_geoms[1] in pair:
                rod = True
        return head, rod, depth

    def truth(self) -> Truth:
        """The true state now (never hand this to the controller)."""
        d, p = self.data, self.params
        target = self.true_target_position()
        head = d.site_xpos[self.tool_site].copy()
        head_axis = d.site_xmat[self.tool_site].reshape(3, 3)[:, 2]
        bottom = head - head_axis * (p.head_height_m / 2)
        be = d.site_xpos[self.big_end_site]
        ext = d.cfrc_ext
        head_bore, rod_block, depth = self._contacts()
        return Truth(
            time_s=float(d.time),
            target_position=target,
            block_offset_m=self._offset.copy(),
            block_yaw_rad=self._yaw,
            head_position=head,
            head_depth_m=float(target[2] - bottom[2]),
            head_center_depth_m=float(target[2] - head[2]),
            rod_angle_rad=float(d.qpos[self.pin_qpos]),
            rod_rate_rad_s=float(d.qvel[self.pin_dof]),
            big_end_offset_m=np.array(be[:2] - target[:2]),
            big_end_height_m=float(be[2] - target[2]),
            head_force_n=float(np.linalg.norm(ext[self.piston_body, 3:])),
            rod_force_n=float(np.linalg.norm(ext[self.rod_body, 3:])),
            gripper_force_n=float(np.linalg.norm(ext[self.gripper_body, 3:])),
            max_head_force_n=math.sqrt(self._max_head),  # maxima are kept squared
            max_rod_force_n=math.sqrt(self._max_rod),
            max_contact_force_n=math.sqrt(self._max_any),
            max_penetration_m=depth,
            head_bore_contact=head_bore,
            rod_block_contact=rod_block,
        )

    def measure_raw_step_rate(self, steps: int = 2000) -> float:
        """``mj_step`` calls per wall-clock second on a copy of the current state (no
        controller), the denominator of ``raw_step_ratio``."""
        d = mujoco.MjData(self.model)
        mujoco.mj_copyData(d, self.model, self.data)
        ctrl = self.data.ctrl.copy()
        d.ctrl[:] = ctrl
        t0 = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(self.model, d)
        return steps / (time.perf_counter() - t0)
