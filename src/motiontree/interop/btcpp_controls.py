"""BehaviorTree.CPP's built-in control nodes that motiontree's own processors do not cover,
each one class ticking as BT.CPP 4.8's (BT.CPP's source is the specification; docs/interop.md
"BT.CPP's own nodes" lists them with their tests): ``SequenceWithMemory`` (also
``SequenceStar``), ``AsyncSequence``, ``AsyncFallback``, ``IfThenElse``, ``WhileDoElse``,
``Switch2`` ... ``Switch6``, ``ParallelAll``, ``Parallel`` with counts no eBT parallel has, and
``TryCatch`` (BT.CPP 4.10).

What BT.CPP's nodes do that eBT processors never need is kept: a child that started and
finished in one tick makes the async sequences answer RUNNING (BT.CPP then wakes the tree
up: a motiontree tick is one pass, like ``tickExactlyOnce``); a child BT.CPP does not reset
keeps its finished status (:meth:`~motiontree.tree.Node.forget` where BT.CPP resets one).
Ports are read as BT.CPP reads them, at every tick (:class:`BtcppProcessor`).
"""

from __future__ import annotations

from collections.abc import Mapping
from collections.abc import Sequence as Seq
from typing import TYPE_CHECKING, Any, ClassVar

from motiontree.interop.btcpp_runtime import PortTypes, Scoped, pointer
from motiontree.interop.btcpp_values import (
    FLOAT_EPS,
    BtScriptError,
    from_chars_double,
    from_chars_int,
    parse_string,
)
from motiontree.tree.params import ParamSpec
from motiontree.tree.processor import Btcpp, Processor
from motiontree.tree.status import FAILURE, RUNNING, SKIPPED, SUCCESS, Status

if TYPE_CHECKING:
    from motiontree.tree import Node, TickContext


def halt_child(child: Node, ctx: TickContext) -> None:
    """BT.CPP's ``haltChild``: halt it if RUNNING, then reset its status."""
    if child.status is RUNNING:
        child.halt(ctx)
    child.forget()


def reset_children(children: Seq[Node], ctx: TickContext) -> None:
    """BT.CPP's ``resetChildren``."""
    for c in children:
        halt_child(c, ctx)


def kept_or_tick(child: Node, ctx: TickContext) -> Status:
    """Tick a child BT.CPP may not have reset since it finished: a StatefulActionNode
    (``btcpp_stateful``) then answers its kept status without running."""
    if child.status in (SUCCESS, FAILURE) and getattr(type(child), "btcpp_stateful", False):
        return child.status
    return child.tick(ctx)


class BtcppProcessor(Scoped, Processor):
    """A BT.CPP node's ports as its arguments: the texts as written, checked like BT.CPP
    checks a literal of a typed port when it creates the tree, read at every tick."""

    __slots__ = ("texts",)
    port_types: ClassVar[PortTypes] = {}
    required_ports: ClassVar[tuple[str, ...]] = ()

    def __init__(self, **texts: Any) -> None:
        self._bt = None
        self.configure(**texts)
        self.prepare()  # scripts parsed once, in the root scope until the importer scopes it

    def configure(self, **texts: Any) -> None:
        unknown = sorted(set(texts) - set(self.port_types))
        if unknown:
            raise ValueError(f"{self.name} has no port {unknown[0]!r}")
        for port in self.required_ports:
            if texts.get(port) is None:
                raise ValueError(f"{self.name} needs {port}")
        for port, text in texts.items():
            if text is None:
                continue
            if not isinstance(text, str):
                text = texts[port] = _text(text)
            if pointer(text, port) is None:
                strong = self.port_types[port][0]
                try:
                    parse_string(text, strong)
                except BtScriptError as e:
                    raise ValueError(
                        f"the port {port} with value {text!r} can not be converted to {strong}: {e}"
                    ) from None
        self.texts = {k: v for k, v in texts.items() if v is not None}

    def args(self) -> dict[str, object]:
        return dict(self.texts)

    def btcpp_attrs(self) -> dict[str, str]:
        """The ports as they were written (defaults not written stay unwritten)."""
        return dict(self.texts)

    def ports_text(self) -> dict[str, str]:
        return self.texts

    def port_text(self, arg: str, value: Any) -> str:
        return str(value)

    @classmethod
    def port_value(cls, arg: str, text: str) -> Any:
        return text


def _text(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def _ports(**types: tuple[str, str | None]) -> tuple[ParamSpec, ...]:
    return tuple(
        ParamSpec(p, "str", default=d, description=f"BT.CPP port ({t})")
        for p, (t, d) in types.items()
    )


class _MemorySequence(Processor):
    """BT.CPP's SequenceNode / FallbackNode / SequenceWithMemory: ``_next`` lets the next
    child run; ``wake`` (async, or with memory) answers RUNNING after a child that started
    and finished with ``_next`` in one tick."""

    __slots__ = ("index", "skipped")
    _next: ClassVar[Status]
    _keep_index: ClassVar[bool] = False  # SequenceWithMemory: the index survives a failure

    def __init__(self) -> None:
        self.index = 0
        self.skipped = 0

    def reset(self) -> None:
        self.skipped = 0
        if not self._keep_index:
            self.index = 0

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        reset_children(children, ctx)
        if not self._keep_index:
            self.index = 0
            self.skipped = 0

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        n = len(children)
        nxt = self._next
        while self.index < n:
            child = children[self.index]
            fresh = child.status is not RUNNING
            s = child.tick(ctx)
            if s is RUNNING:
                return RUNNING
            if s is nxt:
                self.index += 1
                if fresh and self.index < n:  # BT.CPP emits a wake-up and yields
                    return RUNNING
            elif s is SKIPPED:
                self.index += 1
                self.skipped += 1
            else:
                if self._keep_index:
                    for j in range(self.index, n):
                        halt_child(children[j], ctx)
                else:
                    reset_children(children, ctx)
                    self.index = 0
                return s
        every = self.skipped == n
        reset_children(children, ctx)
        self.index = 0
        self.skipped = 0
        return SKIPPED if every else nxt


class SequenceWithMemory(_MemorySequence):
    """BT.CPP's SequenceWithMemory (and SequenceStar): a sequence that resumes at the child
    that failed or was halted; RUNNING after a child that started and succeeded in one tick."""

    __slots__ = ()
    name = "SequenceWithMemory"
    btcpp = Btcpp("SequenceWithMemory", also=("SequenceStar",))
    _next = SUCCESS
    _keep_index = True


class AsyncSequence(_MemorySequence):
    """BT.CPP's AsyncSequence: a sequence with memory that answers RUNNING after a child
    that started and succeeded in one tick (one child per tick); restarts after a failure."""

    __slots__ = ()
    name = "AsyncSequence"
    btcpp = Btcpp("AsyncSequence")
    _next = SUCCESS


class AsyncFallback(_MemorySequence):
    """BT.CPP's AsyncFallback: a fallback with memory that answers RUNNING after a child
    that started and failed in one tick."""

    __slots__ = ()
    name = "AsyncFallback"
    btcpp = Btcpp("AsyncFallback")
    _next = FAILURE


class IfThenElse(Processor):
    """BT.CPP's IfThenElse: the first child is the condition; SUCCESS ticks the second,
    FAILURE the third (or answers FAILURE with two children, keeping the condition's
    status: BT.CPP does not reset it then); the branch's status is the answer."""

    __slots__ = ("branch",)
    name = "IfThenElse"
    btcpp = Btcpp("IfThenElse")

    def __init__(self) -> None:
        self.branch = 0

    def check_children(self, n: int) -> None:
        if n not in (2, 3):
            raise ValueError(f"IfThenElse must have either 2 or 3 children, got {n}")

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self.branch = 0
        reset_children(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        if self.branch == 0:
            s = kept_or_tick(children[0], ctx)
            if s is RUNNING:
                return RUNNING
            if s is SUCCESS:
                self.branch = 1
            elif s is FAILURE:
                if len(children) != 3:
                    return FAILURE
                self.branch = 2
            else:
                raise BtScriptError("Something unexpected happened in IfThenElseNode")
        s = children[self.branch].tick(ctx)
        if s is RUNNING:
            return RUNNING
        reset_children(children, ctx)
        self.branch = 0
        return s


class WhileDoElse(Processor):
    """BT.CPP's WhileDoElse: the condition (first child) is ticked every tick; SUCCESS ticks
    the second child (halting the third), FAILURE the third (halting the second) or answers
    FAILURE with two children."""

    __slots__ = ()
    name = "WhileDoElse"
    btcpp = Btcpp("WhileDoElse")

    def check_children(self, n: int) -> None:
        if n not in (2, 3):
            raise ValueError(f"WhileDoElse must have either 2 or 3 children, got {n}")

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        reset_children(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        cond = kept_or_tick(children[0], ctx)
        if cond is RUNNING:
            return RUNNING
        if cond is SUCCESS:
            if len(children) == 3:
                halt_child(children[2], ctx)
            s = children[1].tick(ctx)
        elif cond is FAILURE:
            if len(children) != 3:
                s = FAILURE
            else:
                halt_child(children[1], ctx)
                s = children[2].tick(ctx)
        else:  # BT.CPP answers IDLE here, which its parent refuses
            raise BtScriptError("WhileDoElse: the condition child answered SKIPPED")
        if s is RUNNING:
            return RUNNING
        reset_children(children, ctx)
        return s


def check_string_equality(v1: str, v2: str, enums: Mapping[str, int]) -> bool:
    """BT.CPP 4.8's ``CheckStringEquality`` (Switch): equal as text, else as integers (an
    enum name is its value), else as reals within a float epsilon — each read from the
    longest numeric prefix, as ``std::from_chars`` does."""
    if v1 == v2:
        return True

    def as_int(s: str) -> int | None:
        if s in enums:
            return enums[s]
        try:
            return from_chars_int(s)
        except BtScriptError:
            return None

    a, b = as_int(v1), as_int(v2)
    if a is not None and b is not None and a == b:
        return True
    try:
        return abs(from_chars_double(v1) - from_chars_double(v2)) <= FLOAT_EPS
    except BtScriptError:
        return False


class _Switch(BtcppProcessor):
    """BT.CPP's SwitchN: ticks the child of the first ``case_i`` equal to ``variable``
    (:func:`check_string_equality`), the last child (default) when none is; a running
    child whose case no longer matches is halted."""

    __slots__ = ("running",)
    cases: ClassVar[int]
    running_when_skipped = False  # BT.CPP's Switch never sets itself RUNNING

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.running = -1

    def check_children(self, n: int) -> None:
        if n != self.cases + 1:
            raise ValueError(
                f"Wrong number of children in {self.name}; must be (num_cases + default): "
                f"{self.cases + 1}, got {n}"
            )

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self.running = -1
        reset_children(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        match = self.cases
        variable = self.try_read(ctx, "variable")
        if variable is not None:
            enums = self._scope_state()[1]
            for i in range(self.cases):
                value = self.try_read(ctx, f"case_{i + 1}")
                if value is not None and check_string_equality(variable, value, enums):
                    match = i
                    break
        if self.running != -1 and self.running != match:
            halt_child(children[self.running], ctx)
        s = children[match].tick(ctx)
        if s is SKIPPED:
            self.running = -1
        elif s is RUNNING:
            self.running = match
        else:
            reset_children(children, ctx)
            self.running = -1
        return s


def _switch(n: int) -> type[_Switch]:
    types = {
        "variable": ("string", None),
        **{f"case_{i}": ("string", None) for i in range(1, n + 1)},
    }
    return type(
        f"Switch{n}",
        (_Switch,),
        {
            "__slots__": (),
            "__doc__": f"BT.CPP's Switch{n}: {n} cases and a default (the last child).",
            "__module__": __name__,
            "name": f"Switch{n}",
            "cases": n,
            "port_types": types,
            "arguments": _ports(**types),
            "btcpp": Btcpp(f"Switch{n}", ports={p: p for p in types}),
        },
    )


Switch2, Switch3, Switch4, Switch5, Switch6 = (_switch(n) for n in range(2, 7))


class ParallelAll(BtcppProcessor):
    """BT.CPP's ParallelAll: ticks every child until all finished (a finished child is not
    ticked again); FAILURE when ``max_failures`` of them failed (-1: all), else SUCCESS."""

    __slots__ = ("done", "failures")
    name = "ParallelAll"
    port_types: ClassVar[PortTypes] = {"max_failures": ("int", "1")}
    arguments = _ports(max_failures=("int", "1"))
    btcpp = Btcpp("ParallelAll", ports={"max_failures": "max_failures"})

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.done: set[int] = set()
        self.failures = 0

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self.done.clear()
        self.failures = 0
        reset_children(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        n = len(children)
        m = self.read(ctx, "max_failures")
        threshold = max(n + m + 1, 0) if m < 0 else m
        if n < threshold:
            raise BtScriptError("Number of children is less than threshold. Can never fail.")
        skipped = 0
        for i, c in enumerate(children):
            if i in self.done:
                continue
            s = c.tick(ctx)
            if s is SUCCESS:
                self.done.add(i)
            elif s is FAILURE:
                self.done.add(i)
                self.failures += 1
            elif s is SKIPPED:
                skipped += 1
        if skipped == n:
            return SKIPPED
        if skipped + len(self.done) >= n:
            reset_children(children, ctx)
            self.done.clear()
            status = FAILURE if self.failures >= threshold else SUCCESS
            self.failures = 0
            return status
        return RUNNING


class Parallel(BtcppProcessor):
    """BT.CPP's Parallel with counts no eBT parallel has (``ParallelFs`` is 1/1,
    ``ParallelFfStar`` -1/1): SUCCESS once ``success_count`` children succeeded, FAILURE
    once ``failure_count`` failed or success is out of reach (-1: all children); a finished
    child is not ticked again."""

    __slots__ = ("done", "failures", "successes")
    name = "Parallel"
    port_types: ClassVar[PortTypes] = {
        "success_count": ("int", "-1"),
        "failure_count": ("int", "1"),
    }
    arguments = _ports(success_count=("int", "-1"), failure_count=("int", "1"))
    btcpp = Btcpp(
        "Parallel",
        ports={"success_count": "success_count", "failure_count": "failure_count"},
        form="any other success_count / failure_count (Parallel)",
    )

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.done: set[int] = set()
        self.successes = self.failures = 0

    def _clear(self) -> None:
        self.done.clear()
        self.successes = self.failures = 0

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self._clear()
        reset_children(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        n = len(children)
        s_raw = self.read(ctx, "success_count")
        f_raw = self.read(ctx, "failure_count")
        need = max(n + s_raw + 1, 0) if s_raw < 0 else s_raw
        fail_at = max(n + f_raw + 1, 0) if f_raw < 0 else f_raw
        if n < need:
            raise BtScriptError("Number of children is less than threshold. Can never succeed.")
        if n < fail_at:
            raise BtScriptError("Number of children is less than threshold. Can never fail.")
        skipped = 0
        for i, c in enumerate(children):
            if i not in self.done:
                s = c.tick(ctx)
                if s is SKIPPED:
                    skipped += 1
                elif s is SUCCESS:
                    self.done.add(i)
                    self.successes += 1
                elif s is FAILURE:
                    self.done.add(i)
                    self.failures += 1
            if self.successes >= need or (s_raw < 0 and self.successes + skipped >= need):
                self._clear()
                reset_children(children, ctx)
                return SUCCESS
            if n - self.failures < need or self.failures == fail_at:
                self._clear()
                reset_children(children, ctx)
                return FAILURE
        return SKIPPED if skipped == n else RUNNING

    @classmethod
    def btcpp_accepts(cls, attrs: Mapping[str, str], n_children: int) -> bool:
        return True  # the eBT parallels are asked first (registration order)


class TryCatch(BtcppProcessor):
    """BT.CPP 4.10's TryCatch: the children but the last run as a sequence (the try block);
    when one fails, the last child (the catch block) runs and TryCatch answers FAILURE
    when it finished; SUCCESS when the try block did. ``catch_on_halt``: a halt during the
    try block runs the catch block once."""

    __slots__ = ("catching", "index", "skipped")
    name = "TryCatch"
    port_types: ClassVar[PortTypes] = {"catch_on_halt": ("bool", "false")}
    arguments = _ports(catch_on_halt=("bool", "false"))
    btcpp = Btcpp("TryCatch", ports={"catch_on_halt": "catch_on_halt"})

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.index = self.skipped = 0
        self.catching = False

    def check_children(self, n: int) -> None:
        if n < 2:
            raise ValueError(f"TryCatch requires at least 2 children, got {n}")

    def reset(self) -> None:
        self.skipped = 0
        self.catching = False

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        if self.try_read(ctx, "catch_on_halt") and not self.catching:
            for c in children[:-1]:
                halt_child(c, ctx)
            if children[-1].tick(ctx) is RUNNING:
                halt_child(children[-1], ctx)
        self.index = self.skipped = 0
        self.catching = False
        reset_children(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        if not self.catching:
            tries = len(children) - 1
            while self.index < tries:
                s = children[self.index].tick(ctx)
                if s is RUNNING:
                    return RUNNING
                if s is FAILURE:
                    reset_children(children, ctx)
                    self.index = 0
                    self.catching = True
                    break
                self.index += 1
                if s is SKIPPED:
                    self.skipped += 1
            else:
                every = self.skipped == tries
                reset_children(children, ctx)
                self.index = self.skipped = 0
                return SKIPPED if every else SUCCESS
        s = children[-1].tick(ctx)
        if s is RUNNING:
            return RUNNING
        reset_children(children, ctx)
        self.index = 0
        self.catching = False
        return FAILURE


CONTROLS: tuple[type[Processor], ...] = (
    SequenceWithMemory,
    AsyncSequence,
    AsyncFallback,
    IfThenElse,
    WhileDoElse,
    Switch2,
    Switch3,
    Switch4,
    Switch5,
    Switch6,
    ParallelAll,
    Parallel,
    TryCatch,
)
