"""The skill library's error: a skill misconfigured, naming its node path and field."""

from __future__ import annotations

from motiontree._errors import TransportableError


class SkillConfigError(TransportableError, ValueError):
    """A skill is misconfigured (a bad motion field, no sink, no target); names the node
    path and the field. Raised inside a tick it becomes a safe hold (docs/safety.md)."""

    def __init__(self, node_path: str, field: str, reason: str, *, file: str = "") -> None:
        self.node_path = node_path
        self.field = field
        self.reason = reason
        self.file = file
        where = f"{file}: " if file else ""
        super().__init__(f"{where}node {node_path}: field {field}: {reason}")
