"""The typed error and warning of the BehaviorTree.CPP importer."""

from __future__ import annotations

from motiontree.tree import TreeDefinitionError


class InteropError(TreeDefinitionError):
    """A BT.CPP XML file cannot be mapped onto a motiontree tree.

    A :class:`~motiontree.tree.TreeDefinitionError` (so the CLI reports it like a YAML
    error): ``file``, ``line``, ``node_path`` (the element's path, e.g.
    ``Insert/Config/Branch1``), ``field`` (the attribute) and ``reason``; ``element`` is the
    XML tag.
    """

    def __init__(
        self,
        reason: str,
        *,
        file: str = "<string>",
        line: int = 0,
        element: str = "",
        node_path: str = "",
        field: str = "",
    ) -> None:
        self.element = element
        where = f"<{element}> " if element else ""
        super().__init__(f"{where}{reason}", file=file, line=line, node_path=node_path, field=field)


class InteropWarning(UserWarning):
    """A BT.CPP construct was imported onto the nearest motiontree processor, which ticks
    differently (``docs/interop.md``, "Checked against BT.CPP itself"); the message names
    the file, line, element and the difference."""
