"""motiontree.record: tick samples, crash-safe MCAP recordings and Fig. 8-style plots."""

from motiontree.record.errors import RecordingError, RecordingFileError, SampleFormatError
from motiontree.record.trace import TickSample

__all__ = ["RecordingError", "RecordingFileError", "SampleFormatError", "TickSample"]
