"""Recording errors name the file / record, the field and the reason."""

from __future__ import annotations

from motiontree.record.errors import RecordingError, RecordingFileError, SampleFormatError


def test_sample_format_error_carries_its_context() -> None:
    err = SampleFormatError("run.mcap#12", "position", "expected 3 numbers, got 2")
    assert (err.source, err.field, err.reason) == (
        "run.mcap#12",
        "position",
        "expected 3 numbers, got 2",
    )
    assert str(err) == "run.mcap#12: field 'position': expected 3 numbers, got 2"
    assert isinstance(err, RecordingError)
    assert isinstance(err, ValueError)


def test_recording_file_error_is_an_os_error_with_path() -> None:
    err = RecordingFileError("/tmp/x.mcap", "not an MCAP file")
    assert err.path == "/tmp/x.mcap"
    assert str(err) == "/tmp/x.mcap: not an MCAP file"
    assert isinstance(err, RecordingError)
    assert isinstance(err, OSError)
