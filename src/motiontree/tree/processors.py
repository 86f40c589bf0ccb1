"""Processors: the algorithm a compound skill runs over its children when ticked.

Each processor instance belongs to one skill node and keeps that node's memory (e.g. the
SerialStar index). Children are always visited left to right. Whenever a processor stops
ticking a RUNNING child it halts it (``on_end(preempted=True)`` in its running descendants).
"""

from __future__ import annotations

from collections import abc
from typing import TYPE_CHECKING, Any, ClassVar

from motiontree.tree.params import ParamSpec
from motiontree.tree.status import FAILURE, RUNNING, SUCCESS, Status

if TYPE_CHECKING:
    from motiontree.tree.context import TickContext
    from motiontree.tree.node import Node


def halt_running(
    children: abc.Sequence[Node], ctx: TickContext, start: int, skip: int = -1
) -> None:
    """Preempt every RUNNING child from index ``start`` on (except index ``skip``)."""
    for j in range(start, len(children)):
        c = children[j]
        if c.status is RUNNING and j != skip:
            c.halt(ctx)


class Processor:
    """Base class. Subclasses implement :meth:`tick`; ``reset`` clears memory at activation.

    Class attributes describe the processor to the loader and the tools: ``name`` (what a
    tree file writes after ``processor:`` / ``decorator:``), ``aliases`` (other accepted
    names), ``arguments`` (its constructor arguments as :class:`ParamSpec`s — a tree file
    writes them next to ``decorator:``, literally or as ``$param``) and ``is_decorator``.
    """

    __slots__ = ()
    name: ClassVar[str] = "Processor"
    aliases: ClassVar[tuple[str, ...]] = ()
    arguments: ClassVar[tuple[ParamSpec, ...]] = ()
    is_decorator: ClassVar[bool] = False

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        raise NotImplementedError

    def reset(self) -> None:
        """Forget memory; called when the owning skill is activated."""

    def check_children(self, n: int) -> None:
        """Raise ``ValueError`` when ``n`` children do not fit this processor."""
        if n < 1:
            raise ValueError(f"{self.name} needs at least one child, got {n}")

    def configure(self, **arguments: Any) -> None:
        """Set the :attr:`arguments` (validated; ``ValueError`` names the bad one). The
        loader calls it at every activation for arguments bound to ``$param``s."""
        if arguments:
            raise ValueError(f"{self.name} takes no arguments, got {sorted(arguments)}")

    def args(self) -> dict[str, object]:
        """Constructor arguments, for introspection and export."""
        return {}


class _Ordered(Processor):
    """Shared shape of Sequence and Selector: tick from the left while children answer
    ``_next`` (SUCCESS for a Sequence, FAILURE for a Selector); the first other answer is
    returned and running children to its right are halted; ``_next`` when all answered it."""

    __slots__ = ()
    _next: ClassVar[Status]

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        nxt = self._next
        for i, c in enumerate(children):
            s = c.tick(ctx)
            if s is not nxt:
                halt_running(children, ctx, i + 1)
                return s
        return nxt


class _OrderedStar(Processor):
    """Shared shape of SerialStar and SelectorStar: the same as :class:`_Ordered` but with
    memory — children that answered ``_next`` in this activation are not re-run; the next tick
    resumes at the running child."""

    __slots__ = ("index",)
    _next: ClassVar[Status]

    def __init__(self) -> None:
        self.index = 0

    def reset(self) -> None:
        self.index = 0

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        nxt = self._next
        i = self.index
        n = len(children)
        while i < n:
            s = children[i].tick(ctx)
            if s is nxt:
                i += 1
            elif s is RUNNING:
                self.index = i
                return RUNNING
            else:
                self.index = 0
                return s
        self.index = 0
        return nxt


class Sequence(_Ordered):
    """Sequence without memory: every tick re-ticks from the left (re-activating children that
    succeeded, so their pre-conditions are checked again); FAILURE/RUNNING of a child is
    returned at once and running children to its right are halted."""

    __slots__ = ()
    name = "Sequence"
    _next = SUCCESS


class SerialStar(_OrderedStar):
    """Serial with memory (``*``, Fig. 4): children that succeeded in this activation are
    not re-run; the next tick resumes at the running child."""

    __slots__ = ()
    name = "SerialStar"
    _next = SUCCESS


class Selector(_Ordered):
    """Reactive selector: every tick re-evaluates from the left; the first child answering
    RUNNING or SUCCESS decides, and a lower-priority child that was running is preempted."""

    __slots__ = ()
    name = "Selector"
    _next = FAILURE


class SelectorStar(_OrderedStar):
    """Selector with memory: children that failed in this activation are not re-tried; the
    next tick resumes at the running child."""

    __slots__ = ()
    name = "SelectorStar"
    _next = FAILURE


class ParallelFf(Processor):
    """Parallel, *fail first*: ticks **every** child every tick (finished children are
    re-ticked, i.e. re-activated with their pre-conditions checked again — that is what lets a
    conditional branch such as CheckCollision activate mid-run); FAILURE as soon as a child
    fails (the others are halted); SUCCESS when all children succeed in the same tick."""

    __slots__ = ()
    name = "ParallelFf"

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        all_done = True
        for i, c in enumerate(children):
            s = c.tick(ctx)
            if s is FAILURE:
                halt_running(children, ctx, 0, skip=i)
                return FAILURE
            if s is RUNNING:
                all_done = False
        return SUCCESS if all_done else RUNNING


class ParallelFs(Processor):
    """Parallel, *first finished decides*: ticks every child every tick; the first child (left
    to right) that returns SUCCESS or FAILURE decides the result; the others are halted."""

    __slots__ = ()
    name = "ParallelFs"

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        for i, c in enumerate(children):
            s = c.tick(ctx)
            if s is not RUNNING:
                halt_running(children, ctx, 0, skip=i)
                return s
        return RUNNING


class ParallelFfStar(Processor):
    """Parallel with memory: like :class:`ParallelFf` but a child that succeeded is not
    re-ticked until the parallel finishes ("wait for all": SUCCESS once every child has
    succeeded at least once in this activation)."""

    __slots__ = ("done",)
    name = "ParallelFfStar"

    def __init__(self) -> None:
        self.done: set[int] = set()

    def reset(self) -> None:
        self.done = set()

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        done = self.done
        for i, c in enumerate(children):
            if i in done:
                continue
            s = c.tick(ctx)
            if s is FAILURE:
                halt_running(children, ctx, 0, skip=i)
                done.clear()
                return FAILURE
            if s is SUCCESS:
                done.add(i)
        if len(done) == len(children):
            done.clear()
            return SUCCESS
        return RUNNING
