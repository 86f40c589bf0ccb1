"""Export a tree to BehaviorTree.CPP v4 XML, with a ``<TreeNodesModel>`` for Groot2.

Mapping (``docs/interop.md``): each processor is written as its class says
(``Processor.btcpp``): the BT.CPP control node or decorator with the same semantics where one
exists (``Sequence`` → ``ReactiveSequence``, ``SerialStar`` → ``Sequence``, ...), a custom
control declared in the model otherwise (``ParallelFf`` re-ticks finished children, which
BT.CPP's Parallel never does; a user's control node; ``Procedure``), with its children.
Primitives are leaves whose element name is
their registry ID; literal params are ports with values, blackboard-bound params are ports
``{key}``. What BT.CPP has no place for (pre/post/hold conditions, a compound skill's param
declarations and values, tree-level params) goes into ``_mt_*`` attributes, which BT.CPP
and Groot2 do not treat as ports.
"""

from __future__ import annotations

import json
from typing import Any
from xml.sax.saxutils import quoteattr

from motiontree.interop.btcpp_hooks import hooks_texts
from motiontree.interop.btcpp_ids import BTCPP_BUILTINS, PROCEDURE
from motiontree.interop.values import encode
from motiontree.tree import BUILTIN_PROCESSORS, Node, ParamSpec, Registry, Tree
from motiontree.tree.processor import Processor, doc_summary

PROCEDURE_DOC = (
    "abstract procedure: the first child whose pre-conditions hold is chosen at activation"
)
COND_FIELDS = ("pre", "post", "hold")


def spec_json(spec: ParamSpec) -> dict[str, Any]:
    out: dict[str, Any] = {"type": spec.type}
    if spec.default is not None:
        out["default"] = spec.default
    if spec.required:
        out["required"] = True
    if spec.description:
        out["description"] = spec.description
    if spec.object_class:
        out["class"] = spec.object_class
    return out


def _json(value: Any) -> str:
    return "json:" + json.dumps(value, separators=(",", ":"), sort_keys=False)


class _Exporter:
    def __init__(self, tree: Tree, registry: Registry | None) -> None:
        self.tree = tree
        self.names: dict[type, str] = {}
        if registry is not None:
            for name in registry:
                self.names.setdefault(registry.get(name), name)
        self.leaves: dict[str, Node] = {}
        # the custom controls the model declares: the built-in ones always (as before a
        # user could add any: the model says what a runtime must register), a user's
        # processor when the tree uses it
        self.customs: dict[str, type[Processor] | None] = {
            c.btcpp.id: c for c in BUILTIN_PROCESSORS if c.btcpp.custom
        }
        self.customs[PROCEDURE] = None
        self.lines: list[str] = []
        origin = tree.origin.get("btcpp", {})
        #: node path -> (BehaviorTree ID, SubTree attributes) of the SubTrees it was read from
        self.subtrees: dict[str, tuple[str, dict[str, str]]] = origin.get("subtrees", {})
        self.port_texts: dict[str, dict[str, str]] = origin.get("ports", {})
        self.bodies: dict[str, list[str]] = {}

    def leaf_id(self, node: Node) -> str:
        return self.names.get(type(node), type(node).__name__)

    def attrs(self, node: Node, tag: str, extra: dict[str, str]) -> str:
        out: dict[str, str] = {"name": node.name}
        out.update(extra)
        for f in COND_FIELDS:
            conds = getattr(node, f)
            if conds:
                out[f"_mt_{f}"] = _json([c.to_spec() for c in conds])
        out.update(hooks_texts(node))
        if node.kind == "primitive" and getattr(type(node), "btcpp_raw", False):
            # BT.CPP's own leaves: their ports as written, those not written left out
            out.update({k: v for k, v in node.consts.items() if isinstance(v, str)})
        elif node.kind == "primitive":
            texts = self.port_texts.get(node.path, {})
            for name, spec in node.specs.items():
                if name in texts:
                    out[name] = texts[name]
                elif name in node.consts:
                    if node.consts[name] is None and not spec.required:
                        continue
                    out[name] = encode(node.consts[name], spec)
                else:
                    out[name] = "{" + node.blackboard_key(name) + "}"
            if node.skill_type != tag:
                out["_mt_type"] = node.skill_type
        elif node.kind in ("skill", "procedure"):
            if node.specs:
                out["_mt_params"] = _json({n: spec_json(s) for n, s in node.specs.items()})
            if node.consts:
                out["_mt_values"] = _json(node.consts)
            own = (
                {
                    k: v
                    for k, v in node.remap.items()
                    if k in node.specs and v != node._scope.get(k, k)
                }
                if hasattr(node, "_scope")
                else dict(node.remap)
            )
            if own:
                out["_mt_remap"] = _json(own)
            if node.skill_type != node.name:
                out["_mt_type"] = node.skill_type
        return " ".join(f"{k}={quoteattr(v)}" for k, v in out.items())

    def node(self, node: Node, indent: int, body: bool = False) -> None:
        pad = "  " * indent
        sub = self.subtrees.get(node.path)
        if sub is not None and not body:  # read from a SubTree: written as one again
            tid, attrs = sub
            self.lines.append(
                f"{pad}<SubTree {' '.join(f'{k}={quoteattr(v)}' for k, v in attrs.items())}/>"
            )
            if tid not in self.bodies:
                self.bodies[tid] = []
                outer, self.lines = self.lines, self.bodies[tid]
                try:
                    self.node(node, 2, body=True)
                finally:
                    self.lines = outer
            return
        proc = getattr(node, "processor", None)
        if node.kind == "primitive":
            tag = self.leaf_id(node)
            self.leaves.setdefault(tag, node)
            self.lines.append(f"{pad}<{tag} {self.attrs(node, tag, {})}/>")
            return
        if node.kind == "procedure":
            tag, extra = PROCEDURE, dict[str, str]()
        elif isinstance(proc, Processor):
            tag, extra = type(proc).btcpp.id, proc.btcpp_attrs()
            if tag in type(proc).btcpp.differs:  # ticks unlike BT.CPP's node: say which it is
                extra["_mt_processor"] = proc.name
            if type(proc).btcpp.custom:
                self.customs.setdefault(tag, type(proc))
        else:
            raise ValueError(f"{node.path}: node kind {node.kind!r} has no BT.CPP mapping")
        self.lines.append(f"{pad}<{tag} {self.attrs(node, tag, extra)}>")
        for c in node.children:
            self.node(c, indent + 1)
        self.lines.append(f"{pad}</{tag}>")

    def model(self) -> list[str]:
        out = ["  <TreeNodesModel>"]
        for tag, proc in self.customs.items():
            out.extend(_custom_model(tag, proc))
        for tag, node in sorted(self.leaves.items()):
            if tag in BTCPP_BUILTINS:
                continue  # BT.CPP's own leaves: every runtime has them
            cls = type(node)
            kind = "Condition" if getattr(cls, "btcpp_kind", "Action") == "Condition" else "Action"
            out.append(f"    <{kind} ID={quoteattr(tag)}>")
            for name, spec in node.specs.items():
                default = (
                    ""
                    if spec.default is None
                    else f" default={quoteattr(encode(spec.default, spec))}"
                )
                out.append(
                    f"      <input_port name={quoteattr(name)} type={quoteattr(spec.type)}"
                    f"{default}>{_esc(spec.description)}</input_port>"
                )
            doc = doc_summary(cls)
            if doc:
                out.append(f"      <description>{_esc(doc)}</description>")
            out.append(f"    </{kind}>")
        out.append("  </TreeNodesModel>")
        return out


def _custom_model(tag: str, proc: type[Processor] | None) -> list[str]:
    """The TreeNodesModel entry of a custom control (``None``: the procedure's)."""
    if proc is None:
        doc = f"      <description>{_esc(PROCEDURE_DOC)}</description>"
        return [f"    <Control ID={quoteattr(tag)}>", doc, "    </Control>"]
    kind = "Decorator" if proc.is_decorator else "Control"
    out = [f"    <{kind} ID={quoteattr(tag)}>"]
    for arg in proc.arguments:
        port = proc.btcpp.ports.get(arg.name, arg.name)
        out.append(
            f"      <input_port name={quoteattr(port)} type={quoteattr(arg.type)}>"
            f"{_esc(arg.description)}</input_port>"
        )
    out.append(f"      <description>{_esc(proc.btcpp.custom)}</description>")
    out.append(f"    </{kind}>")
    return out


def _esc(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _tree_id(name: str, leaf_ids: set[str], custom_ids: set[str]) -> str:
    """The root's name, unless it is a node ID: BT.CPP refuses a BehaviorTree ID that
    names a registered node ("must not use the name of a registered Node"), e.g. a tree
    whose root is a leaf ``Wait`` or a skill named ``Sequence``."""
    taken = leaf_ids | BTCPP_BUILTINS | custom_ids
    while name in taken:
        name += "Tree"
    return name


def export_btcpp(tree: Tree, *, registry: Registry | None = None) -> str:
    """The tree as BehaviorTree.CPP v4 XML text: one ``BehaviorTree`` whose ID is the
    root's name (with ``Tree`` appended while that names a node ID, which BT.CPP refuses)
    and a ``TreeNodesModel`` declaring every leaf and custom control with its ports.

    ``registry`` maps primitive classes back to the IDs they are registered under (default:
    the class name). Raises ``ValueError`` for an argument without a BT.CPP form (a Timeout
    that is not a whole number of milliseconds).
    """
    ex = _Exporter(tree, registry)
    params = ""
    if tree.params:
        params = (
            f" _mt_params={quoteattr(_json({n: spec_json(s) for n, s in tree.params.items()}))}"
        )
    ex.node(tree.root, 2)
    main = tree.origin.get("btcpp", {}).get("main")
    tree_id = main or _tree_id(tree.root.name, set(ex.leaves), set(ex.customs))
    taken = set(ex.leaves) | BTCPP_BUILTINS | set(ex.customs)
    for tid in (tree_id, *ex.bodies):
        if tid in taken:  # BT.CPP: "must not use the name of a registered Node"
            raise ValueError(f"BehaviorTree ID {tid!r} is the ID of a node: BT.CPP refuses it")
    head = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<root BTCPP_format="4" main_tree_to_execute={quoteattr(tree_id)}>',
        f"  <BehaviorTree ID={quoteattr(tree_id)}{params}>",
    ]
    subs = [
        line
        for tid, lines in ex.bodies.items()
        for line in (f"  <BehaviorTree ID={quoteattr(tid)}>", *lines, "  </BehaviorTree>")
    ]
    return "\n".join([*head, *ex.lines, "  </BehaviorTree>", *subs, *ex.model(), "</root>", ""])
