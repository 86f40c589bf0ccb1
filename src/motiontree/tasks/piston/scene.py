"""The piston task's scene pieces, as the task file names them: the engine block (the
environment), the gripper holding the piston (the tool) and the named dimensions the
controller's world model is built from — all from one :class:`PistonSceneParams`.

``task.yaml`` refers to them as ``motiontree.tasks.piston.scene:engine_block`` and so on;
each takes the task's scene params (the ``--scene`` overrides of the defaults).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import mujoco

from motiontree.tasks.piston.mjcf_block import (
    BLOCK_CONTACT_CLASS,
    _f,
    block_asset_xml,
    block_body_xml,
)
from motiontree.tasks.piston.mjcf_payload import PAYLOAD_CONTACT_CLASS, payload_xml
from motiontree.tasks.piston.params import PistonSceneParams, params_from


def _contact(p: PistonSceneParams) -> str:
    c = p.contact
    solref = _f(c.solref_timeconst_s, c.solref_dampratio)
    return (
        f'friction="{c.friction} 0.005 0.0001" solref="{solref}" '
        f'solimp="{_f(*c.solimp)}" margin="{c.margin_m}"'
    )


def engine_block_xml(p: PistonSceneParams) -> str:
    """The environment's MJCF: the physics options and the motor block on its nominal pose.

    Contact classes: the block (contype 0, conaffinity 1) collides with anything whose
    contype has bit 1 (the tool and the arm); tool and arm never collide with each other or
    themselves, which the task does not need and which would only cost time."""
    c = p.contact
    flags = '<flag multiccd="enable"/>' if c.multiccd else ""
    return f"""<mujoco model="engine_block">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{p.timestep_s}" integrator="implicitfast" cone="elliptic"
          impratio="{c.impratio}" ccd_tolerance="{c.ccd_tolerance_m}">
    {flags}
  </option>
  <default>
    <default class="{BLOCK_CONTACT_CLASS}">
      <geom contype="0" conaffinity="1" {_contact(p)} rgba="0.55 0.6 0.65 1"/>
    </default>
  </default>
  <asset>
    {block_asset_xml(p)}
  </asset>
  <worldbody>
    <light pos="0.5 0 2" dir="0 0 -1"/>
    {block_body_xml(p)}
  </worldbody>
</mujoco>
"""


def piston_tool_xml(p: PistonSceneParams) -> str:
    """The tool's MJCF: gripper, piston head and the connecting rod on its free wrist pin."""
    return f"""<mujoco model="piston_tool">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="{PAYLOAD_CONTACT_CLASS}">
      <geom contype="1" conaffinity="0" {_contact(p)}/>
    </default>
  </default>
  <worldbody>
    {payload_xml(p)}
  </worldbody>
</mujoco>
"""


def engine_block(params: Mapping[str, Any]) -> mujoco.MjSpec:
    """The environment: the motor block with its bore (``task.yaml``'s ``environment``)."""
    return mujoco.MjSpec.from_string(engine_block_xml(params_from(params)))


def piston_tool(params: Mapping[str, Any]) -> mujoco.MjSpec:
    """The tool: the gripper holding the piston and its rod (``task.yaml``'s ``tool``)."""
    return mujoco.MjSpec.from_string(piston_tool_xml(params_from(params)))


def dimensions(params: Mapping[str, Any]) -> dict[str, Any]:
    """Nominal part dimensions the controller may know (the CAD), by the names
    ``task.yaml``'s world model uses (``$head_diameter_m`` ...), m.

    The gripper's footprint is that of the head it clasps (2·r_head in x and y) and the
    target's x/y extent is the bore opening (bore + chamfer), so ``{allen: [gripper, during,
    x, target]}`` holds when the gripper is within ``radial_clearance + chamfer_width``
    (1.2 mm by default) of the estimated axis: "the head would drop into the opening if the
    estimate were right"."""
    p = params_from(params)
    d = 2.0 * p.head_radius_m
    return {
        "head_diameter_m": d,
        "head_height_m": p.head_height_m,
        "gripper_length_m": p.gripper_length_m,
        # tool point (head centre) to the gripper box centre, along the piston axis
        "gripper_above_tool_m": p.head_height_m / 2 + p.gripper_length_m / 2,
        "piston_below_gripper_m": -(p.head_height_m / 2 + p.gripper_length_m / 2),
        "rod_length_m": p.rod_length_m,
        "rod_below_piston_m": -(p.head_height_m / 2 + p.rod_length_m / 2),
        "opening_diameter_m": 2.0 * p.opening_radius_m,
        "bore_depth_m": p.bore_depth_m,
        "pin_pivot_m": [0.0, 0.0, -p.pin_offset_m],
        # the tool data's TCP: below the flange by the gripper and half the head
        "tcp_below_flange_m": p.gripper_length_m + p.head_height_m / 2,
        "head_half_height_m": p.head_height_m / 2,
        # 25 cm over the deck centre: where the fault drills circle in the air
        "home_m": [p.deck_center_m[0], p.deck_center_m[1], p.deck_center_m[2] + 0.25],
    }
