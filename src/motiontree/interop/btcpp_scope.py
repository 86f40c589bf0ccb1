"""BehaviorTree.CPP's blackboard scoping, resolved when a file is imported: every SubTree
instance has its own scope, as BT.CPP gives it its own blackboard; a name read in a scope is
the key of one motiontree blackboard (one per tree, docs/semantics.md).

BT.CPP looks a name up (``Blackboard::getEntry`` / ``createEntry``): ``@name`` in the root
tree's blackboard; a SubTree port given as a literal (``<SubTree ID="T" x="3"/>``) is an
entry of the SubTree's own; a remapped port (``x="{y}"``, ``x="{=}"``) is the parent's entry
``y``; with ``_autoremap="true"`` every other name not starting with ``_`` is the parent's;
anything else is the SubTree's own. Since the remappings are fixed when the tree is created,
the importer resolves each name once: the root scope's keys are the names themselves, a
SubTree's own entries are prefixed with its path (``Main/Sub/x``).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Scope:
    """One BT.CPP blackboard: the root tree's (``parent`` None) or a SubTree instance's."""

    prefix: str = ""
    parent: Scope | None = None
    remaps: dict[str, str] = field(default_factory=dict)
    """Port name -> the parent's name it is remapped to."""
    constants: dict[str, str] = field(default_factory=dict)
    """Ports given as literals: entries of this scope holding the text."""
    autoremap: bool = False

    def key(self, name: str) -> str:
        """The blackboard key ``name`` reads and writes in this scope."""
        if name.startswith("@"):
            return self.root().key(name[1:])
        if name in self.constants:
            return self.prefix + name
        if self.parent is not None:
            if name in self.remaps:
                return self.parent.key(self.remaps[name])
            if self.autoremap and not name.startswith("_"):
                return self.parent.key(name)
        return self.prefix + name

    def owns(self, name: str) -> bool:
        """Whether ``name`` is an entry of this scope's own blackboard (BT.CPP's ``unset``
        removes only those)."""
        return not name.startswith("@") and self.key(name) == self.prefix + name

    def root(self) -> Scope:
        s = self
        while s.parent is not None:
            s = s.parent
        return s

    def child(
        self, prefix: str, remaps: dict[str, str], constants: dict[str, str], autoremap: bool
    ) -> Scope:
        return Scope(prefix, self, remaps, constants, autoremap)


ROOT = Scope()
"""The scope of a tree that is not inside a SubTree (its names are its keys)."""
