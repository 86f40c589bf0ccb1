"""Tick statuses of eBT nodes (§III-B of the paper)."""

from __future__ import annotations

import enum


class Status(enum.Enum):
    """What a node answered to its last tick.

    ``IDLE`` means "not started" (never ticked, reset, or preempted); the paper's three
    tick results are ``SUCCESS``, ``FAILURE`` and ``RUNNING``. Members are singletons, so the
    tick path compares them by identity (``status is Status.RUNNING``).
    """

    IDLE = "IDLE"
    RUNNING = "RUNNING"
    SUCCESS = "SUCCESS"
    FAILURE = "FAILURE"


IDLE = Status.IDLE
RUNNING = Status.RUNNING
SUCCESS = Status.SUCCESS
FAILURE = Status.FAILURE
