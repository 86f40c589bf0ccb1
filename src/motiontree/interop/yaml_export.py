"""Write a tree as a motiontree YAML tree file (docs/tree-format.md), e.g. after importing
BehaviorTree.CPP XML, so ``load_tree`` gives an equivalent tree back.

Primitives become instances of registered primitives (or of a one-line definition when
their skill type differs from the implementation), compound skills with params or a skill
type become definitions, plain processors and decorators stay inline, procedures become
their implementations' definitions with ``type:``.
"""

from __future__ import annotations

from typing import Any

import yaml

from motiontree.interop.btcpp_export import spec_json
from motiontree.tree import Node, ParamSpec, Registry, Tree

COND_FIELDS = ("pre", "post", "hold")


class _Writer:
    def __init__(self, tree: Tree, registry: Registry | None) -> None:
        self.tree = tree
        self.names: dict[type, str] = {}
        if registry is not None:
            for name in registry:
                self.names.setdefault(registry.get(name), name)
        self.skills: dict[str, dict[str, Any]] = {}
        self.reserved = set(self.names.values())
        #: blackboard key a remap names -> the param bound to it first (tree order)
        self.targets: dict[str, ParamSpec] = {}

    def remapped(self, node: Node, remap: dict[str, str]) -> dict[str, str]:
        for param, key in remap.items():
            self.targets.setdefault(key, node.specs[param])
        return remap

    def impl(self, node: Node) -> str:
        return self.names.get(type(node), type(node).__name__)

    def define(self, wanted: str, body: dict[str, Any]) -> str:
        """A new definition under ``wanted`` (or ``wanted_2``...); returns its name."""
        name, k = wanted, 1
        while name in self.skills or name in self.reserved:
            if self.skills.get(name) == body:
                return name
            k += 1
            name = f"{wanted}_{k}"
        self.skills[name] = body
        return name

    def conds(self, node: Node, out: dict[str, Any]) -> None:
        for f in COND_FIELDS:
            conds = getattr(node, f)
            # one condition is written as itself: a YAML list would be read as all(list)
            if len(conds) == 1:
                out[f] = conds[0].to_spec()
            elif conds:
                out[f] = [c.to_spec() for c in conds]

    def own_remap(self, node: Node) -> dict[str, str]:
        scope = getattr(node, "_scope", {})
        return {k: v for k, v in node.remap.items() if k in node.specs and v != scope.get(k, k)}

    def node(self, node: Node) -> Any:
        if node.kind == "primitive":
            return self.primitive(node)
        if node.kind == "procedure":
            return self.procedure(node)
        proc = node.processor  # type: ignore[attr-defined]
        if node.kind == "decorator":
            if any(getattr(node, f) for f in COND_FIELDS) or node.specs:
                raise ValueError(
                    f"{node.path}: a decorator with conditions or params has no YAML form"
                )
            out: dict[str, Any] = {"decorator": proc.name}
            if node.name != proc.name:
                out["name"] = node.name
            out.update(proc.args())
            out["child"] = self.node(node.children[0])
            return out
        children = [self.node(c) for c in node.children]
        if not node.specs and node.skill_type == node.name:
            out = {"processor": proc.name}
            if node.name != proc.name:
                out["name"] = node.name
            out.update(proc.args())
            self.conds(node, out)
            out["children"] = children
            return out
        body: dict[str, Any] = {}
        if node.specs:
            body["params"] = {n: spec_json(s) for n, s in node.specs.items()}
        body["processor"] = proc.name
        body.update(proc.args())
        body["children"] = children
        if node.skill_type != node.name:
            # the loader gives a compound instance its own name as type unless told
            body["type"] = node.skill_type
        label = self.define(node.skill_type, body)
        inst: dict[str, Any] = {"skill": label}
        if node.name != label:
            inst["name"] = node.name
        if node.consts:
            inst["params"] = dict(node.consts)
        remap = self.remapped(node, self.own_remap(node))
        if remap:
            inst["remap"] = remap
        self.conds(node, inst)
        return inst

    def primitive(self, node: Node) -> dict[str, Any]:
        impl = self.impl(node)
        label = impl
        if node.skill_type != impl:
            label = self.define(node.skill_type, {"primitive": impl})
            if label != node.skill_type:
                self.skills[label]["type"] = node.skill_type
        out: dict[str, Any] = {"skill": label}
        if node.name != label:
            out["name"] = node.name
        if node.consts:
            out["params"] = dict(node.consts)
        remap = {k: v for k, v in node.remap.items() if k not in node.consts and v != k}
        if remap:
            out["remap"] = self.remapped(node, remap)
        self.conds(node, out)
        return out

    def procedure(self, node: Node) -> dict[str, Any]:
        ptype = node.skill_type
        for impl in node.children:
            if impl.kind != "primitive":
                raise ValueError(
                    f"{impl.path}: only primitive implementations of a procedure have a YAML form"
                )
            if impl.name in self.skills or impl.name in self.reserved:
                raise ValueError(f"{impl.path}: implementation name {impl.name!r} is taken")
            if {k: v for k, v in impl.remap.items() if v != k}:
                raise ValueError(f"{impl.path}: a procedure implementation cannot remap")
            # the loader expands the procedure to every definition of this type, in order
            body: dict[str, Any] = {"primitive": self.impl(impl), "type": ptype}
            if impl.consts:
                body["params"] = dict(impl.consts)
            self.conds(impl, body)
            self.skills[impl.name] = body
        out: dict[str, Any] = {"procedure": ptype}
        if node.name != ptype:
            out["name"] = node.name
        return out


def tree_to_yaml(tree: Tree, *, registry: Registry | None = None) -> str:
    """The YAML text of ``tree``; ``ValueError`` for constructs the format cannot hold
    (a decorator with conditions, a procedure with compound implementations)."""
    w = _Writer(tree, registry)
    root = w.node(tree.root)
    doc: dict[str, Any] = {}
    params = {n: spec_json(s) for n, s in tree.params.items()}
    # a remap target is a declared key in a tree file (BT.CPP XML creates {key} entries on
    # first use): one no compound skill declares becomes a tree param, typed like the param
    # bound to it and holding its default, so the blackboard starts out the same
    declared = {n for node in tree.nodes() if node.kind != "primitive" for n in node.specs}
    for key, spec in w.targets.items():
        if key not in params and key not in declared:
            default = list(spec.default) if isinstance(spec.default, tuple) else spec.default
            decl: dict[str, Any] = {"type": spec.type}
            if default is not None:
                decl["default"] = default
            if spec.object_class:
                decl["class"] = spec.object_class
            params[key] = decl
    if params:
        doc["params"] = params
    if w.skills:
        doc["skills"] = w.skills
    doc["tree"] = root
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100)
