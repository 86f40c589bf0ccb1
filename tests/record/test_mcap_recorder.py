"""McapRecorder: round trip, Foxglove-readable layout, flush policy, crash safety."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader

from motiontree.record.errors import RecordingFileError, SampleFormatError
from motiontree.record.mcap_recorder import McapRecorder, read_recording, read_samples
from motiontree.record.schemas import TOPIC_STATUS, TOPIC_TRUTH, TOPICS
from motiontree.record.trace import TickSample

from ._helpers import FakeClock, make_recorder, snapshot
from ._synthetic import experiment_b


def test_round_trip_and_metadata(tmp_path: Path) -> None:
    samples = experiment_b(80)
    path = tmp_path / "run.mcap"
    with McapRecorder(path, metadata={"task": "piston", "seed": "3"}) as rec:
        for s in samples:
            rec.write(s)
    assert rec.closed and rec.samples_written == 80
    recording = read_recording(path)
    assert recording.complete and recording.reason == ""
    assert recording.metadata == {"task": "piston", "seed": "3"}
    assert recording.messages_read == 80 * (len(TOPICS) + 1)  # + the Foxglove pose topic
    back = recording.samples
    assert [s.t_s for s in back] == [s.t_s for s in samples]
    assert [s.active for s in back] == [s.active for s in samples]
    assert [s.wrench for s in back] == [s.wrench for s in samples]
    assert back[42].truth["error_to_true_target"] == list(samples[42].truth["error_to_true_target"])
    assert back[42].blackboard == samples[42].blackboard


def test_finished_file_is_indexed_json_with_jsonschema(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    with McapRecorder(path) as rec:
        for s in experiment_b(10):
            rec.write(s)
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        assert summary.statistics.message_count == 10 * 5
        assert len(summary.chunk_indexes) >= 1
        channels = {c.topic: c for c in summary.channels.values()}
        assert set(TOPICS) <= set(channels)
        assert all(c.message_encoding == "json" for c in channels.values())
        assert all(s.encoding == "jsonschema" for s in summary.schemas.values())
        assert channels[TOPIC_TRUTH].metadata["ground_truth"] == "true"
        times = [m.log_time for _, ch, m in reader.iter_messages(topics=[TOPIC_STATUS])]
    assert times == [round(k * 0.05 * 1e9) for k in range(10)]  # log_time = sim time in ns


def test_flushes_by_wall_clock_age_and_fsyncs(tmp_path: Path) -> None:
    clock = FakeClock()
    rec, fsyncs = make_recorder(tmp_path / "a.mcap", clock, flush_interval_s=0.5)
    for k in range(10):  # 10 samples in 0.45 s of wall time: not yet due
        clock.now_s = k * 0.05
        rec.write(TickSample(t_s=k * 0.05))
    assert rec.flush_count == 0 and len(fsyncs) == 1  # only the header's fsync
    assert read_samples(snapshot(rec.path, tmp_path / "s0.mcap")) == []
    clock.now_s = 0.5  # the oldest pending sample (written at 0.0) is now 0.5 s old
    rec.write(TickSample(t_s=0.5))
    assert rec.flush_count == 1 and len(fsyncs) == 2
    assert len(read_samples(snapshot(rec.path, tmp_path / "s1.mcap"))) == 11
    rec.close()


def test_a_stalled_writer_still_gets_flushed(tmp_path: Path) -> None:
    # The tree stalls after one tick: nothing calls write(), the flush thread's poll must.
    clock = FakeClock()
    rec, _ = make_recorder(tmp_path / "a.mcap", clock, flush_interval_s=0.5)
    rec.write(TickSample(t_s=0.0))
    clock.now_s = 0.49
    assert not rec.flush_if_due()
    clock.now_s = 0.5
    assert rec.flush_if_due()
    assert not rec.flush_if_due()  # nothing pending any more
    assert len(read_samples(snapshot(rec.path, tmp_path / "s.mcap"))) == 1
    rec.close()


def test_size_trigger_cuts_chunks_between_samples(tmp_path: Path) -> None:
    clock = FakeClock()
    rec, _ = make_recorder(tmp_path / "a.mcap", clock, max_chunk_bytes=4000)
    for s in experiment_b(40):
        rec.write(s)
    assert rec.flush_count >= 5
    snap = read_recording(snapshot(rec.path, tmp_path / "s.mcap"))
    assert snap.partial_samples == 0 and 0 < len(snap.samples) <= 40
    rec.close()


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    gaps_s=st.lists(st.floats(0.0, 0.4), min_size=1, max_size=60),
    kill_after=st.integers(0, 60),
    interval_s=st.sampled_from([0.2, 0.5, 1.0]),
)
def test_kill_at_any_moment_loses_only_samples_younger_than_the_interval(
    tmp_path: Path, gaps_s: list[float], kill_after: int, interval_s: float
) -> None:
    clock = FakeClock()
    path = tmp_path / "p.mcap"
    rec, _ = make_recorder(path, clock, flush_interval_s=interval_s)
    written_at: list[float] = []
    for k, gap in enumerate(gaps_s[:kill_after]):
        clock.now_s += gap
        rec.flush_if_due()  # what the background thread does while the writer is idle
        rec.write(TickSample(t_s=k * 0.05))
        written_at.append(clock.now_s)
    rec.flush_if_due()
    recovered = read_recording(snapshot(path, tmp_path / "killed.mcap"))
    assert not recovered.complete
    must_survive = sum(1 for w in written_at if clock.now_s - w >= interval_s)
    assert len(recovered.samples) >= must_survive
    # What survives is exactly the first samples written, in order.
    assert [s.t_s for s in recovered.samples] == [k * 0.05 for k in range(len(recovered.samples))]
    rec.close()


def test_keyboard_interrupt_finishes_the_file(tmp_path: Path) -> None:
    path = tmp_path / "ctrl_c.mcap"
    with pytest.raises(KeyboardInterrupt), McapRecorder(path) as rec:
        for k, s in enumerate(experiment_b(30)):
            rec.write(s)
            if k == 19:
                raise KeyboardInterrupt
    recording = read_recording(path)
    assert recording.complete
    assert len(recording.samples) == 20


def test_ctrl_c_during_a_flush_lands_after_it(tmp_path: Path) -> None:
    # SIGINT arrives while the recorder is inside its flush; it must not cut the flush short.
    completed: list[int] = []

    def interrupted_fsync(fd: int) -> None:
        if len(completed) == 1:  # the first flush after the header's fsync at open
            os.kill(os.getpid(), signal.SIGINT)
        os.fsync(fd)
        completed.append(fd)

    clock = FakeClock()
    path = tmp_path / "a.mcap"
    with (
        pytest.raises(KeyboardInterrupt),
        McapRecorder(
            path, wall_clock=clock, background_flush=False, fsync=interrupted_fsync
        ) as rec,
    ):
        for k in range(10):
            clock.now_s = k * 0.3
            rec.write(TickSample(t_s=k * 0.05))
    # The interrupted fsync ran to its end, Ctrl-C unwound after it, close() fsync-ed again.
    assert len(completed) == 3
    recording = read_recording(path)
    assert recording.complete
    assert len(recording.samples) == 3  # the flush came at the third sample's write


def test_bad_samples_and_closedmake_recorder(tmp_path: Path) -> None:
    path = tmp_path / "a.mcap"
    rec = McapRecorder(path, background_flush=False)
    rec.write(TickSample(t_s=0.0))
    for bad in (float("nan"), float("inf"), -0.1):
        with pytest.raises(SampleFormatError, match="t_s"):
            rec.write(TickSample(t_s=bad))
    with pytest.raises(SampleFormatError, match="/motion/config"):
        rec.write(TickSample(t_s=0.1, blackboard={"x": object()}))
    with pytest.raises(SampleFormatError, match="TickSample"):
        rec.write({"t_s": 0.0})  # type: ignore[arg-type]
    rec.close()
    rec.close()  # idempotent
    with pytest.raises(RecordingFileError, match="after close"):
        rec.write(TickSample(t_s=1.0))
    # Rejected samples left no partial record behind.
    recording = read_recording(path)
    assert recording.complete and len(recording.samples) == 1


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"flush_interval_s": 0.0}, "flush_interval_s"),
        ({"flush_interval_s": 1.5}, "flush_interval_s"),
        ({"max_chunk_bytes": 0}, "max_chunk_bytes"),
        ({"compression": "gzip"}, "compression"),
        ({"metadata": {"seed": 3}}, "metadata['seed']"),
    ],
)
def test_bad_recorder_arguments(tmp_path: Path, kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(SampleFormatError) as info:
        McapRecorder(tmp_path / "a.mcap", **kwargs)  # type: ignore[arg-type]
    assert info.value.field == field


def test_disk_full_is_a_recording_file_error_naming_the_file(tmp_path: Path) -> None:
    calls: list[int] = []

    def full_disk(fd: int) -> None:
        calls.append(fd)
        if len(calls) > 1:  # the header went through; the disk filled up later
            raise OSError(28, "No space left on device")

    path = tmp_path / "a.mcap"
    rec = McapRecorder(path, background_flush=False, fsync=full_disk)
    rec.write(TickSample(t_s=0.0))
    with pytest.raises(RecordingFileError, match=r"flush failed.*No space") as info:
        rec.flush()
    assert info.value.path == str(path)
    with pytest.raises(RecordingFileError, match="finishing failed"):
        rec.close()
    assert rec.closed


def test_unwritable_path_is_a_recording_file_error(tmp_path: Path) -> None:
    with pytest.raises(RecordingFileError, match="cannot create"):
        McapRecorder(tmp_path / "missing_dir" / "a.mcap")


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_compressions_round_trip(tmp_path: Path, compression: str) -> None:
    path = tmp_path / f"{compression}.mcap"
    with McapRecorder(path, compression=compression) as rec:
        for s in experiment_b(5):
            rec.write(s)
    assert len(read_samples(path)) == 5


def _run_and_kill(path: Path, *args: str, wait_for: str) -> tuple[float, str]:
    """Start the crash writer, wait for a line starting with ``wait_for``, SIGKILL it.

    Returns the kill time and the line."""
    child = subprocess.Popen(
        [sys.executable, str(Path(__file__).with_name("_crash_writer.py")), str(path), *args],
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
    )
    try:
        assert child.stdout is not None
        for line in child.stdout:
            if line.startswith(wait_for):
                break
        killed_at = time.monotonic()
        child.send_signal(signal.SIGKILL)
        assert child.wait(timeout=10) == -signal.SIGKILL
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    return killed_at, line.strip()


@pytest.mark.slow
def test_real_sigkill_leaves_everything_older_than_one_second(tmp_path: Path) -> None:
    path = tmp_path / "killed.mcap"
    killed_at, _ = _run_and_kill(path, "1.2", wait_for="steady")
    recording = read_recording(path)
    assert not recording.complete
    assert recording.metadata == {"test": "sigkill"}
    walls = [s.blackboard["wall_s"] for s in recording.samples]
    assert walls, "nothing survived the kill"
    # The writer wrote every ms up to the kill: the last sample on disk is < 1 s old, so
    # every sample written more than 1 s before the kill is there, in order.
    assert walls[-1] >= killed_at - 1.0
    assert walls == sorted(walls)
    assert [s.t_s for s in recording.samples] == [k * 0.001 for k in range(len(walls))]


@pytest.mark.slow
def test_real_sigkill_after_a_stall_keeps_everything(tmp_path: Path) -> None:
    # The tree stalls 0.7 s (> flush interval + thread period) before the kill: the
    # background thread alone must have made every sample durable.
    path = tmp_path / "stalled.mcap"
    _, line = _run_and_kill(path, "0.1", "0.7", wait_for="stalled")
    written = int(line.split()[1])
    recording = read_recording(path)
    assert written > 0
    assert len(recording.samples) == written
    assert recording.partial_samples == 0


def test_the_signals_the_tree_read_are_recorded_even_when_infinite(tmp_path: Path) -> None:
    """A broken sensor's signal reads inf (docs/tasks.md, "Signals"): it is recorded as
    JSON's tagged "Infinity" and read back as inf."""
    path = tmp_path / "run.mcap"
    sigs = [
        {"ft_sensor": {"ForceZMean": 14.6, "WrenchNorm": 15.25}},
        {"ft_sensor": {"ForceZMean": math.inf, "WrenchNorm": math.inf}},
    ]
    with McapRecorder(path) as rec:
        for i, sig in enumerate(sigs):
            rec.write(TickSample(t_s=0.05 * i, signals=sig))
    back = read_recording(path).samples
    assert [dict(s.signals) for s in back] == sigs
