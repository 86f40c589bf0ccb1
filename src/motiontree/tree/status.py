"""Tick statuses of eBT nodes (§III-B of the paper)."""

from __future__ import annotations

import enum


class Status(enum.Enum):
    """What a node answered to its last tick.

    ``IDLE`` means "not started" (never ticked, reset, or preempted); the paper's three
    tick results are ``SUCCESS``, ``FAILURE`` and ``RUNNING``. ``SKIPPED`` is BehaviorTree.CPP's
    fourth answer: a BT.CPP pre-condition script (``_skipIf``, ``_while``) skipped the node,
    which keeps the status it had (docs/interop.md, "Scripts"); eBT nodes never answer it
    unless a script or a BT.CPP node makes them. Members are singletons, so the tick path
    compares them by identity (``status is Status.RUNNING``).
    """

    IDLE = "IDLE"
    RUNNING = "RUNNING"
    SUCCESS = "SUCCESS"
    FAILURE = "FAILURE"
    SKIPPED = "SKIPPED"


IDLE = Status.IDLE
RUNNING = Status.RUNNING
SUCCESS = Status.SUCCESS
FAILURE = Status.FAILURE
SKIPPED = Status.SKIPPED
