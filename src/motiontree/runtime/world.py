"""The controller's world model of a run, built from the task file and synced each tick from
what the robot reports — never from the simulator's truth.

Objects that ``track`` the TCP take the sensed TCP pose (moved by their offset in the TCP
frame); the sensor object gets the wrench signals (:class:`~motiontree.runtime.signals.
WrenchSignals`) as properties; objects with an ``estimate`` sit at the nominal pose of an
environment site or body (the CAD / calibration), which a placement error makes wrong.

Example::

    world = ControllerWorld(objects, ontology_edges, estimates={"target": (0.5, 0.0, 0.25)})
    world.sync(state, signals)     # once per tree tick
    world.model.world_pose(world.model.by_label("gripper").id)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from motiontree.robot.interface import RobotState
from motiontree.runtime.signals import WrenchSignals
from motiontree.world import WorldModel, WorldObject
from motiontree.world.ontology import ontology_from_edges

Vec3 = tuple[float, float, float]


def rotate(q: Sequence[float], v: Vec3) -> Vec3:
    """``R(q) · v`` for a unit quaternion (w, x, y, z), term by term (only the nonzero
    components of ``v`` are summed, so an offset along one axis is one column of R)."""
    w, x, y, z = (float(c) for c in q)
    cols = (
        (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)),
        (2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + w * x)),
        (2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)),
    )
    out: list[float] | None = None
    for k in range(3):
        if v[k] == 0.0:
            continue
        term = [cols[k][i] * v[k] for i in range(3)]
        out = term if out is None else [a + b for a, b in zip(out, term, strict=True)]
    if out is None:
        return (0.0, 0.0, 0.0)
    return (out[0], out[1], out[2])


class ControllerWorld:
    """The run's :class:`~motiontree.world.WorldModel` and the one call that syncs it.

    ``objects`` are the task's resolved object declarations (dicts with ``label``,
    ``type``, ``parent``, ``relation``, ``position_m``, ``orientation``, ``size_m``,
    ``tracks``, ``offset_m``, ``signals``, ``properties``); ``estimates`` the estimated
    positions of the objects that have one.
    """

    def __init__(
        self,
        objects: Sequence[Mapping[str, Any]],
        ontology_edges: Sequence[tuple[str, str]],
        *,
        estimates: Mapping[str, Vec3] | None = None,
        signal_keys: Sequence[str] = ("WrenchNorm",),
    ) -> None:
        onto = ontology_from_edges(ontology_edges) if ontology_edges else None
        wm = WorldModel(onto)
        self.model = wm
        self._trackers: list[tuple[int, Vec3]] = []
        self._starters: list[tuple[int, Vec3]] = []
        self._sensors: list[int] = []
        ids: dict[str, int] = {}
        for o in objects:
            props: dict[str, Any] = dict(o.get("properties") or {})
            position = (estimates or {}).get(o["label"], o.get("position_m"))
            if position is not None:
                props["position"] = tuple(float(v) for v in position)
            if o.get("orientation") is not None:
                props["orientation"] = tuple(float(v) for v in o["orientation"])
            if o.get("size_m") is not None:
                props["size"] = tuple(float(v) for v in o["size_m"])
            if o.get("signals") == "wrench":
                for key in signal_keys:
                    props.setdefault(key, 0.0)
            parent = ids.get(o["parent"]) if o.get("parent") else None
            obj = WorldObject(wm.next_id(), o["type"], o["label"], props)
            ids[o["label"]] = wm.add(obj, parent, o.get("relation") or "contain").id
            if o.get("tracks") in ("tcp", "start"):
                off = o.get("offset_m") or (0.0, 0.0, 0.0)
                entry = (ids[o["label"]], (float(off[0]), float(off[1]), float(off[2])))
                (self._trackers if o["tracks"] == "tcp" else self._starters).append(entry)
            if o.get("signals") == "wrench":
                self._sensors.append(ids[o["label"]])
        self.ids = ids
        self._signal_names = frozenset(signal_keys)

    def sync(self, state: RobotState, signals: WrenchSignals | None = None) -> None:
        """Write the sensed TCP pose and the wrench signals into the model (once per tick).

        A non-finite force reads as ``inf`` ("very large"), never as calm."""
        wm = self.model
        q = state.quaternion.tolist()
        trackers = self._trackers
        if self._starters:  # the first sync: where the run began
            trackers, self._starters = [*trackers, *self._starters], []
        if trackers:
            px, py, pz = state.position.tolist()
            for oid, off in trackers:
                dx, dy, dz = rotate(q, off)
                wm.set_property(oid, "position", (px + dx, py + dy, pz + dz))
                wm.set_property(oid, "orientation", (q[0], q[1], q[2], q[3]))
        if self._sensors:
            fn = state.force_norm_n
            if not math.isfinite(fn):
                fn = math.inf
            values = signals.properties(state) if signals is not None else {}
            for oid in self._sensors:
                wm.set_property(oid, "WrenchNorm", float(fn))
                for key, v in values.items():
                    wm.set_property(oid, key, v)

    def signal_snapshot(self) -> dict[str, dict[str, float]]:
        """The force signals of every sensor object as the tree reads them now (for the
        recording): ``{label: {property: value}}``."""
        wm = self.model
        out: dict[str, dict[str, float]] = {}
        for oid in self._sensors:
            obj = wm.get(oid)
            out[obj.label] = {
                k: float(v)
                for k, v in obj.properties.items()
                if k in self._signal_names and isinstance(v, int | float)
            }
        return out

    def sync_pose(
        self,
        position: Sequence[float],
        quaternion: Sequence[float] = (1.0, 0.0, 0.0, 0.0),
        wrench: Sequence[float] = (0.0,) * 6,
    ) -> None:
        """:meth:`sync` from a TCP pose and a wrench given by hand (trying a tree without
        a robot; the run syncs from the robot's state)."""
        import numpy as np

        self.sync(
            RobotState(
                time_s=0.0,
                position=np.array(position, dtype=float),
                quaternion=np.array(quaternion, dtype=float),
                linear_velocity=np.zeros(3),
                angular_velocity=np.zeros(3),
                wrench=np.array(wrench, dtype=float),
            )
        )

    def position(self, label: str) -> Vec3:
        p = self.model.world_pose(self.ids[label])[0]
        return (float(p[0]), float(p[1]), float(p[2]))
