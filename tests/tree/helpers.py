"""Test doubles shared by the tree tests: scripted primitives and flag conditions."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from motiontree.tree import ParamSpec, Primitive, Status, TickContext

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


class Flag:
    """A condition that reads ``state[key]`` (a stand-in for a world condition)."""

    def __init__(self, state: dict[str, bool], key: str) -> None:
        self.state = state
        self.key = key
        self.evaluations = 0

    def evaluate(self, ctx: Any) -> bool:
        self.evaluations += 1
        return self.state[self.key]

    def param_names(self) -> frozenset[str]:
        return frozenset()


class Scripted(Primitive):
    """Returns the statuses of ``script`` one per tick (the last one repeats) and logs its
    hooks into the shared ``log`` as ``(hook, name[, preempted])`` tuples."""

    def __init__(
        self, name: str, script: Iterable[Status], log: list[tuple[Any, ...]], **kw: Any
    ) -> None:
        super().__init__(name, **kw)
        self.script = list(script)
        self.log = log
        self.i = 0

    def on_start(self, ctx: TickContext) -> None:
        self.log.append(("start", self.name))

    def on_tick(self, ctx: TickContext) -> Status:
        self.log.append(("tick", self.name))
        s = self.script[min(self.i, len(self.script) - 1)]
        self.i += 1
        return s

    def on_end(self, ctx: TickContext, preempted: bool) -> None:
        self.log.append(("end", self.name, preempted))


class Counter(Primitive):
    """Increments its ``n`` param every tick (pull, +1, push) and stays RUNNING."""

    params = (ParamSpec("n", "int", default=0, direction="inout"),)

    def on_tick(self, ctx: TickContext) -> Status:
        self["n"] = self["n"] + 1
        return R


def ticks(log: list[tuple[Any, ...]]) -> list[str]:
    return [e[1] for e in log if e[0] == "tick"]


def ends(log: list[tuple[Any, ...]]) -> list[tuple[str, bool]]:
    return [(e[1], e[2]) for e in log if e[0] == "end"]
