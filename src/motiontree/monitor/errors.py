"""Typed errors of the monitor: each names the option or field it is about."""

from __future__ import annotations

from motiontree._errors import TransportableError


class MonitorError(TransportableError, ValueError):
    """The monitor cannot start as asked: ``field`` names the option (``--bind``,
    ``--port``, ``recording``, ...), ``reason`` says what is wrong."""

    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"monitor: {field}: {reason}")
