"""eBT nodes: the shared skill machinery (params, pre/post/hold conditions, activation).

The tick of every node follows §III-B/C of the paper::

    pull params from the blackboard
    if the node is not RUNNING (activation): check pre-conditions  -> FAILURE if false
    elif running: check hold conditions -> preempt the body, FAILURE if false
    tick the body (primitive function or processor over the children)
    on SUCCESS check post-conditions -> FAILURE if false
    push params back to the blackboard (primitives) / re-sync them (compound skills)
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol

from motiontree.tree.context import ConditionLike, NodeConditionContext, TickContext
from motiontree.tree.errors import (
    BlackboardKeyError,
    BlackboardTypeError,
    SkillExecutionError,
    TreeError,
)
from motiontree.tree.params import Checker, ParamSpec
from motiontree.tree.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status

Link = tuple[str, str, Checker]


class TickHooks(Protocol):
    """What runs around a node's tick besides its own conditions: BehaviorTree.CPP's
    pre- and post-condition scripts (``_skipIf`` ... ``_post``; the implementation and its
    rules are in :mod:`motiontree.interop.btcpp_hooks`, docs/interop.md "Scripts").

    ``before`` runs first in every tick: None lets the node tick, a status replaces the
    tick (``SKIPPED``: the node keeps its status; ``SUCCESS`` / ``FAILURE``: it finishes
    without ticking its body). It may halt the node (``node.halt(ctx)``, BT.CPP's
    ``_while`` turning false while running). ``after`` runs when the node finished
    (SUCCESS or FAILURE, its own conditions and pushes done), ``halted`` after the node
    was halted."""

    def before(self, node: Node, ctx: TickContext) -> Status | None: ...

    def after(self, node: Node, ctx: TickContext, status: Status) -> None: ...

    def halted(self, node: Node, ctx: TickContext) -> None: ...


def noop_hook(fn: Any) -> Any:
    """Mark a lifecycle hook that does nothing: the tick skips calling it (a call per node
    per tick is a third of the cost of a 1,000-leaf Sequence, benchmarks/tick.py). A
    subclass that overrides the hook is called as always."""
    fn.noop = True
    return fn


@dataclass(frozen=True, slots=True)
class Ref:
    """``$name`` inside a param value (a mapping or list): the value of the param ``name``
    in scope, read from the blackboard each time the node ticks.

    Example (a tree file's ``fields: {c_F3: $press_n}``)::

        ConfigMotion("Press", params={"fields": {"c_F3": Ref("press_n")}})
    """

    name: str


def find_refs(v: Any) -> list[Ref]:
    """Every :class:`Ref` inside ``v`` (mappings, lists and tuples are searched)."""
    if isinstance(v, Ref):
        return [v]
    if isinstance(v, dict):
        return [r for x in v.values() for r in find_refs(x)]
    if isinstance(v, list | tuple):
        return [r for x in v for r in find_refs(x)]
    return []


def _substitute(v: Any, found: Mapping[str, Any]) -> Any:
    if isinstance(v, Ref):
        return found[v.name]
    if isinstance(v, dict):
        return {k: _substitute(x, found) for k, x in v.items()}
    if isinstance(v, list):
        return [_substitute(x, found) for x in v]
    if isinstance(v, tuple):
        return tuple(_substitute(x, found) for x in v)
    return v


class _Template:
    """A param value holding :class:`Ref`s, rebuilt when a referenced value changes."""

    __slots__ = ("keys", "last", "local", "names", "template")

    def __init__(self, local: str, template: Any, names: tuple[str, ...], keys: tuple[str, ...]):
        self.local = local
        self.template = template
        self.names = names
        self.keys = keys
        self.last: tuple[Any, ...] | None = None

    def value(self, data: Mapping[str, Any], current: Any) -> Any:
        now = tuple(data.get(k) for k in self.keys)
        last = self.last
        if last is not None and all(a is b for a, b in zip(now, last, strict=True)):
            return current  # unchanged inputs: the same object (primitives cache on identity)
        self.last = now
        return _substitute(self.template, dict(zip(self.names, now, strict=True)))


class Node:
    """Base of all eBT nodes. Users subclass :class:`~motiontree.tree.primitive.Primitive`
    or build :class:`Skill`/:class:`Procedure` nodes; they do not subclass Node directly."""

    __slots__ = (
        "_calls_end",
        "_calls_start",
        "_cond_ctx",
        "_links",
        "_out",
        "_scope",
        "_templates",
        "_writes",
        "children",
        "consts",
        "hold",
        "hooks",
        "name",
        "parent",
        "path",
        "post",
        "pre",
        "remap",
        "skill_type",
        "specs",
        "status",
        "values",
    )

    #: primitives push their params after the tick; compound nodes only re-read them
    pushes: ClassVar[bool] = False

    def __init__(
        self,
        name: str,
        *,
        params: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
        pre: Sequence[ConditionLike] = (),
        post: Sequence[ConditionLike] = (),
        hold: Sequence[ConditionLike] = (),
        specs: Sequence[ParamSpec] = (),
        skill_type: str | None = None,
        children: Sequence[Node] = (),
    ) -> None:
        self.name = name
        self.path = name
        self.parent: Node | None = None
        self.children: list[Node] = list(children)
        self.status: Status = IDLE
        self.specs: dict[str, ParamSpec] = {s.name: s for s in specs}
        self.consts: dict[str, Any] = dict(params or {})
        self.remap: dict[str, str] = dict(remap or {})
        self.pre = tuple(pre)
        self.post = tuple(post)
        self.hold = tuple(hold)
        self.skill_type = skill_type or name
        self.values: dict[str, Any] = {}
        self._links: tuple[Link, ...] = ()
        self._out: tuple[Link, ...] = ()
        self._templates: tuple[_Template, ...] = ()
        self._writes: tuple[tuple[str, str, Any], ...] = ()
        #: blackboard renames inherited from enclosing compound skills' remaps
        self._scope: dict[str, str] = {}
        self._cond_ctx: NodeConditionContext | None = None
        self._calls_start = True  # False when _start is a noop_hook (set by bind)
        self._calls_end = True
        self.hooks: TickHooks | None = None
        """BT.CPP's pre/post scripts of this node (:class:`TickHooks`), None for none."""

    # ----------------------------------------------------------------- introspection
    @property
    def kind(self) -> str:
        """``"procedure"``, ``"skill"``, ``"decorator"`` or ``"primitive"``."""
        return "node"

    @property
    def processor_name(self) -> str | None:
        """Name of the processor (compound nodes) or ``None`` (primitives)."""
        return None

    def blackboard_key(self, param: str) -> str:
        """The blackboard key a param is bound to (its name unless remapped)."""
        return self.remap.get(param, param)

    def effective_params(self) -> dict[str, Any]:
        """The param values the node saw at its last tick (or its initial values)."""
        return dict(self.values)

    def conditions(self) -> dict[str, tuple[ConditionLike, ...]]:
        return {"pre": self.pre, "post": self.post, "hold": self.hold}

    def walk(self) -> Iterator[Node]:
        """This node and all descendants, depth first, left to right."""
        yield self
        for c in self.children:
            yield from c.walk()

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.path} {self.status.value}>"

    # ----------------------------------------------------------------- compile
    def bind(self, ctx: TickContext) -> None:
        """Attach to a tree execution: precompile the pull/push list for the blackboard."""
        bb = ctx.blackboard
        links: list[Link] = []
        writes: list[tuple[str, str, Any]] = []
        values: dict[str, Any] = {}
        templates: list[_Template] = []
        for name, spec in self.specs.items():
            const = self.consts.get(name)
            refs = find_refs(const) if name in self.consts else []
            if refs:
                names = tuple(dict.fromkeys(r.name for r in refs))
                keys = tuple(self._scope.get(n, n) for n in names)
                for k in keys:
                    if k not in bb.types:
                        raise BlackboardKeyError(
                            f"skill {self.path!r} param {name!r}: ${k} is no blackboard key"
                        )
                templates.append(_Template(name, const, names, keys))
            if name in self.consts and self.pushes:
                values[name] = self.consts[name]  # literal value: private to this primitive
                continue
            key = self.blackboard_key(name)
            bb.declare(key, spec.type, spec.default, finite=spec.finite)
            links.append((name, key, bb.checker(key)))
            if name in self.consts:
                # a compound skill publishes its literal params at activation, for its children
                v = self.consts[name]
                if not refs and not bb.checker(key)(v):
                    raise BlackboardTypeError(
                        skill=self.path, param=name, key=key, expected=bb.types[key], value=v
                    )
                writes.append((name, key, v))
            values[name] = bb.data[key]
        self._templates = tuple(templates)
        for t in templates:
            values[t.local] = t.value(bb.data, None)
        self.values = values
        self._links = tuple(links)
        # only out / inout params are pushed back after a primitive's tick
        self._out = tuple(lk for lk in links if self.specs[lk[0]].writes) if self.pushes else ()
        self._writes = tuple(writes)
        self._cond_ctx = NodeConditionContext(self, ctx)
        cls = type(self)
        self._calls_start = not getattr(cls._start, "noop", False)
        self._calls_end = not getattr(cls._end, "noop", False)
        if cls.__dictoffset__:  # primitives have an instance dict; compound nodes do not
            plain = not (
                self._links or self._templates or self._writes or self.pre or self.hold
            ) and not (self.post or self._out or self.hooks)
            if plain:
                self.__dict__["tick"] = self._tick_plain
            elif "tick" in self.__dict__:  # bound again after it changed
                del self.__dict__["tick"]

    # ----------------------------------------------------------------- tick
    def tick(self, ctx: TickContext) -> Status:
        """Tick once (§III-B). Returns SUCCESS, FAILURE or RUNNING.

        The measured hot path (benchmarks/tick.py, ``ratio_vs_btcpp``): every loop is
        guarded by the truth of what it loops over, and hooks that do nothing are not
        called (:func:`noop_hook`) — the same steps in the same order as §III-B."""
        hooks = self.hooks
        if hooks is not None:  # BT.CPP scripts: before anything else, as BT.CPP checks them
            replaced = self._hook_before(hooks, ctx)
            if replaced is not None:
                return replaced
        links = self._links
        data = ctx.data
        values = self.values
        if links:
            for local, key, _ in links:
                values[local] = data[key]
        templates = self._templates
        if templates:  # values written with $param inside: rebuilt on change
            for t in templates:
                values[t.local] = t.value(data, values.get(t.local))
        old = self.status
        try:
            if old is not RUNNING:
                if self._writes:
                    for local, key, v in self._writes:
                        if templates and any(t.local == local for t in templates):
                            v = values[local]  # a literal with $param inside, resolved above
                        data[key] = v
                        values[local] = v
                if self.pre and not self._conditions_hold(self.pre):
                    # pre-condition failed at activation: FAILURE without ticking the body
                    return self._finished(ctx, old, FAILURE)
                if self._calls_start:
                    self._start(ctx)
                if ctx.listeners:
                    ctx.emit("activate", self, old, RUNNING)
            elif self.hold and not self._conditions_hold(self.hold):
                # hold condition false while running: preempt the body (SkiROS2-style extension)
                self._end(ctx, True)
                return self._finished(ctx, old, FAILURE)
            status = self._body(ctx)
            if status.__class__ is not Status:
                raise TypeError(f"the tick returned {status!r}, not a Status")
            if status is not RUNNING:
                if status is SKIPPED:
                    return self._skipped(ctx, old)
                if links and not self.pushes:
                    for local, key, _ in links:
                        values[local] = data[key]
                if status is SUCCESS and self.post and not self._conditions_hold(self.post):
                    status = FAILURE
                if self._calls_end:
                    self._end(ctx, False)
        except TreeError:
            raise
        except Exception as e:  # a user hook failed: say which node, keep the cause
            raise SkillExecutionError(self.path, e) from e
        if self.pushes:
            out = self._out
            if out:
                for local, key, check in out:
                    v = values[local]
                    if v is not data[key]:
                        if not check(v):
                            raise BlackboardTypeError(
                                skill=self.path,
                                param=local,
                                key=key,
                                expected=ctx.blackboard.types[key],
                                value=v,
                            )
                        data[key] = v
        elif links and status is RUNNING:
            for local, key, _ in links:
                values[local] = data[key]
        self.status = status
        if ctx.listeners and old is not status:
            ctx.emit("status", self, old, status)
        if hooks is not None and status is not RUNNING:
            self._hook_after(hooks, ctx, status)
        return status

    def _tick_plain(self, ctx: TickContext) -> Status:
        """:meth:`tick` of a leaf with nothing to pull, push, publish or check (no params
        bound to the blackboard, no conditions) — the leaves of large trees: the same
        steps as :meth:`tick` where the others are empty; :meth:`bind` installs it."""
        old = self.status
        try:
            if old is not RUNNING:
                if self._calls_start:
                    self._start(ctx)
                if ctx.listeners:
                    ctx.emit("activate", self, old, RUNNING)
            status = self._body(ctx)
            if status.__class__ is not Status:
                raise TypeError(f"the tick returned {status!r}, not a Status")
            if status is not RUNNING:  # RUNNING (most leaves of a big tree) tests once
                if status is SKIPPED:
                    return SKIPPED
                if self._calls_end:
                    self._end(ctx, False)
        except TreeError:
            raise
        except Exception as e:  # a user hook failed: say which node, keep the cause
            raise SkillExecutionError(self.path, e) from e
        self.status = status
        if ctx.listeners and old is not status:
            ctx.emit("status", self, old, status)
        return status

    def _set(self, ctx: TickContext, old: Status, new: Status) -> Status:
        self.status = new
        if ctx.listeners and old is not new:
            ctx.emit("status", self, old, new)
        return new

    def _finished(self, ctx: TickContext, old: Status, new: Status) -> Status:
        """Finish the tick with ``new`` without the body's answer (a false pre or hold
        condition): the status set, the BT.CPP post scripts run."""
        self._set(ctx, old, new)
        if self.hooks is not None:
            self._hook_after(self.hooks, ctx, new)
        return new

    def _skipped(self, ctx: TickContext, old: Status) -> Status:
        """The body answered SKIPPED (BT.CPP): nothing is checked, pushed or ended and the
        node keeps its status (a compound node may say otherwise, :class:`Skill`)."""
        return SKIPPED

    def _hook_before(self, hooks: TickHooks, ctx: TickContext) -> Status | None:
        old = self.status
        try:
            got = hooks.before(self, ctx)
        except TreeError:
            raise
        except Exception as e:  # a script failed: say which node, keep the cause
            raise SkillExecutionError(self.path, e) from e
        if got is None or got is SKIPPED:
            return got
        return self._finished(ctx, old, got)  # _successIf / _failureIf: the body not ticked

    def _hook_after(self, hooks: TickHooks, ctx: TickContext, status: Status) -> None:
        try:
            hooks.after(self, ctx, status)
        except TreeError:
            raise
        except Exception as e:
            raise SkillExecutionError(self.path, e) from e

    def forget(self) -> None:
        """BT.CPP's ``resetStatus`` of a finished node: its status becomes IDLE, no hook
        runs. The BT.CPP control nodes call it where BT.CPP resets a child that finished
        (a RUNNING node is halted instead, :meth:`halt`)."""
        if self.status is not RUNNING:
            self.status = IDLE

    def _conditions_hold(self, conds: tuple[ConditionLike, ...]) -> bool:
        cctx = self._cond_ctx
        # a plain loop: cheaper than all() over a generator on the tick path
        for c in conds:  # noqa: SIM110
            if not c.evaluate(cctx):
                return False
        return True

    def check_pre(self, ctx: TickContext) -> bool:
        """Pull params and evaluate the pre-conditions without ticking (used by procedures)."""
        for local, key, _ in self._links:
            self.values[local] = ctx.data[key]
        for local, _key, v in self._writes:
            self.values[local] = v  # what activation would publish; the blackboard stays as is
        return self._conditions_hold(self.pre)

    def halt(self, ctx: TickContext) -> None:
        """Preempt: stop a RUNNING node and its running descendants; their
        ``on_end(preempted=True)`` runs and they become IDLE."""
        if self.status is RUNNING:
            self._end(ctx, True)
            old = self.status
            self.status = IDLE
            if ctx.listeners:
                ctx.emit("preempt", self, old, IDLE)
            if self.hooks is not None:  # BT.CPP's _onHalted, after the node halted
                try:
                    self.hooks.halted(self, ctx)
                except TreeError:
                    raise
                except Exception as e:
                    raise SkillExecutionError(self.path, e) from e

    def reset(self) -> None:
        """Forget the last status (IDLE) without running hooks; for a fresh execution."""
        self.status = IDLE
        for c in self.children:
            c.reset()

    # ----------------------------------------------------------------- subclass hooks
    @noop_hook
    def _start(self, ctx: TickContext) -> None:
        """Called at activation (after pre-conditions held)."""

    def _body(self, ctx: TickContext) -> Status:
        raise NotImplementedError

    @noop_hook
    def _end(self, ctx: TickContext, preempted: bool) -> None:
        """Called when the node stops: finished (``preempted=False``) or halted."""
