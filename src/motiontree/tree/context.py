"""What a node sees while it ticks: time, blackboard, world model, event listeners."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from motiontree.tree.blackboard import Blackboard
from motiontree.tree.status import Status
from motiontree.world.errors import WorldModelError

if TYPE_CHECKING:
    from motiontree.tree.node import Node


class ConditionLike(Protocol):
    """What the tree needs of a condition (``motiontree.world.conditions.Condition``)."""

    def evaluate(self, ctx: Any) -> bool: ...

    def param_names(self) -> frozenset[str]: ...


@dataclass(frozen=True, slots=True)
class TreeEvent:
    """One event for tools: ``kind`` is ``"activate"``, ``"preempt"`` or ``"status"``."""

    kind: str
    path: str
    old: Status
    new: Status
    time_s: float


Listener = Callable[[TreeEvent], None]


class TickContext:
    """Passed down every tick. ``now`` is the clock time of this tick (s), read once per tick.

    Primitives use ``ctx.now`` for time, ``ctx.blackboard`` for shared data beyond their
    params, ``ctx.world`` for the world model (may be ``None``) and the per-tick channels
    (:meth:`contribute`, :meth:`contributions`) for what lives exactly one tick — the
    motion contributions a MotionCtrl superposes (docs/semantics.md, "Per-tick channels").
    """

    __slots__ = ("blackboard", "channels", "data", "listeners", "now", "tick_count", "world")

    def __init__(self, blackboard: Blackboard, world: Any = None) -> None:
        self.blackboard = blackboard
        self.data = blackboard.data  # the tick path reads the dict directly
        self.world = world
        self.now = 0.0
        self.tick_count = 0
        self.listeners: list[Listener] = []
        self.channels: dict[str, list[Any]] = {}
        """Channel name -> what was contributed to it so far in this tick (cleared by
        :meth:`~motiontree.tree.tree.Tree.tick` before the root is ticked)."""

    def contribute(self, item: Any, channel: str = "motion") -> None:
        """Add ``item`` to ``channel`` for the rest of this tick (tick order = tree order
        of the nodes ticked). Nothing of it survives the tick: a branch that fails before
        its consumer ran leaves nothing behind for the next one."""
        ch = self.channels.get(channel)
        if ch is None:
            self.channels[channel] = [item]
        else:
            ch.append(item)

    def contributions(self, channel: str = "motion") -> tuple[Any, ...]:
        """What was contributed to ``channel`` so far in this tick, in tick order."""
        ch = self.channels.get(channel)
        return tuple(ch) if ch else ()

    def emit(self, kind: str, node: Node, old: Status, new: Status) -> None:
        ev = TreeEvent(kind, node.path, old, new, self.now)
        for listener in self.listeners:
            listener(ev)


_LOOKUP_ERRORS: tuple[type[BaseException], ...] = (WorldModelError, LookupError)
"""What a world's ``by_label`` / ``get`` raise for a label or id not (yet) in the scene."""


class NodeConditionContext:
    """The ``ConditionContext`` a node gives its conditions: object params resolved against
    the world model *now* (§III-C "synchronized with the world model"), values from the
    node's freshly pulled params."""

    __slots__ = ("_node", "_tick")

    def __init__(self, node: Node, tick: TickContext) -> None:
        self._node = node
        self._tick = tick

    @property
    def world(self) -> Any:
        return self._tick.world

    def value(self, param: str) -> Any:
        values = self._node.values
        if param in values:
            return values[param]
        # tree-level params (thresholds) and enclosing skills' params come from the blackboard,
        # under the key an enclosing remap gave them
        return self._tick.data.get(self._node._scope.get(param, param))

    def resolve(self, param: str) -> Any:
        values = self._node.values
        v = values[param] if param in values else self.value(param)
        if v is None or hasattr(v, "label"):
            return v
        world = self._tick.world
        if world is None:
            return None
        try:
            if isinstance(v, str):
                return world.by_label(v)
            if isinstance(v, int) and not isinstance(v, bool):
                return None if v < 0 else world.get(v)
        except _LOOKUP_ERRORS:
            return None  # a label not (yet) in the scene is an unbound object
        return None
