"""Typed errors of the motion package: every one names its source, field and reason."""

from __future__ import annotations

from motiontree._errors import TransportableError


class MotionConfigError(TransportableError, ValueError):
    """A motion parameter is malformed: unknown key, wrong shape, NaN/inf or out of range.

    ``source`` is the contribution (primitive / skill name, or ``"MotionConfig"``),
    ``field`` the parameter key as in Table I (``k_3``, ``phi_F2``, ...), ``reason`` a
    plain sentence. ``file``, ``line`` and ``node`` are filled in by loaders that know them.
    """

    def __init__(
        self,
        source: str,
        field: str,
        reason: str,
        *,
        file: str | None = None,
        node: str | None = None,
        line: int = 0,
    ) -> None:
        self.source = source
        self.field = field
        self.reason = reason
        self.file = file
        self.node = node
        self.line = line
        """The line of the value in ``file`` (0: unknown)."""
        where = f"{file}:{line}: " if file and line else f"{file}: " if file else ""
        at = f"node '{node}', " if node else ""
        super().__init__(f"{where}{at}source '{source}', field '{field}': {reason}")


class UnsafeMotionConfig(MotionConfigError):  # noqa: N818 - the contract's name
    """A well-formed config that violates a safety rule (e.g. an under-damped axis)."""
