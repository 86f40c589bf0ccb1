"""Export a tree to BehaviorTree.CPP v4 XML, with a ``<TreeNodesModel>`` for Groot2.

Mapping (``docs/interop.md``): our processors become the BT.CPP control node with the same
semantics where one exists (``Sequence`` → ``ReactiveSequence``, ``SerialStar`` →
``Sequence``, ``Selector`` → ``ReactiveFallback``, ``SelectorStar`` → ``Fallback``,
``ParallelFs`` / ``ParallelFfStar`` → ``Parallel`` with success/failure counts) and a custom
control declared in the model otherwise (``ParallelFf`` re-ticks finished children, which
BT.CPP's Parallel never does; ``Procedure``). Primitives are leaves whose element name is
their registry ID; literal params are ports with values, blackboard-bound params are ports
``{key}``. What BT.CPP has no place for (pre/post/hold conditions, a compound skill's param
declarations and values, tree-level params) goes into ``_mt_*`` attributes, which BT.CPP
and Groot2 do not treat as ports.
"""

from __future__ import annotations

import json
import math
from typing import Any
from xml.sax.saxutils import quoteattr

from motiontree.interop.btcpp_ids import BTCPP_NODE_IDS
from motiontree.interop.values import encode
from motiontree.tree import Node, ParamSpec, Registry, Tree
from motiontree.tree import decorators as d
from motiontree.tree import processors as p

#: motiontree processor -> (BT.CPP ID, fixed attributes)
CONTROLS: dict[str, tuple[str, dict[str, str]]] = {
    "Sequence": ("ReactiveSequence", {}),
    "SerialStar": ("Sequence", {}),
    "Selector": ("ReactiveFallback", {}),
    "SelectorStar": ("Fallback", {}),
    "ParallelFs": ("Parallel", {"success_count": "1", "failure_count": "1"}),
    "ParallelFfStar": ("Parallel", {"success_count": "-1", "failure_count": "1"}),
    "ParallelFf": ("ParallelFf", {}),
}
#: custom controls we emit, for the TreeNodesModel
CUSTOM_CONTROLS = {
    "ParallelFf": "parallel that re-ticks finished children every tick "
    "(fails on the first failure, succeeds when all succeed "
    "in one tick)",
    "Procedure": "abstract procedure: the first child whose pre-conditions "
    "hold is chosen at activation",
}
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
        self.lines: list[str] = []

    def leaf_id(self, node: Node) -> str:
        return self.names.get(type(node), type(node).__name__)

    def attrs(self, node: Node, tag: str, extra: dict[str, str]) -> str:
        out: dict[str, str] = {"name": node.name}
        out.update(extra)
        for f in COND_FIELDS:
            conds = getattr(node, f)
            if conds:
                out[f"_mt_{f}"] = _json([c.to_spec() for c in conds])
        if node.kind == "primitive":
            for name, spec in node.specs.items():
                if name in node.consts:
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

    def node(self, node: Node, indent: int) -> None:
        pad = "  " * indent
        proc = getattr(node, "processor", None)
        if node.kind == "primitive":
            tag = self.leaf_id(node)
            self.leaves.setdefault(tag, node)
            self.lines.append(f"{pad}<{tag} {self.attrs(node, tag, {})}/>")
            return
        if node.kind == "procedure":
            tag, extra = "Procedure", dict[str, str]()
        elif isinstance(proc, d.Decorator):
            tag, extra = _decorator(proc)
        elif isinstance(proc, p.Processor) and proc.name in CONTROLS:
            tag, extra = CONTROLS[proc.name]
        else:
            raise ValueError(f"{node.path}: processor {type(proc).__name__} has no BT.CPP mapping")
        self.lines.append(f"{pad}<{tag} {self.attrs(node, tag, extra)}>")
        for c in node.children:
            self.node(c, indent + 1)
        self.lines.append(f"{pad}</{tag}>")

    def model(self) -> list[str]:
        out = ["  <TreeNodesModel>"]
        for tag, doc in CUSTOM_CONTROLS.items():
            out.append(f"    <Control ID={quoteattr(tag)}>")
            out.append(f"      <description>{_esc(doc)}</description>")
            out.append("    </Control>")
        for tag, node in sorted(self.leaves.items()):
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
            doc = (cls.__doc__ or "").strip().split("\n\n")[0]
            if doc:
                out.append(f"      <description>{_esc(' '.join(doc.split()))}</description>")
            out.append(f"    </{kind}>")
        out.append("  </TreeNodesModel>")
        return out


def _decorator(proc: d.Decorator) -> tuple[str, dict[str, str]]:
    if isinstance(proc, d.Retry):
        return "RetryUntilSuccessful", {"num_attempts": str(proc.attempts)}
    if isinstance(proc, d.Repeat):
        return "Repeat", {"num_cycles": str(proc.count)}
    if isinstance(proc, d.Timeout):
        return "Timeout", {"msec": _msec(proc.timeout_s)}
    if isinstance(proc, d.Inverter | d.ForceSuccess):
        return proc.name, {}
    raise ValueError(f"decorator {type(proc).__name__} has no BT.CPP mapping")


MAX_MSEC = 2**32 - 1  # BT.CPP reads Timeout's msec as an unsigned int


def _msec(seconds: float) -> str:
    # BT.CPP parses msec as an unsigned int and stops at a '.', so "1.5" would run as a
    # 1 ms timeout (test_btcpp_runtime.py::test_btcpp_truncates_a_fractional_msec)
    ms = seconds * 1000.0
    whole = round(ms) if math.isfinite(ms) else -1
    if not (math.isclose(ms, whole, rel_tol=1e-12, abs_tol=1e-9) and 0 < whole <= MAX_MSEC):
        raise ValueError(
            f"Timeout of {seconds!r} s: BT.CPP's msec is a whole number of milliseconds "
            f"(1 to {MAX_MSEC})"
        )
    return str(whole)


def _esc(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _tree_id(name: str, leaf_ids: set[str]) -> str:
    """The root's name, unless it is a node ID: BT.CPP refuses a BehaviorTree ID that
    names a registered node ("must not use the name of a registered Node"), e.g. a tree
    whose root is a leaf ``Wait`` or a skill named ``Sequence``."""
    taken = leaf_ids | BTCPP_NODE_IDS | set(CUSTOM_CONTROLS)
    while name in taken:
        name += "Tree"
    return name


def export_btcpp(tree: Tree, *, registry: Registry | None = None) -> str:
    """The tree as BehaviorTree.CPP v4 XML text: one ``BehaviorTree`` whose ID is the
    root's name (with ``Tree`` appended while that names a node ID, which BT.CPP refuses)
    and a ``TreeNodesModel`` declaring every leaf and custom control with its ports.

    ``registry`` maps primitive classes back to the IDs they are registered under (default:
    the class name). Raises ``ValueError`` for a processor without a BT.CPP mapping.
    """
    ex = _Exporter(tree, registry)
    params = ""
    if tree.params:
        params = (
            f" _mt_params={quoteattr(_json({n: spec_json(s) for n, s in tree.params.items()}))}"
        )
    ex.node(tree.root, 2)
    tree_id = _tree_id(tree.root.name, set(ex.leaves))
    head = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<root BTCPP_format="4" main_tree_to_execute={quoteattr(tree_id)}>',
        f"  <BehaviorTree ID={quoteattr(tree_id)}{params}>",
    ]
    return "\n".join([*head, *ex.lines, "  </BehaviorTree>", *ex.model(), "</root>", ""])
