"""MJCF of the gripper, the piston head and the connecting rod on its free wrist pin.

The payload hangs below a robot's flange (flange z pointing down, as on the iiwa). Its
own frame is turned 180° about y so that, with the piston upright, the payload frame and
the ``tool`` site (piston-head centre) are aligned with the world: reference quaternion
(1, 0, 0, 0) means "piston upright, pin along world y".

Why a flat box big end (see docs/simulation.md): a round big end meeting the opening edge
gets a contact normal that points into the bore, so the rod simply swings aside and
enters. A flat-bottomed box whose bottom lands on the flat deck past the chamfer gets an
upward reaction at a point outward of the rod axis; its moment about the pin turns the rod
further outward, onto the deck, so the rod wedges — the paper's rod collision (Fig. 7c).
The rod's swing is bounded by ``pin_range_rad`` (where it meets the piston skirt), so a
wedged rod holds the head ~12 cm above the deck, inside Branch 3's "> 8 cm" band.
"""

from __future__ import annotations

from motiontree.tasks.piston.mjcf_block import _f
from motiontree.tasks.piston.params import PistonSceneParams

PAYLOAD_CONTACT_CLASS = "payload"
GRIPPER_HALF_SIZE_M = (0.03, 0.055, None)
"""Gripper fingers are wider than the bore, so they stop on the deck if pushed that far."""


def _box_inertia(m: float, hx: float, hy: float, hz: float) -> tuple[float, float, float]:
    return (
        m * (hy * hy + hz * hz) / 3.0,
        m * (hx * hx + hz * hz) / 3.0,
        m * (hx * hx + hy * hy) / 3.0,
    )


def payload_xml(p: PistonSceneParams) -> str:
    """The ``<body name="gripper">`` subtree, to be placed inside a robot's flange body."""
    g_len = p.gripper_length_m
    g_hx, g_hy = GRIPPER_HALF_SIZE_M[0], GRIPPER_HALF_SIZE_M[1]
    head_c = -(g_len + p.head_height_m / 2)
    r, hh = p.head_radius_m, p.head_height_m / 2
    head_i = (
        p.head_mass_kg * (3 * r * r + 4 * hh * hh) / 12,
        p.head_mass_kg * (3 * r * r + 4 * hh * hh) / 12,
        p.head_mass_kg * r * r / 2,
    )
    L = p.rod_length_m
    shaft_hz = (L - p.big_end_half_height_m) / 2
    be = (p.big_end_half_width_m, p.big_end_half_depth_m, p.big_end_half_height_m)
    rod_m = p.rod_mass_kg + p.big_end_mass_kg
    rod_com = -(p.rod_mass_kg * shaft_hz + p.big_end_mass_kg * L) / rod_m
    rod_i = _box_inertia(rod_m, be[0], be[1], L / 2)
    return f"""<body name="gripper" quat="0 0 1 0">
          <site name="ft" pos="0 0 0" size="0.004"/>
          <inertial pos="0 0 {-g_len / 2:.6g}" mass="{p.gripper_mass_kg:.6g}"
                    diaginertia="{_f(*_box_inertia(p.gripper_mass_kg, g_hx, g_hy, g_len / 2))}"/>
          <geom name="gripper" class="{PAYLOAD_CONTACT_CLASS}" type="box"
                pos="0 0 {-g_len / 2:.6g}" size="{_f(g_hx, g_hy, g_len / 2)}" mass="0"
                rgba="0.3 0.3 0.35 1"/>
          <body name="piston" pos="0 0 {head_c:.6g}">
            <site name="tool" pos="0 0 0" size="0.004" rgba="1 0 0 1"/>
            <site name="head_bottom" pos="0 0 {-hh:.6g}" size="0.002"/>
            <inertial pos="0 0 0" mass="{p.head_mass_kg:.6g}" diaginertia="{_f(*head_i)}"/>
            <geom name="head" class="{PAYLOAD_CONTACT_CLASS}" type="cylinder"
                  size="{_f(r, hh)}" mass="0" rgba="0.75 0.75 0.8 1"/>
            <body name="rod" pos="0 0 {-p.pin_offset_m:.6g}">
              <joint name="pin" type="hinge" axis="0 1 0" limited="true"
                     range="{_f(-p.pin_range_rad, p.pin_range_rad)}"
                     damping="{p.pin_damping_nms:.6g}" frictionloss="{p.pin_frictionloss_nm:.6g}"/>
              <inertial pos="0 0 {rod_com:.6g}" mass="{rod_m:.6g}" diaginertia="{_f(*rod_i)}"/>
              <geom name="rod" class="{PAYLOAD_CONTACT_CLASS}" type="box" mass="0"
                    friction="{p.contact.rod_friction} 0.005 0.0001"
                    pos="0 0 {-shaft_hz:.6g}"
                    size="{_f(p.rod_half_width_m, be[1] * 0.8, shaft_hz)}" rgba="0.5 0.5 0.55 1"/>
              <geom name="big_end" class="{PAYLOAD_CONTACT_CLASS}" type="box" mass="0"
                    friction="{p.contact.rod_friction} 0.005 0.0001"
                    pos="0 0 {-L:.6g}" size="{_f(*be)}" rgba="0.5 0.5 0.55 1"/>
              <site name="big_end_bottom" pos="0 0 {-(L + be[2]):.6g}" size="0.003"/>
            </body>
          </body>
        </body>"""
