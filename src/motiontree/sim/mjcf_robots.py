"""MJCF of the two robots that carry the payload: the KUKA LBR iiwa 7 R800 and a gantry.

iiwa 7 R800 from its published data sheet: 7 revolute joints (axes z y z y z y z),
base→shoulder (axis 2) 0.34 m, shoulder→elbow (axis 4) 0.40 m, elbow→wrist (axis 6)
0.40 m, wrist→flange 0.126 m; limits ±170 ±120 ±170 ±120 ±170 ±120 ±175 deg; maximal
torques 176 176 110 110 110 40 40 N m. Link masses follow the published model (3.4–4 kg
class for links 1–4, ~2 kg for the wrist links); inertias are those of solid cylinders of
the link envelopes (the exact CAD tensors are not public). Collision shapes are capsules.
Joint ``armature`` models the reflected rotor inertia, which the real arm has and which
keeps a 1 kHz explicit torque loop well conditioned.

The gantry is three actuated slides and a compliant three-hinge wrist carrying the same
payload: a fast stand-in for large sweeps.
"""

from __future__ import annotations

import math

from motiontree.sim.mjcf_block import _f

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
GANTRY_FORCE_LIMIT_N = 600.0
GANTRY_WRIST_TORQUE_LIMIT_NM = 30.0


def _cyl_inertia(m: float, r: float, half_len: float) -> tuple[float, float, float]:
    h = 2 * half_len + 2 * r
    ixx = m * (3 * r * r + h * h) / 12
    return (ixx, ixx, m * r * r / 2)


def iiwa_xml(payload: str) -> tuple[str, str]:
    """Return ``(worldbody_xml, actuator_xml)`` of the iiwa with ``payload`` at its flange."""
    open_tags: list[str] = []
    indent = "    "
    for i, (dz, axis, mass, rad, hl) in enumerate(_IIWA_LINKS, start=1):
        lim = IIWA_JOINT_LIMITS_RAD[i - 1]
        inertia = _cyl_inertia(mass, rad, hl)
        com_z = hl * 0.6 if i < 7 else 0.02
        open_tags.append(
            f'{indent}<body name="iiwa_link{i}" pos="0 0 {dz}">\n'
            f'{indent}  <joint name="iiwa_j{i}" class="arm" axis="{axis}" '
            f'range="{_f(-lim, lim)}"/>\n'
            f'{indent}  <inertial pos="0 0 {com_z:.4g}" mass="{mass}" '
            f'diaginertia="{_f(*inertia)}"/>\n'
            f'{indent}  <geom class="arm_collision" type="capsule" fromto="0 0 0 0 0 {2 * hl:.4g}" '
            f'size="{rad}"/>'
        )
        indent += "  "
    flange = (
        f'{indent}<body name="flange" pos="0 0 {IIWA_FLANGE_OFFSET_M}">\n'
        f"{indent}  {payload}\n{indent}</body>"
    )
    closes = "".join(f"\n{'    ' + '  ' * k}</body>" for k in reversed(range(len(_IIWA_LINKS))))
    base = (
        '    <body name="iiwa_base" pos="0 0 0">\n'
        '      <geom class="arm_collision" type="cylinder" size="0.07 0.075" pos="0 0 0.075"/>\n'
        "    </body>\n"
    )
    body = base + "\n".join(open_tags) + "\n" + flange + closes
    actuators = "\n".join(
        f'    <motor name="iiwa_m{i + 1}" joint="iiwa_j{i + 1}" ctrlrange="{_f(-t, t)}"/>'
        for i, t in enumerate(IIWA_TORQUE_LIMITS_NM)
    )
    return body, actuators


def gantry_xml(payload: str, home_m: tuple[float, float, float]) -> tuple[str, str]:
    """Return ``(worldbody_xml, actuator_xml)`` of a Cartesian gantry whose slides are zero
    with the flange at ``home_m``; the wrist (hinges x, y, z) sits at the flange."""
    body = f"""    <body name="gantry_x" pos="{_f(*home_m)}">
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
                <body name="flange" quat="0 0 1 0">
                  {payload}
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>"""
    f, t = GANTRY_FORCE_LIMIT_N, GANTRY_WRIST_TORQUE_LIMIT_NM
    acts = [
        f'    <motor name="{j}" joint="{j}" ctrlrange="{_f(-f, f)}"/>'
        for j in ("gantry_x", "gantry_y", "gantry_z")
    ]
    acts += [
        f'    <motor name="{j}" joint="{j}" ctrlrange="{_f(-t, t)}"/>'
        for j in ("wrist_rx", "wrist_ry", "wrist_rz")
    ]
    return body, "\n".join(acts)
