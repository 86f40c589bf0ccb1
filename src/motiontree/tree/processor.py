"""What every processor is: the algorithm a compound skill runs over its children when
ticked, and the interfaces through which it describes itself to the tools.

A processor is one class that carries everything about it (docs/semantics.md, "Processors"):
its tick, its paper symbol (``symbol``, what ``motiontree render`` draws), its
BehaviorTree.CPP v4 element (``btcpp``, export and import), its static-analysis rule
(:meth:`Processor.fresh_outcomes` / :meth:`Processor.continuing_outcomes`, what
``motiontree check`` asks) and its row of docs/semantics.md (``semantics`` and the tests
that prove it, ``semantics_tests``). A user's control node is a subclass registered in a
:class:`~motiontree.tree.registry.Registry`; every facet it does not declare has a default
(its name as symbol and as a custom BT.CPP control, the analyser's sound fallback, its
docstring as rule). The built-in control nodes are in :mod:`motiontree.tree.processors`,
the decorators in :mod:`motiontree.tree.decorators`::

    class RecoveryNode(Processor):
        \"\"\"Ticks its first child; when that fails, the second and then the first again.\"\"\"
        name = "RecoveryNode"
        arguments = (ParamSpec("retries", "int", required=True),)
        ...

Each processor instance belongs to one skill node and keeps that node's memory (e.g. the
SerialStar index). Children are always visited left to right. Whenever a processor stops
ticking a RUNNING child it halts it (``on_end(preempted=True)`` in its running descendants).
"""

from __future__ import annotations

from collections import abc
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, TypeVar

from motiontree.tree.params import ParamSpec
from motiontree.tree.status import RUNNING, Status

if TYPE_CHECKING:
    from motiontree.tree.context import TickContext
    from motiontree.tree.node import Node

O = TypeVar("O")  # one outcome of the analyser, opaque to the processors


def halt_running(
    children: abc.Sequence[Node], ctx: TickContext, start: int, skip: int = -1
) -> None:
    """Preempt every RUNNING child from index ``start`` on (except index ``skip``)."""
    for j in range(start, len(children)):
        c = children[j]
        if c.status is RUNNING and j != skip:
            c.halt(ctx)


@dataclass(frozen=True)
class Btcpp:
    """How a processor is written in BehaviorTree.CPP v4 XML (docs/interop.md).

    ``id`` is the element it is exported as and ``also`` the other IDs imported as it;
    ``ports`` maps its arguments to BT.CPP port names; ``fixed`` are attributes written as
    they are (they choose between processors sharing an ID, e.g. Parallel's counts: see
    :meth:`Processor.btcpp_accepts`, and ``form`` says which in an error); ``differs`` maps
    an imported ID to how this processor ticks differently from BT.CPP's node (the import
    warns with it, :meth:`Processor.btcpp_difference`). ``custom`` is non-empty when ``id``
    is no BT.CPP node: the export declares it in the ``TreeNodesModel`` with this description
    and a BT.CPP runtime must register it.
    Example (Retry)::

        Btcpp("RetryUntilSuccessful", ports={"attempts": "num_attempts"})
    """

    id: str
    ports: abc.Mapping[str, str] = field(default_factory=dict)
    fixed: abc.Mapping[str, str] = field(default_factory=dict)
    also: tuple[str, ...] = ()
    differs: abc.Mapping[str, str] = field(default_factory=dict)
    custom: str = ""
    form: str = ""

    @property
    def ids(self) -> tuple[str, ...]:
        """Every BT.CPP ID imported as this processor."""
        return (self.id, *self.also)


class TickAnalysis(Protocol[O]):
    """The static analyser (:mod:`motiontree.analysis.enumerate`) as a processor's
    analysis rule sees it (docs/analysis.md, "Processor rules").

    An *outcome* is one way a node's tick can go: the status it answers, the motion
    primitives it made active and the conditions that must hold in that tick; it is opaque
    to the rule, which combines its children's outcomes with these operations and returns
    its body's outcomes (the analyser adds the node's own pre/hold/post conditions). A
    *fresh* child is activated in this tick (its pre-conditions are checked), a
    *continuing* one was RUNNING when the tick started.
    """

    def fresh(self, child: Node) -> list[O]:
        """The child's outcomes when it is activated in this tick."""
        ...

    def cont(self, child: Node) -> list[O]:
        """The child's outcomes when it was RUNNING at the start of the tick ([] when it
        never answers RUNNING)."""
        ...

    def fresh_or_cont(self, child: Node) -> list[O]:
        """Either of the two (a child ticked whatever it did in the tick before)."""
        ...

    def can(self, child: Node, status: Status) -> bool:
        """The child answers ``status`` in some tick."""
        ...

    def skipped(self) -> list[O]:
        """The child is not ticked: SUCCESS, nothing active (a finished child a memory
        processor passes over)."""
        ...

    def halted(self) -> list[O]:
        """The body halts its child and answers FAILURE, nothing active (a timeout)."""
        ...

    def union(self, *outcomes: list[O]) -> list[O]:
        """Any of these outcomes."""
        ...

    def relabel(
        self, outcomes: list[O], statuses: abc.Mapping[Status, tuple[Status, ...]]
    ) -> list[O]:
        """Each outcome answering ``s`` once with every status of ``statuses[s]`` instead
        (statuses not in the mapping are kept)."""
        ...

    def serial(self, lists: abc.Sequence[list[O]], *, go_on: Status) -> list[O]:
        """Children ticked left to right, each with its outcomes of ``lists``; the next one
        only while each answers ``go_on``: the first other status is the answer, ``go_on``
        when every child answered it."""
        ...

    def resume(self, children: abc.Sequence[Node], *, go_on: Status, memory: bool) -> list[O]:
        """The continuing tick of a serial processor (:meth:`serial`): exactly one child,
        one that every child before it can let pass (answer ``go_on``), was RUNNING and
        continues; the children before it are ticked fresh (``memory=False``) or skipped
        (``memory=True``), those after it fresh."""
        ...

    def parallel(self, lists: abc.Sequence[list[O]], *, first_decides: bool) -> list[O]:
        """Every child ticked in the same tick, left to right, with its outcomes of
        ``lists``. ``first_decides``: the first child that finishes decides (RUNNING while
        none did); else FAILURE at the first failure (the rest not ticked), SUCCESS when
        all succeeded, RUNNING otherwise."""
        ...

    def anything(self, children: abc.Sequence[Node]) -> list[O]:
        """The sound fallback: any child may or may not be ticked (fresh or continuing),
        and the body may answer any status."""
        ...


def doc_summary(cls: type) -> str:
    """The first paragraph of a class's own docstring, on one line ("" without one): what
    a docs row, the skills reference and a BT.CPP model's description say of it."""
    doc = (cls.__doc__ or "").strip().split("\n\n")[0]
    return " ".join(doc.split())


class Processor:
    """Base class. Subclasses implement :meth:`tick`; ``reset`` clears memory at activation.

    Class attributes describe the processor to the loader and the tools: ``name`` (what a
    tree file writes after ``processor:`` / ``decorator:``), ``aliases`` (other accepted
    names), ``arguments`` (its constructor arguments as :class:`ParamSpec`s — a tree file
    writes them next to ``processor:`` / ``decorator:``, literally or as ``$param``),
    ``is_decorator``, ``symbol`` (default: ``name``), ``btcpp`` (default: a custom BT.CPP
    control named ``name`` with its arguments as ports), ``semantics`` (default: the first
    paragraph of the docstring) and ``semantics_tests``. The analysis rule is
    :meth:`fresh_outcomes` / :meth:`continuing_outcomes` (default: the analyser's sound
    fallback, :meth:`TickAnalysis.anything`).
    """

    __slots__ = ()
    name: ClassVar[str] = "Processor"
    aliases: ClassVar[tuple[str, ...]] = ()
    arguments: ClassVar[tuple[ParamSpec, ...]] = ()
    is_decorator: ClassVar[bool] = False
    symbol: ClassVar[str] = "Processor"
    """How ``motiontree render`` labels the node (the paper's notation, Fig. 4)."""
    btcpp: ClassVar[Btcpp] = Btcpp("Processor")
    semantics: ClassVar[str] = ""
    """The rule, as its row of docs/semantics.md states it."""
    semantics_tests: ClassVar[tuple[str, ...]] = ()
    """The tests (``tests/tree/FILE::NAME``) that prove :attr:`semantics`."""
    running_when_skipped: ClassVar[bool] = True
    """Whether the node stays RUNNING when its tick answers SKIPPED (every child was
    skipped by a BT.CPP script), as BT.CPP's control nodes and decorators do: they set
    RUNNING before ticking a child. A few (Switch, RunOnce, Precondition) do not."""

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        # facets a subclass does not declare itself are its own, never its base's: a
        # user's subclass of Sequence is not exported as BT.CPP's ReactiveSequence
        own = cls.__dict__
        if "symbol" not in own:
            cls.symbol = cls.name
        if "btcpp" not in own:
            ports = {a.name: a.name for a in cls.arguments}
            cls.btcpp = Btcpp(cls.name, ports=ports, custom=doc_summary(cls) or cls.name)
        if "semantics" not in own:
            cls.semantics = doc_summary(cls)
        if "semantics_tests" not in own:
            cls.semantics_tests = ()

    # ------------------------------------------------------------------ tick
    def tick(self, children: abc.Sequence[Node], ctx: TickContext) -> Status:
        raise NotImplementedError

    def reset(self) -> None:
        """Forget memory; called when the owning skill is activated."""

    def halted(self, children: abc.Sequence[Node], ctx: TickContext) -> None:
        """The owning skill was halted: halt its RUNNING children (a BT.CPP node also
        resets its memory and its children's statuses here)."""
        halt_running(children, ctx, 0)

    def check_children(self, n: int) -> None:
        """Raise ``ValueError`` when ``n`` children do not fit this processor."""
        if n < 1:
            raise ValueError(f"{self.name} needs at least one child, got {n}")

    def configure(self, **arguments: Any) -> None:
        """Set the :attr:`arguments` (validated; ``ValueError`` names the bad one). The
        loader calls it at every activation for arguments bound to ``$param``s."""
        if arguments:
            raise ValueError(f"{self.name} takes no arguments, got {sorted(arguments)}")

    def args(self) -> dict[str, object]:
        """Constructor arguments, for introspection and export."""
        return {}

    # ------------------------------------------------------------------ static analysis
    def fresh_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        """The outcomes of a tick in which the node is activated (so are its children).
        Without a rule of its own a processor gets the sound fallback: any child may or
        may not run, any status (it prunes nothing, so ``check`` may list combinations the
        processor never produces, never miss one)."""
        return a.anything(children)

    def continuing_outcomes(self, a: TickAnalysis[O], children: abc.Sequence[Node]) -> list[O]:
        """The outcomes of a tick in which the node was RUNNING when the tick started."""
        return a.anything(children)

    # ------------------------------------------------------------------ BT.CPP
    def btcpp_attrs(self) -> dict[str, str]:
        """The attributes of this processor's BT.CPP element: ``btcpp.fixed`` and one port
        per argument (``ValueError`` when an argument has no BT.CPP form)."""
        ports = type(self).btcpp.ports
        args = self.args()
        return {
            **type(self).btcpp.fixed,
            **{port: self.port_text(arg, args[arg]) for arg, port in ports.items()},
        }

    def port_text(self, arg: str, value: Any) -> str:
        """The argument ``arg`` as the text of its BT.CPP port."""
        if isinstance(value, bool):
            return "true" if value else "false"
        return repr(value) if isinstance(value, float) else str(value)

    @classmethod
    def port_value(cls, arg: str, text: str) -> Any:
        """The argument ``arg`` read from its port's text (``ValueError`` if it does not
        fit), by the argument's declared type."""
        kind = next((a.type for a in cls.arguments if a.name == arg), "str")
        if kind == "int":
            return int(text)
        if kind == "float":
            return float(text)
        if kind == "bool":
            if text not in ("true", "false"):
                raise ValueError("expected true or false")
            return text == "true"
        return text

    @classmethod
    def btcpp_accepts(cls, attrs: abc.Mapping[str, str], n_children: int) -> bool:
        """Whether an element of one of ``btcpp.ids`` with ``attrs`` is this processor
        (``ValueError(attribute, reason)`` for an attribute that cannot be read)."""
        return True

    def btcpp_difference(self, tag: str) -> str | None:
        """How this processor, imported from a BT.CPP ``tag`` element, ticks differently
        from BT.CPP's node (the import warns with it), or None."""
        return type(self).btcpp.differs.get(tag)


def semantics_row(cls: type[Processor]) -> str:
    """The processor's row of docs/semantics.md's "Processors" table (``| processor |
    symbol | rule | test |``) or, for a decorator, of its "Decorators" table (``|
    decorator | rule | test |``): what the doc shows is what the class says."""
    args = ", ".join(a.name for a in cls.arguments)
    name = f"`{cls.name}({args})`" if args else f"`{cls.name}`"
    if cls.aliases:
        name += " (alias " + ", ".join(f"`{a}`" for a in cls.aliases) + ")"
    tests = ", ".join(f"`{t}`" for t in cls.semantics_tests) or "—"
    rule = cls.semantics.replace("|", "\\|")
    cells = (name, rule, tests) if cls.is_decorator else (name, _code(cls.symbol), rule, tests)
    return "| " + " | ".join(cells) + " |"


def _code(text: str) -> str:
    # a '|' inside a table cell, even in backticks, must be escaped in GitHub markdown
    return "`" + text.replace("|", "\\|") + "`"
