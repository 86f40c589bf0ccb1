"""The world model the Insert tree's conditions read, synced from what the robot reports.

Scene graph (world frame, z up; the controller's view — never the simulator's truth)::

    robot (Robot, at the origin)
      hasA gripper (Gripper)   pose = sensed tool pose, shifted up to the fingertip centre
             contain piston (Piston)  origin = the tool point (piston-head centre)
                    hasA rod (ConnectingRod)  hanging plumb (the robot cannot sense it)
      hasA ft_sensor (Sensor)  WrenchNorm = |sensed force| (the paper's ``src``)
    target (Cylinder)           origin = ESTIMATED bore opening centre on the deck top

Sizes are the nominal CAD of the parts (:class:`InsertGeometry`), which a real cell knows:
the gripper's footprint is that of the head it clasps (2·r_head in x and y) and the target's
x/y extent is the bore opening (bore + chamfer), so ``{allen: [gripper, during, x, target]}``
holds when the gripper is within ``radial_clearance + chamfer_width`` (1.2 mm by default) of
the estimated axis: "the head would drop into the opening if the estimate were right".
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from motiontree.world import WorldModel, WorldObject
from motiontree.world.ontology import piston_ontology


@dataclass(frozen=True)
class InsertGeometry:
    """Nominal part dimensions the controller may know (m)."""

    head_radius_m: float = 0.040
    head_height_m: float = 0.05
    gripper_length_m: float = 0.08
    opening_radius_m: float = 0.0412
    bore_depth_m: float = 0.10
    rod_length_m: float = 0.13

    @classmethod
    def from_scene(cls, params: object) -> InsertGeometry:
        """From a :class:`motiontree.sim.params.PistonSceneParams` (duck-typed)."""
        return cls(
            head_radius_m=float(params.head_radius_m),  # type: ignore[attr-defined]
            head_height_m=float(params.head_height_m),  # type: ignore[attr-defined]
            gripper_length_m=float(params.gripper_length_m),  # type: ignore[attr-defined]
            opening_radius_m=float(params.opening_radius_m),  # type: ignore[attr-defined]
            bore_depth_m=float(params.bore_depth_m),  # type: ignore[attr-defined]
            rod_length_m=float(params.rod_length_m),  # type: ignore[attr-defined]
        )

    @property
    def gripper_above_tool_m(self) -> float:
        """Tool point (head centre) to the gripper box centre, along the piston axis."""
        return self.head_height_m / 2 + self.gripper_length_m / 2


class TaskWorld:
    """The task's :class:`WorldModel` and the one call that syncs it every tree tick.

    Example::

        tw = TaskWorld(InsertGeometry(), target_estimate_m=(0.55, 0.0, 0.25))
        tw.sync(position=(0.55, 0.0, 0.45), quaternion=(1, 0, 0, 0), force_norm_n=0.0)
        tw.world.world_pose(tw.gripper_id)[0]
    """

    def __init__(self, geometry: InsertGeometry, target_estimate_m: Sequence[float]) -> None:
        self.geometry = g = geometry
        wm = WorldModel(piston_ontology())
        self.world = wm

        def add(type_: str, label: str, parent: int | None, relation: str, **props: object) -> int:
            return wm.add(WorldObject(wm.next_id(), type_, label, dict(props)), parent, relation).id

        self.robot_id = add("Robot", "robot", None, "contain", position=(0.0, 0.0, 0.0))
        d = 2.0 * g.head_radius_m
        self.gripper_id = add(
            "Gripper",
            "gripper",
            self.robot_id,
            "hasA",
            position=(0.0, 0.0, 1.0),
            size=(d, d, g.gripper_length_m),
        )
        self.piston_id = add(
            "Piston",
            "piston",
            self.gripper_id,
            "contain",
            position=(0.0, 0.0, -g.gripper_above_tool_m),
            size=(d, d, g.head_height_m),
        )
        self.rod_id = add(
            "ConnectingRod",
            "rod",
            self.piston_id,
            "hasA",
            position=(0.0, 0.0, -(g.head_height_m / 2 + g.rod_length_m / 2)),
            size=(0.02, 0.02, g.rod_length_m),
        )
        self.sensor_id = add("Sensor", "ft_sensor", self.robot_id, "hasA", WrenchNorm=0.0)
        o = 2.0 * g.opening_radius_m
        self.target_id = add(
            "Cylinder",
            "target",
            None,
            "contain",
            position=tuple(float(v) for v in target_estimate_m),
            size=(o, o, g.bore_depth_m),
        )

    def set_target_estimate(self, target_estimate_m: Sequence[float]) -> None:
        self.world.set_property(
            self.target_id, "position", tuple(float(v) for v in target_estimate_m)
        )

    def sync(
        self, *, position: Sequence[float], quaternion: Sequence[float], force_norm_n: float
    ) -> None:
        """Write the sensed tool pose and force norm into the model (once per tree tick)."""
        w, x, y, z = (float(v) for v in quaternion)
        h = self.geometry.gripper_above_tool_m
        # the gripper centre sits h along the tool's z axis: third column of R(q)
        ax = 2.0 * (x * z + w * y)
        ay = 2.0 * (y * z - w * x)
        az = 1.0 - 2.0 * (x * x + y * y)
        px, py, pz = (float(v) for v in position)
        wm = self.world
        wm.set_property(self.gripper_id, "position", (px + h * ax, py + h * ay, pz + h * az))
        wm.set_property(self.gripper_id, "orientation", (w, x, y, z))
        if not math.isfinite(force_norm_n):
            force_norm_n = math.inf  # a broken sensor reads as "very large", never as calm
        wm.set_property(self.sensor_id, "WrenchNorm", float(force_norm_n))
