"""The Table II grid: paired seeded situations, bins, the markdown table."""

from __future__ import annotations

import pytest

from motiontree.runtime import RunSpecError
from motiontree.sim.errors import SceneParameterError
from motiontree.tasks.piston.table2 import BINS_MM, Table2, bin_of, run_table2, trial_specs
from motiontree.tree import TreeDefinitionError


def test_a_b_c_see_identical_situations_and_magnitudes_fall_in_their_bin() -> None:
    specs = trial_specs(trials=5, seed=3)
    assert len(specs) == 3 * 3 * 5
    by_exp = {e: [s for s in specs if s.variant == e] for e in "ABC"}
    key = [(s.params["misalignment_mm"], s.params["direction_deg"], s.seed) for s in by_exp["A"]]
    assert key == [
        (s.params["misalignment_mm"], s.params["direction_deg"], s.seed) for s in by_exp["B"]
    ]
    assert key == [
        (s.params["misalignment_mm"], s.params["direction_deg"], s.seed) for s in by_exp["C"]
    ]
    for i, (name, lo, hi) in enumerate(BINS_MM):
        cell = by_exp["A"][5 * i : 5 * i + 5]
        mm = [s.params["misalignment_mm"] for s in cell]
        assert all(lo <= m < hi and bin_of(m) == name for m in mm)
    assert len({s.seed for s in by_exp["A"]}) == 15  # start poses differ per trial
    assert trial_specs(trials=5, seed=3) == specs  # same seed, same grid
    assert trial_specs(trials=5, seed=4) != specs


def test_bins_and_counts_are_checked() -> None:
    assert bin_of(0.0) == "0-1" and bin_of(1.0) == "1-2" and bin_of(5.0) == "2-5"
    with pytest.raises(RunSpecError):
        bin_of(5.5)
    with pytest.raises(RunSpecError, match="must be >= 1"):
        trial_specs(trials=0)


def test_marks_use_the_issue_thresholds() -> None:
    t = Table2(
        rates={"A": {"0-1": 0.9, "1-2": 0.5, "2-5": 0.2}},
        counts={"A": {"0-1": (18, 20), "1-2": (10, 20), "2-5": (4, 20)}},
    )
    assert [t.mark("A", b) for b in ("0-1", "1-2", "2-5")] == ["✓", "~", "✗"]
    assert "| A | ✓ 18/20 (90 %; paper ✓) | ~ 10/20 (50 %; paper ✗) |" in t.markdown()


def test_safety_stops_are_counted_under_the_table() -> None:
    t = Table2(
        rates={"A": {"0-1": 1.0, "1-2": 0.5, "2-5": 0.0}},
        counts={"A": {"0-1": (1, 1), "1-2": (1, 2), "2-5": (0, 1)}},
        trials=[
            {"outcome": "ok"},
            {"outcome": "stopped(force_limit)"},
            {"outcome": "ok"},
            {"outcome": "ok"},
        ],
    )
    assert [x["outcome"] for x in t.safety_stops()] == ["stopped(force_limit)"]
    assert t.markdown().endswith("Safety stops: 1 of 4 trials (stopped(force_limit))")
    t.trials = [{"outcome": "ok"}] * 4
    assert t.safety_stops() == [] and t.markdown().endswith("Safety stops: 0 of 4 trials")


@pytest.mark.parametrize(
    ("overrides", "error", "needle"),
    [
        ({"tree_params": {"bogus": 1}}, TreeDefinitionError, "unknown tree param 'bogus'"),
        ({"tree_params": {"force_threshold_n": "x"}}, TreeDefinitionError, "expected float"),
        ({"scene": {"bogus_m": 1.0}}, SceneParameterError, "unknown scene parameter"),
    ],
)
def test_a_bad_override_fails_before_the_pool_with_its_own_error(
    overrides: dict[str, dict[str, object]], error: type[Exception], needle: str
) -> None:
    # a worker's exception does not survive the trip back intact (a garbled message, or
    # BrokenProcessPool), so the grid checks its overrides in this process first
    with pytest.raises(error, match=needle) as info:
        run_table2(trials=1, workers=2, **overrides)  # type: ignore[arg-type]
    assert "<python>" not in str(info.value)  # not re-wrapped on the way back from a worker
