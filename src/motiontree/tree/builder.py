"""The tree-file builder: one pass over a parsed document that builds nodes and collects
every definition error (file, line, node path, field) instead of stopping at the first.

This module holds the document level and the by-name references (skills, procedures, the
check of definitions the tree never uses); its parts live next to it: shared state in
:mod:`~motiontree.tree.build_state`, definitions in :mod:`~motiontree.tree.definitions`,
param binding in :mod:`~motiontree.tree.param_binding`, conditions in
:mod:`~motiontree.tree.condition_builder` and node kinds in :mod:`~motiontree.tree.node_kinds`.
"""

from __future__ import annotations

from typing import Any

from motiontree.tree.build_state import INSTANCE_KEYS, TOP_KEYS, Spec, as_loc, key_line
from motiontree.tree.definitions import Definitions
from motiontree.tree.node import Node
from motiontree.tree.node_kinds import NodeKinds
from motiontree.tree.skill import Procedure
from motiontree.tree.yaml_marks import line_of


class Builder(NodeKinds, Definitions):
    """One pass over a document; collects errors instead of stopping at the first."""

    # ------------------------------------------------------------------ document
    def build(self, doc: Any) -> Node | None:
        if not isinstance(doc, dict):
            self.err("a tree file is a mapping with 'skills' and 'tree'", line=line_of(doc, 1))
            return None
        skills = self._declarations(doc)
        if "tree" not in doc:
            self.err("missing 'tree' (the root node)", line=line_of(doc, 1), field="tree")
            return None
        root = self.node(doc["tree"], "", (), frozenset(self.tree_params), key_line(doc, "tree"))
        self._check_unused(skills)
        return root

    def _declarations(self, doc: dict[str, Any]) -> dict[Any, Any]:
        """Check the top-level keys, declare the tree params, collect the definitions;
        returns the ``skills`` mapping (empty if it is not one)."""
        for k in doc:
            if k not in TOP_KEYS:
                self.err(
                    f"unknown top-level key; expected {sorted(TOP_KEYS)}",
                    line=key_line(doc, k),
                    field=str(k),
                )
        if "params" in doc:
            for spec in self._param_decls(doc["params"], "<tree>", key_line(doc, "params")):
                self.tree_params[spec.name] = spec
                self.key_types[spec.name] = (spec.type, "<tree>")
                self.key_specs[spec.name] = spec
        skills = doc.get("skills") or {}
        if not isinstance(skills, dict):
            self.err(
                "'skills' must be a mapping name -> definition",
                line=key_line(doc, "skills"),
                field="skills",
            )
            skills = {}
        for name, d in skills.items():
            if not (isinstance(name, str) and name):  # YAML reads `1:` as an int key
                self.err(
                    f"a skill name is a non-empty string, got {type(name).__name__} {name!r}",
                    line=key_line(skills, name),
                    path="skills",
                    field=str(name),
                )
                continue
            self._collect_def(name, d, key_line(skills, name))
        return skills

    def _check_unused(self, skills: dict[Any, Any]) -> None:
        # definitions the tree never instantiates are still checked, so errors do not wait
        # until someone uses them: as if instantiated at the root, so the tree-level params
        # are in scope (their conditions may read them); required params cannot be judged
        # there (no call site), so every other key counts as provided
        unused_scope = _AnyKey(self.tree_params)
        unused = [n for n in self.defs if n not in self.used]
        nested: set[str] = set()
        for n in unused:
            _skill_refs(self.defs[n], nested)
        # outermost first: a definition used only inside another unused one is then checked
        # in its place, with the enclosing definition's params in scope too
        for name in [n for n in unused if n not in nested] + [n for n in unused if n in nested]:
            if name not in self.used:
                self._skill(
                    name,
                    as_loc({"skill": name}, key_line(skills, name)),
                    f"skills/{name}",
                    (),
                    unused_scope,
                    key_line(skills, name),
                )

    # ------------------------------------------------------------------ nodes
    def node(
        self, spec: Any, prefix: str, stack: tuple[str, ...], keys: frozenset[str], line: int
    ) -> Node | None:
        if isinstance(spec, str):
            spec = as_loc({"skill": spec}, line)
        if not isinstance(spec, dict):
            self.err("a node is a skill name or a mapping", line=line, path=prefix or "<root>")
            return None
        line = line_of(spec, line)
        forms = [k for k in ("skill", "procedure", "processor", "decorator") if k in spec]
        if len(forms) != 1:
            self.err(
                "a node needs exactly one of skill / procedure / processor / decorator",
                line=line,
                path=prefix or "<root>",
                field=",".join(forms),
            )
            return None
        form = forms[0]
        label = spec.get(form)
        given = spec.get("name")
        if given is not None and not (isinstance(given, str) and given):
            self.err(
                f"a node name is a non-empty string, got {type(given).__name__} {given!r}",
                line=key_line(spec, "name"),
                path=f"{prefix}/{label}" if prefix else str(label),
                field="name",
            )
            return None
        name = str(given or label)
        path = f"{prefix}/{name}" if prefix else name
        if form == "skill":
            return self._skill(str(label), spec, path, stack, keys, line)
        if form == "procedure":
            return self._procedure(str(label), spec, path, stack, keys, line)
        if form == "processor":
            return self._compound(spec, spec, path, stack, keys, line, [], None)
        return self._decorator(str(label), spec, path, stack, keys, line)

    def _skill(
        self,
        label: str,
        spec: Spec,
        path: str,
        stack: tuple[str, ...],
        keys: frozenset[str],
        line: int,
    ) -> Node | None:
        self._check_keys(spec, INSTANCE_KEYS | {"skill"}, path)
        if label in stack:
            self.err(
                f"cyclic skill reference: {' -> '.join((*stack, label))}",
                line=line,
                path=path,
                field="skill",
            )
            return None
        d = self.defs.get(label)
        self.used.add(label)
        if d is None:
            if label in self.registry:
                return self._primitive(label, as_loc({}, line), spec, path, keys, line, label)
            known = sorted(set(self.defs) | set(self.registry))
            self.err(
                f"unknown skill {label!r}; known: {known}", line=line, path=path, field="skill"
            )
            return None
        if "primitive" in d:
            return self._primitive(str(d["primitive"]), d, spec, path, keys, line, label)
        return self._compound(
            d, spec, path, (*stack, label), keys, line, self.def_specs.get(label, []), label
        )

    def _procedure(
        self,
        ptype: str,
        spec: Spec,
        path: str,
        stack: tuple[str, ...],
        keys: frozenset[str],
        line: int,
    ) -> Node | None:
        self._check_keys(spec, frozenset({"procedure", "name"}), path)
        impls = self.by_type.get(ptype, [])
        if not impls:
            self.err(
                f"no skill implements procedure type {ptype!r}",
                line=line,
                path=path,
                field="procedure",
            )
            return None
        nodes = [
            self._skill(n, as_loc({"skill": n}, line), f"{path}/{n}", stack, keys, line)
            for n in impls
        ]
        ok = [n for n in nodes if n is not None]
        if len(ok) != len(nodes):
            return None
        return Procedure(str(spec.get("name") or ptype), ok, skill_type=ptype)


class _AnyKey(frozenset[str]):
    """The scope of a definition checked without a call site: iterating it gives the keys
    known to be in scope (the tree-level params, plus what enclosing definitions declare),
    whose types conditions are checked against; membership says "every blackboard key may
    be provided", so a required param is not reported missing."""

    def __contains__(self, key: object) -> bool:
        return True

    def __or__(self, other: Any) -> _AnyKey:
        return _AnyKey(frozenset(self).union(other))


def _skill_refs(spec: Any, out: set[str]) -> None:
    """Collect the skill names a definition's subtree instantiates by name."""
    if isinstance(spec, str):
        out.add(spec)
    elif isinstance(spec, dict):
        if isinstance(spec.get("skill"), str):
            out.add(spec["skill"])
        kids = spec.get("children")
        for kid in kids if isinstance(kids, list) else []:
            _skill_refs(kid, out)
        if spec.get("child") is not None:
            _skill_refs(spec["child"], out)
