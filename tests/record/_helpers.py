"""Helpers shared by the recorder and reader tests: an injected wall clock, crash snapshots."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from motiontree.record.mcap_recorder import McapRecorder


class FakeClock:
    """A wall clock the test advances by hand."""

    def __init__(self) -> None:
        self.now_s = 0.0

    def __call__(self) -> float:
        return self.now_s


def make_recorder(path: Path, clock: FakeClock, **kwargs: object) -> tuple[McapRecorder, list[int]]:
    fsyncs: list[int] = []

    def fsync(fd: int) -> None:
        fsyncs.append(fd)
        os.fsync(fd)

    rec = McapRecorder(
        path,
        wall_clock=clock,
        background_flush=False,
        fsync=fsync,
        **kwargs,  # type: ignore[arg-type]
    )
    return rec, fsyncs


def snapshot(path: Path, out: Path) -> Path:
    """What a SIGKILL at this instant would leave on disk: the bytes flushed so far."""
    shutil.copyfile(path, out)
    return out
