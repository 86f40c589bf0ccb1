"""Errors of the static analyser; each names the file, the node and the field."""

from __future__ import annotations

from motiontree._errors import TransportableError


class AnalysisError(TransportableError):
    """A tree cannot be analysed: a motion primitive's static contribution is malformed.

    ``str()`` is one line, ``file: node PATH: field FIELD: reason``, like the loader's
    :class:`~motiontree.tree.errors.TreeDefinitionError`.
    """

    def __init__(
        self, reason: str, *, file: str = "<python>", node_path: str = "", field: str = ""
    ) -> None:
        self.reason = reason
        self.file = file
        self.node_path = node_path
        self.field = field
        super().__init__(f"{file}: node {node_path or '<root>'}: field {field or '-'}: {reason}")


class LibraryError(Exception):
    """A ``--library MODULE[:ATTR]`` or ``--world`` argument cannot be turned into a
    registry / world model; names the argument and why."""
