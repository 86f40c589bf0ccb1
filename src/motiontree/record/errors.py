"""Errors raised by the recording package, each naming the file, the record and the field."""

from __future__ import annotations

from motiontree._errors import TransportableError


class RecordingError(TransportableError):
    """Base class of every error the recording side raises."""


class SampleFormatError(RecordingError, ValueError):
    """A tick sample (in memory or read from a file) has a missing or malformed field.

    ``source`` names where the sample came from (a file path and record index, or
    ``"<dict>"``), ``field`` the offending field and ``reason`` what was wrong with it.
    Example: ``SampleFormatError("run.mcap#12", "position", "expected 3 numbers, got 2")``.
    """

    def __init__(self, source: str, field: str, reason: str) -> None:
        self.source = source
        self.field = field
        self.reason = reason
        super().__init__(f"{source}: field '{field}': {reason}")


class RecordingFileError(RecordingError, OSError):
    """A recording file cannot be written or read (missing, not MCAP, closed recorder)."""

    def __init__(self, path: str, reason: str) -> None:
        self.path = path
        self.reason = reason
        super().__init__(f"{path}: {reason}")
