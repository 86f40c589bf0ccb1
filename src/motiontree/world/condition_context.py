"""What a condition reads the world through: the :class:`ConditionContext` protocol (the
running tree's world and the current bindings of skill params to world objects) and
:class:`StaticContext`, fixed bindings for tests, tools and the CLI."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from motiontree.world.model import WorldModel, WorldObject


class ConditionContext(Protocol):
    """What a condition needs from the running tree: the world and the current bindings."""

    world: WorldModel

    def resolve(self, param: str) -> WorldObject | None:
        """The world object ``param`` is bound to now; ``None`` if unbound or abstract."""
        ...

    def value(self, param: str) -> Any:
        """The current (blackboard) value of skill parameter ``param``."""
        ...


@dataclass
class StaticContext:
    """A :class:`ConditionContext` over fixed bindings — for tests, tools and the CLI.

    ``bindings`` maps a parameter to an object id or label (``None`` = unbound);
    ``values`` maps a parameter to its plain value (thresholds referenced by ``$name``).
    """

    world: WorldModel
    bindings: Mapping[str, int | str | None] = field(default_factory=dict)
    values: Mapping[str, Any] = field(default_factory=dict)

    def resolve(self, param: str) -> WorldObject | None:
        ref = self.bindings.get(param)
        if ref is None:
            return None
        obj = self.world.get(ref) if isinstance(ref, int) else self.world.by_label(ref)
        return obj if obj.is_grounded else None

    def value(self, param: str) -> Any:
        return self.values.get(param)
