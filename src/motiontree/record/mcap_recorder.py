"""Crash-safe MCAP recordings of a run, and reading them back (also after a crash).

:class:`McapRecorder` writes each :class:`~motiontree.record.trace.TickSample` as JSON
messages with JSON Schemas (see :mod:`motiontree.record.schemas`), which Foxglove opens as is.

Crash safety (issue 6): the recorder closes the current MCAP chunk, ``flush()``-es and
``os.fsync``-s the file as soon as the oldest unflushed sample is ``flush_interval_s`` old by
the *wall* clock (checked on every write and by a small background thread, so a tree that
stalls does not hold data back). A run killed with SIGKILL therefore loses at most
``flush_interval_s`` + one thread period (0.5 s + 0.1 s by default) of samples, and the file
it leaves is a valid MCAP data section without a footer: :func:`read_samples` (and Foxglove,
and ``mcap recover``) read every complete chunk. Leaving a ``with`` block by any exception,
Ctrl-C included, writes the footer and summary so the file is complete and indexed.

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
import signal
import struct
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType, TracebackType
from typing import IO, Any, Final

from mcap.exceptions import EndOfFile, McapError
from mcap.records import Channel, Chunk, Footer, Message, Metadata
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import CompressionType, Writer

import motiontree
from motiontree.record.errors import RecordingError, RecordingFileError, SampleFormatError
from motiontree.record.schemas import (
    CHANNEL_METADATA,
    SCHEMAS,
    TOPIC_STATUS,
    TOPICS,
    encode_json,
    messages_to_sample,
    sample_to_messages,
)
from motiontree.record.trace import TickSample

_LOG = logging.getLogger(__name__)

try:
    from zstandard import ZstdError

    _ZSTD_ERRORS: tuple[type[Exception], ...] = (ZstdError,)
except ImportError:  # pragma: no cover - zstandard ships with mcap's zstd support
    _ZSTD_ERRORS = ()

METADATA_NAME: Final = "motiontree"
DEFAULT_FLUSH_INTERVAL_S: Final = 0.5
# Our own chunk policy decides when to cut a chunk (always between samples, so a crash never
# leaves half a sample); the mcap writer's size trigger is set out of the way.
_WRITER_CHUNK_BYTES: Final = 1 << 40
_MAGIC: Final = b"\x89MCAP0\r\n"  # the MCAP spec's file magic
_SEQUENCE_MOD: Final = 1 << 32  # MCAP's sequence field is uint32
# Our chunks stay near max_chunk_bytes; a corrupt length field must not allocate gigabytes.
_READ_RECORD_LIMIT_BYTES: Final = 64 << 20
# What a cut-off or corrupt file raises inside the mcap stream reader: EndOfFile / struct.error
# for a cut, CRCValidationError / UnicodeDecodeError (ValueErrors) and zstd / lz4 (RuntimeError)
# errors for damaged bytes.
_TAIL_ERRORS: Final[tuple[type[Exception], ...]] = (
    McapError,
    EOFError,
    ValueError,
    OSError,
    struct.error,
    RuntimeError,
    *_ZSTD_ERRORS,
)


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
        try:
            self._stream: IO[bytes] = open(self.path, "wb")  # noqa: SIM115 - closed in close()
        except OSError as exc:
            raise RecordingFileError(where, f"cannot create: {exc.strerror}") from exc
        self._writer = Writer(
            self._stream, chunk_size=_WRITER_CHUNK_BYTES, compression=kinds[compression]
        )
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
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        if background_flush:
            self._thread = threading.Thread(
                target=self._flush_loop, name=f"mcap-flush:{self.path.name}", daemon=True
            )
            self._thread.start()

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
        with self._lock, _signals_deferred():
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
        with _signals_deferred():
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


# Ctrl-C and SIGTERM (see signals.py) raise in the main thread at the next bytecode, which may
# be in the middle of the mcap writer emitting a record. While the writer works we hold them
# and re-raise them right after, so the footer that the unwinding `with` block writes follows
# consistent data. (Blocking with pthread_sigmask is not enough: a process-directed signal is
# then delivered to another thread, e.g. a BLAS worker, and Python still raises in ours.)
_DEFERRED_SIGNALS: Final = (signal.SIGINT, signal.SIGTERM)


@contextmanager
def _signals_deferred() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield  # Python runs signal handlers in the main thread only
        return
    held: list[int] = []

    def hold(signum: int, frame: FrameType | None) -> None:
        held.append(signum)

    previous = {}
    for sig in _DEFERRED_SIGNALS:
        handler = signal.getsignal(sig)
        if handler is not None:  # None: installed outside Python, leave it alone
            previous[sig] = signal.signal(sig, hold)
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for signum in held:
            signal.raise_signal(signum)  # now through the restored handler


@dataclass(frozen=True, slots=True)
class Recording:
    """What :func:`read_recording` recovered from a file.

    ``complete`` is False for a file without its footer (the writer was killed) or cut in the
    middle of a record; ``reason`` then says where reading stopped. ``messages_read`` counts
    the messages recovered, ``partial_samples`` the samples dropped because not all of their
    topics were recovered, ``bad_chunks`` the chunks skipped for a failed CRC or
    decompression, and ``orphan_messages`` messages skipped because the chunk declaring their
    channel was lost.
    """

    path: str
    samples: list[TickSample]
    metadata: dict[str, str] = field(default_factory=dict)
    complete: bool = True
    messages_read: int = 0
    partial_samples: int = 0
    reason: str = ""
    bad_chunks: int = 0
    orphan_messages: int = 0


def _records(path: Path) -> Iterator[Any]:
    """Yield the MCAP records of ``path``, chunks opened and CRC-checked.

    A chunk that fails its CRC or does not decompress yields a ``_BadChunk`` and reading goes
    on with the next one (its length field is intact, or the next read fails); a file that
    ends inside a record, as a killed run leaves it, yields a final ``_Truncated``.
    """
    try:
        stream = open(path, "rb")  # noqa: SIM115 - closed below
    except OSError as exc:
        raise RecordingFileError(str(path), f"cannot open: {exc.strerror}") from exc
    with stream:
        if stream.read(len(_MAGIC)) != _MAGIC:
            raise RecordingFileError(str(path), "not an MCAP file (bad or missing magic)")
        stream.seek(0)
        reader = StreamReader(stream, emit_chunks=True, record_size_limit=_READ_RECORD_LIMIT_BYTES)
        records = iter(reader.records)
        while True:
            try:
                record = next(records)
            except StopIteration:
                return
            except _TAIL_ERRORS as exc:
                cut = isinstance(exc, EndOfFile | EOFError | struct.error)
                yield _Truncated("file ends inside a record" if cut else f"corrupt tail: {exc}")
                return
            if isinstance(record, Chunk):
                try:
                    inner = breakup_chunk(record, validate_crc=True)
                except _TAIL_ERRORS as exc:
                    yield _BadChunk(f"{type(exc).__name__}: {exc}")
                    continue
                yield from inner
            else:
                yield record


@dataclass(frozen=True, slots=True)
class _Truncated:
    reason: str


@dataclass(frozen=True, slots=True)
class _BadChunk:
    reason: str


def read_recording(path: str | os.PathLike[str]) -> Recording:
    """Read every complete sample of a recording, also of one cut short by a crash.

    Damaged chunks are skipped and counted rather than fatal: a recording is evidence of
    what the robot did, and the rest of it is still worth reading. Logs a warning with the
    counts when anything was lost. Raises :class:`RecordingFileError` when the file is
    missing or not MCAP, and :class:`SampleFormatError` (naming file, record and field) for a
    message that passed its chunk's CRC yet is not a valid sample.
    """
    where = Path(path)
    channels: dict[int, str] = {}
    metadata: dict[str, str] = {}
    samples: list[TickSample] = []
    group: dict[str, dict[str, Any]] = {}
    group_key: tuple[int, int] | None = None
    messages = partial = bad_chunks = orphans = 0
    footer, reason = False, "file ends without an MCAP footer"

    def close_group() -> None:
        nonlocal partial
        if group_key is None:
            return
        if all(t in group for t in TOPICS):
            samples.append(messages_to_sample(group, f"{where}#{len(samples) + partial}"))
        else:
            partial += 1

    for record in _records(where):
        if isinstance(record, _Truncated):
            reason = record.reason
        elif isinstance(record, _BadChunk):
            bad_chunks += 1
            _LOG.warning("recording %s: skipped a damaged chunk (%s)", where, record.reason)
        elif isinstance(record, Channel):
            channels[record.id] = record.topic
        elif isinstance(record, Metadata) and record.name == METADATA_NAME:
            metadata.update(record.metadata)
        elif isinstance(record, Message):
            topic = channels.get(record.channel_id)
            if topic is None:
                orphans += 1
                continue
            messages += 1
            key = (record.sequence, record.log_time)
            if key != group_key:
                close_group()
                group, group_key = {}, key
            group[topic] = _decode(record.data, f"{where}@{record.log_time}", topic)
        elif isinstance(record, Footer):
            footer, reason = True, ""
    close_group()
    complete = footer and bad_chunks == 0 and orphans == 0 and partial == 0
    if not complete:
        reason = reason or "damaged chunks were skipped"
        _LOG.warning(
            "recording %s is incomplete (%s): recovered %d samples (%d messages); dropped %d "
            "partial samples, %d damaged chunks, %d messages of unknown channels",
            where,
            reason,
            len(samples),
            messages,
            partial,
            bad_chunks,
            orphans,
        )
    return Recording(
        path=str(where),
        samples=samples,
        metadata=metadata,
        complete=complete,
        messages_read=messages,
        partial_samples=partial,
        reason=reason,
        bad_chunks=bad_chunks,
        orphan_messages=orphans,
    )


def read_samples(path: str | os.PathLike[str]) -> list[TickSample]:
    """Return the samples of a recording in file order; see :func:`read_recording`."""
    return read_recording(path).samples


def status_at(path: str | os.PathLike[str], t_s: float) -> dict[str, str]:
    """Node statuses of the last tick at or before simulation time ``t_s`` (for the renderer).

    Raises :class:`RecordingError` when ``t_s`` lies before the first tick or the recording
    has no tick at all.
    """
    where = Path(path)
    if not math.isfinite(t_s):
        raise SampleFormatError(str(where), "t_s", f"must be finite, got {t_s}")
    limit_ns = round(t_s * 1e9)
    status_channels: set[int] = set()
    best: tuple[int, dict[str, str]] | None = None
    first_ns: int | None = None
    for record in _records(where):
        if isinstance(record, Channel) and record.topic == TOPIC_STATUS:
            status_channels.add(record.id)
        elif isinstance(record, Message) and record.channel_id in status_channels:
            first_ns = record.log_time if first_ns is None else min(first_ns, record.log_time)
            # ">=" so the last of several ticks with the same time wins, as in the run.
            if record.log_time <= limit_ns and (best is None or record.log_time >= best[0]):
                message = _decode(record.data, f"{where}@{record.log_time}", TOPIC_STATUS)
                statuses = message.get("statuses")
                if not isinstance(statuses, dict) or not all(
                    isinstance(v, str) for v in statuses.values()
                ):
                    raise SampleFormatError(f"{where}@{record.log_time}", "statuses", "bad")
                best = (record.log_time, statuses)
    if first_ns is None:
        raise RecordingError(f"{where}: no {TOPIC_STATUS} message in the recording")
    if best is None:
        raise RecordingError(
            f"{where}: t_s={t_s} is before the first tick at {first_ns / 1e9:.6f} s"
        )
    return best[1]


def _decode(data: bytes, source: str, topic: str) -> dict[str, Any]:
    try:
        message = json.loads(data)
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise SampleFormatError(source, topic, f"message is not JSON: {exc}") from exc
    if not isinstance(message, dict):
        raise SampleFormatError(source, topic, "message is not a JSON object")
    return message
