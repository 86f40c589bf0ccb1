"""Reading recordings back: truncated, damaged, foreign files; status_at for the renderer."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motiontree.record.errors import RecordingError, RecordingFileError, SampleFormatError
from motiontree.record.mcap_reader import read_recording, read_samples, status_at
from motiontree.record.mcap_recorder import McapRecorder

from ._helpers import FakeClock, make_recorder, snapshot
from ._synthetic import experiment_b


def test_every_truncation_reads_a_prefix(tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    path = tmp_path / "full.mcap"
    clock = FakeClock()
    samples = experiment_b(60)
    rec, _ = make_recorder(path, clock, flush_interval_s=0.2)
    for s in samples:
        clock.now_s += 0.05  # a chunk every 4 samples
        rec.write(s)
    rec.close()
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    counts = []
    with caplog.at_level(logging.ERROR):  # the incomplete-file warnings are expected here
        for end in range(len(b"\x89MCAP0\r\n"), len(data), max(1, len(data) // 150)):
            cut.write_bytes(data[:end])
            recording = read_recording(cut)
            assert not recording.complete
            counts.append(len(recording.samples))
            assert [s.t_s for s in recording.samples] == [s.t_s for s in samples[: counts[-1]]]
    assert counts == sorted(counts) and counts[-1] == 60 and counts[0] == 0


def test_damaged_chunk_is_skipped_and_counted(tmp_path: Path) -> None:
    path = tmp_path / "full.mcap"
    clock = FakeClock()
    rec, _ = make_recorder(path, clock, flush_interval_s=0.2, compression="none")
    for s in experiment_b(40):
        clock.now_s += 0.05
        rec.write(s)
    rec.close()
    data = bytearray(path.read_bytes())
    # Flip a byte inside a later chunk's payload (a t_s digit of a middle sample).
    where = data.index(b'"t_s":1.0')
    data[where + 6] ^= 0x01
    path.write_bytes(bytes(data))
    recording = read_recording(path)
    assert recording.bad_chunks == 1 and not recording.complete
    assert 30 <= len(recording.samples) < 40


def test_missing_and_non_mcap_files(tmp_path: Path) -> None:
    with pytest.raises(RecordingFileError, match="cannot open"):
        read_samples(tmp_path / "nope.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"this is not an mcap file at all")
    with pytest.raises(RecordingFileError, match="not an MCAP file"):
        read_samples(junk)
    empty = tmp_path / "empty.mcap"
    empty.write_bytes(b"")
    with pytest.raises(RecordingFileError, match="not an MCAP file"):
        read_samples(empty)


def test_a_run_killed_before_its_first_chunk_leaves_a_valid_empty_file(tmp_path: Path) -> None:
    rec, fsyncs = make_recorder(tmp_path / "a.mcap", FakeClock(), metadata={"task": "piston"})
    assert len(fsyncs) == 1  # the header was made durable at once
    recording = read_recording(snapshot(rec.path, tmp_path / "killed.mcap"))
    assert recording.samples == [] and not recording.complete
    assert recording.metadata == {"task": "piston"}
    rec.close()


def test_status_at_picks_the_last_tick_at_or_before(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    samples = experiment_b(160)
    with McapRecorder(path) as rec:
        for s in samples:
            rec.write(s)
    assert status_at(path, 1.0) == dict(samples[20].statuses)  # exactly on tick 20
    assert status_at(path, 1.02) == dict(samples[20].statuses)  # between ticks 20 and 21
    assert status_at(path, 5.5)["root/Shake"] == "RUNNING"
    assert status_at(path, 100.0) == dict(samples[-1].statuses)
    with pytest.raises(RecordingError, match="before the first tick"):
        status_at(path, -1.0)
    with pytest.raises(SampleFormatError):
        status_at(path, float("nan"))


def test_status_at_on_empty_and_truncated_recordings(tmp_path: Path) -> None:
    clock = FakeClock()
    path = tmp_path / "run.mcap"
    rec, _ = make_recorder(path, clock)
    with pytest.raises(RecordingError, match="no /tree/status"):
        status_at(snapshot(path, tmp_path / "empty.mcap"), 0.0)
    for s in experiment_b(30):
        clock.now_s += 0.1
        rec.write(s)
    killed = snapshot(path, tmp_path / "killed.mcap")
    assert status_at(killed, 0.5) == {"root": "RUNNING", "root/Align": "RUNNING"}
    rec.close()


@pytest.fixture(scope="module")
def small_recording(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    path = tmp_path_factory.mktemp("fuzz") / "small.mcap"
    clock = FakeClock()
    rec, _ = make_recorder(path, clock, flush_interval_s=0.2, metadata={"k": "v"})
    for s in experiment_b(24):
        clock.now_s += 0.05
        rec.write(s)
    rec.close()
    return path.read_bytes()


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_damaged_files_give_samples_or_a_typed_error(
    small_recording: bytes, tmp_path: Path, data: st.DataObject
) -> None:
    raw = bytearray(small_recording)
    end = data.draw(st.integers(0, len(raw)), label="truncate_at")
    flips = data.draw(st.lists(st.integers(0, len(raw) - 1), max_size=4), label="flips")
    for i in flips:
        raw[i] ^= data.draw(st.integers(1, 255))
    path = tmp_path / "damaged.mcap"
    path.write_bytes(bytes(raw[:end]))
    logging.disable(logging.WARNING)
    try:
        recording = read_recording(path)
    except RecordingError:
        return  # typed, names the file
    finally:
        logging.disable(logging.NOTSET)
    # Whatever came back is real data: a subsequence of what was written, in order.
    written = [round(k * 0.05, 9) for k in range(24)]
    got = [round(s.t_s, 9) for s in recording.samples]
    assert all(t in written for t in got) and got == sorted(got)
