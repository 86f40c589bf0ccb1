"""Table II of the paper: success rate per experiment (A, B, C) and misalignment bin.

Every cell runs ``trials`` seeded runs of the piston task (:mod:`motiontree.runtime`).
Trial ``i`` of a bin has the same misalignment (magnitude uniform in the bin, direction
uniform) and the same start pose in A, B and C, so the three experiments are compared on
identical situations; only the tree differs. The grid runs in a process pool (each run
builds its own MuJoCo model).

Example::

    table = run_table2(trials=20, workers=2, robot="gantry", seed=0)
    table.rates["C"]["2-5"]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from motiontree.runtime import Run, RunSpec
from motiontree.runtime.run import RunSpecError

EXPERIMENTS = ("A", "B", "C")

BINS_MM: tuple[tuple[str, float, float], ...] = (
    ("0-1", 0.0, 1.0),
    ("1-2", 1.0, 2.0),
    ("2-5", 2.0, 5.0),
)
PAPER_TABLE2 = {
    "A": {"0-1": True, "1-2": False, "2-5": False},
    "B": {"0-1": True, "1-2": True, "2-5": False},
    "C": {"0-1": True, "1-2": True, "2-5": True},
}
"""The paper's Table II (✓ = True)."""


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
    if trials < 1:
        raise RunSpecError(f"must be >= 1, got {trials}", field="trials")
    specs: list[RunSpec] = []
    for exp in experiments:
        for b, (_, lo, hi) in enumerate(BINS_MM):
            for i in range(trials):
                # one generator per (bin, trial): the same situation for A, B and C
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
                        time_limit_s=time_limit_s,
                        tree_params=dict(tree_params or {}),
                        scene=dict(scene or {}),
                    )
                )
    return specs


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


def _check_overrides(specs: Sequence[RunSpec]) -> None:
    """Build (not run) the first run of each experiment here, so a bad tree param or
    scene override raises its own error in this process before any worker starts. About
    10 ms per experiment."""
    seen: set[str | None] = set()
    for spec in specs:
        if spec.variant not in seen:
            seen.add(spec.variant)
            Run(spec)


def _run_summary(spec: RunSpec) -> dict[str, Any]:
    return Run(spec).run().summary()


def run_table2(
    *,
    trials: int = 20,
    workers: int = 2,
    robot: str = "gantry",
    seed: int = 0,
    time_limit_s: float = 60.0,
    progress: Callable[[Iterable[Any], int], Iterable[Any]] | None = None,
    tree_params: Mapping[str, Any] | None = None,
    scene: Mapping[str, Any] | None = None,
) -> Table2:
    """Run the 3 x 3 grid. ``progress(iterable, total)`` wraps the results (a tqdm bar)."""
    import time

    if workers < 1:
        raise RunSpecError(f"must be >= 1, got {workers}", field="workers")
    specs = trial_specs(
        trials=trials,
        robot=robot,
        seed=seed,
        time_limit_s=time_limit_s,
        tree_params=tree_params,
        scene=scene,
    )
    _check_overrides(specs)
    t0 = time.perf_counter()
    results: list[dict[str, Any]]
    if workers == 1:
        it: Iterable[Any] = map(_run_summary, specs)
        results = list(progress(it, len(specs)) if progress else it)
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            it = pool.map(_run_summary, specs, chunksize=1)
            results = list(progress(it, len(specs)) if progress else it)
    wall = time.perf_counter() - t0
    counts: dict[str, dict[str, tuple[int, int]]] = {}
    for spec, res in zip(specs, results, strict=True):
        cell = counts.setdefault(str(spec.variant), {b: (0, 0) for b, _, _ in BINS_MM})
        b = bin_of(spec.params["misalignment_mm"])
        ok, n = cell[b]
        cell[b] = (ok + int(bool(res["success"])), n + 1)
    rates = {
        e: {b: (ok / n if n else math.nan) for b, (ok, n) in c.items()} for e, c in counts.items()
    }
    return Table2(rates=rates, counts=counts, trials=results, wall_time_s=wall, robot=robot)
