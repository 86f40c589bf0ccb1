"""Time and condition skills: Wait, Check (a condition as a node) and WaitUntil.

A ``condition`` param holds a world condition written in the tree file as in ``pre:``
(docs/world.md), checked at load time against the params in scope::

    - skill: WaitUntil
      params:
        until: {property: [ft_sensor, ForceZMean, ">", $contact_n]}   # the surface pushes back
        timeout_s: $approach_timeout_s
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import Any, ClassVar

from motiontree.tree import ParamSpec, Primitive, Status, TickContext
from motiontree.tree.status import FAILURE, RUNNING, SUCCESS

TICK_SLACK_S = 5e-7
"""Tick times are start + n·period in floating point: durations compare with this slack."""


def _duration_problem(name: str, value: Any, *, positive: bool) -> str | None:
    if value is None:
        return None
    if not (isinstance(value, int | float) and math.isfinite(value)):
        return f"{name} must be a finite number of seconds, got {value!r}"
    if value < 0 or (positive and value == 0):
        return f"{name} must be {'>' if positive else '>='} 0 s, got {value}"
    return None


class Wait(Primitive):
    """Succeeds once ``duration_s`` seconds of tick-clock time passed since activation."""

    tick_statuses: ClassVar[frozenset[Status]] = frozenset({RUNNING, SUCCESS})
    params = (ParamSpec("duration_s", "float", default=5.0, description="how long to wait, s"),)

    @classmethod
    def validate_params(cls, values: Mapping[str, Any]) -> Iterator[tuple[str, str]]:
        bad = _duration_problem("duration_s", values.get("duration_s"), positive=False)
        if bad:
            yield "duration_s", bad

    def on_start(self, ctx: TickContext) -> None:
        self._t0 = ctx.now
        bad = _duration_problem("duration_s", self["duration_s"], positive=False)
        if bad:  # a $param that changed to a bad value at run time
            raise ValueError(bad)

    def on_tick(self, ctx: TickContext) -> Status:
        return SUCCESS if ctx.now - self._t0 >= self["duration_s"] - TICK_SLACK_S else RUNNING


class Check(Primitive):
    """A condition as a node: SUCCESS when ``condition`` holds in this tick, else FAILURE
    (unlike a ``pre:``, it is evaluated every tick it is ticked)."""

    tick_statuses: ClassVar[frozenset[Status]] = frozenset({SUCCESS, FAILURE})
    params = (
        ParamSpec("condition", "condition", required=True, description="the world condition"),
    )

    def on_tick(self, ctx: TickContext) -> Status:
        return SUCCESS if self.holds("condition") else FAILURE


class WaitUntil(Primitive):
    """RUNNING until ``until`` holds (then SUCCESS); FAILURE once ``timeout_s`` seconds of
    tick-clock time passed since activation without it (no timeout: wait for ever)."""

    tick_statuses: ClassVar[frozenset[Status]] = frozenset({RUNNING, SUCCESS, FAILURE})
    params = (
        ParamSpec("until", "condition", required=True, description="the awaited condition"),
        ParamSpec("timeout_s", "float", description="give up after this long, s (> 0)"),
    )

    @classmethod
    def validate_params(cls, values: Mapping[str, Any]) -> Iterator[tuple[str, str]]:
        bad = _duration_problem("timeout_s", values.get("timeout_s"), positive=True)
        if bad:
            yield "timeout_s", bad

    def on_start(self, ctx: TickContext) -> None:
        self._t0 = ctx.now
        bad = _duration_problem("timeout_s", self["timeout_s"], positive=True)
        if bad:
            raise ValueError(bad)

    def on_tick(self, ctx: TickContext) -> Status:
        if self.holds("until"):
            return SUCCESS
        timeout = self["timeout_s"]
        if timeout is not None and ctx.now - self._t0 >= timeout - TICK_SLACK_S:
            return FAILURE
        return RUNNING


FLOW_SKILLS: tuple[type[Primitive], ...] = (Wait, Check, WaitUntil)
