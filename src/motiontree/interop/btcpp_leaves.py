"""BehaviorTree.CPP's built-in leaves as motiontree primitives, ticking as BT.CPP 4.8's do:
``AlwaysSuccess``, ``AlwaysFailure``, ``Script``, ``ScriptCondition``, ``SetBlackboard``,
``UnsetBlackboard`` and ``Sleep`` (on the tick clock, where BT.CPP's runs on wall time).

They have no eBT meaning (no motion, no world condition); they exist so that a BT.CPP file
runs here as it runs in BT.CPP (docs/interop.md, "BT.CPP's own nodes"). Their ports are
params holding the port's text as written (``{key}`` included: BT.CPP reads it when the
node ticks), exported back verbatim.
"""

from __future__ import annotations

from typing import Any, ClassVar

from motiontree.interop import btcpp_script
from motiontree.interop.btcpp_runtime import PortTypes, Scoped, pointer
from motiontree.interop.btcpp_values import EMPTY, STRONG, BtScriptError, parse_string, to_bool
from motiontree.tree import ParamSpec, Primitive, Status, TickContext


class BtcppLeaf(Scoped, Primitive):
    """A BT.CPP built-in leaf: its ports are private literal params (never blackboard
    keys of their own), read the BT.CPP way when it ticks."""

    btcpp_raw: ClassVar[bool] = True
    """Its params are port texts, exported as they are."""
    btcpp_stateful: ClassVar[bool] = False
    """A BT.CPP StatefulActionNode: ticked again while it keeps a finished status (not
    reset by its parent) it answers that status without running."""
    btcpp_kind: ClassVar[str] = "Action"

    def __init__(self, name: str | None = None, **kw: Any) -> None:
        params = dict(kw.pop("params", None) or {})
        for spec in type(self).params:  # a port not written stays unset, bound to nothing
            params.setdefault(spec.name, None)
        super().__init__(name, params=params, **kw)
        for port, text in params.items():
            if text is not None and not isinstance(text, str):
                raise ValueError(f"{type(self).__name__} port {port} must be text, got {text!r}")
        self.prepare()

    def ports_text(self) -> dict[str, str]:
        return {k: v for k, v in self.consts.items() if isinstance(v, str)}


def _port(name: str, description: str, required: bool = False) -> ParamSpec:
    return ParamSpec(name, "str", required=required, description=description)


class AlwaysSuccess(BtcppLeaf):
    """BT.CPP's AlwaysSuccess: SUCCESS."""

    def on_tick(self, ctx: TickContext) -> Status:
        return Status.SUCCESS


class AlwaysFailure(BtcppLeaf):
    """BT.CPP's AlwaysFailure: FAILURE."""

    def on_tick(self, ctx: TickContext) -> Status:
        return Status.FAILURE


class _Scripted(BtcppLeaf):
    params = (_port("code", "the script", required=True),)
    port_types: ClassVar[PortTypes] = {"code": ("string", None)}
    _script: btcpp_script.Script | None = None

    def prepare(self) -> None:
        code = self.consts.get("code")
        if isinstance(code, str) and pointer(code) is None:
            self._script = self.script(code)  # ScriptSyntaxError: refused when loaded

    def _run(self, ctx: TickContext) -> Any:
        script = self._script
        if script is None:  # code="{key}": the script is the entry's text, read now
            script = self.script(self.read(ctx, "code"))
        return script.run(self.env(ctx))


class Script(_Scripted):
    """BT.CPP's Script: runs ``code`` (docs/interop.md, "Scripts"); SUCCESS."""

    def on_tick(self, ctx: TickContext) -> Status:
        self._run(ctx)
        return Status.SUCCESS


class ScriptCondition(_Scripted):
    """BT.CPP's ScriptCondition: SUCCESS when ``code`` is true, FAILURE when false."""

    btcpp_kind = "Condition"

    def on_tick(self, ctx: TickContext) -> Status:
        return Status.SUCCESS if to_bool(self._run(ctx)) else Status.FAILURE


class SetBlackboard(BtcppLeaf):
    """BT.CPP's SetBlackboard: writes ``value`` (a text, or the entry ``{key}`` names)
    into the entry ``output_key``; SUCCESS (FAILURE when the value is empty)."""

    params = (
        _port("value", "the text to write, or {key} of the entry to copy", required=True),
        _port("output_key", "the entry written", required=True),
    )
    port_types: ClassVar[PortTypes] = {"value": ("any", None), "output_key": ("string", None)}

    def on_tick(self, ctx: TickContext) -> Status:
        board = ctx.blackboard
        name = self.read(ctx, "output_key")
        dst = self.key(name)
        text = self.ports_text().get("value")
        if text is None:
            raise BtScriptError("Missing port [value]")
        src_name = pointer(text)
        if src_name is not None:
            src = self.key(src_name)
            if src not in board:
                raise BtScriptError("Can't find the port referred by [value]")
            if dst not in board:
                board.declare(dst, board.types.get(src, "any"))
            value: Any = board.data[src]
        else:
            value = text
        if value is None or value is EMPTY:
            return Status.FAILURE
        if dst in board:
            strong = STRONG.get(board.types.get(dst, "any"))
            if strong is not None and strong != "string" and isinstance(value, str):
                value = parse_string(value, strong)
        else:
            board.declare(dst, "any")
        board.write(dst, value)
        return Status.SUCCESS


class UnsetBlackboard(BtcppLeaf):
    """BT.CPP's UnsetBlackboard: removes the entry ``key`` of the node's own scope (an
    entry a SubTree remaps to its parent is left alone, as in BT.CPP); SUCCESS."""

    params = (_port("key", "the entry removed", required=True),)
    port_types: ClassVar[PortTypes] = {"key": ("string", None)}

    def on_tick(self, ctx: TickContext) -> Status:
        name = self.read(ctx, "key")
        scope = self._scope_state()[0]
        if scope.owns(name):
            ctx.blackboard.unset(scope.key(name))
        return Status.SUCCESS


class Sleep(BtcppLeaf):
    """BT.CPP's Sleep: RUNNING until ``msec`` milliseconds of the tick clock passed since
    it started (BT.CPP: of wall time, woken up by a timer); SUCCESS at once for 0."""

    params = (_port("msec", "milliseconds (unsigned)", required=True),)
    port_types: ClassVar[PortTypes] = {"msec": ("unsigned", None)}
    btcpp_stateful = True
    _until: float = 0.0

    def on_start(self, ctx: TickContext) -> None:
        self._until = ctx.now + self.read(ctx, "msec") / 1000.0
        self._first = True

    def on_tick(self, ctx: TickContext) -> Status:
        if self._first:  # onStart: RUNNING unless msec is 0
            self._first = False
            return Status.SUCCESS if self._until <= ctx.now else Status.RUNNING
        return Status.SUCCESS if ctx.now >= self._until else Status.RUNNING


LEAVES: tuple[type[BtcppLeaf], ...] = (
    AlwaysSuccess,
    AlwaysFailure,
    Script,
    ScriptCondition,
    SetBlackboard,
    UnsetBlackboard,
    Sleep,
)
"""BT.CPP's built-in leaves motiontree imports (registered under their class names)."""
