"""Decorators: processors with exactly one child."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from motiontree.tree.params import ParamSpec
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
    aliases = ("NoFail",)

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        return SUCCESS if s is FAILURE else s


class Retry(Decorator):
    """Gives the child up to ``attempts`` attempts: a failure restarts it on the *next* tick
    (RUNNING meanwhile, so one tick never loops); FAILURE after the last failed attempt."""

    __slots__ = ("attempts", "failures")
    name = "Retry"
    arguments = (ParamSpec("attempts", "int", required=True, description="attempts, >= 1"),)

    def __init__(self, attempts: int) -> None:
        self.configure(attempts=attempts)
        self.failures = 0

    def configure(self, **arguments: Any) -> None:
        self.attempts = _count(self.name, "attempts", arguments)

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
    arguments = (ParamSpec("count", "int", required=True, description="successful runs, >= 1"),)

    def __init__(self, count: int) -> None:
        self.configure(count=count)
        self.successes = 0

    def configure(self, **arguments: Any) -> None:
        self.count = _count(self.name, "count", arguments)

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
    arguments = (ParamSpec("timeout_s", "float", required=True, description="seconds, > 0"),)

    def __init__(self, timeout_s: float) -> None:
        self.configure(timeout_s=timeout_s)
        self.start_s: float | None = None

    def configure(self, **arguments: Any) -> None:
        (value,) = _only(self.name, "timeout_s", arguments)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ValueError(f"Timeout timeout_s must be a number, got {value!r}")
        if not (value > 0 and math.isfinite(value)):
            raise ValueError(f"Timeout timeout_s must be finite and > 0, got {value}")
        self.timeout_s = float(value)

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


def _only(name: str, arg: str, arguments: dict[str, Any]) -> tuple[Any]:
    if set(arguments) != {arg}:
        raise ValueError(f"{name} takes exactly the argument {arg!r}, got {sorted(arguments)}")
    return (arguments[arg],)


def _count(name: str, arg: str, arguments: dict[str, Any]) -> int:
    """A whole number >= 1 (Retry attempts, Repeat count)."""
    (value,) = _only(name, arg, arguments)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{name} {arg} must be an integer, got {value!r}")
    if value < 1:
        raise ValueError(f"{name} {arg} must be >= 1, got {value}")
    return value
