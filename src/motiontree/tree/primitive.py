"""Skill primitives (T): the leaves users write in Python."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any, ClassVar

from motiontree.tree.context import ConditionLike, TickContext
from motiontree.tree.errors import ParamAccessError
from motiontree.tree.node import Node, noop_hook
from motiontree.tree.params import ParamSpec
from motiontree.tree.status import Status


class Primitive(Node):
    """A leaf skill linked to an execution function. Subclass it and override the hooks::

        class Wait(Primitive):
            \"\"\"Succeeds after ``duration_s`` seconds of tick-clock time.\"\"\"
            params = (ParamSpec("duration_s", "float", default=1.0),)

            def on_start(self, ctx):
                self.t0 = ctx.now

            def on_tick(self, ctx):
                done = ctx.now - self.t0 >= self["duration_s"]
                return Status.SUCCESS if done else Status.RUNNING

    ``params`` (class attribute) declares the params; ``self[name]`` reads the value pulled
    from the blackboard this tick and ``self[name] = v`` sets the value pushed after it —
    for params declared ``direction="out"`` or ``"inout"`` only (assigning an input raises
    :class:`~motiontree.tree.errors.ParamAccessError`).
    Subclasses that keep state in attributes should declare ``__slots__`` or leave them out
    (instances get a ``__dict__`` then).

    Hooks: ``on_start(ctx)`` at activation (pre-conditions held), ``on_tick(ctx) -> Status``
    every tick, ``on_end(ctx, preempted)`` when the primitive finished (``preempted=False``)
    or was halted by its parent or a false hold condition (``preempted=True``).
    """

    __slots__ = ("__dict__",)
    params: ClassVar[Sequence[ParamSpec]] = ()
    pushes: ClassVar[bool] = True

    def __init__(
        self,
        name: str | None = None,
        *,
        params: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
        pre: Sequence[ConditionLike] = (),
        post: Sequence[ConditionLike] = (),
        hold: Sequence[ConditionLike] = (),
        skill_type: str | None = None,
    ) -> None:
        cls = type(self)
        declared = {s.name for s in cls.params}
        unknown = set(params or {}) - declared | set(remap or {}) - declared
        if unknown:
            raise ValueError(
                f"{cls.__name__}: unknown param(s) {sorted(unknown)}; declared {sorted(declared)}"
            )
        super().__init__(
            name or cls.__name__,
            params=params,
            remap=remap,
            pre=pre,
            post=post,
            hold=hold,
            specs=cls.params,
            skill_type=skill_type or cls.__name__,
        )

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        # bind the user hooks straight into the tick path: one Python call less per hook
        cls._start = cls.on_start  # type: ignore[method-assign]
        cls._body = cls.on_tick  # type: ignore[method-assign]
        cls._end = cls.on_end  # type: ignore[method-assign]

    @property
    def kind(self) -> str:
        return "primitive"

    def __getitem__(self, param: str) -> Any:
        return self.values[param]

    def __setitem__(self, param: str, value: Any) -> None:
        spec = self.specs.get(param)
        if spec is None or not spec.writes:
            raise ParamAccessError(self.path, param, spec is None)
        self.values[param] = value

    def holds(self, param: str) -> bool:
        """Evaluate the ``condition`` param ``param`` against the world now (unset: False)."""
        cond = self.values.get(param)
        return cond is not None and bool(cond.evaluate(self._cond_ctx))

    def resolve(self, param: str) -> Any:
        """The world object an ``object`` param is bound to *now* (None when unbound)."""
        cctx = self._cond_ctx
        return cctx.resolve(param) if cctx is not None else None

    def _start(self, ctx: TickContext) -> None:
        self.on_start(ctx)

    def _body(self, ctx: TickContext) -> Status:
        return self.on_tick(ctx)

    def _end(self, ctx: TickContext, preempted: bool) -> None:
        self.on_end(ctx, preempted)

    # ------------------------------------------------------------ user hooks
    @noop_hook
    def on_start(self, ctx: TickContext) -> None:
        """Called at activation, after the pre-conditions held."""

    def on_tick(self, ctx: TickContext) -> Status:
        """The execution function: do one step, return SUCCESS, FAILURE or RUNNING."""
        raise NotImplementedError(f"{type(self).__name__}.on_tick")

    @noop_hook
    def on_end(self, ctx: TickContext, preempted: bool) -> None:
        """Called when the primitive stops (finished, or ``preempted`` by its parent)."""


TickFunction = Callable[[Primitive, TickContext], Status]


def primitive(
    name: str | None = None, params: Sequence[ParamSpec] = ()
) -> Callable[[TickFunction], type[Primitive]]:
    """Decorator turning a tick function ``f(node, ctx) -> Status`` into a Primitive class::

    @primitive(params=[ParamSpec("flag", "bool", default=True)])
    def CheckFlag(node, ctx):
        return Status.SUCCESS if node["flag"] else Status.FAILURE
    """

    def wrap(fn: TickFunction) -> type[Primitive]:
        def on_tick(self: Primitive, ctx: TickContext) -> Status:
            return fn(self, ctx)

        cls = type(
            name or fn.__name__,
            (Primitive,),
            {
                "params": tuple(params),
                "on_tick": on_tick,
                "__doc__": fn.__doc__,
                "__module__": fn.__module__,
            },
        )
        return cls

    return wrap
