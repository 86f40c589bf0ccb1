"""Decorators: processors with exactly one child (each one class owning its tick, its
BT.CPP element, its analysis rule and its docs/semantics.md row, like the control nodes of
:mod:`motiontree.tree.processors`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, ClassVar

from motiontree.tree.params import ParamSpec
from motiontree.tree.processor import Btcpp, O, Processor, TickAnalysis
from motiontree.tree.status import FAILURE, RUNNING, SUCCESS, Status

if TYPE_CHECKING:
    from motiontree.tree.context import TickContext
    from motiontree.tree.node import Node

MAX_MSEC = 2**32 - 1
"""BT.CPP reads Timeout's ``msec`` as an unsigned int."""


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
    btcpp = Btcpp("Inverter")
    semantics = "swaps `SUCCESS`/`FAILURE`"
    semantics_tests = ("test_decorators.py::test_inverter_swaps_success_and_failure",)

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        if s is SUCCESS:
            return FAILURE
        if s is FAILURE:
            return SUCCESS
        return s

    def fresh_outcomes(self, a: TickAnalysis[O], children: Sequence[Node]) -> list[O]:
        return a.relabel(a.fresh(children[0]), {SUCCESS: (FAILURE,), FAILURE: (SUCCESS,)})

    def continuing_outcomes(self, a: TickAnalysis[O], children: Sequence[Node]) -> list[O]:
        return a.relabel(a.cont(children[0]), {SUCCESS: (FAILURE,), FAILURE: (SUCCESS,)})


class ForceSuccess(Decorator):
    """Turns FAILURE into SUCCESS (a.k.a. NoFail). Wrap conditional branches of a Parallel
    with it so a false pre-condition does not fail the parallel."""

    __slots__ = ()
    name = "ForceSuccess"
    aliases = ("NoFail",)
    btcpp = Btcpp("ForceSuccess")
    semantics = "`FAILURE` → `SUCCESS`"
    semantics_tests = (
        "test_decorators.py::test_force_success_turns_failure_into_success",
        "test_decorators.py::test_force_success_keeps_parallel_alive_when_branch_pre_fails",
    )

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        return SUCCESS if s is FAILURE else s

    def fresh_outcomes(self, a: TickAnalysis[O], children: Sequence[Node]) -> list[O]:
        return a.relabel(a.fresh(children[0]), {FAILURE: (SUCCESS,)})

    def continuing_outcomes(self, a: TickAnalysis[O], children: Sequence[Node]) -> list[O]:
        return a.relabel(a.cont(children[0]), {FAILURE: (SUCCESS,)})


class _Again(Decorator):
    """Shared shape of Retry and Repeat: a child answering ``_again`` is restarted fresh on
    the next tick (RUNNING meanwhile) until ``_runs`` runs answered it."""

    __slots__ = ()
    _again: ClassVar[Status]

    def _runs(self) -> int:
        raise NotImplementedError

    def fresh_outcomes(self, a: TickAnalysis[O], children: Sequence[Node]) -> list[O]:
        # a first run answering _again is RUNNING, unless it was the only run allowed
        again = self._again
        return a.relabel(
            a.fresh(children[0]), {again: (RUNNING,) if self._runs() > 1 else (again,)}
        )

    def continuing_outcomes(self, a: TickAnalysis[O], children: Sequence[Node]) -> list[O]:
        # the child was restarted (fresh) or continues; the count is not tracked, so a run
        # answering _again may be the last one (its status) or not (RUNNING)
        again = self._again
        statuses = (RUNNING, again) if self._runs() > 1 else (again,)
        return a.relabel(a.fresh_or_cont(children[0]), {again: statuses})

    def btcpp_difference(self, tag: str) -> str | None:
        # with one run both runtimes agree (tests/interop/test_btcpp_runtime.py)
        return super().btcpp_difference(tag) if self._runs() > 1 else None


class Retry(_Again):
    """Gives the child up to ``attempts`` attempts: a failure restarts it on the *next* tick
    (RUNNING meanwhile, so one tick never loops); FAILURE after the last failed attempt."""

    __slots__ = ("attempts", "failures")
    name = "Retry"
    arguments = (ParamSpec("attempts", "int", required=True, description="attempts, >= 1"),)
    btcpp = Btcpp(
        "RetryUntilSuccessful",
        ports={"attempts": "num_attempts"},
        differs={
            "RetryUntilSuccessful": "num_attempts > 1 is imported as Retry, which restarts a "
            "failed child on the next tick; BT.CPP restarts a child that was RUNNING before "
            "it failed in the same tick (docs/interop.md)"
        },
    )
    semantics = (
        "a failure restarts the child on the next tick (`RUNNING` meanwhile, one tick never "
        "loops); `FAILURE` after the last attempt"
    )
    semantics_tests = ("test_decorators.py::test_retry_gives_n_attempts_one_per_tick",)
    _again = FAILURE

    def __init__(self, attempts: int) -> None:
        self.configure(attempts=attempts)
        self.failures = 0

    def configure(self, **arguments: Any) -> None:
        self.attempts = _count(self.name, "attempts", arguments)

    def reset(self) -> None:
        self.failures = 0

    def args(self) -> dict[str, object]:
        return {"attempts": self.attempts}

    def _runs(self) -> int:
        return self.attempts

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        if s is FAILURE:
            self.failures += 1
            return RUNNING if self.failures < self.attempts else FAILURE
        return s


class Repeat(_Again):
    """Runs the child to SUCCESS ``count`` times (one run per tick at most); FAILURE at once
    when the child fails."""

    __slots__ = ("count", "successes")
    name = "Repeat"
    arguments = (ParamSpec("count", "int", required=True, description="successful runs, >= 1"),)
    btcpp = Btcpp(
        "Repeat",
        ports={"count": "num_cycles"},
        differs={
            "Repeat": "num_cycles > 1 is imported as Repeat, which restarts a succeeded child "
            "on the next tick; BT.CPP restarts a child that was RUNNING before it succeeded "
            "in the same tick (docs/interop.md)"
        },
    )
    semantics = "child run to `SUCCESS` `count` times, at most once per tick; `FAILURE` at once"
    semantics_tests = ("test_decorators.py::test_repeat_runs_child_to_success_n_times",)
    _again = SUCCESS

    def __init__(self, count: int) -> None:
        self.configure(count=count)
        self.successes = 0

    def configure(self, **arguments: Any) -> None:
        self.count = _count(self.name, "count", arguments)

    def reset(self) -> None:
        self.successes = 0

    def args(self) -> dict[str, object]:
        return {"count": self.count}

    def _runs(self) -> int:
        return self.count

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
    btcpp = Btcpp("Timeout", ports={"timeout_s": "msec"})
    semantics = (
        "on the tick clock: `FAILURE` and the child preempted once `timeout_s` passed since "
        "activation; each activation has its own window"
    )
    semantics_tests = (
        "test_decorators.py::test_timeout_fails_and_preempts_child_on_injected_clock",
        "test_decorators.py::test_timeout_restarts_at_reactivation",
    )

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

    def fresh_outcomes(self, a: TickAnalysis[O], children: Sequence[Node]) -> list[O]:
        return a.fresh(children[0])

    def continuing_outcomes(self, a: TickAnalysis[O], children: Sequence[Node]) -> list[O]:
        # the clock is not tracked: the window may have passed (the child halted, FAILURE)
        return a.union(a.cont(children[0]), a.halted())

    def port_text(self, arg: str, value: Any) -> str:
        # BT.CPP parses msec as an unsigned int and stops at a '.', so "1.5" would run as a
        # 1 ms timeout (test_btcpp_runtime.py::test_btcpp_truncates_a_fractional_msec)
        ms = float(value) * 1000.0
        whole = round(ms) if math.isfinite(ms) else -1
        if not (math.isclose(ms, whole, rel_tol=1e-12, abs_tol=1e-9) and 0 < whole <= MAX_MSEC):
            raise ValueError(
                f"Timeout of {value!r} s: BT.CPP's msec is a whole number of milliseconds "
                f"(1 to {MAX_MSEC})"
            )
        return str(whole)

    @classmethod
    def port_value(cls, arg: str, text: str) -> Any:
        # the same unsigned int: "1.5" runs as 1 ms in BT.CPP, so it is refused, not 1.5 ms
        if not text.strip().isdigit():
            raise ValueError("BT.CPP reads a whole number of milliseconds")
        return int(text) / 1000.0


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
