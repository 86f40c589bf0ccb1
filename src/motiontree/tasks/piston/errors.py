"""Errors of the piston task: bad skill fields, bad experiment specs, bad CLI input."""

from __future__ import annotations

from motiontree._errors import TransportableError


class PistonTaskError(TransportableError):
    """Base of the piston task's errors."""


class ExperimentSpecError(PistonTaskError, ValueError):
    """An experiment / trial specification is invalid; names the field and the reason."""

    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"experiment spec: field {field}: {reason}")
