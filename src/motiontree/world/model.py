"""The world model: a scene graph of objects (paper §III-A.2).

Objects are nodes; each object has at most one parent, reached by a ``contain`` or ``hasA``
edge, so the graph is a forest whose roots live in the world frame. Poses are relative to
the parent; :meth:`WorldModel.world_pose` chains them. Any other predicate
(``add_relation(a, "near", b)``) is stored as a plain triple beside the tree.

Mutate objects only through :class:`WorldModel` (``add``, ``set_property``, ``move``):
the model keeps a ``version`` counter and caches world poses and boxes per geometry
version, which is what keeps condition evaluation cheap at controller rates.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from motiontree.world.errors import WorldModelError
from motiontree.world.ontology import Ontology
from motiontree.world.poses import (
    IDENTITY_WXYZ,
    FloatArray,
    compose,
    quat_multiply,
    quat_rotate,
    world_aabb_half_extents,
)

# The object and its property conventions live in world_object; re-exported so that
# ``from motiontree.world.model import WorldObject`` keeps working.
from motiontree.world.world_object import (
    ABSTRACT_ID,
    GEOMETRY_KEYS,
    ORIENTATION,
    POSITION,
    SIZE,
    WorldObject,
    normalize_property,
)

__all__ = [
    "ABSTRACT_ID",
    "GEOMETRY_KEYS",
    "ORIENTATION",
    "POSITION",
    "SIZE",
    "TREE_RELATIONS",
    "WorldModel",
    "WorldObject",
    "normalize_property",
]

TREE_RELATIONS: frozenset[str] = frozenset({"contain", "hasA"})


class WorldModel:
    """The scene graph the tree's conditions read and the simulator keeps in sync.

    >>> from motiontree.world.ontology import ontology_from_edges
    >>> wm = WorldModel(ontology_from_edges([("Robot", "Thing"), ("Gripper", "Thing")]))
    >>> robot = wm.add(WorldObject(wm.next_id(), "Robot", "robot"))
    >>> grip = wm.add(WorldObject(wm.next_id(), "Gripper", "gripper",
    ...                           {"position": (0.0, 0.0, 1.0)}), parent=robot.id, relation="hasA")
    >>> wm.world_pose(grip.id)[0].tolist()
    [0.0, 0.0, 1.0]

    With an ontology, every object type must be one of its classes.
    """

    def __init__(self, ontology: Ontology | None = None) -> None:
        self.ontology = ontology
        self._objects: dict[int, WorldObject] = {}
        self._by_label: dict[str, int] = {}
        self._parent: dict[int, tuple[int, str]] = {}
        self._children: dict[int, list[int]] = {}
        self._triples: set[tuple[int, str, int]] = set()
        self.version = 0
        """Incremented on every change; observers compare it to skip work."""
        self.geometry_version = 0
        """Incremented when a pose, size or parent changes; the caches key on it."""
        self._pose_cache: dict[int, tuple[FloatArray, FloatArray]] = {}
        self._box_cache: dict[int, tuple[FloatArray, FloatArray]] = {}

    # -- building -------------------------------------------------------------------------
    def next_id(self) -> int:
        """A free instance id (one above the largest used, 0 for an empty model)."""
        return max(self._objects, default=-1) + 1

    def add(
        self, obj: WorldObject, parent: int | None = None, relation: str = "contain"
    ) -> WorldObject:
        """Insert ``obj`` under ``parent`` (a root in the world frame when ``None``).

        ``relation`` is the edge from the parent to ``obj``: ``"contain"`` or ``"hasA"``.
        Returns ``obj`` itself, its geometric properties normalised to float tuples.
        """
        if not isinstance(obj.id, int) or isinstance(obj.id, bool) or obj.id < 0:
            raise WorldModelError(
                "id must be an int >= 0 to be added", subject=obj.label, field="id"
            )
        if obj.id in self._objects:
            raise WorldModelError(f"id {obj.id} is already used", subject=obj.label, field="id")
        if not isinstance(obj.label, str) or not obj.label:
            raise WorldModelError("label must be a non-empty string", subject=obj.id, field="label")
        if obj.label in self._by_label:
            raise WorldModelError(
                "label is already used in this scene", subject=obj.label, field="label"
            )
        if self.ontology is not None and not self.ontology.has_class(obj.type):
            raise WorldModelError(
                f"type {obj.type!r} is not an ontology class", subject=obj.label, field="type"
            )
        if parent is not None:
            self._require(parent)
            self._check_relation(relation, obj.label)
        obj.properties = {k: normalize_property(k, v, obj.label) for k, v in obj.properties.items()}
        self._objects[obj.id] = obj
        self._by_label[obj.label] = obj.id
        self._children[obj.id] = []
        if parent is not None:
            self._parent[obj.id] = (parent, relation)
            self._children[parent].append(obj.id)
        self._touch(geometry=True)
        return obj

    def move(
        self,
        id: int,
        parent: int | None,
        relation: str = "contain",
        *,
        keep_world_pose: bool = True,
    ) -> None:
        """Re-attach object ``id`` under ``parent`` (e.g. the piston leaves the gripper).

        With ``keep_world_pose`` the relative pose is rewritten so the object does not jump.
        """
        self._require(id)
        if parent is not None:
            self._require(parent)
            self._check_relation(relation, id)
            anc: int | None = parent
            while anc is not None:
                if anc == id:
                    raise WorldModelError(f"moving under {parent} would create a cycle", subject=id)
                anc = self.parent(anc)
        p_w, q_w = self.world_pose(id)
        old = self._parent.pop(id, None)
        if old is not None:
            self._children[old[0]].remove(id)
        if parent is not None:
            self._parent[id] = (parent, relation)
            self._children[parent].append(id)
        if keep_world_pose:
            if parent is None:
                p_rel, q_rel = p_w, q_w
            else:
                # The parent is not below ``id`` (checked above), so its cached pose is valid.
                pp, pq = self.world_pose(parent)
                q_inv = np.array([pq[0], -pq[1], -pq[2], -pq[3]])
                p_rel = quat_rotate(q_inv, p_w - pp)
                q_rel = quat_multiply(q_inv, q_w)
            props = self._objects[id].properties
            props[POSITION] = normalize_property(POSITION, p_rel, id)
            props[ORIENTATION] = normalize_property(ORIENTATION, q_rel, id)
        self._touch(geometry=True)

    def set_property(self, id: int, key: str, value: Any) -> None:
        """Set one property; geometric ones are validated and invalidate the pose cache."""
        obj = self.get(id)
        if not isinstance(key, str) or not key:
            raise WorldModelError(
                "property key must be a non-empty string", subject=id, field=str(key)
            )
        obj.properties[key] = normalize_property(key, value, obj.label)
        if key in GEOMETRY_KEYS:
            self._invalidate_subtree(id)
        self._touch(geometry=False)
        if key in GEOMETRY_KEYS:
            self.geometry_version += 1

    def remove_property(self, id: int, key: str) -> None:
        """Delete a property (no error if it was absent)."""
        if self.get(id).properties.pop(key, None) is not None:
            if key in GEOMETRY_KEYS:
                self._invalidate_subtree(id)
                self.geometry_version += 1
            self._touch(geometry=False)

    def add_relation(self, subject_id: int, predicate: str, object_id: int) -> None:
        """Store the triple ``(subject, predicate, object)`` beside the tree.

        ``contain``/``hasA`` are the tree edges themselves; change those with :meth:`add`
        or :meth:`move` so every object keeps exactly one parent.
        """
        self._require(subject_id)
        self._require(object_id)
        if predicate in TREE_RELATIONS:
            raise WorldModelError(
                f"{predicate!r} is a scene-graph edge; use add(..., parent=) or move()",
                subject=object_id,
                field="predicate",
            )
        if not isinstance(predicate, str) or not predicate:
            raise WorldModelError(
                "predicate must be a non-empty string", subject=subject_id, field="predicate"
            )
        self._triples.add((subject_id, predicate, object_id))
        self._touch(geometry=False)

    def remove_relation(self, subject_id: int, predicate: str, object_id: int) -> None:
        """Delete a stored triple (no error if absent)."""
        if (subject_id, predicate, object_id) in self._triples:
            self._triples.discard((subject_id, predicate, object_id))
            self._touch(geometry=False)

    # -- queries --------------------------------------------------------------------------
    def get(self, id: int) -> WorldObject:
        """The object with instance id ``id``."""
        try:
            return self._objects[id]
        except (KeyError, TypeError):
            raise WorldModelError("no object with this id", subject=id) from None

    def by_label(self, label: str) -> WorldObject:
        """The object whose label is ``label``."""
        try:
            return self._objects[self._by_label[label]]
        except (KeyError, TypeError):
            raise WorldModelError("no object with this label", subject=label) from None

    def has_label(self, label: str) -> bool:
        """Whether an object is labelled ``label``."""
        return label in self._by_label

    def find(self, type: str | None = None, label: str | None = None) -> list[WorldObject]:
        """Objects matching all given filters, sorted by id.

        ``type`` matches subclasses too when the model has an ontology (``find("Workpiece")``
        returns the piston), exactly otherwise.
        """
        out = []
        for oid in sorted(self._objects):
            obj = self._objects[oid]
            if label is not None and obj.label != label:
                continue
            if type is not None and not self.is_type(obj, type):
                continue
            out.append(obj)
        return out

    def is_type(self, obj: WorldObject, type_name: str) -> bool:
        """The paper's ``isType``: ``obj.type`` is ``type_name`` or one of its subclasses."""
        if self.ontology is None:
            return obj.type == type_name
        return self.ontology.is_subclass(obj.type, type_name)

    def parent(self, id: int) -> int | None:
        """Id of the parent of ``id``, ``None`` for a root."""
        self._require(id)
        edge = self._parent.get(id)
        return None if edge is None else edge[0]

    def parent_relation(self, id: int) -> str | None:
        """``"contain"``/``"hasA"`` edge from the parent to ``id``, ``None`` for a root."""
        self._require(id)
        edge = self._parent.get(id)
        return None if edge is None else edge[1]

    def children(self, id: int) -> list[int]:
        """Ids of the direct children of ``id`` in insertion order."""
        self._require(id)
        return list(self._children[id])

    def roots(self) -> list[int]:
        """Ids of objects without a parent, sorted."""
        return sorted(i for i in self._objects if i not in self._parent)

    def has_relation(self, s: int, p: str, o: int) -> bool:
        """Whether the direct edge or stored triple ``(s, p, o)`` exists (not transitive)."""
        if p in TREE_RELATIONS:
            return self._parent.get(o) == (s, p)
        return (s, p, o) in self._triples

    def relations(self) -> list[tuple[int, str, int]]:
        """All triples: the tree edges (parent, contain/hasA, child) and the stored ones."""
        edges = [(p, r, c) for c, (p, r) in self._parent.items()]
        return sorted(edges + list(self._triples))

    def world_pose(self, id: int) -> tuple[FloatArray, FloatArray]:
        """``(position m, quaternion wxyz)`` of ``id`` in the world frame (read-only arrays).

        Chains the parent-relative poses from the root down; cached until the next
        geometric change anywhere in the model.
        """
        cached = self._pose_cache.get(id)
        if cached is None:
            self._require(id)
            p, q = self._uncached_pose(id)
            p.setflags(write=False)
            q.setflags(write=False)
            cached = self._pose_cache[id] = (p, q)
        return cached

    def world_box(self, id: int) -> tuple[FloatArray, FloatArray]:
        """``(lower, upper)`` corners (m, world frame) of the world-axis-aligned box of ``id``.

        A rotated object is bounded by the axis-aligned box around its rotated box; an
        object without ``size`` is a point. Cached like :meth:`world_pose`.
        """
        cached = self._box_cache.get(id)
        if cached is None:
            p, q = self.world_pose(id)
            size = self._objects[id].properties.get(SIZE, (0.0, 0.0, 0.0))
            half = world_aabb_half_extents(q, np.asarray(size, dtype=float))
            lo, hi = p - half, p + half
            lo.setflags(write=False)
            hi.setflags(write=False)
            cached = self._box_cache[id] = (lo, hi)
        return cached

    def __len__(self) -> int:
        return len(self._objects)

    def __iter__(self) -> Iterator[WorldObject]:
        return iter([self._objects[i] for i in sorted(self._objects)])

    def __contains__(self, id: object) -> bool:
        return id in self._objects

    # -- internals ------------------------------------------------------------------------
    def _uncached_pose(self, id: int) -> tuple[FloatArray, FloatArray]:
        props = self._objects[id].properties
        p = np.array(props.get(POSITION, (0.0, 0.0, 0.0)), dtype=float)
        q = np.array(props.get(ORIENTATION, IDENTITY_WXYZ), dtype=float)
        edge = self._parent.get(id)
        if edge is None:
            return p, q
        pp, pq = self.world_pose(edge[0])
        return compose(pp, pq, p, q)

    def _require(self, id: int) -> None:
        if id not in self._objects:
            raise WorldModelError("no object with this id", subject=id)

    def _check_relation(self, relation: str, subject: int | str) -> None:
        if relation not in TREE_RELATIONS:
            raise WorldModelError(
                f"relation must be one of {sorted(TREE_RELATIONS)}, got {relation!r}",
                subject=subject,
                field="relation",
            )

    def _invalidate_subtree(self, id: int) -> None:
        # A pose or size change moves only this object's box and its descendants' poses;
        # the rest of the scene (e.g. the target while the gripper is synced) stays cached.
        stack = [id]
        while stack:
            i = stack.pop()
            self._pose_cache.pop(i, None)
            self._box_cache.pop(i, None)
            stack.extend(self._children[i])

    def _touch(self, *, geometry: bool) -> None:
        self.version += 1
        if geometry:
            self.geometry_version += 1
            self._pose_cache.clear()
            self._box_cache.clear()
