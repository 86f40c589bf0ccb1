"""Make a killed or damaged MCAP recording a finished file other tools open.

A run killed with SIGKILL leaves a valid MCAP data section without footer, summary or
index (see :mod:`motiontree.record.mcap_recorder`). motiontree's own reader reads it as
it is, but readers that start from the summary — the mcap package's
``make_reader(f).iter_messages()``, ``get_summary()``, viewers that seek — refuse it.
:func:`recover_recording` (``motiontree record recover IN.mcap OUT.mcap``) copies every
message of a complete record into a new file written by the mcap package's own writer,
which adds the summary, indexes and footer.

Why not have the recorder write a summary now and then instead? MCAP has one summary, at
the end, pointing at offsets behind it; the mcap package's ``Writer`` writes it once, in
``finish()``, and cannot go on afterwards, so a periodic summary would mean writing the
format by hand. Recovery after the fact keeps the recorder on the library's writer.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from mcap.records import Attachment, Channel, Footer, Header, Message, Metadata, Schema
from mcap.writer import Writer

from motiontree.record.errors import RecordingFileError
from motiontree.record.mcap_reader import DamagedChunk, TruncatedTail, walk_records


@dataclass(frozen=True, slots=True)
class Recovery:
    """What :func:`recover_recording` copied from a damaged or unfinished file.

    ``messages`` were written to ``output``; ``input_reason`` says where reading the input
    stopped (empty for a finished input); ``bad_chunks`` and ``orphan_messages`` count what
    could not be copied (a chunk failing its CRC or decompression; messages of a channel
    declared only in a lost chunk).
    """

    source: str
    output: str
    messages: int
    channels: int
    schemas: int
    metadata: int
    attachments: int
    bad_chunks: int
    orphan_messages: int
    input_complete: bool
    input_reason: str


def recover_recording(source: str | os.PathLike[str], output: str | os.PathLike[str]) -> Recovery:
    """Copy every message of a complete record of ``source`` into a finished MCAP file.

    A recording left by a killed run has no footer, summary or index, so readers that start
    from the summary (``mcap.reader.make_reader(f).iter_messages()``, many viewers) refuse it.
    This reads it with the same tolerant walk as :func:`read_recording` and writes schemas,
    channels, metadata, attachments and messages again with the mcap package's writer, which
    adds what a finished file has. Any MCAP file works, not only motiontree's. The output is
    written next to ``output`` and renamed onto it at the end, so a failure leaves no half
    file. Raises :class:`RecordingFileError` for a missing or non-MCAP input, an output that
    is the input, or a write that fails.
    """
    src, dst = Path(source), Path(output)
    if dst.exists() and src.exists() and os.path.samefile(src, dst):
        raise RecordingFileError(str(dst), "the output must not be the input")
    partial = dst.with_name(dst.name + ".partial")
    try:
        with open(partial, "wb") as stream:
            copier = _Copier(stream)
            for record in walk_records(src):
                copier.take(record)
            copier.finish()
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(partial, dst)
    except OSError as exc:
        partial.unlink(missing_ok=True)
        if isinstance(exc, RecordingFileError):
            raise
        raise RecordingFileError(str(dst), f"cannot write: {exc.strerror or exc}") from exc
    except BaseException:
        partial.unlink(missing_ok=True)
        raise
    return Recovery(
        source=str(src),
        output=str(dst),
        messages=copier.messages,
        channels=len(copier.channel_ids),
        schemas=len(copier.schema_ids),
        metadata=copier.metadata,
        attachments=copier.attachments,
        bad_chunks=copier.bad_chunks,
        orphan_messages=copier.orphans,
        input_complete=copier.footer and not copier.reason,
        input_reason=copier.reason,
    )


class _Copier:
    """Feeds the records of a damaged file to an mcap ``Writer``, ids renumbered."""

    def __init__(self, stream: IO[bytes]) -> None:
        self.writer = Writer(stream)
        self.started = False
        self.schema_ids: dict[int, int] = {}
        self.channel_ids: dict[int, int] = {}
        self.messages = self.metadata = self.attachments = self.bad_chunks = self.orphans = 0
        self.footer, self.reason = False, ""

    def start(self, profile: str = "", library: str = "") -> None:
        if not self.started:
            self.writer.start(profile=profile, library=library or "motiontree record recover")
            self.started = True

    def take(self, record: Any) -> None:
        if isinstance(record, Header):
            self.start(record.profile, record.library)
            return
        self.start()
        if isinstance(record, Schema):
            # the summary repeats schemas and channels: the first copy is the one
            if record.id not in self.schema_ids:
                self.schema_ids[record.id] = self.writer.register_schema(
                    record.name, record.encoding, record.data
                )
        elif isinstance(record, Channel):
            if record.id not in self.channel_ids:
                self.channel_ids[record.id] = self.writer.register_channel(
                    record.topic,
                    record.message_encoding,
                    self.schema_ids.get(record.schema_id, 0),  # a lost schema: none
                    dict(record.metadata),
                )
        elif isinstance(record, Message):
            channel = self.channel_ids.get(record.channel_id)
            if channel is None:
                self.orphans += 1
                return
            self.writer.add_message(
                channel,
                record.log_time,
                record.data,
                publish_time=record.publish_time,
                sequence=record.sequence,
            )
            self.messages += 1
        elif isinstance(record, Metadata):
            self.writer.add_metadata(record.name, dict(record.metadata))
            self.metadata += 1
        elif isinstance(record, Attachment):
            self.writer.add_attachment(
                record.create_time, record.log_time, record.name, record.media_type, record.data
            )
            self.attachments += 1
        elif isinstance(record, DamagedChunk):
            self.bad_chunks += 1
        elif isinstance(record, TruncatedTail):
            self.reason = record.reason
        elif isinstance(record, Footer):
            self.footer = True

    def finish(self) -> None:
        self.start()
        self.writer.finish()
