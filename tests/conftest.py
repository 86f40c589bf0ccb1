"""Suite-wide test settings: the ``slow`` marker and the hypothesis profile.

``make test`` runs everything (CI does); ``make test-fast`` leaves out the tests marked
``slow`` — closed-loop physics runs, real subprocess kills, differential runs against
BT.CPP — for the edit loop.

Hypothesis: no per-example deadline and no ``too_slow`` health check, suite-wide. On the
shared 2-core machine a loaded run made data generation look slow and failed tests that
had found nothing (``test_trace.py``); what a property test checks is unchanged.
"""

from __future__ import annotations

from hypothesis import HealthCheck, settings

settings.register_profile("motiontree", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("motiontree")
