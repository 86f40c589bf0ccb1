"""The safety limits of a piston run: numbers measured on the task, not guessed.

The insertion is a contact task with a swinging rod: when the head lands on the deck, the
chamfer or the bore wall, the 1 kHz F/T reading shows impact spikes of 0.5–1.1 kN on the
gantry and up to ~2.2 kN on the iiwa (since its physics steps at 1 ms) that last one to a
few control periods, and the torque reading peaks at 15–48 N m for single periods. The
push itself is 80 N (c_F3 = −80 N) with Shake's ±10 N circle on top (|F| ≈ 81 N).
Measured over 13 gantry and 9 iiwa seeded trials of A, B and C, 0–4.5 mm, and the 45
trials of ``table2 --trials 5 --robot gantry``: the sensed force never stayed above 120 N
for more than 4 consecutive periods (gantry: 3; the table2 grid: 2); the torque never
stayed above 5 N m for more than 1 (docs/piston.md, "Safety limits").

So the run keeps the supervisor's force limit of 120 N — 40 N over the push, below the
MG's F_max = 150 N so that a saturated MG pushing on something trips it — and widens only
the debounce window, to 10 periods (10 ms): an impact rides through (4 ms measured at
worst, 2.5x margin), a sustained overload stops the robot within 10 ms. Torque likewise.
``TrialResult.max_over_force_periods`` reports every run's longest run over the limit, so
the margin is visible in every result.
"""

from __future__ import annotations

from typing import Final

from motiontree.safety import SafetyLimits

FORCE_LIMIT_N: Final = 120.0
TORQUE_LIMIT_NM: Final = 15.0
DEBOUNCE_PERIODS: Final = 10
"""Consecutive 1 kHz periods over a limit before the stop: 10 ms."""
MISSED_TICKS: Final = 4
"""The tree watchdog fires after this many tick periods without a completed tick."""
MIN_TREE_DEADLINE_S: Final = 0.2


def piston_safety_limits(tick_hz: float = 20.0) -> SafetyLimits:
    """The :class:`SafetyLimits` of a piston run ticked at ``tick_hz`` (see module doc).

    The tree deadline is 4 tick periods (0.2 s at the paper's 20 Hz), never less than
    0.2 s, so a slow tick rate chosen on the command line is not mistaken for a stall.
    """
    return SafetyLimits(
        force_limit_n=FORCE_LIMIT_N,
        torque_limit_nm=TORQUE_LIMIT_NM,
        force_limit_samples=DEBOUNCE_PERIODS,
        tree_deadline_s=max(MIN_TREE_DEADLINE_S, MISSED_TICKS / tick_hz),
    )
