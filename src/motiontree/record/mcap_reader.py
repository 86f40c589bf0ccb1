"""Reading motiontree MCAP recordings back, including files cut short by a crash.

:func:`read_recording` uses the mcap *stream* reader, so it needs neither footer nor index:
a file left by a SIGKILL-ed run reads up to its last complete chunk. Damaged chunks (failed
CRC, bad compression) are skipped and counted, not fatal. :func:`status_at` gives the tree's
node statuses at a moment of the run, for the renderer.

Example::

    recording = read_recording("run.mcap")
    if not recording.complete:
        print(f"recovered {len(recording.samples)} samples: {recording.reason}")
"""

from __future__ import annotations

import json
import logging
import math
import mmap
import os
import struct
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

from mcap.exceptions import EndOfFile, McapError
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Message, Metadata
from mcap.stream_reader import StreamReader, breakup_chunk

from motiontree.record.errors import RecordingError, RecordingFileError, SampleFormatError
from motiontree.record.schemas import METADATA_NAME, TOPIC_STATUS, TOPICS, messages_to_sample
from motiontree.record.trace import TickSample

_LOG = logging.getLogger(__name__)

try:
    from zstandard import ZstdError

    _ZSTD_ERRORS: tuple[type[Exception], ...] = (ZstdError,)
except ImportError:  # pragma: no cover - zstandard ships with mcap's zstd support
    _ZSTD_ERRORS = ()

MCAP_MAGIC: Final = b"\x89MCAP0\r\n"  # the MCAP spec's file magic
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
    OverflowError,  # a length field beyond ssize_t
    *_ZSTD_ERRORS,
)
_CHUNK_ERRORS: Final[tuple[type[BaseException], ...]] = (*_TAIL_ERRORS, MemoryError)
"""A chunk's decompression also fails with MemoryError: a damaged zstd frame header can
claim a window zstandard refuses to allocate. The output is capped at the chunk's declared
size (itself capped by the record limit), so this is a corrupt chunk, not a full machine."""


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


def walk_records(path: Path) -> Iterator[Any]:
    """Yield the MCAP records of ``path``, chunks opened and CRC-checked (any MCAP file).

    A chunk that fails its CRC or does not decompress yields a :class:`DamagedChunk` and
    reading goes on with the next one (its length field is intact, or the next read fails);
    a file without its footer, as a killed run leaves it, yields a final
    :class:`TruncatedTail` saying exactly where and how it ends.
    """
    try:
        stream = open(path, "rb")  # noqa: SIM115 - closed below
    except OSError as exc:
        raise RecordingFileError(str(path), f"cannot open: {exc.strerror}") from exc
    with stream:
        if stream.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
            raise RecordingFileError(str(path), "not an MCAP file (bad or missing magic)")
        # Read through a memory map: a corrupt length field then yields a short read (and a
        # clean "file ends inside a record") instead of a huge up-front allocation.
        with mmap.mmap(stream.fileno(), 0, access=mmap.ACCESS_READ) as view:
            yield from _walk(view)


def _walk(view: mmap.mmap) -> Iterator[Any]:
    reader = StreamReader(
        view,  # type: ignore[arg-type]  # mmap offers the read() the stream reader needs
        emit_chunks=True,
        record_size_limit=_READ_RECORD_LIMIT_BYTES,
    )
    records = iter(reader.records)
    while True:
        # the stream reader reads the map sequentially, no read-ahead: where the map stands
        # is where the next record starts (after the magic, read with the first one)
        start = max(view.tell(), len(MCAP_MAGIC))
        try:
            record = next(records)
        except StopIteration:
            return
        except _TAIL_ERRORS as exc:
            yield TruncatedTail(_why_it_stops(view, start, exc))
            return
        if isinstance(record, Chunk):
            try:
                inner = breakup_chunk(record, validate_crc=True)
            except _CHUNK_ERRORS as exc:
                yield DamagedChunk(f"{type(exc).__name__}: {exc}")
                continue
            yield from inner
        else:
            yield record


def _why_it_stops(view: mmap.mmap, start: int, exc: Exception) -> str:
    """The exact reason reading stopped at the record starting at byte ``start``."""
    size = len(view)
    if not isinstance(exc, EndOfFile | EOFError | struct.error):
        return f"corrupt record at byte offset {start}: {exc}"
    if start >= size:
        return (
            f"file ends on a record boundary at byte {size} without the footer and summary "
            "of a finished recording (the writer did not reach close(): killed?)"
        )
    if size - start < _RECORD_HEADER_BYTES:
        return (
            f"file ends inside a record: {size - start} bytes of a record header at byte "
            f"offset {start}"
        )
    opcode = view[start]
    (length,) = struct.unpack_from("<Q", view, start + 1)
    try:
        name = Opcode(opcode).name.lower().replace("_", " ")
    except ValueError:
        name = f"0x{opcode:02x}"
    return (
        f"file ends inside a record: the {name} record at byte offset {start} has "
        f"{_RECORD_HEADER_BYTES + length} bytes, {size - start} are in the file"
    )


_RECORD_HEADER_BYTES: Final = 9  # opcode (1) + length (8)


@dataclass(frozen=True, slots=True)
class TruncatedTail:
    """The end of a file that stops before its footer: ``reason`` says where and how."""

    reason: str


@dataclass(frozen=True, slots=True)
class DamagedChunk:
    """A chunk skipped because it failed its CRC or did not decompress."""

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
    gathered = _Gathered(where)
    for record in walk_records(where):
        gathered.take(record)
    gathered.close_group()
    return gathered.recording()


class _Gathered:
    """What :func:`read_recording` has recovered so far, fed one record at a time.

    The messages of one sample share ``(sequence, log_time)``; a sample is complete once
    every topic of :data:`TOPICS` arrived before the key changes.
    """

    def __init__(self, where: Path) -> None:
        self.where = where
        self.channels: dict[int, str] = {}
        self.metadata: dict[str, str] = {}
        self.samples: list[TickSample] = []
        self.group: dict[str, dict[str, Any]] = {}
        self.group_key: tuple[int, int] | None = None
        self.messages = self.partial = self.bad_chunks = self.orphans = 0
        # the stream reader stops at the footer or with an error, which sets the reason
        self.footer, self.reason = False, "file ends without an MCAP footer"

    def take(self, record: Any) -> None:
        if isinstance(record, TruncatedTail):
            self.reason = record.reason
        elif isinstance(record, DamagedChunk):
            self.bad_chunks += 1
            _LOG.warning("recording %s: skipped a damaged chunk (%s)", self.where, record.reason)
        elif isinstance(record, Channel):
            self.channels[record.id] = record.topic
        elif isinstance(record, Metadata) and record.name == METADATA_NAME:
            self.metadata.update(record.metadata)
        elif isinstance(record, Message):
            self._take_message(record)
        elif isinstance(record, Footer):
            self.footer, self.reason = True, ""

    def _take_message(self, record: Message) -> None:
        topic = self.channels.get(record.channel_id)
        if topic is None:
            self.orphans += 1
            return
        self.messages += 1
        key = (record.sequence, record.log_time)
        if key != self.group_key:
            self.close_group()
            self.group, self.group_key = {}, key
        self.group[topic] = _decode(record.data, f"{self.where}@{record.log_time}", topic)

    def close_group(self) -> None:
        if self.group_key is None:
            return
        if all(t in self.group for t in TOPICS):
            source = f"{self.where}#{len(self.samples) + self.partial}"
            self.samples.append(messages_to_sample(self.group, source))
        else:
            self.partial += 1

    def recording(self) -> Recording:
        complete = self.footer and self.bad_chunks == 0 and self.orphans == 0 and self.partial == 0
        reason = self.reason
        if not complete:
            reason = reason or "damaged chunks were skipped"
            _LOG.warning(
                "recording %s is incomplete (%s): recovered %d samples (%d messages); dropped "
                "%d partial samples, %d damaged chunks, %d messages of unknown channels",
                self.where,
                reason,
                len(self.samples),
                self.messages,
                self.partial,
                self.bad_chunks,
                self.orphans,
            )
        return Recording(
            path=str(self.where),
            samples=self.samples,
            metadata=self.metadata,
            complete=complete,
            messages_read=self.messages,
            partial_samples=self.partial,
            reason=reason,
            bad_chunks=self.bad_chunks,
            orphan_messages=self.orphans,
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
    for record in walk_records(where):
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
