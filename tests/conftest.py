"""Suite-wide test settings: the ``slow`` marker and the hypothesis profile.

``make test`` runs everything (CI does); ``make test-fast`` leaves out the tests marked
``slow`` — closed-loop physics runs, real subprocess kills, differential runs against
BT.CPP — for the edit loop.

Hypothesis: no per-example deadline and no ``too_slow`` health check, suite-wide. On the
shared 2-core machine a loaded run made data generation look slow and failed tests that
had found nothing (``test_trace.py``); what a property test checks is unchanged.

SIGINT: a process started in the background of a non-interactive shell (``make test &``,
some CI runners) inherits SIGINT *ignored*, and Python then installs no KeyboardInterrupt
handler; the tests of what Ctrl-C does (the recorder's held signals, the runtime's e-stop
on SIGINT) would see nothing. The suite runs with Python's own handler, as in a terminal.
"""

from __future__ import annotations

import signal
from collections.abc import Iterator

import pytest
from hypothesis import HealthCheck, settings

if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

settings.register_profile("motiontree", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("motiontree")


_WATCHED = (signal.SIGINT, signal.SIGTERM, signal.SIGUSR1)


@pytest.fixture(autouse=True)
def _signal_handlers_restored() -> Iterator[None]:
    """Every test leaves the process's SIGINT / SIGTERM / SIGUSR1 handlers as it found
    them: a leaked handler is inherited by every process the rest of the suite forks (a
    stopped sweep's worker then ignored its SIGTERM)."""
    before = {s: signal.getsignal(s) for s in _WATCHED}
    yield
    after = {s: signal.getsignal(s) for s in _WATCHED}
    leaked = {s.name: after[s] for s in _WATCHED if after[s] is not before[s]}
    for s in _WATCHED:
        signal.signal(s, before[s])
    assert not leaked, f"the test left signal handlers installed: {leaked}"
