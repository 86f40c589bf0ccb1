"""The piston run's safety limits: the numbers docs/piston.md justifies, and the tree
deadline following the tick rate."""

from __future__ import annotations

import pytest

from motiontree.tasks.piston.limits import (
    DEBOUNCE_PERIODS,
    FORCE_LIMIT_N,
    piston_safety_limits,
)


def test_the_force_limit_sits_between_the_push_and_the_mg_saturation() -> None:
    lim = piston_safety_limits()
    assert lim.force_limit_n == FORCE_LIMIT_N
    assert 80.0 + 2 * 10.0 < lim.force_limit_n < 150.0  # push + Shake < limit < F_max
    assert lim.force_limit_samples == DEBOUNCE_PERIODS == 10  # 10 ms at 1 kHz


@pytest.mark.parametrize(("tick_hz", "deadline_s"), [(20.0, 0.2), (1000.0, 0.2), (5.0, 0.8)])
def test_the_tree_deadline_is_four_ticks_and_never_below_0_2_s(
    tick_hz: float, deadline_s: float
) -> None:
    assert piston_safety_limits(tick_hz).tree_deadline_s == pytest.approx(deadline_s)
