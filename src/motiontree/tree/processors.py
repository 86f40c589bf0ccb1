"""The built-in control nodes of §III (Fig. 4): Sequence, SerialStar, Selector,
SelectorStar, ParallelFf, ParallelFs and ParallelFfStar — each one class owning its tick,
its symbol, its BT.CPP element, its analysis rule and its docs/semantics.md row
(:mod:`motiontree.tree.processor`).
"""

from __future__ import annotations

from collections import abc
from typing import TYPE_CHECKING, ClassVar

from motiontree.tree.processor import Btcpp, O, Processor, TickAnalysis, halt_running
from motiontree.tree.status import FAILURE, RUNNING, SKIPPED, SUCCESS, Status

if TYPE_CHECKING:
    from motiontree.tree.context import TickContext
    from motiontree.tree.node import Node


class _Ordered(Processor):
    """Shared shape of Sequence and Selector: tick from the left while children answer
    ``_next`` (SUCCESS for a Sequence, FAILURE for a Selector); the first other answer is
    returned and running children to its right are halted; ``_next`` when all answered it.
    A child a BT.CPP script skipped (SKIPPED) is halted if it stayed RUNNING and passed
    over; SKIPPED when every child was (BT.CPP's ReactiveSequence / ReactiveFallback)."""

    __slots__ = ()
    _next: ClassVar[Status]

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        nxt = self._next
        skipped = 0
        for c in children:  # no enumerate on the hot path: the index only when it stops
            s = c.tick(ctx)
            if s is not nxt:
                if s is SKIPPED:
                    skipped += 1
                    if c.status is RUNNING:  # a control whose children were all skipped
                        c.halt(ctx)
                    continue
                halt_running(children, ctx, children.index(c) + 1)
                return s
        return SKIPPED if skipped and skipped == len(children) else nxt

    def fresh_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        return a.serial([a.fresh(c) for c in children], go_on=self._next)

    def continuing_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        # the running child continues; those before it were re-ticked fresh (no memory)
        return a.resume(children, go_on=self._next, memory=False)


class _OrderedStar(_Ordered):
    """Shared shape of SerialStar and SelectorStar: the same as :class:`_Ordered` but with
    memory — children that answered ``_next`` in this activation are not re-run; the next tick
    resumes at the running child."""

    __slots__ = ("index", "skipped")

    def __init__(self) -> None:
        self.index = 0
        self.skipped = 0  # children a BT.CPP script skipped in this activation

    def reset(self) -> None:
        self.index = 0
        self.skipped = 0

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
            elif s is SKIPPED:  # passed over; SKIPPED if every child was (BT.CPP)
                i += 1
                self.skipped += 1
            else:
                self.index = 0
                if self.skipped:  # BT.CPP resets its children: a skipped control stayed RUNNING
                    halt_running(children, ctx, 0)
                return s
        self.index = 0
        if self.skipped:
            every = self.skipped == n
            self.skipped = 0
            halt_running(children, ctx, 0)
            return SKIPPED if every else nxt
        return nxt

    def continuing_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        # resume at the running child: the ones before it are not ticked (memory)
        return a.resume(children, go_on=self._next, memory=True)


class Sequence(_Ordered):
    """Sequence without memory: every tick re-ticks from the left (re-activating children that
    succeeded, so their pre-conditions are checked again); FAILURE/RUNNING of a child is
    returned at once and running children to its right are halted."""

    __slots__ = ()
    name = "Sequence"
    symbol = "->"
    btcpp = Btcpp("ReactiveSequence")
    semantics = (
        "no memory: re-ticks from the left every tick (children that succeeded are "
        "re-activated); the first `FAILURE`/`RUNNING` is returned and running children to "
        "its right are halted"
    )
    semantics_tests = (
        "test_processors.py::test_sequence_reticks_succeeded_children",
        "test_processors.py::test_sequence_failure_stops_and_halts_right_running",
    )
    _next = SUCCESS


class SerialStar(_OrderedStar):
    """Serial with memory (``*``, Fig. 4): children that succeeded in this activation are
    not re-run; the next tick resumes at the running child."""

    __slots__ = ()
    name = "SerialStar"
    symbol = "->*"
    btcpp = Btcpp(
        "Sequence",
        also=("SequenceWithMemory",),
        differs={
            "SequenceWithMemory": "is imported as SerialStar, which restarts at the first "
            "child after a failure or a halt and goes on to the next child in the same tick; "
            "BT.CPP resumes at the failed or halted child and returns RUNNING after a child "
            "that started and succeeded in one tick (docs/interop.md)"
        },
    )
    semantics = (
        "memory: children that succeeded in this activation are not re-run; restarts from "
        "the first child after finishing"
    )
    semantics_tests = (
        "test_processors.py::test_serial_star_does_not_rerun_succeeded_children",
        "test_processors.py::test_serial_star_restarts_from_first_after_finishing",
    )
    _next = SUCCESS


class Selector(_Ordered):
    """Reactive selector: every tick re-evaluates from the left; the first child answering
    RUNNING or SUCCESS decides, and a lower-priority child that was running is preempted."""

    __slots__ = ()
    name = "Selector"
    symbol = "?"
    btcpp = Btcpp("ReactiveFallback")
    semantics = (
        "reactive: re-evaluates from the left every tick; the first child answering "
        "`RUNNING`/`SUCCESS` decides; a lower-priority child that was running is preempted"
    )
    semantics_tests = (
        "test_processors.py::test_selector_returns_first_non_failure",
        "test_processors.py::test_selector_higher_priority_preempts_running_lower",
        "test_processors.py::test_selector_all_fail_is_failure",
    )
    _next = FAILURE


class SelectorStar(_OrderedStar):
    """Selector with memory: children that failed in this activation are not re-tried; the
    next tick resumes at the running child."""

    __slots__ = ()
    name = "SelectorStar"
    symbol = "?*"
    btcpp = Btcpp("Fallback")
    semantics = "memory: children that failed in this activation are not re-tried"
    semantics_tests = ("test_processors.py::test_selector_star_does_not_retry_failed_children",)
    _next = FAILURE


class ParallelFf(Processor):
    """Parallel, *fail first*: ticks **every** child every tick (finished children are
    re-ticked, i.e. re-activated with their pre-conditions checked again — that is what lets a
    conditional branch such as CheckCollision activate mid-run); FAILURE as soon as a child
    fails (the others are halted); SUCCESS when all children succeed in the same tick."""

    __slots__ = ()
    name = "ParallelFf"
    symbol = "||"
    # BT.CPP's Parallel never re-ticks a finished child: ours is a custom control there
    btcpp = Btcpp(
        "ParallelFf",
        custom="parallel that re-ticks finished children every tick (fails on the first "
        "failure, succeeds when all succeed in one tick)",
    )
    semantics = (
        "ticks **every** child **every** tick — finished children are re-ticked "
        "(re-activated, pre-conditions checked again); `FAILURE` on the first failure "
        "(others halted); `SUCCESS` when all children succeed in the same tick"
    )
    semantics_tests = (
        "test_processors.py::test_parallel_ff_fails_on_first_failure_and_halts_others",
        "test_processors.py::test_parallel_ff_succeeds_when_all_succeed_in_one_tick",
        "test_processors.py::test_parallel_reticks_finished_children",
    )

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        all_done = True
        skipped = 0
        for c in children:  # no enumerate on the hot path: the index only on a failure
            s = c.tick(ctx)
            if s is RUNNING:
                all_done = False
            elif s is FAILURE:
                halt_running(children, ctx, 0, skip=children.index(c))
                return FAILURE
            elif s is SKIPPED:  # a child a BT.CPP script skipped counts as done
                skipped += 1
        if skipped:
            if all_done:
                halt_running(children, ctx, 0)
            if skipped == len(children):
                return SKIPPED
        return SUCCESS if all_done else RUNNING

    def fresh_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        return a.parallel([a.fresh(c) for c in children], first_decides=False)

    def continuing_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        # every child is ticked: a running one continues, a finished one is re-activated
        lists = [a.fresh_or_cont(c) for c in children]
        return a.parallel(lists, first_decides=False)


def _parallel_counts(attrs: abc.Mapping[str, str], n: int) -> tuple[int, int, bool]:
    """BT.CPP Parallel's ``success_count`` / ``failure_count`` (-1: all ``n`` children) and
    whether success means "all" as written (-1, the default)."""

    def count(attr: str, default: int) -> int:
        text = attrs.get(attr, str(default))
        try:
            v = int(text)
        except ValueError:
            raise ValueError(attr, f"{attr} must be an integer, got {text!r}") from None
        return n if v < 0 else v

    every = attrs.get("success_count", "-1").strip() == "-1"
    return count("success_count", -1), count("failure_count", 1), every


class ParallelFs(Processor):
    """Parallel, *first finished decides*: ticks every child every tick; the first child (left
    to right) that returns SUCCESS or FAILURE decides the result; the others are halted."""

    __slots__ = ()
    name = "ParallelFs"
    symbol = "||fs"
    btcpp = Btcpp(
        "Parallel",
        fixed={"success_count": "1", "failure_count": "1"},
        form="success_count=1 failure_count=1 (ParallelFs)",
    )
    semantics = (
        "ticks every child every tick; the first child (left to right) that finishes "
        "decides, the others are halted"
    )
    semantics_tests = ("test_processors.py::test_parallel_fs_first_finished_decides",)

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        skipped = 0
        for i, c in enumerate(children):
            s = c.tick(ctx)
            if s is not RUNNING:
                if s is SKIPPED:  # BT.CPP: a skipped child decides nothing
                    skipped += 1
                    continue
                halt_running(children, ctx, 0, skip=i)
                return s
        return SKIPPED if skipped == len(children) else RUNNING

    def fresh_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        return a.parallel([a.fresh(c) for c in children], first_decides=True)

    def continuing_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        # it answered RUNNING only while every child did: all of them continue
        return a.parallel([a.cont(c) for c in children], first_decides=True)

    @classmethod
    def btcpp_accepts(cls, attrs: abc.Mapping[str, str], n_children: int) -> bool:
        # with one child 1/1 and all/1 mean the same: what was written is kept
        s, f, every = _parallel_counts(attrs, n_children)
        return f == 1 and s == 1 and not (every or (s == n_children and s != 1))


class ParallelFfStar(Processor):
    """Parallel with memory: like :class:`ParallelFf` but a child that succeeded is not
    re-ticked until the parallel finishes ("wait for all": SUCCESS once every child has
    succeeded at least once in this activation)."""

    __slots__ = ("done",)
    name = "ParallelFfStar"
    symbol = "||*"
    # BT.CPP does not re-tick children that finished: its Parallel of "all" is this one
    btcpp = Btcpp(
        "Parallel",
        fixed={"success_count": "-1", "failure_count": "1"},
        form="success_count=-1 or N failure_count=1 (ParallelFfStar)",
    )
    semantics = (
        "like `ParallelFf` but a succeeded child is not re-ticked until the parallel "
        'finishes ("wait for all")'
    )
    semantics_tests = ("test_processors.py::test_parallel_ff_star_waits_for_all",)

    def __init__(self) -> None:
        self.done: set[int] = set()

    def reset(self) -> None:
        self.done = set()

    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        done = self.done
        skipped = 0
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
            elif s is SKIPPED:
                skipped += 1
        # BT.CPP's Parallel of success_count -1 counts the children skipped in this tick
        # as succeeded (every child skipped is SUCCESS too)
        if len(done) + skipped >= len(children):
            done.clear()
            if skipped:
                halt_running(children, ctx, 0)
            return SUCCESS
        return RUNNING

    def fresh_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        return a.parallel([a.fresh(c) for c in children], first_decides=False)

    def continuing_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        # a child that succeeded earlier in this activation is skipped (done); the others
        # all answered RUNNING last tick
        lists = [
            a.union(a.skipped(), a.cont(c)) if a.can(c, SUCCESS) else a.cont(c) for c in children
        ]
        return a.parallel(lists, first_decides=False)

    @classmethod
    def btcpp_accepts(cls, attrs: abc.Mapping[str, str], n_children: int) -> bool:
        s, f, every = _parallel_counts(attrs, n_children)
        return f == 1 and (every or (s == n_children and s != 1))
