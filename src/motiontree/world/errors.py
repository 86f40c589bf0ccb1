"""Exception types of the world package.

Every error names what it is about (object id or label, ontology class, file, or the
location inside a condition spec) so a user can fix the input without reading our code.
"""

from __future__ import annotations

from motiontree._errors import TransportableError


class WorldError(TransportableError):
    """Base class of every error raised by :mod:`motiontree.world`."""


class WorldModelError(WorldError):
    """A scene-graph operation was asked about an unknown or invalid object.

    ``subject`` is the object id or label concerned (or ``None``), ``field`` the property
    or argument at fault (or ``None``), ``reason`` a human sentence.
    """

    def __init__(
        self, reason: str, *, subject: int | str | None = None, field: str | None = None
    ) -> None:
        self.reason = reason
        self.subject = subject
        self.field = field
        where = ""
        if subject is not None:
            where += f"object {subject!r}"
        if field is not None:
            where += f"{', ' if where else ''}field {field!r}"
        super().__init__(f"{where}: {reason}" if where else reason)


class OntologyError(WorldError):
    """An ontology class is unknown, duplicated, or would create a subclass cycle."""

    def __init__(self, reason: str, *, class_name: str | None = None) -> None:
        self.reason = reason
        self.class_name = class_name
        super().__init__(f"class {class_name!r}: {reason}" if class_name else reason)


class TurtleFormatError(WorldError):
    """A Turtle file (scene or ontology) cannot be read or written.

    ``file`` is the path (or ``"<string>"``); ``line`` the 1-based line of the offending
    text (0 when unknown, e.g. for a scene being written); ``node`` the RDF subject
    concerned, as Turtle (``mt:Piston-3``); ``field`` the predicate or property at fault.
    ``str()`` gives ``file:line: node N: field F: reason`` so editors can jump to the spot.
    """

    def __init__(
        self,
        reason: str,
        *,
        file: str = "<string>",
        node: str | None = None,
        line: int = 0,
        field: str | None = None,
    ) -> None:
        self.reason = reason
        self.file = file
        self.node = node
        self.line = line
        self.field = field
        where = f"{file}:{line}:" if line else f"{file}:"
        if node:
            where += f" node {node}:"
        if field:
            where += f" field {field}:"
        super().__init__(f"{where} {reason}")


class ConditionSpecError(WorldError):
    """A condition spec (the YAML form) or a parsed condition is invalid.

    ``path`` locates the problem inside the spec, e.g. ``"[1].property[2]"`` is the third
    element of the ``property`` condition that is the second item of a top-level list.
    """

    def __init__(self, path: str, reason: str) -> None:
        self.path = path
        self.reason = reason
        super().__init__(f"at {path or '<root>'}: {reason}")


class ConditionEvaluationError(WorldError):
    """A well-formed condition could not be evaluated against the current world.

    Raised for values that cannot be compared (e.g. ``"red" > 10``) or objects missing the
    geometry an Allen relation needs; a missing *property* makes a comparison false instead.
    """

    def __init__(self, condition: str, reason: str) -> None:
        self.condition = condition
        self.reason = reason
        super().__init__(f"{condition}: {reason}")
