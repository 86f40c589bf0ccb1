import math

import pytest

from motiontree.safety.errors import SafetyConfigError
from motiontree.safety.limits import SafetyLimits


def test_defaults_leave_margin_over_the_80_n_push_and_stay_under_f_max() -> None:
    lim = SafetyLimits()
    assert 80.0 < lim.force_limit_n < 150.0
    assert lim.tree_deadline_s >= 2 * 0.05  # at least two missed 20 Hz ticks


@pytest.mark.parametrize(
    "field",
    [
        "force_limit_n",
        "stale_after_s",
        "tree_deadline_s",
        "relief_time_constant_s",
        "force_limit_samples",
    ],
)
@pytest.mark.parametrize("bad", [0, -1.0, math.nan, math.inf, "120", True, None])
def test_bad_limits_are_rejected_naming_the_field(field: str, bad: object) -> None:
    with pytest.raises(SafetyConfigError) as info:
        SafetyLimits(**{field: bad})  # type: ignore[arg-type]
    assert info.value.field == field and info.value.owner == "SafetyLimits"


def test_sample_count_must_be_an_integer() -> None:
    with pytest.raises(SafetyConfigError, match="force_limit_samples"):
        SafetyLimits(force_limit_samples=2.5)  # type: ignore[arg-type]
