"""The robots the simulator builds: the two built-in ones and any MJCF arm a user brings.

A :class:`RobotModel` is the robot's MJCF (a fresh ``mujoco.MjSpec`` per call, with a
body named by ``flange`` where the tool is attached), the joints its controller drives
(in actuator order; each has a ``motor`` actuator whose ``ctrlrange`` is the joint's torque
limit) and the control law: ``"arm"`` (operational-space impedance of a serial arm with a
null-space posture task, :class:`~motiontree.sim.arm.ArmSim`) or ``"gantry"`` (a Cartesian
gantry with a compliant wrist, :class:`~motiontree.sim.gantry.GantrySim`).

Built in: :data:`IIWA` — the KUKA LBR iiwa 7 R800 from its published data sheet: 7
revolute joints (axes z y z y z y z), base→shoulder (axis 2) 0.34 m, shoulder→elbow
(axis 4) 0.40 m, elbow→wrist (axis 6) 0.40 m, wrist→flange 0.126 m; limits ±170 ±120 ±170
±120 ±170 ±120 ±175 deg; maximal torques 176 176 110 110 110 40 40 N m. Link masses follow
the published model (3.4–4 kg class for links 1–4, ~2 kg for the wrist links); inertias are
those of solid cylinders of the link envelopes (the exact CAD tensors are not public).
Collision shapes are capsules. Joint ``armature`` models the reflected rotor inertia, which
the real arm has and which keeps a 1 kHz explicit torque loop well conditioned. And
:data:`GANTRY` — three actuated slides and a compliant three-hinge wrist: a fast stand-in
for large sweeps (far fewer degrees of freedom to integrate). Its slides are zero with the
flange at the mount position.

A user's arm::

    model = RobotModel.from_mjcf("my_arm.xml", joints=("j1", "j2", "j3", "j4", "j5", "j6"),
                                 flange="tool0", seed_postures=((0, -1.2, 1.6, -1.9, -1.6, 0),))
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import mujoco

from motiontree.sim.errors import ModelBuildError

ControlLaw = Literal["arm", "gantry"]


def fmt(*values: float) -> str:
    """Numbers as MJCF attribute text (12 significant digits, the scenes' convention)."""
    return " ".join(f"{v:.12g}" for v in values)


@dataclass(frozen=True)
class RobotModel:
    """How to build and drive one robot (see the module docstring)."""

    name: str
    mjcf: Callable[[], mujoco.MjSpec] = field(repr=False, compare=False)
    control: ControlLaw
    joints: tuple[str, ...]
    flange: str = "flange"
    seed_postures: tuple[tuple[float, ...], ...] = ()
    """Arm IK start postures, tried in order (the first one is also the null-space home
    until the IK solution replaces it)."""
    gains: dict[str, Any] = field(default_factory=dict, compare=False)
    """Overrides of the control law's gains (:class:`~motiontree.sim.arm.ArmGains`,
    :class:`~motiontree.sim.gantry.GantryGains` field names)."""

    def spec(self) -> mujoco.MjSpec:
        """A fresh MjSpec of the robot (raises :class:`ModelBuildError` naming the robot)."""
        try:
            s = self.mjcf()
        except Exception as e:  # a user's MJCF: say which robot failed and why
            raise ModelBuildError(f"robot {self.name!r}: cannot build its MJCF: {e}") from e
        if s.body(self.flange) is None:
            raise ModelBuildError(f"robot {self.name!r}: no flange body {self.flange!r}")
        return s

    @classmethod
    def from_mjcf(
        cls,
        path: str | Path,
        *,
        joints: tuple[str, ...],
        flange: str,
        control: ControlLaw = "arm",
        seed_postures: tuple[tuple[float, ...], ...] = (),
        name: str | None = None,
        gains: dict[str, Any] | None = None,
    ) -> RobotModel:
        """A robot from an MJCF file (its ``<worldbody>`` holds the robot, base at the
        origin; joints driven by ``motor`` actuators)."""
        p = Path(path)

        def load() -> mujoco.MjSpec:
            return mujoco.MjSpec.from_file(str(p))

        return cls(
            name or p.stem,
            load,
            control,
            tuple(joints),
            flange,
            tuple(tuple(float(x) for x in s) for s in seed_postures),
            dict(gains or {}),
        )


# ----------------------------------------------------------------------------- the iiwa
IIWA_JOINT_LIMITS_RAD = tuple(math.radians(d) for d in (170, 120, 170, 120, 170, 120, 175))
IIWA_TORQUE_LIMITS_NM = (176.0, 176.0, 110.0, 110.0, 110.0, 40.0, 40.0)
# (body offset from parent along z, joint axis, mass, capsule radius, capsule half length)
_IIWA_LINKS = (
    (0.1575, "0 0 1", 3.4525, 0.065, 0.08),
    (0.1825, "0 1 0", 3.4821, 0.065, 0.09),
    (0.2045, "0 0 1", 4.05623, 0.06, 0.09),
    (0.1955, "0 1 0", 3.4822, 0.06, 0.09),
    (0.2045, "0 0 1", 2.1633, 0.055, 0.08),
    (0.1955, "0 1 0", 2.3466, 0.055, 0.05),
    (0.081, "0 0 1", 0.63, 0.045, 0.02),
)
IIWA_FLANGE_OFFSET_M = 0.045
"""Link 7 origin to flange: 0.081 + 0.045 = 0.126 m from the wrist centre (axis 6)."""
IIWA_SEED_POSTURE_RAD = (0.0, 0.38, 0.0, 1.13, 0.0, 1.62, 0.0)
"""Elbow-up posture with the flange pointing down in front of the base; the IK starts here."""
IIWA_FALLBACK_SEEDS_RAD = (
    (0.0, 0.1, 0.0, 1.9, 0.0, 1.1, 0.0),  # close to the base, elbow folded
    (0.0, 0.7, 0.0, 0.9, 0.0, 1.5, 0.0),  # far reach
)
_ARM_DEFAULTS = """
    <default class="arm">
      <joint type="hinge" damping="0.5" armature="0.1" limited="true"/>
    </default>
    <default class="arm_collision">
      <geom contype="1" conaffinity="0" rgba="1 0.5 0.1 1" mass="0"/>
    </default>"""


def _cyl_inertia(m: float, r: float, half_len: float) -> tuple[float, float, float]:
    h = 2 * half_len + 2 * r
    ixx = m * (3 * r * r + h * h) / 12
    return (ixx, ixx, m * r * r / 2)


def iiwa_mjcf() -> str:
    """The MJCF document of the iiwa (base at the origin, an empty ``flange`` body).

    The arm's geoms collide with what has ``conaffinity`` 1 (the environment) but not with
    each other or a tool (contype 1, conaffinity 0)."""
    open_tags: list[str] = []
    indent = "    "
    for i, (dz, axis, mass, rad, hl) in enumerate(_IIWA_LINKS, start=1):
        lim = IIWA_JOINT_LIMITS_RAD[i - 1]
        inertia = _cyl_inertia(mass, rad, hl)
        com_z = hl * 0.6 if i < 7 else 0.02
        open_tags.append(
            f'{indent}<body name="iiwa_link{i}" pos="0 0 {dz}">\n'
            f'{indent}  <joint name="iiwa_j{i}" class="arm" axis="{axis}" '
            f'range="{fmt(-lim, lim)}"/>\n'
            f'{indent}  <inertial pos="0 0 {com_z:.4g}" mass="{mass}" '
            f'diaginertia="{fmt(*inertia)}"/>\n'
            f'{indent}  <geom class="arm_collision" type="capsule" fromto="0 0 0 0 0 {2 * hl:.4g}" '
            f'size="{rad}"/>'
        )
        indent += "  "
    flange = f'{indent}<body name="flange" pos="0 0 {IIWA_FLANGE_OFFSET_M}"/>'
    closes = "".join(f"\n{'    ' + '  ' * k}</body>" for k in reversed(range(len(_IIWA_LINKS))))
    base = (
        '    <body name="iiwa_base" pos="0 0 0">\n'
        '      <geom class="arm_collision" type="cylinder" size="0.07 0.075" pos="0 0 0.075"/>\n'
        "    </body>\n"
    )
    body = base + "\n".join(open_tags) + "\n" + flange + closes
    actuators = "\n".join(
        f'    <motor name="iiwa_m{i + 1}" joint="iiwa_j{i + 1}" ctrlrange="{fmt(-t, t)}"/>'
        for i, t in enumerate(IIWA_TORQUE_LIMITS_NM)
    )
    return f"""<mujoco model="iiwa7">
  <compiler angle="radian" autolimits="true"/>
  <default>{_ARM_DEFAULTS}
  </default>
  <worldbody>
{body}
  </worldbody>
  <actuator>
{actuators}
  </actuator>
</mujoco>"""


# ----------------------------------------------------------------------------- the gantry
GANTRY_FORCE_LIMIT_N = 600.0
GANTRY_WRIST_TORQUE_LIMIT_NM = 30.0
GANTRY_JOINTS = ("gantry_x", "gantry_y", "gantry_z", "wrist_rx", "wrist_ry", "wrist_rz")


def gantry_mjcf() -> str:
    """The MJCF document of the gantry: slides x, y, z (zero with the flange at the
    origin, where the mount places it) and a wrist of three hinges at the flange, whose
    ``flange`` body points its z axis down (quat 0 0 1 0) as the iiwa's does upright."""
    f, t = GANTRY_FORCE_LIMIT_N, GANTRY_WRIST_TORQUE_LIMIT_NM
    acts = [
        f'    <motor name="{j}" joint="{j}" ctrlrange="{fmt(-f, f)}"/>' for j in GANTRY_JOINTS[:3]
    ]
    acts += [
        f'    <motor name="{j}" joint="{j}" ctrlrange="{fmt(-t, t)}"/>' for j in GANTRY_JOINTS[3:]
    ]
    actuators = "\n".join(acts)
    return f"""<mujoco model="gantry">
  <compiler angle="radian" autolimits="true"/>
  <default>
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
  <worldbody>
    <body name="gantry_x" pos="0 0 0">
      <joint name="gantry_x" type="slide" axis="1 0 0" class="gantry"/>
      <inertial pos="0 0 0" mass="4" diaginertia="0.05 0.05 0.05"/>
      <body name="gantry_y">
        <joint name="gantry_y" type="slide" axis="0 1 0" class="gantry"/>
        <inertial pos="0 0 0" mass="3" diaginertia="0.04 0.04 0.04"/>
        <body name="gantry_z">
          <joint name="gantry_z" type="slide" axis="0 0 1" class="gantry"/>
          <inertial pos="0 0 0" mass="2" diaginertia="0.02 0.02 0.02"/>
          <geom class="arm_collision" type="box" size="0.03 0.03 0.03" pos="0 0 0.05"/>
          <body name="wrist_rx">
            <joint name="wrist_rx" type="hinge" axis="1 0 0" class="wrist"/>
            <inertial pos="0 0 0" mass="0.2" diaginertia="1e-4 1e-4 1e-4"/>
            <body name="wrist_ry">
              <joint name="wrist_ry" type="hinge" axis="0 1 0" class="wrist"/>
              <inertial pos="0 0 0" mass="0.2" diaginertia="1e-4 1e-4 1e-4"/>
              <body name="wrist_rz">
                <joint name="wrist_rz" type="hinge" axis="0 0 1" class="wrist"/>
                <inertial pos="0 0 0" mass="0.2" diaginertia="1e-4 1e-4 1e-4"/>
                <body name="flange" quat="0 0 1 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
{actuators}
  </actuator>
</mujoco>"""


IIWA = RobotModel(
    "iiwa",
    lambda: mujoco.MjSpec.from_string(iiwa_mjcf()),
    "arm",
    tuple(f"iiwa_j{i}" for i in range(1, 8)),
    seed_postures=(IIWA_SEED_POSTURE_RAD, *IIWA_FALLBACK_SEEDS_RAD),
)
GANTRY = RobotModel(
    "gantry", lambda: mujoco.MjSpec.from_string(gantry_mjcf()), "gantry", GANTRY_JOINTS
)
BUILTIN_ROBOTS: dict[str, RobotModel] = {"iiwa": IIWA, "gantry": GANTRY}
"""The robots a task file names without an MJCF of its own."""
