"""Decorators: processors with exactly one child."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from motiontree.tree.processors import Processor
from motiontree.tree.status import FAILURE, RUNNING, SUCCESS, Status

if TYPE_CHECKING:
    from motiontree.tree.context import TickContext
    from motiontree.tree.node import Node


class Decorator(Processor):
    """A processor over exactly one child."""

    __slots__ = ()
    is_decorator = True

    def check_children(self, n: int) -> None:
        if n != 1:
            raise ValueError(f"decorator {self.name} needs exactly one child, got {n}")


class Inverter(Decorator):
    """Swaps SUCCESS and FAILURE; RUNNING passes through."""

    __slots__ = ()
    name = "Inverter"

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        if s is SUCCESS:
            return FAILURE
        if s is FAILURE:
            return SUCCESS
        return s


class ForceSuccess(Decorator):
    """Turns FAILURE into SUCCESS (a.k.a. NoFail). Wrap conditional branches of a Parallel
    with it so a false pre-condition does not fail the parallel."""

    __slots__ = ()
    name = "ForceSuccess"

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        return SUCCESS if s is FAILURE else s


class Retry(Decorator):
    """Gives the child up to ``attempts`` attempts: a failure restarts it on the *next* tick
    (RUNNING meanwhile, so one tick never loops); FAILURE after the last failed attempt."""

    __slots__ = ("attempts", "failures")
    name = "Retry"

    def __init__(self, attempts: int) -> None:
        if attempts < 1:
            raise ValueError(f"Retry attempts must be >= 1, got {attempts}")
        self.attempts = attempts
        self.failures = 0

    def reset(self) -> None:
        self.failures = 0

    def args(self) -> dict[str, object]:
        return {"attempts": self.attempts}

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        if s is FAILURE:
            self.failures += 1
            return RUNNING if self.failures < self.attempts else FAILURE
        return s


class Repeat(Decorator):
    """Runs the child to SUCCESS ``count`` times (one run per tick at most); FAILURE at once
    when the child fails."""

    __slots__ = ("count", "successes")
    name = "Repeat"

    def __init__(self, count: int) -> None:
        if count < 1:
            raise ValueError(f"Repeat count must be >= 1, got {count}")
        self.count = count
        self.successes = 0

    def reset(self) -> None:
        self.successes = 0

    def args(self) -> dict[str, object]:
        return {"count": self.count}

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        if s is SUCCESS:
            self.successes += 1
            return RUNNING if self.successes < self.count else SUCCESS
        return s


class Timeout(Decorator):
    """FAILURE (and the child preempted) once ``timeout_s`` seconds of the tick clock have
    passed since activation; otherwise the child's status."""

    __slots__ = ("start_s", "timeout_s")
    name = "Timeout"

    def __init__(self, timeout_s: float) -> None:
        if not timeout_s > 0:
            raise ValueError(f"Timeout timeout_s must be > 0, got {timeout_s}")
        self.timeout_s = float(timeout_s)
        self.start_s: float | None = None

    def reset(self) -> None:
        self.start_s = None

    def args(self) -> dict[str, object]:
        return {"timeout_s": self.timeout_s}

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        if self.start_s is None:
            self.start_s = ctx.now
        elif ctx.now - self.start_s >= self.timeout_s:
            children[0].halt(ctx)
            return FAILURE
        return children[0].tick(ctx)
