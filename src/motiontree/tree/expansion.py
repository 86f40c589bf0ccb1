"""How many nodes a tree file expands to, counted before anything is built.

A skill definition is instantiated wherever it is named, so a few hundred bytes of
definitions that each name the next ten times expand to billions of nodes (the YAML
sibling of BT.CPP's SubTree fan-out). :func:`check_expansion` counts the nodes of the tree
and of every definition — each definition once, memoised, so the count costs one pass over
the document — and stops at the first place the count passes the budget.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from motiontree._errors import TransportableError

MAX_TREE_NODES = 50_000
"""Default node budget of a tree file (``load_tree(..., max_nodes=...)``): the builder
makes ~20,000 nodes a CPU second (a hostile file answers within ~3 s), and a 10,000-node
tree is already a large one."""


class ExpansionError(TransportableError):
    """The count passed the budget at ``spec`` (a node mapping or skill name from YAML);
    ``skill`` is the definition whose expansion passed it (``None``: the tree itself)."""

    def __init__(self, spec: Any, where: str, skill: str | None = None) -> None:
        self.spec = spec
        self.where = where
        self.skill = skill
        super().__init__(where)


class _Counter:
    def __init__(self, defs: Mapping[str, Any], by_type: Mapping[str, list[str]], budget: int):
        self.defs = defs
        self.by_type = by_type
        self.budget = budget
        self.sizes: dict[str, int] = {}
        self.open: set[str] = set()

    def skill(self, name: str, spec: Any) -> int:
        if name in self.sizes:
            return self.sizes[name]
        d = self.defs.get(name)
        if not isinstance(d, dict) or name in self.open:
            return 1  # a primitive, an unknown name or a cycle (the builder reports those)
        self.open.add(name)
        total = self.body(d, f"skill {name!r}", name)
        self.open.discard(name)
        self.sizes[name] = total
        if total > self.budget:
            raise ExpansionError(spec, f"skill {name!r}", name)
        return total

    def node(self, spec: Any, where: str) -> int:
        if isinstance(spec, str):
            return self.skill(spec, spec)
        if not isinstance(spec, dict):
            return 1
        if isinstance(spec.get("skill"), str):
            return self.skill(spec["skill"], spec)
        if isinstance(spec.get("procedure"), str):
            total = 1 + sum(self.skill(n, spec) for n in self.by_type.get(spec["procedure"], []))
        else:
            total = self.body(spec, where, None)
        if total > self.budget:
            raise ExpansionError(spec, where)
        return total

    def body(self, d: Mapping[str, Any], where: str, skill: str | None) -> int:
        """A compound or decorator: itself and its children (``children`` and ``child``)."""
        kids = d.get("children")
        items = list(kids) if isinstance(kids, list) else []
        if d.get("child") is not None:
            items.append(d["child"])
        total = 1
        for c in items:
            total += self.node(c, where)
            if total > self.budget:
                raise ExpansionError(c, where, skill)
        return total


def check_expansion(
    root: Any, defs: Mapping[str, Any], by_type: Mapping[str, list[str]], budget: int
) -> None:
    """Raise :class:`ExpansionError` if the tree ``root`` or any definition of ``defs``
    expands to more than ``budget`` nodes. A chain of definitions too long to count
    recursively is left to the builder's depth limit."""
    counter = _Counter(defs, by_type, budget)
    try:
        counter.node(root, "the tree")
        for name in defs:
            counter.skill(name, name)
    except RecursionError:
        return
