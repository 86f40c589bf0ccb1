"""Compound skills (S) and abstract procedures (P)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from motiontree.tree.context import ConditionLike, TickContext
from motiontree.tree.node import Node
from motiontree.tree.params import ParamSpec
from motiontree.tree.processor import Processor
from motiontree.tree.status import FAILURE, RUNNING, SKIPPED, Status


class Skill(Node):
    """A compound skill: params, pre/post/hold conditions, a processor and children.

    Without params or conditions it is just a processor node (the paper's "compound skills
    can boil down to nodes containing only a processor"). Example::

        Skill("Branch1", Selector(), children=[done, push, align])
    """

    __slots__ = ("_arg_keys", "arg_refs", "arg_values", "processor")

    def __init__(
        self,
        name: str,
        processor: Processor,
        *,
        children: Sequence[Node] = (),
        params: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
        pre: Sequence[ConditionLike] = (),
        post: Sequence[ConditionLike] = (),
        hold: Sequence[ConditionLike] = (),
        specs: Sequence[ParamSpec] = (),
        skill_type: str | None = None,
    ) -> None:
        super().__init__(
            name,
            params=params,
            remap=remap,
            pre=pre,
            post=post,
            hold=hold,
            specs=specs,
            skill_type=skill_type,
            children=children,
        )
        self.processor = processor
        processor.check_children(len(self.children))
        self.arg_values: dict[str, Any] = {}
        """Literal processor arguments (with :attr:`arg_refs`: set again at activation)."""
        self.arg_refs: dict[str, str] = {}
        """Processor arguments written as ``$param``: argument -> param name, read from
        the blackboard and handed to ``processor.configure`` at every activation."""
        self._arg_keys: dict[str, str] = {}

    def bind(self, ctx: TickContext) -> None:
        super().bind(ctx)
        self._arg_keys = {a: self._scope.get(n, n) for a, n in self.arg_refs.items()}

    @property
    def kind(self) -> str:
        return "decorator" if self.processor.is_decorator else "skill"

    @property
    def processor_name(self) -> str | None:
        return self.processor.name

    def _start(self, ctx: TickContext) -> None:
        if self._arg_keys:  # arguments bound to $params: their values now (validated)
            data = ctx.data
            self.processor.configure(
                **self.arg_values, **{a: data.get(k) for a, k in self._arg_keys.items()}
            )
        self.processor.reset()

    def _body(self, ctx: TickContext) -> Status:
        return self.processor.tick(self.children, ctx)

    def _end(self, ctx: TickContext, preempted: bool) -> None:
        if preempted:
            self.processor.halted(self.children, ctx)

    def _skipped(self, ctx: TickContext, old: Status) -> Status:
        # BT.CPP's control nodes and decorators set RUNNING before ticking their children
        # and keep it when they answer SKIPPED: the parent halts them later (its _onHalted
        # runs then); Processor.running_when_skipped says which
        if self.processor.running_when_skipped:
            self._set(ctx, old, RUNNING)
        return SKIPPED


class Procedure(Node):
    """An abstract procedure (P): at activation it expands to the first implementation
    (in the given order, deterministic) whose pre-conditions hold, then ticks that one until
    it finishes. FAILURE when no implementation's pre-conditions hold."""

    __slots__ = ("chosen",)

    @property
    def kind(self) -> str:
        return "procedure"

    def __init__(self, name: str, implementations: Sequence[Node], **kw: Any) -> None:
        super().__init__(name, children=implementations, **kw)
        self.chosen: Node | None = None

    def _start(self, ctx: TickContext) -> None:
        self.chosen = None
        for impl in self.children:
            if impl.check_pre(ctx):
                self.chosen = impl
                return

    def _body(self, ctx: TickContext) -> Status:
        if self.chosen is None:
            return FAILURE
        return self.chosen.tick(ctx)

    def _end(self, ctx: TickContext, preempted: bool) -> None:
        if preempted and self.chosen is not None:
            self.chosen.halt(ctx)
