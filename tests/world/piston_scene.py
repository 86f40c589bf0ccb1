"""A test scene for the world package: the paper's piston-insertion world (§IV, Fig. 5),
built by hand. Runs use the piston task's own world (src/motiontree/tasks/piston/task.yaml);
this is test data for the world model, conditions and Turtle, not a geometry source.

Scene graph (relative poses, m; world frame z up, origin at the robot base)::

    robot (Robot)  hasA gripper (Gripper)  contain piston (Piston)  hasA rod (ConnectingRod)
                   hasA ft_sensor (Sensor), WrenchNorm = 0.0 N (the paper's ``src``)
    table (Fixture)  contain motor_block (MotorBlock)  contain target (Cylinder)

The rod hangs below the piston head, as it enters the bore first.

Sizes are chosen so the Allen checks of branch 1 mean what the paper says: the piston
head (74 mm) fits the bore (``target``, 76 mm) with 1 mm clearance per side, so
``{allen: [piston, during, target, x]}`` holds when the piston is within 1 mm on x; the
gripper fingertip box (70 mm) is within ``target`` when it is within 3 mm. The simulator
will overwrite poses and ``WrenchNorm`` through :meth:`WorldModel.set_property`.
"""

from __future__ import annotations

from collections.abc import Sequence

from motiontree.world.model import WorldModel, WorldObject
from motiontree.world.ontology import Ontology, ontology_from_edges

TABLE_SIZE_M = (0.8, 0.8, 0.7)
TABLE_POSITION_M = (0.6, 0.0, 0.35)
MOTOR_BLOCK_SIZE_M = (0.3, 0.2, 0.2)
BORE_DIAMETER_M = 0.076
BORE_DEPTH_M = 0.12
PISTON_HEAD_SIZE_M = (0.074, 0.074, 0.06)
ROD_SIZE_M = (0.02, 0.02, 0.15)
GRIPPER_SIZE_M = (0.07, 0.07, 0.1)
ROBOT_BASE_SIZE_M = (0.2, 0.2, 0.3)
PISTON_BELOW_GRIPPER_M = 0.08


PISTON_ONTOLOGY_EDGES: tuple[tuple[str, str], ...] = (
    ("Object", "Thing"),
    ("Robot", "Object"),
    ("Gripper", "Object"),
    ("Sensor", "Object"),
    ("Workpiece", "Object"),
    ("Piston", "Workpiece"),
    ("ConnectingRod", "Workpiece"),
    ("Fixture", "Object"),
    ("MotorBlock", "Fixture"),
    ("Location", "Object"),
    ("Cylinder", "Location"),
)


def piston_ontology() -> Ontology:
    """The default ontology of the piston-insertion task (paper §IV).

    Thing > Object > {Robot, Gripper, Sensor, Workpiece > {Piston, ConnectingRod},
    Fixture > {MotorBlock}, Location > Cylinder}.
    """
    return ontology_from_edges(PISTON_ONTOLOGY_EDGES)


def target_world_position_m() -> tuple[float, float, float]:
    """World position of the bore centre (``target``) in the default scene."""
    x, y, z_table = TABLE_POSITION_M
    table_top = z_table + TABLE_SIZE_M[2] / 2
    block_top = table_top + MOTOR_BLOCK_SIZE_M[2]
    return (x, y, block_top - BORE_DEPTH_M / 2)


def build_piston_world(
    *, gripper_position_m: Sequence[float] | None = None, wrench_norm_n: float = 0.0
) -> WorldModel:
    """The piston scene with the default :func:`piston_ontology`.

    ``gripper_position_m`` is the gripper's position relative to the robot base (the
    robot sits at the world origin); by default 20 cm above the bore, aligned.
    """
    wm = WorldModel(piston_ontology())
    tx, ty, tz = target_world_position_m()
    if gripper_position_m is None:
        gripper_position_m = (tx, ty, tz + 0.2 + PISTON_BELOW_GRIPPER_M)
    # Ids follow insertion order: the robot's subtree first (0-4), then the table's (5-7).
    _add_robot(wm, gripper_position_m, wrench_norm_n)
    _add_table(wm)
    return wm


def _add(
    wm: WorldModel, type_: str, label: str, parent: int | None, relation: str, **props: object
) -> int:
    obj = WorldObject(wm.next_id(), type_, label, dict(props))
    return wm.add(obj, parent, relation).id


def _add_robot(wm: WorldModel, gripper_position_m: Sequence[float], wrench_norm_n: float) -> None:
    """Robot, gripper, force sensor, and the piston with its rod held in the gripper."""
    robot = _add(
        wm, "Robot", "robot", None, "contain", position=(0.0, 0.0, 0.0), size=ROBOT_BASE_SIZE_M
    )
    gripper = _add(
        wm,
        "Gripper",
        "gripper",
        robot,
        "hasA",
        position=tuple(gripper_position_m),
        size=GRIPPER_SIZE_M,
    )
    _add(wm, "Sensor", "ft_sensor", robot, "hasA", WrenchNorm=float(wrench_norm_n))
    piston = _add(
        wm,
        "Piston",
        "piston",
        gripper,
        "contain",
        position=(0.0, 0.0, -PISTON_BELOW_GRIPPER_M),
        size=PISTON_HEAD_SIZE_M,
    )
    _add(
        wm,
        "ConnectingRod",
        "rod",
        piston,
        "hasA",
        position=(0.0, 0.0, -(PISTON_HEAD_SIZE_M[2] / 2 + ROD_SIZE_M[2] / 2)),
        size=ROD_SIZE_M,
    )


def _add_table(wm: WorldModel) -> None:
    """Table, the motor block on it, and the bore (``target``) in the block."""
    table = _add(
        wm, "Fixture", "table", None, "contain", position=TABLE_POSITION_M, size=TABLE_SIZE_M
    )
    block = _add(
        wm,
        "MotorBlock",
        "motor_block",
        table,
        "contain",
        position=(0.0, 0.0, TABLE_SIZE_M[2] / 2 + MOTOR_BLOCK_SIZE_M[2] / 2),
        size=MOTOR_BLOCK_SIZE_M,
    )
    _add(
        wm,
        "Cylinder",
        "target",
        block,
        "contain",
        position=(0.0, 0.0, MOTOR_BLOCK_SIZE_M[2] / 2 - BORE_DEPTH_M / 2),
        size=(BORE_DIAMETER_M, BORE_DIAMETER_M, BORE_DEPTH_M),
    )
