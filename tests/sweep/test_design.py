"""The trials of a sweep: Table II's exact trials, shared situations, designs, keys."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import qmc

from motiontree.runtime import RunSpec
from motiontree.sweep import Factor, SweepSpecError, load_sweep, sweep_trials, trial_key
from motiontree.tasks.piston.table2 import table2_sweep


def _legacy_table2(trials: int, robot: str, seed: int) -> list[RunSpec]:
    """How ``motiontree table2`` drew its trials before the sweep machinery (the code of
    tasks/piston/table2.py at f5c9dec): the cells measured on this machine come from these
    specs, so the sweep must give exactly them."""
    specs = []
    for exp in ("A", "B", "C"):
        for b, (lo, hi) in enumerate(((0.0, 1.0), (1.0, 2.0), (2.0, 5.0))):
            for i in range(trials):
                rng = np.random.default_rng([seed, b, i])
                magnitude = float(rng.uniform(lo, hi))
                direction = float(rng.uniform(0.0, 360.0))
                start_seed = int(rng.integers(0, 2**31 - 1))
                specs.append(
                    RunSpec(
                        task="piston",
                        variant=exp,
                        params={"misalignment_mm": magnitude, "direction_deg": direction},
                        seed=start_seed,
                        robot=robot,
                        time_limit_s=60.0,
                        tree_params={},
                        scene={},
                    )
                )
    return specs


@pytest.mark.parametrize(("robot", "seed"), [("gantry", 0), ("iiwa", 0), ("gantry", 7)])
def test_the_table2_spec_gives_the_trials_table2_always_ran(robot: str, seed: int) -> None:
    trials = sweep_trials(table2_sweep(trials=20, robot=robot, seed=seed))
    assert [t.spec for t in trials] == _legacy_table2(20, robot, seed)
    assert [t.cell_label for t in trials[:1]] == ["variant=A, params.misalignment_mm=0-1"]


def _spec(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text("sweep: s\ntask: piston\n" + textwrap.dedent(body), encoding="utf-8")
    return path


def test_every_grid_cell_runs_the_same_situations(tmp_path: Path) -> None:
    sweep = load_sweep(
        _spec(
            tmp_path,
            """\
            trials_per_cell: 4
            factors:
              variant: [A, B, C]
              robot: [iiwa, gantry]
              params.misalignment_mm: {uniform: [0, 5]}
            """,
        )
    )
    trials = sweep_trials(sweep)
    assert len(trials) == 3 * 2 * 4
    by_cell: dict[str, list[tuple[float, int]]] = {}
    for t in trials:
        by_cell.setdefault(t.cell_label, []).append((t.spec.params["misalignment_mm"], t.spec.seed))
    assert len(by_cell) == 6
    situations = list(by_cell.values())
    assert all(s == situations[0] for s in situations)  # common random numbers
    assert len(set(situations[0])) == 4  # ... which differ within a cell
    assert len({t.key for t in trials}) == len(trials)


def test_strata_are_cells_and_draws_stay_in_their_stratum(tmp_path: Path) -> None:
    sweep = load_sweep(
        _spec(
            tmp_path,
            """\
            trials_per_cell: 5
            factors:
              params.misalignment_mm: {strata: [0, 0.5, 3]}
              params.direction_deg: {strata: [0, 180, 360]}
            """,
        )
    )
    trials = sweep_trials(sweep)
    cells = {t.cell_label: [] for t in trials}  # type: ignore[var-annotated]
    for t in trials:
        cells[t.cell_label].append(t)
    assert list(cells) == [
        "params.misalignment_mm=0-0.5, params.direction_deg=0-180",
        "params.misalignment_mm=0-0.5, params.direction_deg=180-360",
        "params.misalignment_mm=0.5-3, params.direction_deg=0-180",
        "params.misalignment_mm=0.5-3, params.direction_deg=180-360",
    ]
    for label, ts in cells.items():
        (mm, deg) = (part.split("=")[1] for part in label.split(", "))
        lo, hi = (float(x) for x in mm.split("-"))
        dlo, dhi = (float(x) for x in deg.split("-"))
        assert all(lo <= t.spec.params["misalignment_mm"] <= hi for t in ts)
        assert all(dlo <= t.spec.params["direction_deg"] <= dhi for t in ts)
        assert len({t.stratum for t in ts}) == 1 and [t.situation for t in ts] == list(range(5))
    assert len({t.stratum for t in trials}) == 4


def _drawn(tmp_path: Path, design: str, n: int, seed: int = 0) -> np.ndarray:
    sweep = load_sweep(
        _spec(
            tmp_path,
            f"""\
            trials_per_cell: {n}
            design: {design}
            seed: {seed}
            factors:
              params.misalignment_mm: {{uniform: [0, 4]}}
              params.direction_deg: {{uniform: [0, 360]}}
            """,
        )
    )
    t = sweep_trials(sweep)
    return np.array(
        [
            [x.spec.params["misalignment_mm"] / 4.0, x.spec.params["direction_deg"] / 360.0]
            for x in t
        ]
    )


def test_a_latin_hypercube_puts_one_draw_in_every_row_and_column(tmp_path: Path) -> None:
    u = _drawn(tmp_path, "lhs", 16)
    for axis in (0, 1):
        assert sorted(np.floor(u[:, axis] * 16).astype(int)) == list(range(16))


def test_low_discrepancy_designs_cover_the_range_more_evenly_than_random_draws(
    tmp_path: Path,
) -> None:
    random = qmc.discrepancy(_drawn(tmp_path, "random", 64))
    for design in ("sobol", "halton"):
        assert qmc.discrepancy(_drawn(tmp_path, design, 64)) < random / 2, design
    assert np.array_equal(_drawn(tmp_path, "sobol", 8), _drawn(tmp_path, "sobol", 8))
    assert not np.array_equal(_drawn(tmp_path, "sobol", 8), _drawn(tmp_path, "sobol", 8, seed=1))


def test_linspace_grids_and_whole_numbers_of_float_params(tmp_path: Path) -> None:
    sweep = load_sweep(
        _spec(
            tmp_path,
            """\
            run: {params: {direction_deg: 90}}
            factors:
              params.misalignment_mm: {linspace: [0, 2, 5]}
            """,
        )
    )
    trials = sweep_trials(sweep)
    assert [t.spec.params["misalignment_mm"] for t in trials] == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert [t.cell for t in trials][1] == (("params.misalignment_mm", "0.5"),)
    # 90 and 90.0 are one run with one key
    assert all(type(t.spec.params["direction_deg"]) is float for t in trials)
    whole = sweep_trials(sweep.replace(run={**sweep.run, "time_limit_s": 5}))
    assert [t.key for t in whole] == [
        t.key for t in sweep_trials(sweep.replace(run={**sweep.run, "time_limit_s": 5.0}))
    ]
    spec = trials[0].spec
    assert trial_key(spec, "piston") == trials[0].key
    renamed = RunSpec(**{**spec.__dict__, "task": "/elsewhere/piston/task.yaml"})
    assert trial_key(renamed, "piston") == trials[0].key  # the task by name, not by path
    moved = RunSpec(**{**spec.__dict__, "seed": spec.seed + 1})
    assert trial_key(moved, "piston") != trials[0].key


def test_the_same_run_twice_in_one_sweep_is_an_error(tmp_path: Path) -> None:
    path = _spec(tmp_path, "factors:\n  params.misalignment_mm: [1, 1.0]\n")
    with pytest.raises(SweepSpecError, match="repeated values") as info:
        load_sweep(path)
    assert (info.value.line, info.value.field) == (4, "factors.params.misalignment_mm")
    # a spec made in code is not read by the loader: the trials catch it
    sweep = load_sweep(_spec(tmp_path, "factors:\n  params.misalignment_mm: [1, 2]\n"))
    twice = Factor("params.misalignment_mm", "values", values=(1.0, 1))
    with pytest.raises(SweepSpecError, match="trials 0 and 1 are the same run"):
        sweep_trials(sweep.replace(factors=(twice,)))


@pytest.mark.parametrize(
    ("design", "kept"), [("random", True), ("sobol", True), ("halton", True), ("lhs", False)]
)
def test_more_trials_per_cell_keep_the_first_ones_but_in_a_latin_hypercube(
    tmp_path: Path, design: str, kept: bool
) -> None:
    # what makes raising trials_per_cell on stored results run only the new trials
    few, more = _drawn(tmp_path, design, 8), _drawn(tmp_path, design, 16)
    assert np.array_equal(few, more[:8]) is kept
