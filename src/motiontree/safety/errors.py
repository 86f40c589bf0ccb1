"""Typed errors of the safety package; each names the object and field it is about."""

from __future__ import annotations

from motiontree._errors import TransportableError


class SafetyError(TransportableError):
    """Base class of every error raised by :mod:`motiontree.safety`."""


class SafetyConfigError(SafetyError, ValueError):
    """A safety limit or drill parameter is malformed (non-finite, negative, wrong type).

    ``owner`` is the object being configured (``"SafetyLimits"``, ``"FaultyRobot"``, ...),
    ``field`` the argument name, ``reason`` a plain sentence.
    """

    def __init__(self, owner: str, field: str, reason: str) -> None:
        self.owner = owner
        self.field = field
        self.reason = reason
        super().__init__(f"{owner}: field '{field}': {reason}")
