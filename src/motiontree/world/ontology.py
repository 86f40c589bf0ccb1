"""Type hierarchy of world objects (the paper's ontology, §III-A.2).

The ontology answers one question in the hot path: "is type ``t`` a kind of ``ancestor``?"
(``isType(x, Workpiece)`` holds for a ``Piston``). The answer comes from a closure cached
per class on its first query, so conditions never touch rdflib while the tree ticks;
Turtle I/O lives in :mod:`motiontree.world.turtle`.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import cast

from motiontree.world.errors import OntologyError

ROOT_CLASS = "Thing"


class Ontology:
    """A set of named classes with (possibly multiple) parents.

    >>> onto = Ontology()
    >>> onto.add_class("Workpiece", "Thing")
    >>> onto.add_class("Piston", "Workpiece")
    >>> onto.is_subclass("Piston", "Workpiece")
    True

    ``Thing`` always exists and is the root. Adding a class whose parent is ``None`` makes
    it a direct child of ``Thing``. Calling :meth:`add_class` again for an existing class
    adds another parent (RDF allows several ``rdfs:subClassOf``).
    """

    def __init__(self) -> None:
        self._parents: dict[str, set[str]] = {ROOT_CLASS: set()}
        # name -> every ancestor including itself, filled per class on its first query:
        # the whole closure of a 10,000-class chain would hold 50 million names
        self._closure: dict[str, frozenset[str]] = {}

    def add_class(self, name: str, parent: str | None = None) -> None:
        """Declare ``name`` as a subclass of ``parent`` (``Thing`` when ``None``)."""
        if not isinstance(name, str) or not name:
            raise OntologyError("class name must be a non-empty string", class_name=str(name))
        parent = ROOT_CLASS if parent is None else parent
        if parent not in self._parents:
            raise OntologyError(f"unknown parent class {parent!r}", class_name=name)
        if name == ROOT_CLASS:
            raise OntologyError("the root class cannot have a parent", class_name=name)
        if name in self._parents and self.is_subclass(parent, name):
            raise OntologyError(
                f"making it a subclass of {parent!r} creates a cycle", class_name=name
            )
        self._parents.setdefault(name, set()).add(parent)
        self._closure.clear()

    def has_class(self, name: str) -> bool:
        """Whether ``name`` is a declared class."""
        return name in self._parents

    def classes(self) -> list[str]:
        """All class names, sorted."""
        return sorted(self._parents)

    def parents(self, name: str) -> frozenset[str]:
        """Direct parents of ``name`` (empty for ``Thing``)."""
        self._require(name)
        return frozenset(self._parents[name])

    def ancestors(self, name: str) -> frozenset[str]:
        """``name`` and every class it is (transitively) a subclass of."""
        self._require(name)
        got = self._ancestors(name)
        return cast(frozenset[str], got)  # _require: a known class, so never None

    def is_subclass(self, t: str, ancestor: str) -> bool:
        """Whether ``t`` is ``ancestor`` or a transitive subclass of it (reflexive).

        Unknown names are not errors here: an unknown ``t`` is a subclass only of itself,
        so the check stays cheap and total in the tick loop. Use :meth:`has_class` or
        :func:`motiontree.world.condition_spec.validate_condition` to reject typos at load time.
        """
        if t == ancestor:
            return True
        anc = self._ancestors(t)
        return anc is not None and ancestor in anc

    def edges(self) -> list[tuple[str, str]]:
        """Every ``(class, parent)`` pair, sorted — the ``rdfs:subClassOf`` triples."""
        return sorted((c, p) for c, ps in self._parents.items() for p in ps)

    def __contains__(self, name: object) -> bool:
        return name in self._parents

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Ontology) and self._parents == other._parents

    __hash__ = None  # type: ignore[assignment]  # mutable

    def _require(self, name: str) -> None:
        if name not in self._parents:
            raise OntologyError("unknown class", class_name=name)

    def _ancestors(self, name: str) -> frozenset[str] | None:
        got = self._closure.get(name)
        if got is None:
            if name not in self._parents:
                return None
            # an iterative walk: a chain deeper than Python's recursion limit is a valid file
            seen = {name}
            stack = [name]
            while stack:
                for p in self._parents[stack.pop()]:
                    if p not in seen:
                        seen.add(p)
                        stack.append(p)
            got = self._closure[name] = frozenset(seen)
        return got


def ontology_from_edges(edges: Iterable[tuple[str, str | None]]) -> Ontology:
    """Build an ontology from ``(class, parent)`` pairs given in any order.

    Linear in the number of edges (Kahn's topological sort); a parent never declared,
    the root given a parent, or a cycle is an :class:`OntologyError` naming a class.
    """
    order: list[str] = []
    parents: dict[str, set[str]] = {}
    for name, parent in edges:
        if name == ROOT_CLASS:
            if parent is None:
                continue  # "Thing is a class": true, nothing to add
            raise OntologyError(
                f"the root class cannot be a subclass of {parent!r}", class_name=name
            )
        if not isinstance(name, str) or not name:
            raise OntologyError("class name must be a non-empty string", class_name=str(name))
        if name not in parents:
            parents[name] = set()
            order.append(name)
        parents[name].add(ROOT_CLASS if parent is None else parent)
    for name in order:
        for parent in sorted(parents[name]):
            if parent != ROOT_CLASS and parent not in parents:
                raise OntologyError(f"parent {parent!r} is never declared", class_name=name)
    children: dict[str, list[str]] = {}
    waiting = {name: len(ps) for name, ps in parents.items()}
    for name in order:
        for parent in parents[name]:
            children.setdefault(parent, []).append(name)
    ready = [ROOT_CLASS]
    placed = 0
    while ready:
        for child in children.get(ready.pop(), ()):
            waiting[child] -= 1
            if waiting[child] == 0:
                ready.append(child)
                placed += 1
    if placed < len(order):
        # what is left waits on itself: a cycle (and every class below it)
        left = [name for name in order if waiting[name] > 0]
        raise OntologyError(f"subclass edges form a cycle among {sorted(left)}", class_name=left[0])
    onto = Ontology()
    onto._parents.update(parents)  # acyclic and complete: checked above
    return onto
