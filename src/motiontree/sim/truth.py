"""Ground truth: what only the simulator knows, read to judge a run — never by the controller.

A :class:`TruthProbe` reads, at a tick, the world poses of named sites and bodies and
whether named groups of geoms touch (penetrating contacts, MuJoCo ``dist <= 0``).

Example::

    probe = TruthProbe(scene, points={"deck": ("site", "target")},
                       contacts={"rod_block": (("tool/rod", "tool/big_end"), None)})
    probe.position("deck"), probe.touching()["rod_block"]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np
from numpy.typing import NDArray

from motiontree.sim.errors import SceneParameterError
from motiontree.sim.scene import SimScene

PointKind = str  # "site" or "body"


class TruthProbe:
    """Reads truth from ``scene``: ``points`` name -> (``"site"``/``"body"``, MuJoCo name),
    ``contacts`` name -> (geoms or bodies of one side, of the other side or None: anything)."""

    def __init__(
        self,
        scene: SimScene,
        *,
        points: Mapping[str, tuple[PointKind, str]] | None = None,
        contacts: Mapping[str, tuple[Sequence[str], Sequence[str] | None]] | None = None,
    ) -> None:
        self.scene = scene
        self._points: dict[str, tuple[bool, int]] = {}
        for name, (kind, ref) in (points or {}).items():
            if kind == "site":
                self._points[name] = (True, scene.site_id(ref))
            elif kind == "body":
                self._points[name] = (False, scene.body_id(ref))
            else:
                raise SceneParameterError("truth", name, f"a point is a site or a body, got {kind}")
        self._contacts = {
            name: (scene.geoms_of(a), None if b is None else scene.geoms_of(b))
            for name, (a, b) in (contacts or {}).items()
        }
        ngeom = scene.model.ngeom

        def mask(geoms: frozenset[int]) -> NDArray[np.bool_]:
            out = np.zeros(ngeom, dtype=bool)
            out[list(geoms)] = True
            return out

        self._masks = {
            name: (mask(a), None if b is None else mask(b))
            for name, (a, b) in self._contacts.items()
        }
        self._scratch: mujoco.MjData | None = None

    def gone(self) -> set[str]:
        """The points on bodies taken out of the physics (:meth:`SimScene.remove_body`):
        there is nothing there any more to judge."""
        removed = self.scene.removed_bodies
        if not removed:
            return set()
        m = self.scene.model
        return {
            name
            for name, (is_site, i) in self._points.items()
            if (int(m.site_bodyid[i]) if is_site else i) in removed
        }

    def position(self, name: str) -> NDArray[np.float64]:
        """World position of point ``name`` now (a copy)."""
        is_site, i = self._points[name]
        d = self.scene.data
        return np.array(d.site_xpos[i] if is_site else d.xpos[i])

    def touching(self) -> dict[str, bool]:
        """Per contact probe: do its two sides touch now (a penetrating contact)?"""
        found = self._matches(self.scene.data) if self._contacts else {}
        return {name: name in found for name in self._contacts}

    def contact_forces(self) -> dict[str, tuple[bool, float]]:
        """Per contact probe: (touching now, the summed normal force of its contacts, N).

        Between control periods the data holds the NEXT period's contacts (``mj_step1``
        ran) but the constraint forces of the previous one, so the forces are solved on a
        scratch copy of the state: the simulation itself is not touched. ``mj_step1`` has
        computed the position and velocity stages of that state (kinematics, collision,
        constraints, bias forces) exactly as ``mj_forward`` would, so only the rest is run
        on the copy (``mj_forwardSkip`` past ``mjSTAGE_VEL``: the forces of a whole
        ``mj_forward`` without a second collision pass), and nothing is solved when no
        probe's geoms touch."""
        out = dict.fromkeys(self._contacts, (False, 0.0))
        if not self._contacts:
            return out
        matches = self._matches(self.scene.data)
        if not matches:
            return out
        m = self.scene.model
        if self._scratch is None:
            self._scratch = mujoco.MjData(m)
        d = self._scratch
        mujoco.mj_copyData(d, m, self.scene.data)
        mujoco.mj_forwardSkip(m, d, mujoco.mjtStage.mjSTAGE_VEL, 1)
        f6 = np.zeros(6)
        for name, ks in matches.items():
            total = 0.0
            for k in ks:
                mujoco.mj_contactForce(m, d, k, f6)
                total = total + abs(float(f6[0]))
            out[name] = (True, total)
        return out

    def _matches(self, d: mujoco.MjData) -> dict[str, list[int]]:
        """Per probe with a penetrating contact in ``d``: its contacts' indices, in order."""
        if d.ncon == 0:
            return {}
        con = d.contact
        touching = ~(con.dist > 0.0)
        g1, g2 = con.geom1, con.geom2
        found = {}
        for name, (a, b) in self._masks.items():
            hit = a[g1] | a[g2] if b is None else (a[g1] & b[g2]) | (a[g2] & b[g1])
            ks = np.flatnonzero(hit & touching)
            if ks.size:
                found[name] = ks.tolist()
        return found

    def max_penetration_m(self) -> float:
        """Deepest penetration of any contact now, m (0 without contact)."""
        d = self.scene.data
        deepest = 0.0
        for k in range(d.ncon):
            dist = float(d.contact[k].dist)
            if dist < 0.0 and -dist > deepest:
                deepest = -dist
        return deepest
