"""terminate_gracefully: SIGTERM unwinds like Ctrl-C, so recordings get their footer."""

from __future__ import annotations

import os
import signal
import threading
from pathlib import Path

import pytest

from motiontree.record.errors import RecordingError
from motiontree.record.mcap_recorder import McapRecorder, read_recording
from motiontree.record.signals import TerminationRequested, signals_held, terminate_gracefully
from motiontree.record.trace import TickSample


def test_sigterm_raises_termination_requested_and_finishes_the_recording(tmp_path: Path) -> None:
    path = tmp_path / "term.mcap"
    with (
        pytest.raises(TerminationRequested) as info,
        terminate_gracefully(),
        McapRecorder(path, background_flush=False) as rec,
    ):
        for k in range(50):
            rec.write(TickSample(t_s=k * 0.05))
            if k == 29:
                os.kill(os.getpid(), signal.SIGTERM)
    assert info.value.signum == signal.SIGTERM
    assert isinstance(info.value, KeyboardInterrupt)  # code handling Ctrl-C handles it too
    assert "SIGTERM" in str(info.value)
    recording = read_recording(path)
    assert recording.complete
    assert len(recording.samples) == 30


def test_previous_handler_is_restored() -> None:
    before = signal.getsignal(signal.SIGTERM)
    with terminate_gracefully():
        assert signal.getsignal(signal.SIGTERM) is not before
    assert signal.getsignal(signal.SIGTERM) is before


def test_other_signals_can_be_chosen() -> None:
    with pytest.raises(TerminationRequested) as info, terminate_gracefully((signal.SIGUSR1,)):
        os.kill(os.getpid(), signal.SIGUSR1)
    assert info.value.signum == signal.SIGUSR1


def test_refuses_to_run_outside_the_main_thread() -> None:
    errors: list[BaseException] = []

    def body() -> None:
        try:
            with terminate_gracefully():
                pass
        except RecordingError as exc:
            errors.append(exc)

    worker = threading.Thread(target=body)
    worker.start()
    worker.join()
    assert len(errors) == 1 and "main thread" in str(errors[0])


def test_signals_held_delivers_sigint_after_the_block() -> None:
    reached_end_of_block = False
    with pytest.raises(KeyboardInterrupt), signals_held():
        os.kill(os.getpid(), signal.SIGINT)
        # Without the hold, KeyboardInterrupt would be raised right here.
        reached_end_of_block = True
    assert reached_end_of_block
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
