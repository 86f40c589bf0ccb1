"""``motiontree record recover IN.mcap OUT.mcap``: make a killed recording a finished file.

A run killed with SIGKILL (or a power loss) leaves an MCAP file without its footer and
summary: ``motiontree``'s own reader reads it, but the mcap package's default reader and
tools that start from the summary do not. ``recover`` copies every message of a complete
record into OUT, written by the mcap package's writer (summary, indexes, footer), then
opens OUT with ``mcap.reader.make_reader`` to check that every copied message is there.
Exit status: 0 OUT written and checked, 2 IN missing or not MCAP, OUT not writable, or the
check failed.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from mcap.exceptions import McapError
from mcap.reader import make_reader

from motiontree.record.errors import RecordingError
from motiontree.record.mcap_recover import recover_recording


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "record",
        help="work on recordings (recover a killed run's MCAP file)",
        description="Work on MCAP recordings.",
    )
    sub = p.add_subparsers(dest="record_command", metavar="ACTION", required=True)
    r = sub.add_parser(
        "recover",
        help="copy a killed or damaged recording into a finished, indexed MCAP file",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    r.add_argument("input", metavar="IN.mcap", help="the killed or damaged recording")
    r.add_argument("output", metavar="OUT.mcap", help="the finished file to write")
    r.set_defaults(func=run_recover)


def run_recover(args: argparse.Namespace) -> int:
    try:
        rec = recover_recording(args.input, args.output)
    except RecordingError as e:  # missing / not MCAP / not writable: names the file
        print(f"motiontree record recover: {e}", file=sys.stderr)
        return 2
    try:
        with open(rec.output, "rb") as f:
            reader = make_reader(f)
            summary = reader.get_summary()
            opened = sum(1 for _ in reader.iter_messages())
    except (McapError, OSError, ValueError) as e:
        print(f"motiontree record recover: {rec.output}: check failed: {e}", file=sys.stderr)
        return 2
    if summary is None or opened != rec.messages:
        print(
            f"motiontree record recover: {rec.output}: check failed: the mcap reader "
            f"sees {opened} of {rec.messages} messages"
            + ("" if summary is not None else " and no summary"),
            file=sys.stderr,
        )
        return 2
    state = "was complete" if rec.input_complete else rec.input_reason
    print(f"{rec.source}: {state}")
    lost = []
    if rec.bad_chunks:
        lost.append(f"{rec.bad_chunks} damaged chunks skipped")
    if rec.orphan_messages:
        lost.append(f"{rec.orphan_messages} messages of channels declared in a lost chunk")
    print(
        f"wrote {rec.output}: {rec.messages} messages on {rec.channels} channels, "
        f"{rec.metadata} metadata records, {rec.attachments} attachments"
        + (f"; not copied: {', '.join(lost)}" if lost else "")
    )
    return 0
