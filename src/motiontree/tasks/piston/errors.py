"""Errors of the piston task: bad skill fields, bad experiment specs, bad CLI input."""

from __future__ import annotations

from motiontree._errors import TransportableError


class PistonTaskError(TransportableError):
    """Base of the piston task's errors."""


class SkillConfigError(PistonTaskError, ValueError):
    """A skill of the Insert tree is misconfigured; names the node path and the field."""

    def __init__(self, node_path: str, field: str, reason: str, *, file: str = "") -> None:
        self.node_path = node_path
        self.field = field
        self.reason = reason
        self.file = file
        where = f"{file}: " if file else ""
        super().__init__(f"{where}node {node_path}: field {field}: {reason}")


class ExperimentSpecError(PistonTaskError, ValueError):
    """An experiment / trial specification is invalid; names the field and the reason."""

    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"experiment spec: field {field}: {reason}")
