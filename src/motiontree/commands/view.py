"""``motiontree view RECORDING.mcap``: the live monitor's page replaying a recording.

Serves the page (docs/monitor.md) on 127.0.0.1 (``--port``; another ``--bind`` needs
``--allow-remote``) with every tick of the recording and a time slider, and prints its
address (a per-session token in it). Runs until Ctrl-C, or ``--for-s`` seconds. Exit status:
0, or 2 when the recording cannot be read or the address cannot be used.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "view",
        help="replay a recording in the monitor's web page",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("recording", metavar="RECORDING.mcap", help="a motiontree MCAP recording")
    p.add_argument("--port", type=int, default=0, help="the page's port (default 0: any free)")
    p.add_argument("--bind", default="127.0.0.1", metavar="ADDR", help="default 127.0.0.1")
    p.add_argument(
        "--allow-remote", action="store_true", help="allow a --bind other machines reach"
    )
    p.add_argument(
        "--for-s", type=float, default=None, metavar="S", help="stop serving after S seconds"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from motiontree.monitor import MonitorError, replay_server

    try:
        server = replay_server(
            args.recording, bind=args.bind, port=args.port, allow_remote=args.allow_remote
        ).start()
    except MonitorError as e:
        print(f"motiontree view: {e}", file=sys.stderr)
        return 2
    print(f"motiontree view: open {server.url}  (Ctrl-C to stop)", flush=True)
    try:
        deadline = None if args.for_s is None else time.monotonic() + args.for_s
        while deadline is None or time.monotonic() < deadline:
            time.sleep(0.2)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0
