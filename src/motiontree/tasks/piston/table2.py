"""Table II of the paper: success rate per experiment (A, B, C) and misalignment bin.

The grid is a shipped sweep spec, ``table2.yaml`` beside this file, run through the sweep
machinery (:mod:`motiontree.sweep`: local processes or Ray, results as a Parquet table);
this module adds the paper's marks. Trial ``i`` of a bin has the same misalignment
(magnitude uniform in the bin, direction uniform) and the same start pose in A, B and C, so
the three experiments are compared on identical situations; only the tree differs.

Example::

    table = run_table2(trials=20, workers=2, robot="gantry", seed=0)
    table.rates["C"]["2-5"]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from motiontree.runtime import RunSpec
from motiontree.runtime.run import RunSpecError, run_task
from motiontree.sweep import LocalBackend, SweepSpec, cell_stats, check_sweep, load_sweep, run_sweep
from motiontree.sweep.design import sweep_trials

EXPERIMENTS = ("A", "B", "C")
TABLE2_SPEC = Path(__file__).with_name("table2.yaml")
"""The grid as a sweep spec: ``motiontree sweep`` runs it as it is."""
BIN_FACTOR = "params.misalignment_mm"


def _bins() -> tuple[tuple[str, float, float], ...]:
    f = load_sweep(TABLE2_SPEC, check=False).factor(BIN_FACTOR)
    return tuple((name, lo, hi) for name, (lo, hi) in zip(f.levels(), f.strata(), strict=True))


BINS_MM: tuple[tuple[str, float, float], ...] = _bins()
"""(name, lo, hi) of each misalignment bin, mm: the strata of the spec."""
PAPER_TABLE2 = {
    "A": {"0-1": True, "1-2": False, "2-5": False},
    "B": {"0-1": True, "1-2": True, "2-5": False},
    "C": {"0-1": True, "1-2": True, "2-5": True},
}
"""The paper's Table II (✓ = True)."""


def table2_sweep(
    *,
    trials: int = 20,
    robot: str = "gantry",
    seed: int = 0,
    time_limit_s: float = 60.0,
    experiments: Sequence[str] = EXPERIMENTS,
    tree_params: Mapping[str, Any] | None = None,
    scene: Mapping[str, Any] | None = None,
) -> SweepSpec:
    """The shipped spec with these choices (checked against the task)."""
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise RunSpecError(f"must be >= 1, got {trials}", field="trials")
    base = load_sweep(TABLE2_SPEC, check=False)
    run: dict[str, Any] = {**base.run, "robot": robot, "time_limit_s": float(time_limit_s)}
    if tree_params:
        run["tree_params"] = dict(tree_params)
    if scene:
        run["scene"] = dict(scene)
    factors = tuple(
        replace(f, values=tuple(experiments)) if f.name == "variant" else f for f in base.factors
    )
    sweep = base.replace(trials_per_cell=trials, seed=seed, run=run, factors=factors)
    check_sweep(sweep)
    return sweep


def trial_specs(
    *,
    trials: int,
    robot: str = "gantry",
    seed: int = 0,
    time_limit_s: float = 60.0,
    experiments: Sequence[str] = EXPERIMENTS,
    tree_params: Mapping[str, Any] | None = None,
    scene: Mapping[str, Any] | None = None,
) -> list[RunSpec]:
    """The grid's run specs, experiment-major, in a fixed order."""
    sweep = table2_sweep(
        trials=trials,
        robot=robot,
        seed=seed,
        time_limit_s=time_limit_s,
        experiments=experiments,
        tree_params=tree_params,
        scene=scene,
    )
    return [t.spec for t in sweep_trials(sweep)]


def bin_of(misalignment_mm: float) -> str:
    for name, lo, hi in BINS_MM:
        if lo <= misalignment_mm < hi or (hi == BINS_MM[-1][2] and misalignment_mm == hi):
            return name
    raise RunSpecError(f"{misalignment_mm} mm is in no bin", field="misalignment_mm")


@dataclass
class Table2:
    """Measured rates and the per-trial summaries they come from."""

    rates: dict[str, dict[str, float]]
    counts: dict[str, dict[str, tuple[int, int]]]
    trials: list[dict[str, Any]] = field(default_factory=list)
    wall_time_s: float = 0.0
    robot: str = "gantry"
    sweep: Any = None
    """The :class:`~motiontree.sweep.SweepRun` it comes from (its table, backend, start-up)."""

    def mark(self, exp: str, bin_name: str) -> str:
        """✓ (>= 90 %), ✗ (<= 20 %) or ~ (in between), the issue's thresholds."""
        r = self.rates[exp][bin_name]
        return "✓" if r >= 0.9 else "✗" if r <= 0.2 else "~"

    def safety_stops(self) -> list[dict[str, Any]]:
        """The trials the safety layer stopped (``outcome`` not ``ok``): with the piston
        limits none should be; one here is a limit to revisit, not a task failure."""
        return [t for t in self.trials if t.get("outcome", "ok") != "ok"]

    def markdown(self) -> str:
        head = "| Experiment | " + " | ".join(f"{b} mm" for b, _, _ in BINS_MM) + " |"
        rows = [head, "|---|" + "---|" * len(BINS_MM)]
        for exp in self.rates:
            cells = []
            for b, _, _ in BINS_MM:
                ok, n = self.counts[exp][b]
                paper = "✓" if PAPER_TABLE2[exp][b] else "✗"
                cells.append(
                    f"{self.mark(exp, b)} {ok}/{n} ({100.0 * ok / n:.0f} %; paper {paper})"
                )
            rows.append(f"| {exp} | " + " | ".join(cells) + " |")
        stops = self.safety_stops()
        if self.trials:
            rows.append("")
            rows.append(
                f"Safety stops: {len(stops)} of {len(self.trials)} trials"
                + (
                    ""
                    if not stops
                    else " (" + ", ".join(sorted({str(t["outcome"]) for t in stops})) + ")"
                )
            )
        return "\n".join(rows)


def run_table2(
    *,
    trials: int = 20,
    workers: int = 2,
    robot: str = "gantry",
    seed: int = 0,
    time_limit_s: float = 60.0,
    progress: bool = False,
    tree_params: Mapping[str, Any] | None = None,
    scene: Mapping[str, Any] | None = None,
    backend: Any = None,
    out: str | Path | None = None,
    reuse: str = "same-code",
) -> Table2:
    """Run the 3 x 3 grid (:func:`motiontree.sweep.run_sweep`): on ``backend`` (default:
    ``workers`` local processes), stored in ``out`` when given (a re-run reuses the trials
    stored there that this code ran; ``reuse="any"``: those of other code too), with a
    progress bar when ``progress``."""
    if backend is None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise RunSpecError(f"must be >= 1, got {workers}", field="workers")
        backend = LocalBackend(workers)
    sweep = table2_sweep(
        trials=trials,
        robot=robot,
        seed=seed,
        time_limit_s=time_limit_s,
        tree_params=tree_params,
        scene=scene,
    )
    done = run_sweep(
        sweep, out=out, backend=backend, progress=progress, execute=run_task, reuse=reuse
    )
    rows = done.table.to_pylist()
    counts: dict[str, dict[str, tuple[int, int]]] = {}
    for c in cell_stats(done.table):
        cell = counts.setdefault(c.levels["variant"], {b: (0, 0) for b, _, _ in BINS_MM})
        cell[c.levels[BIN_FACTOR]] = (c.successes, c.n)
    rates = {
        e: {b: (ok / n if n else math.nan) for b, (ok, n) in c.items()} for e, c in counts.items()
    }
    return Table2(
        rates=rates,
        counts=counts,
        trials=rows,
        wall_time_s=done.wall_s,
        robot=robot,
        sweep=done,
    )
