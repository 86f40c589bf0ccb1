"""Crash-safe MCAP recordings of a run, and reading them back (also after a crash).

:class:`McapRecorder` writes each :class:`~motiontree.record.trace.TickSample` as JSON
messages with JSON Schemas (see :mod:`motiontree.record.schemas`), which Foxglove opens as is.

Crash safety (issue 6): the recorder closes the current MCAP chunk, ``flush()``-es and
``os.fsync``-s the file as soon as the oldest unflushed sample is ``flush_interval_s`` old by
the *wall* clock (checked on every write and by a small background thread, so a tree that
stalls does not hold data back). A run killed with SIGKILL therefore loses at most
``flush_interval_s`` + one thread period (0.5 s + 0.1 s by default) of samples, and the file
it leaves is a valid MCAP data section without footer and summary: :func:`read_samples`
reads every complete chunk, and ``motiontree record recover``
(:mod:`motiontree.record.mcap_recover`) makes it a finished file for tools that need the
summary. Leaving a ``with`` block by any exception, Ctrl-C included, writes the footer and
summary so the file is complete and indexed.

Example::

    with McapRecorder("run.mcap", metadata={"task": "piston"}) as rec:
        for sample in samples:
            rec.write(sample)
    samples = read_samples("run.mcap")
"""

from __future__ import annotations

import json
import logging
import math
import os
import threading
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from types import TracebackType
from typing import IO, Final

from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import CompressionType, Writer

import motiontree

# The readers live in mcap_reader; re-exported here so one import serves both directions.
from motiontree.record.errors import RecordingFileError, SampleFormatError
from motiontree.record.mcap_reader import Recording, read_recording, read_samples, status_at
from motiontree.record.schemas import (
    CHANNEL_METADATA,
    METADATA_NAME,
    SCHEMAS,
    encode_json,
    sample_to_messages,
)
from motiontree.record.signals import signals_held
from motiontree.record.trace import TickSample

_LOG = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_FLUSH_INTERVAL_S",
    "McapRecorder",
    "Recording",
    "read_recording",
    "read_samples",
    "status_at",
]

DEFAULT_FLUSH_INTERVAL_S: Final = 0.5
# Our own chunk policy decides when to cut a chunk (always between samples, so a crash never
# leaves half a sample); the mcap writer's size trigger is set out of the way.
_WRITER_CHUNK_BYTES: Final = 1 << 40
_SEQUENCE_MOD: Final = 1 << 32  # MCAP's sequence field is uint32


class McapRecorder:
    """Record tick samples to an MCAP file that survives SIGKILL and closes cleanly on Ctrl-C.

    Args:
        path: the ``.mcap`` file to create (overwritten if it exists).
        metadata: string key/value pairs stored as the file's ``motiontree`` metadata record
            (task name, seed, git revision ...).
        flush_interval_s: wall-clock age of the oldest unflushed sample at which the chunk is
            closed and the file flushed and fsync-ed. Must be in (0, 1] to keep the
            "lose at most one second" promise.
        max_chunk_bytes: also cut a chunk when this much message data is pending (bounds the
            memory held and the loss at high tick rates).
        compression: ``"zstd"`` (default), ``"lz4"`` or ``"none"``.
        wall_clock: monotonic wall clock in seconds; inject a fake one in tests.
        background_flush: run the thread that flushes while no sample arrives. Tests with an
            injected clock turn it off and call :meth:`flush_if_due` themselves.
        fsync: the function that makes a flush durable (``os.fsync``); injectable for tests.

    Use it as a context manager so that any exception (KeyboardInterrupt included, and
    SIGTERM through :func:`motiontree.record.signals.terminate_gracefully`) finishes the file.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        metadata: Mapping[str, str] | None = None,
        flush_interval_s: float = DEFAULT_FLUSH_INTERVAL_S,
        max_chunk_bytes: int = 1 << 20,
        compression: str = "zstd",
        wall_clock: Callable[[], float] = time.monotonic,
        background_flush: bool = True,
        fsync: Callable[[int], None] = os.fsync,
    ) -> None:
        self.path = Path(path)
        where = str(self.path)
        kind, meta = _checked_options(
            where, flush_interval_s, max_chunk_bytes, compression, metadata
        )
        self.flush_interval_s = float(flush_interval_s)
        self.max_chunk_bytes = max_chunk_bytes
        self._clock = wall_clock
        self._fsync = fsync
        self._lock = threading.Lock()
        self._closed = False
        self._samples = 0
        self._pending: list[tuple[int, int, list[tuple[int, bytes]]]] = []
        self._pending_bytes = 0
        self._oldest_pending_wall_s: float | None = None
        self.flush_count = 0
        self._open(kind, meta)
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        if background_flush:
            self._thread = threading.Thread(
                target=self._flush_loop, name=f"mcap-flush:{self.path.name}", daemon=True
            )
            self._thread.start()

    def _open(self, compression: CompressionType, meta: dict[str, str]) -> None:
        """Create the file and write its header, metadata, schemas and channels durably."""
        try:
            self._stream: IO[bytes] = open(self.path, "wb")  # noqa: SIM115 - closed in close()
        except OSError as exc:
            raise RecordingFileError(str(self.path), f"cannot create: {exc.strerror}") from exc
        self._writer = Writer(self._stream, chunk_size=_WRITER_CHUNK_BYTES, compression=compression)
        self._writer.start(profile="", library=f"motiontree {motiontree.__version__}")
        if meta:
            self._writer.add_metadata(METADATA_NAME, meta)
        self._channels: dict[str, int] = {}
        for topic, (name, schema) in SCHEMAS.items():
            schema_id = self._writer.register_schema(
                name, SchemaEncoding.JSONSchema, json.dumps(schema).encode("utf-8")
            )
            self._channels[topic] = self._writer.register_channel(
                topic, MessageEncoding.JSON, schema_id, CHANNEL_METADATA.get(topic, {})
            )
        # Magic, header and metadata go to disk now: a run killed before its first chunk still
        # leaves a valid (empty) MCAP rather than a zero-byte file.
        self._stream.flush()
        self._fsync(self._stream.fileno())

    @property
    def samples_written(self) -> int:
        """Number of samples accepted by :meth:`write` so far."""
        return self._samples

    @property
    def closed(self) -> bool:
        """True once :meth:`close` has run."""
        return self._closed

    def write(self, sample: TickSample) -> None:
        """Append one sample (one message per topic, log_time = ``sample.t_s`` in ns).

        Raises :class:`SampleFormatError` for a non-finite or negative ``t_s`` or a value that
        is not JSON-able, and :class:`RecordingFileError` after :meth:`close`.
        """
        source = f"{self.path}#{self._samples}"
        if not isinstance(sample, TickSample):
            raise SampleFormatError(source, "<sample>", f"expected TickSample, got {type(sample)}")
        if not math.isfinite(sample.t_s) or sample.t_s < 0.0:
            raise SampleFormatError(source, "t_s", f"must be finite and >= 0, got {sample.t_s}")
        log_time_ns = round(sample.t_s * 1e9)
        # Encode everything before touching the writer so a bad sample leaves no partial record.
        payloads = [
            (self._channels[topic], encode_json(message, source, topic))
            for topic, message in sample_to_messages(sample).items()
        ]
        with self._lock:
            if self._closed:
                raise RecordingFileError(str(self.path), "write() after close()")
            # One list.append of a finished tuple: Ctrl-C lands before or after it, never
            # half-way; the mcap writer only sees the data at flush time, signals deferred.
            self._pending.append((log_time_ns, self._samples % _SEQUENCE_MOD, payloads))
            self._samples += 1
            self._pending_bytes += sum(len(data) for _, data in payloads)
            if self._oldest_pending_wall_s is None:
                self._oldest_pending_wall_s = self._clock()
            self._flush_if_due_locked()

    def flush_if_due(self) -> bool:
        """Flush now if the flush policy says so; return whether a flush happened."""
        with self._lock:
            return False if self._closed else self._flush_if_due_locked()

    def flush(self) -> None:
        """Close the current chunk and make everything written so far durable (fsync)."""
        with self._lock:
            if not self._closed:
                self._flush_locked()

    def close(self) -> None:
        """Write the footer and summary, fsync and close the file. Safe to call twice."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join()
        with self._lock, signals_held():
            if self._closed:
                return
            self._closed = True
            try:
                self._hand_pending_to_writer()
                self._writer.finish()
                self._stream.flush()
                self._fsync(self._stream.fileno())
            except OSError as exc:
                raise RecordingFileError(str(self.path), f"finishing failed: {exc}") from exc
            finally:
                self._stream.close()

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def _flush_if_due_locked(self) -> bool:
        if self._oldest_pending_wall_s is None:
            return False
        age_s = self._clock() - self._oldest_pending_wall_s
        if age_s >= self.flush_interval_s or self._pending_bytes >= self.max_chunk_bytes:
            self._flush_locked()
            return True
        return False

    def _hand_pending_to_writer(self) -> None:
        for log_time_ns, sequence, payloads in self._pending:
            for channel_id, data in payloads:
                self._writer.add_message(
                    channel_id, log_time_ns, data, publish_time=log_time_ns, sequence=sequence
                )
        self._pending.clear()

    def _flush_locked(self) -> None:
        with signals_held():
            self._hand_pending_to_writer()
            try:
                self._writer.flush()  # ends the chunk and flushes Python's buffer to the OS
                self._fsync(self._stream.fileno())  # ... and the OS's to the disk
            except OSError as exc:  # disk full, device gone: say which recording
                raise RecordingFileError(str(self.path), f"flush failed: {exc}") from exc
        self._pending_bytes = 0
        self._oldest_pending_wall_s = None
        self.flush_count += 1

    def _flush_loop(self) -> None:
        period_s = min(0.1, self.flush_interval_s / 4.0)
        while not self._stop.wait(period_s):
            try:
                self.flush_if_due()
            except (OSError, ValueError) as exc:  # RecordingFileError is an OSError
                _LOG.error("recording %s: background flush failed: %s", self.path, exc)
                return


def _checked_options(
    where: str,
    flush_interval_s: float,
    max_chunk_bytes: int,
    compression: str,
    metadata: Mapping[str, str] | None,
) -> tuple[CompressionType, dict[str, str]]:
    """Validate :class:`McapRecorder`'s options; return the compression and the metadata."""
    if not (isinstance(flush_interval_s, int | float) and 0.0 < flush_interval_s <= 1.0):
        raise SampleFormatError(where, "flush_interval_s", "must be in (0, 1] s")
    if max_chunk_bytes <= 0:
        raise SampleFormatError(where, "max_chunk_bytes", "must be > 0")
    kinds = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4}
    kinds["none"] = CompressionType.NONE
    if compression not in kinds:
        raise SampleFormatError(where, "compression", f"expected one of {sorted(kinds)}")
    meta = dict(metadata or {})
    for key, value in meta.items():
        if not isinstance(key, str) or not isinstance(value, str):
            raise SampleFormatError(where, f"metadata[{key!r}]", "keys and values must be str")
    return kinds[compression], meta
