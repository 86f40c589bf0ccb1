"""What BehaviorTree.CPP's built-in nodes share in motiontree: their ports as BT.CPP reads
them (``TreeNode::getInput`` — a literal text parsed by the port's type, or a ``{key}``
entry of the node's blackboard scope, cast to it) and the scope the importer gives them."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, ClassVar

from motiontree.interop.btcpp_scope import ROOT, Scope
from motiontree.interop.btcpp_script import Script, ScriptEnv, parse_script
from motiontree.interop.btcpp_values import EMPTY, BtScriptError, cast_to, parse_string

if TYPE_CHECKING:
    from motiontree.tree import TickContext

PortTypes = Mapping[str, tuple[str, str | None]]
"""Port name -> (BT.CPP type, default text or None)."""


def pointer(text: str, port: str = "") -> str | None:
    """The name inside ``{name}`` (``{=}``: the port's own), else None (BT.CPP's
    ``isBlackboardPointer``: spaces around the braces are allowed)."""
    t = text.strip(" ")
    if len(t) >= 3 and t[0] == "{" and t[-1] == "}":
        name = t[1:-1]
        return port if name == "=" and port else name
    return None


class Scoped:
    """A BT.CPP built-in node (a leaf or a processor) that reads its ports at run time.

    ``ports_text`` are its ports as written in the XML; :meth:`btcpp_scope` (the importer
    calls it) gives the blackboard scope its ``{key}`` names and scripts resolve in and the
    application's scripting enums; built elsewhere (a tree file) it is the root scope."""

    #: port name -> (BT.CPP type, default text or None)
    port_types: ClassVar[PortTypes] = {}

    _bt: tuple[Scope, Mapping[str, int]] | None = None

    def _scope_state(self) -> tuple[Scope, Mapping[str, int]]:
        st = self._bt
        return st if st is not None else (ROOT, {})

    def btcpp_scope(self, scope: Scope, enums: Mapping[str, int]) -> None:
        changed = scope is not self._scope_state()[0]
        self._bt = (scope, dict(enums))
        if changed:  # its scripts name the keys of another scope: parse them again
            self.prepare()

    def prepare(self) -> None:
        """Parse what can be parsed before the first tick (scripts): a
        :class:`~motiontree.interop.btcpp_script.ScriptSyntaxError` refuses the node."""

    def ports_text(self) -> dict[str, str]:
        raise NotImplementedError

    def keys_named(self) -> set[str]:
        """The blackboard keys its ``{key}`` ports name (declared when imported)."""
        out = set()
        for port, text in self.ports_text().items():
            name = pointer(text, port)
            if name is not None:
                out.add(self.key(name))
        return out

    def key(self, name: str) -> str:
        return self._scope_state()[0].key(name)

    def script(self, text: str) -> Script:
        return parse_script(text, self._scope_state()[0].key)

    def env(self, ctx: TickContext) -> ScriptEnv:
        return ScriptEnv(ctx.blackboard, self._scope_state()[1])

    def read(self, ctx: TickContext, port: str) -> Any:
        """``getInput<T>(port)``; :class:`BtScriptError` when it fails (BT.CPP's node then
        throws "Missing parameter")."""
        got = self.try_read(ctx, port)
        if got is None:
            raise BtScriptError(f"Missing parameter [{port}]")
        return got

    def try_read(self, ctx: TickContext, port: str) -> Any:
        """``getInput<T>(port)``, or None where BT.CPP's returns an error."""
        strong, default = self.port_types[port]
        text = self.ports_text().get(port)
        if text is None:
            text = default
        if text is None:
            return None
        name = pointer(text, port)
        if name is None:
            try:
                return parse_string(text, strong)
            except BtScriptError:
                return None
        key = self.key(name)
        board = ctx.blackboard
        if key not in board:
            return None
        value = board.data[key]
        if value is None or value is EMPTY:
            return None
        try:
            return cast_to(value, strong)
        except BtScriptError:
            return None
