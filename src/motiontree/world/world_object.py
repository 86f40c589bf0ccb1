"""One object of the scene graph and its well-known geometric properties (paper §III-A.2).

:class:`WorldObject` is the plain data of an object; :func:`normalize_property` is the one
place the ``position`` / ``orientation`` / ``size`` conventions are enforced, for every way
an object's properties are set (:meth:`WorldModel.add`, ``set_property``, ``move``).
Both are re-exported by :mod:`motiontree.world.model`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from motiontree.world.errors import WorldModelError

POSITION = "position"
ORIENTATION = "orientation"
SIZE = "size"
GEOMETRY_KEYS: frozenset[str] = frozenset({POSITION, ORIENTATION, SIZE})
ABSTRACT_ID = -1


@dataclass
class WorldObject:
    """One object of the scene: what it is (``type``), what it is called (``label``),
    and what is known about it (``properties``).

    ``id`` is ``-1`` for an abstract object (a skill parameter not yet grounded) and
    ``>= 0`` once it is an instance in a :class:`WorldModel`. Well-known properties:
    ``position`` (3 floats, m, relative to the parent), ``orientation`` (unit quaternion
    ``w, x, y, z``, relative to the parent) and ``size`` (3 floats, m, full box extents in
    the object's own frame, the box centred on the object's origin). Any other key is free
    (``WrenchNorm``, ``Colour``, …).

    >>> WorldObject(-1, "Piston", "piston", {"size": (0.074, 0.074, 0.06)}).is_grounded
    False
    """

    id: int
    type: str
    label: str
    properties: dict[str, Any] = field(default_factory=dict)

    @property
    def is_grounded(self) -> bool:
        """Whether the object is an instance (``id >= 0``), the paper's ``isGrounded``."""
        return self.id >= 0


def normalize_property(key: str, value: Any, subject: int | str | None = None) -> Any:
    """Validate a well-known geometric property and return it as a tuple of floats.

    Orientations are renormalised (simulators hand out slightly non-unit quaternions);
    other keys pass through unchanged.
    """
    if key not in GEOMETRY_KEYS:
        return value
    n = 4 if key == ORIENTATION else 3
    try:
        vals = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise WorldModelError(
            f"must be {n} numbers, got {value!r}", subject=subject, field=key
        ) from None
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise WorldModelError(
            f"must be {n} finite numbers, got {value!r}", subject=subject, field=key
        )
    if key == SIZE and min(vals) < 0.0:
        raise WorldModelError(f"extents must be >= 0 m, got {value!r}", subject=subject, field=key)
    if key == ORIENTATION:
        norm = math.sqrt(sum(v * v for v in vals))
        if norm < 1e-9:
            raise WorldModelError("quaternion has zero norm", subject=subject, field=key)
        vals = tuple(v / norm for v in vals)
    return vals
