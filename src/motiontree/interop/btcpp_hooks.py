"""BehaviorTree.CPP's pre- and post-condition scripts of a node (the attributes ``_failureIf``
``_successIf`` ``_skipIf`` ``_while`` ``_onSuccess`` ``_onFailure`` ``_post`` ``_onHalted``),
with BT.CPP's timing (``TreeNode::executeTick``, ``checkPreConditions``,
``checkPostConditions``, ``haltNode``; docs/interop.md "Scripts"):

* before the node ticks, when it is not RUNNING: ``_failureIf`` true answers FAILURE,
  ``_successIf`` true SUCCESS, ``_skipIf`` true SKIPPED, ``_while`` false SKIPPED — checked
  in this order, the first that applies decides and the node is not ticked;
* while it is RUNNING only ``_while`` is checked: false halts the node and answers SKIPPED;
* when it finishes (also through ``_failureIf`` / ``_successIf``): ``_onSuccess`` or
  ``_onFailure``, then ``_post``; never after SKIPPED or RUNNING;
* when it is halted: ``_onHalted``, after its children were halted.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from motiontree.interop.btcpp_ids import SCRIPT_ATTRS, SCRIPT_POST, SCRIPT_PRE
from motiontree.interop.btcpp_script import Script, ScriptEnv
from motiontree.tree.status import FAILURE, RUNNING, SKIPPED, SUCCESS, Status

if TYPE_CHECKING:
    from motiontree.tree import Node, TickContext

PRE, POST, ATTRS = SCRIPT_PRE, SCRIPT_POST, SCRIPT_ATTRS


@dataclass
class BtcppHooks:
    """The scripts of one node (a :class:`~motiontree.tree.node.TickHooks`), by attribute."""

    scripts: dict[str, Script]
    enums: Mapping[str, int] = field(default_factory=dict)
    outer: BtcppHooks | None = None
    """The scripts of the ``<SubTree>`` element this node is the root of: BT.CPP checks
    them first (the SubTree node is the parent) and runs its post scripts last."""

    def texts(self) -> dict[str, str]:
        """The attributes as written (for the export)."""
        return {a: s.text for a, s in self.scripts.items()}

    def _env(self, ctx: TickContext) -> ScriptEnv:
        return ScriptEnv(ctx.blackboard, self.enums)

    def before(self, node: Node, ctx: TickContext) -> Status | None:
        if self.outer is not None:
            got = self.outer.before(node, ctx)
            if got is not None:
                return got
        s = self.scripts
        if s.keys().isdisjoint(PRE):
            return None
        env = self._env(ctx)
        if node.status is not RUNNING:  # BT.CPP: IDLE (a skipped node stays IDLE)
            for attr, answer in (
                ("_failureIf", FAILURE),
                ("_successIf", SUCCESS),
                ("_skipIf", SKIPPED),
            ):
                if attr in s and s[attr].holds(env):
                    return answer
            if "_while" in s and not s["_while"].holds(env):
                return SKIPPED
        elif "_while" in s and not s["_while"].holds(env):
            node.halt(ctx)
            return SKIPPED
        return None

    def after(self, node: Node, ctx: TickContext, status: Status) -> None:
        s = self.scripts
        if s:
            env = self._env(ctx)
            if status is SUCCESS and "_onSuccess" in s:
                s["_onSuccess"].run(env)
            elif status is FAILURE and "_onFailure" in s:
                s["_onFailure"].run(env)
            if "_post" in s:
                s["_post"].run(env)
        if self.outer is not None:
            self.outer.after(node, ctx, status)

    def halted(self, node: Node, ctx: TickContext) -> None:
        if "_onHalted" in self.scripts:
            self.scripts["_onHalted"].run(self._env(ctx))
        if self.outer is not None:
            self.outer.halted(node, ctx)


def hooks_texts(node: Any) -> dict[str, str]:
    """The script attributes of ``node`` (empty when it has none)."""
    hooks = getattr(node, "hooks", None)
    return hooks.texts() if isinstance(hooks, BtcppHooks) else {}
