"""Scene assembly with MuJoCo's MjSpec: an environment, a robot on its mount, a tool at the
robot's flange, and the sensors a real cell has — one ``MjModel``/``MjData`` pair.

The environment spec is the root of the scene: its ``<option>`` (timestep, integrator,
contact settings), defaults, assets and bodies stay as they are, unprefixed. The robot's
bodies are attached at a frame at the mount pose with names prefixed ``robot/``, the tool's
root body at the robot's flange with names prefixed ``tool/`` (so a task file names the
tool's TCP ``tool/tcp`` and the environment's bodies by their own names). The scene adds a
force and a torque sensor at the tool's F/T site and frame sensors (position, orientation,
linear and angular velocity) at its TCP: what the robot reports, nothing more.

Example::

    scene = SimScene(environment_spec, IIWA, ToolModel(pad_spec, root="pad", tcp="tcp", ft="ft"))
    scene.model.nbody, scene.tcp_site
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
from numpy.typing import NDArray

from motiontree.sim.errors import ModelBuildError, SceneParameterError
from motiontree.sim.robot_models import RobotModel

CONTROL_DT_S = 0.001
"""Control period of the joint-torque controllers (1 kHz, as the KUKA FRI)."""
ROBOT_PREFIX = "robot/"
TOOL_PREFIX = "tool/"
SENSORS = ("ft_force", "ft_torque", "tcp_pos", "tcp_quat", "tcp_linvel", "tcp_angvel")
"""The scene's sensors, in this order (the backend reads them as consecutive blocks)."""


@dataclass(frozen=True)
class HangingPart:
    """A tool part hanging on a free joint (a pendulum), compensated as hanging plumb below
    its pivot: the robot's load data cannot know its swing. ``pivot_m`` is the pivot in the
    TCP frame."""

    body: str
    pivot_m: tuple[float, float, float]


@dataclass(frozen=True)
class ToolModel:
    """A tool (end effector with what it holds) as MJCF: ``root`` is the body attached at
    the flange (its frame = the flange frame), ``tcp`` and ``ft`` name its TCP site and the
    F/T sensor's site (the sensor measures what the flange exerts on the tool). The static
    load below the sensor (its "load data") is every tool body at its centre of mass, except
    the ``hanging`` parts."""

    mjcf: Callable[[], mujoco.MjSpec] = field(repr=False, compare=False)
    root: str
    tcp: str
    ft: str
    hanging: tuple[HangingPart, ...] = ()
    tcp_offset_m: tuple[float, float, float] | None = None
    """The robot's tool data: the TCP in the flange frame, as a robot controller holds it
    (the nominal tool length, not the simulator's). Used to move a Cartesian robot to a
    start TCP position; None: read from the tool's MJCF."""

    def spec(self) -> mujoco.MjSpec:
        try:
            s = self.mjcf()
        except Exception as e:
            raise ModelBuildError(f"tool: cannot build its MJCF: {e}") from e
        if s.body(self.root) is None:
            raise ModelBuildError(f"tool: no root body {self.root!r} in its MJCF")
        for site in (self.tcp, self.ft):
            if s.site(site) is None:
                raise ModelBuildError(f"tool: no site {site!r} in its MJCF")
        return s


@dataclass(frozen=True)
class Mount:
    """Where the robot stands: its base frame in the world (m, quaternion w x y z)."""

    position_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quaternion: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


def assemble(
    environment: mujoco.MjSpec, robot: RobotModel, tool: ToolModel, mount: Mount = Mount()
) -> mujoco.MjSpec:
    """The scene's spec: ``environment`` with the robot attached on ``mount`` and the tool
    at its flange, plus the sensors (see the module docstring). ``environment`` is used."""
    rspec = robot.spec()
    frame = environment.worldbody.add_frame()
    frame.pos = list(mount.position_m)
    frame.quat = list(mount.quaternion)
    try:
        for body in list(rspec.worldbody.bodies):
            frame.attach_body(body, ROBOT_PREFIX, "")
        flange = environment.body(ROBOT_PREFIX + robot.flange)
        flange.add_frame().attach_body(tool.spec().body(tool.root), TOOL_PREFIX, "")
    except ValueError as e:  # name clashes and the like, in MuJoCo's words
        raise ModelBuildError(f"attaching robot {robot.name!r} and the tool: {e}") from e
    for name, kind, site in (
        ("ft_force", mujoco.mjtSensor.mjSENS_FORCE, tool.ft),
        ("ft_torque", mujoco.mjtSensor.mjSENS_TORQUE, tool.ft),
        ("tcp_pos", mujoco.mjtSensor.mjSENS_FRAMEPOS, tool.tcp),
        ("tcp_quat", mujoco.mjtSensor.mjSENS_FRAMEQUAT, tool.tcp),
        ("tcp_linvel", mujoco.mjtSensor.mjSENS_FRAMELINVEL, tool.tcp),
        ("tcp_angvel", mujoco.mjtSensor.mjSENS_FRAMEANGVEL, tool.tcp),
    ):
        s = environment.add_sensor()
        s.name = name
        s.type = kind
        s.objtype = mujoco.mjtObj.mjOBJ_SITE
        s.objname = TOOL_PREFIX + site
    return environment


class SimScene:
    """One compiled scene (MjModel + MjData) and the ids its users need.

    ``robot_qpos`` / ``robot_dofs`` / ``robot_actuators`` index the controlled joints in
    the order of ``robot.joints``; ``tool_bodies`` is the range of the tool's bodies (its
    root and descendants are consecutive in MuJoCo's depth-first order).
    """

    def __init__(
        self,
        environment: mujoco.MjSpec,
        robot: RobotModel,
        tool: ToolModel,
        mount: Mount = Mount(),
        *,
        control_dt_s: float = CONTROL_DT_S,
    ) -> None:
        self.robot_model = robot
        self.tool_model = tool
        self.mount = mount
        self.spec = assemble(environment, robot, tool, mount)
        try:
            self.model = self.spec.compile()
        except ValueError as e:  # MuJoCo reports compile errors as ValueError
            raise ModelBuildError(f"scene with robot {robot.name!r} rejected: {e}") from e
        self.data = mujoco.MjData(self.model)
        self.removed_bodies: set[int] = set()
        """Bodies taken out of the physics by :meth:`remove_body` (their subtrees)."""
        m = self.model
        self.tcp_site = self.site_id(TOOL_PREFIX + tool.tcp)
        self.ft_site = self.site_id(TOOL_PREFIX + tool.ft)
        root = self.body_id(TOOL_PREFIX + tool.root)
        last = root
        while last + 1 < m.nbody and self._descends(last + 1, root):
            last += 1
        self.tool_bodies = range(root, last + 1)
        self.robot_joints = [self.joint_id(ROBOT_PREFIX + j) for j in robot.joints]
        self.robot_qpos = np.array([m.jnt_qposadr[j] for j in self.robot_joints])
        self.robot_dofs = np.array([m.jnt_dofadr[j] for j in self.robot_joints])
        self.robot_actuators = np.array([self._actuator_of(j) for j in self.robot_joints])
        self.sensor_adr = {n: int(m.sensor_adr[m.sensor(n).id]) for n in SENSORS}
        self.control_dt_s = float(control_dt_s)
        ratio = self.control_dt_s / float(m.opt.timestep)
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise SceneParameterError(
                "scene",
                "timestep",
                f"the physics timestep {m.opt.timestep:g} s must divide the control period "
                f"{self.control_dt_s:g} s",
            )
        self.substeps = round(ratio)
        """Physics steps per control period."""
        self.reset_truth_stats()

    # --- names ----------------------------------------------------------------------------
    def _lookup(self, kind: mujoco.mjtObj, name: str, what: str) -> int:
        i = int(mujoco.mj_name2id(self.model, kind, name))
        if i < 0:
            raise SceneParameterError("scene", what, f"no {what} named {name!r}")
        return i

    def body_id(self, name: str) -> int:
        return self._lookup(mujoco.mjtObj.mjOBJ_BODY, name, "body")

    def site_id(self, name: str) -> int:
        return self._lookup(mujoco.mjtObj.mjOBJ_SITE, name, "site")

    def joint_id(self, name: str) -> int:
        return self._lookup(mujoco.mjtObj.mjOBJ_JOINT, name, "joint")

    def geom_id(self, name: str) -> int:
        return self._lookup(mujoco.mjtObj.mjOBJ_GEOM, name, "geom")

    def _descends(self, body: int, ancestor: int) -> bool:
        parent = self.model.body_parentid
        while body > ancestor:
            body = int(parent[body])
        return body == ancestor

    def _actuator_of(self, joint: int) -> int:
        m = self.model
        for a in range(m.nu):
            if (
                m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT
                and m.actuator_trnid[a, 0] == joint
            ):
                return a
        raise ModelBuildError(
            f"robot {self.robot_model.name!r}: joint {m.joint(joint).name!r} has no actuator"
        )

    def geoms_of(self, names: Sequence[str]) -> frozenset[int]:
        """Geom ids of ``names``: each a body (all its geoms) or, when no body has the
        name, a geom (a body and its geom often share a name: the body wins)."""
        out: set[int] = set()
        m = self.model
        for name in names:
            b = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name))
            if b >= 0:
                out.update(i for i in range(m.ngeom) if m.geom_bodyid[i] == b)
                continue
            out.add(self.geom_id(name))
        return frozenset(out)

    def remove_body(self, name: str) -> int:
        """Take body ``name`` and its subtree out of the physics now: their geoms stop
        colliding (and are drawn faint). A disturbance of the world — a surface pulled away,
        a part falling out — that the controller only learns of through its sensors.
        Returns the number of geoms removed."""
        m = self.model
        root = self.body_id(name)
        self.removed_bodies.update(b for b in range(m.nbody) if self._descends(b, root))
        n = 0
        for g in range(m.ngeom):
            if int(m.geom_bodyid[g]) in self.removed_bodies:
                m.geom_contype[g] = 0
                m.geom_conaffinity[g] = 0
                m.geom_rgba[g, 3] = 0.15
                n += 1
        return n

    # --- truth statistics at the control rate ------------------------------------------------
    def reset_truth_stats(self) -> None:
        self._max_contact_sq = 0.0
        lo, hi = self.tool_bodies.start, self.tool_bodies.stop
        self._v_ext = self.data.cfrc_ext[lo:hi]

    def record_step(self) -> None:
        """Update the largest contact force on the tool since the last reset (cheap: no
        contact loop). ``cfrc_ext`` holds each body's external (contact) wrench; it is
        filled because the scene has a force sensor (MuJoCo then runs
        ``mj_rnePostConstraint``)."""
        top = self._max_contact_sq
        for _, _, _, fx, fy, fz in self._v_ext.tolist():
            f = fx * fx + fy * fy + fz * fz
            if f > top:
                top = f
        self._max_contact_sq = top

    @property
    def max_tool_contact_force_n(self) -> float:
        """Largest contact force on any tool body since :meth:`reset_truth_stats`, N."""
        return float(np.sqrt(self._max_contact_sq))

    def tool_contact_force_n(self) -> float:
        """The largest contact force on a tool body now, N (ground truth)."""
        ext: NDArray[np.float64] = self._v_ext
        return max((float(np.linalg.norm(row[3:])) for row in ext), default=0.0)
