"""BehaviorTree.CPP's built-in decorators that motiontree's own do not cover, each one class
ticking as BT.CPP 4.8's (docs/interop.md "BT.CPP's own nodes" lists them with their tests):
``ForceFailure``, ``KeepRunningUntilFailure``, ``RunOnce``, ``Precondition``, ``Delay``,
``LoopInt`` / ``LoopDouble`` / ``LoopString`` / ``LoopBool``, and ``RetryUntilSuccessful`` /
``Repeat`` where the eBT decorators cannot say it (``-1``: forever; a count read from the
blackboard). ``Delay`` counts the tick clock, where BT.CPP's counts wall time.
"""

from __future__ import annotations

from collections.abc import Mapping
from collections.abc import Sequence as Seq
from typing import TYPE_CHECKING, Any, ClassVar

from motiontree.interop.btcpp_controls import BtcppProcessor, _ports, halt_child
from motiontree.interop.btcpp_runtime import PortTypes, pointer
from motiontree.interop.btcpp_script import Script
from motiontree.interop.btcpp_values import BtScriptError, parse_string
from motiontree.tree.processor import Btcpp, Processor
from motiontree.tree.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status

if TYPE_CHECKING:
    from motiontree.tree import Node, TickContext


class _BtDecorator(BtcppProcessor):
    __slots__ = ()
    is_decorator = True

    def check_children(self, n: int) -> None:
        if n != 1:
            raise ValueError(f"{self.name} is a decorator: exactly one child, got {n}")

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        halt_child(children[0], ctx)


class ForceFailure(_BtDecorator):
    """BT.CPP's ForceFailure: FAILURE when the child finished (either way), else its status."""

    __slots__ = ()
    name = "ForceFailure"
    btcpp = Btcpp("ForceFailure")

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        if s is SUCCESS or s is FAILURE:
            children[0].forget()
            return FAILURE
        return s


class KeepRunningUntilFailure(_BtDecorator):
    """BT.CPP's KeepRunningUntilFailure: RUNNING while the child succeeds (restarted on the
    next tick), FAILURE when it fails."""

    __slots__ = ()
    name = "KeepRunningUntilFailure"
    btcpp = Btcpp("KeepRunningUntilFailure")

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        if s is SUCCESS:
            children[0].forget()
            return RUNNING
        if s is FAILURE:
            children[0].forget()
        return s


class RunOnce(_BtDecorator):
    """BT.CPP's RunOnce: ticks the child until it finished once; afterwards SKIPPED
    (``then_skip`` true, the default) or the status it finished with."""

    __slots__ = ("done",)
    name = "RunOnce"
    port_types: ClassVar[PortTypes] = {"then_skip": ("bool", "true")}
    arguments = _ports(then_skip=("bool", "true"))
    btcpp = Btcpp("RunOnce", ports={"then_skip": "then_skip"})
    running_when_skipped = False

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.done: Status | None = None

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        if self.done is not None:
            return SKIPPED if self.read(ctx, "then_skip") else self.done
        s = children[0].tick(ctx)
        if s is SUCCESS or s is FAILURE:
            self.done = s
            children[0].forget()
        return s


class Precondition(_BtDecorator):
    """BT.CPP's Precondition: the script ``if`` decides whether the child is ticked (not
    checked again while the child runs); when false the answer is ``else`` (FAILURE)."""

    __slots__ = ("_if", "running")
    name = "Precondition"
    port_types: ClassVar[PortTypes] = {"if": ("string", None), "else": ("NodeStatus", "FAILURE")}
    arguments = _ports(**{"if": ("string", None), "else": ("NodeStatus", "FAILURE")})
    btcpp = Btcpp("Precondition", ports={"if": "if", "else": "else"})
    required_ports = ("if",)
    running_when_skipped = False

    def __init__(self, **texts: Any) -> None:  # ``if`` / ``else``: keys, never keywords
        self.running = False
        self._if: Script | None = None
        super().__init__(**texts)  # prepare(): ``if`` parsed once

    def prepare(self) -> None:
        text = self.texts["if"]
        self._if = self.script(text) if pointer(text) is None else None

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        script = self._if if self._if is not None else self.script(self.read(ctx, "if"))
        if not self.running and not script.holds(self.env(ctx)):
            return Status(self.read(ctx, "else"))
        s = children[0].tick(ctx)
        self.running = s is RUNNING
        if s is SUCCESS or s is FAILURE:
            children[0].forget()
        return s

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self.running = False
        super().halted(children, ctx)

    def reset(self) -> None:
        self.running = False


class Delay(_BtDecorator):
    """BT.CPP's Delay: RUNNING for ``delay_msec`` milliseconds of the tick clock (BT.CPP:
    of wall time, on a timer) after it started, then ticks the child until it finished."""

    __slots__ = ("until",)
    name = "Delay"
    port_types: ClassVar[PortTypes] = {"delay_msec": ("unsigned", None)}
    arguments = _ports(delay_msec=("unsigned", None))
    btcpp = Btcpp("Delay", ports={"delay_msec": "delay_msec"})
    required_ports = ("delay_msec",)

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.until: float | None = None

    def reset(self) -> None:
        self.until = None

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self.until = None
        super().halted(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        if self.until is None:
            self.until = ctx.now + self.read(ctx, "delay_msec") / 1000.0
            return RUNNING
        if ctx.now < self.until:
            return RUNNING
        s = children[0].tick(ctx)
        if s is SUCCESS or s is FAILURE:
            self.until = None
            children[0].forget()
        return s


class _Loop(_BtDecorator):
    """BT.CPP's LoopT: per activation, pops the next item of ``queue`` (a literal ``a;b;c``
    or an entry holding a list), writes it to ``value`` and ticks the child with it;
    RUNNING after each item, FAILURE when the child fails, ``if_empty`` (SUCCESS) when no
    item is left."""

    __slots__ = ("child_running", "queue")
    item: ClassVar[str]

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.queue: list[Any] | None = None
        self.child_running = False

    def reset(self) -> None:
        self.queue = None
        self.child_running = False

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self.reset()
        super().halted(children, ctx)

    def _pop(self, ctx: TickContext) -> tuple[bool, Any]:
        """The next item, if any. A literal queue is copied at each activation; an entry
        is the queue itself (a text in it is read as one, as BT.CPP converts it), popped
        in place, so the next activation goes on where this one stopped."""
        text = self.texts.get("queue", "")
        name = pointer(text, "queue")
        if name is None:
            if self.queue is None:
                self.queue = [parse_string(t, self.item) for t in text.split(";") if t != ""]
            return (True, self.queue.pop(0)) if self.queue else (False, None)
        key = self.key(name)
        board = ctx.blackboard
        got = board.data.get(key) if key in board else None
        if got is None:
            raise BtScriptError("Any::cast failed because it is empty")
        if isinstance(got, str):
            if board.types.get(key) == "str":  # a typed string entry is no queue (BT.CPP)
                raise BtScriptError(
                    "[Any::convert]: no known safe conversion between [std::string] and a queue"
                )
            got = [parse_string(t, self.item) for t in got.split(";") if t != ""]
        if not isinstance(got, list):
            raise BtScriptError(f"the entry [{name}] holds no queue")
        if not got:
            board.write(key, got)
            return False, None
        board.write(key, got[1:])
        return True, got[0]

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        popped = False
        value: Any = None
        if not self.child_running:
            popped, value = self._pop(ctx)
        if not popped and not self.child_running:
            return Status(self.read(ctx, "if_empty"))
        if popped:
            out = self.texts.get("value")
            name = pointer(out, "value") if out is not None else None
            if name is not None:
                key = self.key(name)
                if key not in ctx.blackboard:
                    ctx.blackboard.declare(key, "any")
                ctx.blackboard.write(key, value)
        s = children[0].tick(ctx)
        self.child_running = s is RUNNING
        if s is SUCCESS or s is FAILURE:
            children[0].forget()
        if s is FAILURE:
            return FAILURE
        return RUNNING if s is not SKIPPED else SKIPPED


def _loop(suffix: str, item: str) -> type[_Loop]:
    types: PortTypes = {
        "queue": ("string", None),
        "value": ("string", None),
        "if_empty": ("NodeStatus", "SUCCESS"),
    }
    return type(
        f"Loop{suffix}",
        (_Loop,),
        {
            "__slots__": (),
            "__doc__": f"BT.CPP's Loop{suffix} (see the base class).",
            "__module__": __name__,
            "name": f"Loop{suffix}",
            "item": item,
            "port_types": types,
            "required_ports": ("queue",),
            "arguments": _ports(**types),
            "btcpp": Btcpp(f"Loop{suffix}", ports={p: p for p in types}),
        },
    )


LoopInt, LoopDouble, LoopString, LoopBool = (
    _loop("Int", "int64"),
    _loop("Double", "double"),
    _loop("String", "string"),
    _loop("Bool", "bool"),
)


class _Again(_BtDecorator):
    """BT.CPP's RetryUntilSuccessful / Repeat: the child is run again (in the same tick
    when it was RUNNING before; on the next tick, RUNNING meanwhile, when it started and
    finished in one tick) while it answers ``_again`` and runs are left (``-1``: no limit)."""

    __slots__ = ("count",)
    port: ClassVar[str]
    _again: ClassVar[Status]

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.count = 0

    def reset(self) -> None:
        self.count = 0

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self.count = 0
        super().halted(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        child = children[0]
        n = self.read(ctx, self.port)
        while n == -1 or self.count < n:
            fresh = child.status is IDLE
            s = child.tick(ctx)
            if s is RUNNING or s is SKIPPED:
                if s is SKIPPED:
                    child.forget()
                return s
            child.forget()
            if s is not self._again:
                self.count = 0
                return s
            self.count += 1
            n = self.read(ctx, self.port)
            if fresh and (n == -1 or self.count < n):
                return RUNNING  # BT.CPP wakes the tree up: one run per tick
        self.count = 0
        return self._again


class RetryUntilSuccessful(_Again):
    """BT.CPP's RetryUntilSuccessful, ``num_attempts="-1"`` (forever) and a count on the
    blackboard included (see the base class)."""

    __slots__ = ()
    name = "RetryUntilSuccessful"
    port = "num_attempts"
    port_types: ClassVar[PortTypes] = {"num_attempts": ("int", None)}
    arguments = _ports(num_attempts=("int", None))
    btcpp = Btcpp("RetryUntilSuccessful", ports={"num_attempts": "num_attempts"})
    required_ports = ("num_attempts",)
    _again = FAILURE


class RepeatBtcpp(_Again):
    """BT.CPP's Repeat, ``num_cycles="-1"`` (forever) and a count on the blackboard
    included (see :class:`_Again`)."""

    __slots__ = ()
    name = "RepeatBtcpp"
    port = "num_cycles"
    port_types: ClassVar[PortTypes] = {"num_cycles": ("int", None)}
    arguments = _ports(num_cycles=("int", None))
    btcpp = Btcpp("Repeat", ports={"num_cycles": "num_cycles"})
    required_ports = ("num_cycles",)
    _again = SUCCESS


class TimeoutBtcpp(_BtDecorator):
    """BT.CPP's Timeout with ``msec`` on the blackboard: FAILURE (the child halted) once
    ``msec`` milliseconds of the tick clock passed since it started (BT.CPP: wall time)."""

    __slots__ = ("start",)
    name = "TimeoutBtcpp"
    port_types: ClassVar[PortTypes] = {"msec": ("unsigned", None)}
    arguments = _ports(msec=("unsigned", None))
    btcpp = Btcpp("Timeout", ports={"msec": "msec"})
    required_ports = ("msec",)

    def __init__(self, **texts: Any) -> None:
        super().__init__(**texts)
        self.start: float | None = None

    @classmethod
    def btcpp_accepts(cls, attrs: Mapping[str, str], n_children: int) -> bool:
        return pointer(attrs.get("msec", ""), "msec") is not None

    def reset(self) -> None:
        self.start = None

    def halted(self, children: Seq[Node], ctx: TickContext) -> None:
        self.start = None
        super().halted(children, ctx)

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        if self.start is None:
            self.start = ctx.now
        if ctx.now - self.start >= self.read(ctx, "msec") / 1000.0:
            halt_child(children[0], ctx)
            self.start = None
            return FAILURE
        s = children[0].tick(ctx)
        if s is SUCCESS or s is FAILURE:
            children[0].forget()
            self.start = None
        return s


DECORATORS: tuple[type[Processor], ...] = (
    ForceFailure,
    KeepRunningUntilFailure,
    RunOnce,
    Precondition,
    Delay,
    LoopInt,
    LoopDouble,
    LoopString,
    LoopBool,
    RetryUntilSuccessful,
    RepeatBtcpp,
    TimeoutBtcpp,
)
"""BT.CPP's decorators motiontree imports besides its own (Inverter, ForceSuccess, Retry,
Repeat, Timeout)."""
