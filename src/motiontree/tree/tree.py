"""A tree execution: the root node bound to its own blackboard and world model."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from motiontree.tree.blackboard import Blackboard
from motiontree.tree.context import Listener, TickContext
from motiontree.tree.errors import TreeDefinitionError
from motiontree.tree.node import Node
from motiontree.tree.params import ParamSpec
from motiontree.tree.status import RUNNING, Status


@dataclass(frozen=True)
class NodeInfo:
    """Static description of one node for tools (recorder, renderer, analyser, exporter)."""

    path: str
    kind: str
    name: str
    skill_type: str
    processor: str | None
    processor_args: dict[str, object]
    declared_params: dict[str, ParamSpec]
    effective_params: dict[str, Any]
    blackboard_keys: dict[str, str]
    pre: tuple[Any, ...]
    post: tuple[Any, ...]
    hold: tuple[Any, ...]
    children: tuple[str, ...] = field(default=())


class Tree:
    """One eBT execution: a root node, its blackboard (one per execution, §III-C) and the
    world model its conditions read. Build it from Python nodes or with
    :func:`~motiontree.tree.loader.load_tree`; tick it with an
    :class:`~motiontree.tree.executor.Executor` (or :meth:`tick` with an explicit time).

    ``params`` declares tree-level blackboard entries (e.g. thresholds) as ParamSpecs.
    """

    def __init__(
        self,
        root: Node,
        *,
        world: Any = None,
        params: Mapping[str, ParamSpec] | None = None,
        blackboard: Blackboard | None = None,
        file: str = "<python>",
    ) -> None:
        self.root = root
        self.file = file
        self.locations: dict[str, dict[str, int]] = {}
        """Where the loader read each node (``{path: {"<node>": line, "params.fields.k_3":
        line, ...}}``; ``"<tree>"``: the tree-level declarations); empty for code-built trees."""
        self.origin: dict[str, Any] = {}
        """What a loader of another format kept to write the tree back as it was read
        (``"btcpp"``: BT.CPP's tree IDs and SubTrees, :mod:`motiontree.interop`)."""
        self.blackboard = blackboard if blackboard is not None else Blackboard()
        self.context = TickContext(self.blackboard, world)
        self.params = dict(params or {})
        for spec in self.params.values():
            self.blackboard.declare(spec.name, spec.type, spec.default, finite=spec.finite)
        self._nodes: dict[str, Node] = {}
        self._assign_paths(root, None, root.name)
        for node in self._nodes.values():
            node.bind(self.context)

    @property
    def world(self) -> Any:
        return self.context.world

    @world.setter
    def world(self, value: Any) -> None:
        self.context.world = value

    def _assign_paths(self, node: Node, parent: Node | None, path: str) -> None:
        seen: set[int] = set()
        empty: dict[str, str] = {}
        stack = [(node, parent, path, empty)]
        while stack:
            n, p, pth, scope = stack.pop()
            n._scope = scope
            if scope:
                # a compound's remap applies to its whole subtree (SkiROS2 remap semantics)
                for name in n.specs:
                    local = n.remap.get(name, name)
                    if local in scope:
                        n.remap[name] = scope[local]
            child_scope = scope
            if n.remap and n.children:
                child_scope = {**scope, **n.remap}
            if id(n) in seen or pth in self._nodes:
                raise TreeDefinitionError(
                    "node used twice in the tree (a node instance may have only one parent)",
                    file=self.file,
                    node_path=pth,
                    field="children",
                )
            seen.add(id(n))
            if n.children and n.kind == "primitive":
                # a leaf would tick, export and analyse without them: a control node is a
                # Processor (registered like a primitive), never a primitive with children
                raise TreeDefinitionError(
                    f"primitive {type(n).__name__} has {len(n.children)} children: a "
                    "primitive is a leaf (a control node is a Processor subclass)",
                    file=self.file,
                    node_path=pth,
                    field="children",
                )
            n.parent = p
            n.path = pth
            self._nodes[pth] = n
            counts: dict[str, int] = {}
            entries = []
            for c in n.children:
                k = counts.get(c.name, 0)
                counts[c.name] = k + 1
                # duplicate sibling names get an index so every path is unique and stable
                entries.append(
                    (c, n, f"{pth}/{c.name}" if k == 0 else f"{pth}/{c.name}[{k}]", child_scope)
                )
            stack.extend(reversed(entries))

    # ------------------------------------------------------------------ ticking
    def tick(self, now_s: float) -> Status:
        """Tick the root once at clock time ``now_s``."""
        ctx = self.context
        ctx.now = now_s
        ctx.tick_count += 1
        if ctx.channels:  # per-tick channels live exactly one tick
            ctx.channels.clear()
        return self.root.tick(ctx)

    def halt(self) -> None:
        """Preempt the whole tree (running nodes get ``on_end(preempted=True)``)."""
        if self.root.status is RUNNING:
            self.root.halt(self.context)

    @property
    def status(self) -> Status:
        return self.root.status

    # ------------------------------------------------------------------ introspection
    def add_listener(self, listener: Listener) -> None:
        """Call ``listener(TreeEvent)`` on activation, preemption and every status change."""
        self.context.listeners.append(listener)

    def remove_listener(self, listener: Listener) -> None:
        self.context.listeners.remove(listener)

    def node(self, path: str) -> Node:
        """The node at ``path`` (e.g. ``"Insert/Branch1/Push"``)."""
        return self._nodes[path]

    def nodes(self) -> Iterator[Node]:
        """All nodes, depth first, left to right."""
        return iter(self._nodes.values())

    def paths(self) -> list[str]:
        return list(self._nodes)

    def info(self) -> Iterator[NodeInfo]:
        """Static :class:`NodeInfo` of every node, depth first."""
        for n in self._nodes.values():
            proc = getattr(n, "processor", None)
            yield NodeInfo(
                path=n.path,
                kind=n.kind,
                name=n.name,
                skill_type=n.skill_type,
                processor=n.processor_name,
                processor_args=proc.args() if proc is not None else {},
                declared_params=dict(n.specs),
                effective_params=n.effective_params(),
                blackboard_keys={p: n.blackboard_key(p) for p in n.specs if p not in n.consts},
                pre=n.pre,
                post=n.post,
                hold=n.hold,
                children=tuple(c.path for c in n.children),
            )

    def status_snapshot(self) -> dict[str, Status]:
        """``{path: status}`` of every node right now."""
        return {p: n.status for p, n in self._nodes.items()}
