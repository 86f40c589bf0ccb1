"""Recovering killed recordings: the mcap package's default reader opens the result.

A SIGKILL-ed run leaves an MCAP file without footer and summary; ``mcap.reader.make_reader``
(what Foxglove-like tools do: start from the summary) refuses it. ``recover_recording``
(``motiontree record recover``) must give a finished file holding every message of a
complete record, and the reader's reason text must say exactly how the input ends.
"""

from __future__ import annotations

import logging
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.well_known import MessageEncoding
from mcap.writer import Writer

from motiontree.cli import main
from motiontree.record.errors import RecordingFileError
from motiontree.record.mcap_reader import read_recording
from motiontree.record.mcap_recover import recover_recording

from ._helpers import FakeClock, make_recorder, snapshot
from ._synthetic import experiment_b

BOUNDARY = re.compile(r"file ends on a record boundary at byte (\d+) without the footer")
INSIDE = re.compile(r"file ends inside a record: the [a-z ]+ record at byte offset (\d+) has")
KILLS = 15


def default_reader_messages(path: Path) -> tuple[int, int]:
    """(messages iterated, messages the summary's statistics count) with the default reader."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        return sum(1 for _ in reader.iter_messages()), summary.statistics.message_count


def unfinished(tmp_path: Path, n: int = 40) -> tuple[Path, int]:
    """A recording flushed but never closed: what a kill right after a flush leaves."""
    path = tmp_path / "live.mcap"
    clock = FakeClock()
    rec, _ = make_recorder(path, clock, flush_interval_s=0.2)
    for s in experiment_b(n):
        clock.now_s += 0.05
        rec.write(s)
    rec.flush()
    killed = snapshot(path, tmp_path / "killed.mcap")
    rec.close()
    return killed, n


def spawn_writer(path: Path, warmup_s: float) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [
            sys.executable,
            str(Path(__file__).with_name("_crash_writer.py")),
            str(path),
            str(warmup_s),
        ],
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
    )


@pytest.mark.slow
def test_fifteen_sigkilled_recordings_open_with_the_default_reader_after_recover(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    # killed 0.55 ... 1.25 s after start: after the first flush (0.5 s), at every phase
    # of the flush cycle
    recovered = 0
    for batch in range(0, KILLS, 3):  # three writers at a time on the 2 shared cores
        children = []
        for k in range(batch, batch + 3):
            path = tmp_path / f"killed{k}.mcap"
            children.append((path, spawn_writer(path, 0.55 + 0.05 * k)))
        for _, child in children:
            try:
                assert child.stdout is not None
                assert child.stdout.readline().startswith("steady")
                child.send_signal(signal.SIGKILL)
                assert child.wait(timeout=10) == -signal.SIGKILL
            finally:
                if child.poll() is None:
                    child.kill()
                    child.wait()
        for path, _ in children:
            with caplog.at_level(logging.ERROR):  # "incomplete" warnings are the point here
                before = read_recording(path)
            assert not before.complete
            m = BOUNDARY.search(before.reason) or INSIDE.search(before.reason)
            assert m is not None, before.reason
            if m.re is BOUNDARY:
                assert int(m.group(1)) == path.stat().st_size
            out = path.with_suffix(".recovered.mcap")
            rec = recover_recording(path, out)
            assert rec.messages == before.messages_read > 0
            assert default_reader_messages(out) == (rec.messages, rec.messages)
            after = read_recording(out)
            assert after.complete and after.samples == before.samples
            assert after.metadata == {"test": "sigkill"}
            recovered += 1
    assert recovered == KILLS


def test_reason_on_a_record_boundary_says_the_footer_is_missing(tmp_path: Path) -> None:
    killed, n = unfinished(tmp_path)
    size = killed.stat().st_size
    recording = read_recording(killed)
    assert len(recording.samples) == n and not recording.complete
    assert recording.reason == (
        f"file ends on a record boundary at byte {size} without the footer and summary of a "
        "finished recording (the writer did not reach close(): killed?)"
    )


def test_reason_inside_a_record_gives_its_offset(tmp_path: Path) -> None:
    killed, _ = unfinished(tmp_path)
    data = killed.read_bytes()
    cut = tmp_path / "cut.mcap"
    for missing in (1, 7, len(data) // 3):
        cut.write_bytes(data[:-missing])
        recording = read_recording(cut)
        m = INSIDE.search(recording.reason) or re.search(
            r"(\d+) bytes of a record header at byte offset (\d+)", recording.reason
        )
        assert m is not None, recording.reason
        offset = int(m.group(m.lastindex or 1))
        assert offset < len(data) - missing  # the record starts before the cut
        if m.re is INSIDE:
            present = int(recording.reason.rsplit(", ", 1)[1].split()[0])
            assert present == len(data) - missing - offset


def test_recover_skips_a_damaged_chunk_and_keeps_the_rest(tmp_path: Path) -> None:
    path = tmp_path / "full.mcap"
    clock = FakeClock()
    rec, _ = make_recorder(path, clock, flush_interval_s=0.2, compression="none")
    for s in experiment_b(40):
        clock.now_s += 0.05
        rec.write(s)
    rec.close()
    data = bytearray(path.read_bytes())
    data[data.index(b'"t_s":1.0') + 6] ^= 0x01  # one digit of a middle sample: CRC fails
    path.write_bytes(bytes(data))
    damaged = read_recording(path)
    out = tmp_path / "fixed.mcap"
    result = recover_recording(path, out)
    assert result.bad_chunks == 1 and result.messages == damaged.messages_read
    assert default_reader_messages(out) == (result.messages, result.messages)
    assert read_recording(out).samples == damaged.samples


def test_any_mcap_keeps_metadata_attachments_and_schemaless_channels(tmp_path: Path) -> None:
    path = tmp_path / "foreign.mcap"
    with open(path, "wb") as f:
        w = Writer(f, chunk_size=64)
        w.start(profile="ros2", library="someone else 1.0")
        raw = w.register_channel("/raw", MessageEncoding.JSON, 0)
        for k in range(20):
            w.add_message(raw, k, b'{"k": %d}' % k, publish_time=k, sequence=k)
        w.add_metadata("calibration", {"camera": "left"})
        w.add_attachment(1, 2, "notes.txt", "text/plain", b"hello")
        w.finish()
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: _summary_start(path)])  # the data section alone
    out = tmp_path / "out.mcap"
    result = recover_recording(cut, out)
    assert (result.messages, result.metadata, result.attachments) == (20, 1, 1)
    with open(out, "rb") as f:
        reader = make_reader(f)
        header = reader.get_header()
        assert (header.profile, header.library) == ("ros2", "someone else 1.0")
        assert [m.data for _, _, m in reader.iter_messages()] == [
            b'{"k": %d}' % k for k in range(20)
        ]
        assert [(m.name, m.metadata) for m in reader.iter_metadata()] == [
            ("calibration", {"camera": "left"})
        ]
        assert [(a.name, a.data) for a in reader.iter_attachments()] == [("notes.txt", b"hello")]


def _summary_start(path: Path) -> int:
    from mcap.records import Footer
    from mcap.stream_reader import StreamReader

    with open(path, "rb") as f:
        footer = next(r for r in StreamReader(f).records if isinstance(r, Footer))
    return footer.summary_start


def test_a_finished_file_recovers_to_the_same_samples(tmp_path: Path) -> None:
    path = tmp_path / "done.mcap"
    rec, _ = make_recorder(path, FakeClock())
    samples = experiment_b(10)
    for s in samples:
        rec.write(s)
    rec.close()
    result = recover_recording(path, tmp_path / "again.mcap")
    assert result.input_complete and result.input_reason == ""
    assert read_recording(tmp_path / "again.mcap").samples == samples


def test_cli_recover_writes_and_checks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    killed, _ = unfinished(tmp_path)
    out = tmp_path / "fixed.mcap"
    assert main(["record", "recover", str(killed), str(out)]) == 0
    printed = capsys.readouterr().out
    assert "file ends on a record boundary" in printed and f"wrote {out}: 200 messages" in printed
    assert default_reader_messages(out) == (200, 200)


@pytest.mark.parametrize("case", ["missing", "not_mcap", "same_file"])
def test_cli_recover_refuses_bad_input_naming_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str
) -> None:
    src = tmp_path / "in.mcap"
    if case == "not_mcap":
        src.write_text("hello")
    if case == "same_file":
        src = unfinished(tmp_path)[0]
    out = src if case == "same_file" else tmp_path / "out.mcap"
    assert main(["record", "recover", str(src), str(out)]) == 2
    err = capsys.readouterr().err
    assert str(src) in err
    assert not (tmp_path / "out.mcap.partial").exists()
    if case != "same_file":
        assert not out.exists()
    with pytest.raises(RecordingFileError):
        recover_recording(src, out)
