"""The trials of a sweep: cells × situations, each a :class:`~motiontree.runtime.RunSpec`.

The cells are the combinations of the grid values and strata (declaration order, the first
factor slowest). Every cell runs the same ``trials_per_cell`` *situations*: the situations
of a stratum combination ``b`` do not depend on the grid values, so every grid cell sees the
same draws and the same seeds — the cells are compared on identical situations (common
random numbers), the way the paper's experiments A, B and C are.

Situation ``i`` of stratum combination ``b`` (``b`` counts the combinations of the strata,
the first stratified factor slowest; 0 without strata) draws from the generator
``numpy.random.default_rng([seed, b, i])``:

* ``design: random``: each drawn factor, in declaration order, uniformly in its stratum or
  range; then the run's seed, ``integers(0, 2**31 - 1)``;
* ``design: sobol | halton | lhs``: the drawn factors are point ``i`` of a scrambled
  :mod:`scipy.stats.qmc` sequence of the stratum combination (seeded with
  ``default_rng([seed, b])``), scaled to the strata or ranges; the run's seed is the first
  draw of the generator above.

The trial key is a hash of the RunSpec (with the task named by its name, not by where its
file is): the same run has the same key in every sweep, on every machine.

Example::

    trials = sweep_trials(load_sweep("src/motiontree/tasks/piston/table2.yaml"))
    trials[0].cell, trials[0].spec.params
"""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from scipy.stats import qmc

from motiontree.runtime.run import RunSpec, task_path
from motiontree.runtime.task import load_task
from motiontree.runtime.task_model import Task
from motiontree.sweep.spec import MAPPING_FIELDS, SCALAR_FIELDS, Factor, SweepSpec, SweepSpecError

SEED_BOUND = 2**31 - 1
"""A run's seed is drawn from ``[0, SEED_BOUND)``."""


@dataclass(frozen=True)
class Trial:
    """One run of a sweep: where it is (its cell, stratum combination and situation), what
    it runs, and its key."""

    index: int
    """Its place in the sweep's order."""
    key: str
    cell: tuple[tuple[str, str], ...]
    """(factor, level) of each cell factor: ``(("variant", "A"), ("params.x", "0-1"))``."""
    stratum: int
    situation: int
    spec: RunSpec

    @property
    def cell_label(self) -> str:
        return cell_label(self.cell)


def cell_label(cell: Sequence[tuple[str, str]]) -> str:
    """``variant=A, params.misalignment_mm=0-1`` (``all`` for a sweep without cells)."""
    return ", ".join(f"{k}={v}" for k, v in cell) or "all"


def trial_key(spec: RunSpec, task_name: str) -> str:
    """A hash of ``spec`` (its task by name): 16 hex digits of SHA-256 over its canonical
    JSON (sorted keys, floats by ``repr``: exact)."""
    d = asdict(spec)
    d["task"] = task_name
    text = json.dumps(d, sort_keys=True, separators=(",", ":"), allow_nan=False, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def _situations(sweep: SweepSpec, b: int, strata: Sequence[tuple[float, float]]) -> list[Any]:
    """``(drawn values, run seed)`` of each situation of stratum combination ``b``; the
    strata of the stratified factors in ``strata`` (module docstring)."""
    drawn = [f for f in sweep.factors if f.sampled]
    spans = []
    it = iter(strata)
    for f in drawn:
        spans.append(next(it) if f.form == "strata" else (float(f.low), float(f.high)))  # type: ignore[arg-type]
    n = sweep.trials_per_cell
    points: np.ndarray | None = None
    if sweep.design != "random" and drawn:
        sampler = _sampler(sweep.design, len(drawn), np.random.default_rng([sweep.seed, b]))
        points = sampler.random(n)
    out = []
    for i in range(n):
        rng = np.random.default_rng([sweep.seed, b, i])
        values: dict[str, float] = {}
        for j, (f, (lo, hi)) in enumerate(zip(drawn, spans, strict=True)):
            if points is None:
                values[f.name] = float(rng.uniform(lo, hi))
            else:
                values[f.name] = float(lo + (hi - lo) * points[i, j])
        out.append((values, int(rng.integers(0, SEED_BOUND))))
    return out


def _sampler(design: str, d: int, rng: np.random.Generator) -> qmc.QMCEngine:
    if design == "sobol":
        return qmc.Sobol(d, scramble=True, rng=rng)
    if design == "halton":
        return qmc.Halton(d, scramble=True, rng=rng)
    if design == "lhs":
        return qmc.LatinHypercube(d, rng=rng)
    raise SweepSpecError(f"unknown design {design!r}", field="design")


def _levels(f: Factor) -> list[Any]:
    return f.strata() if f.form == "strata" else list(f.values)


def sweep_trials(sweep: SweepSpec, *, task: Task | None = None) -> list[Trial]:
    """Every trial of ``sweep``, cells in order, situations within (module docstring).
    ``task``: the sweep's task, loaded unless given."""
    if task is None:
        task = load_task(task_path(sweep.task))
    name = task.name
    cells = sweep.cell_factors()
    stratified = [f for f in cells if f.form == "strata"]
    stratum_index = {
        combo: b
        for b, combo in enumerate(itertools.product(*(range(len(f.strata())) for f in stratified)))
    }
    situations: dict[int, list[Any]] = {}
    trials: list[Trial] = []
    seen: dict[str, int] = {}
    for combo in itertools.product(*(list(enumerate(_levels(f))) for f in cells)):
        strata_idx = tuple(k for f, (k, _) in zip(cells, combo, strict=True) if f.form == "strata")
        b = stratum_index[strata_idx]
        if b not in situations:
            spans = [f.strata()[k] for f, k in zip(stratified, strata_idx, strict=True)]
            situations[b] = _situations(sweep, b, spans)
        grid = {f.name: v for f, (_, v) in zip(cells, combo, strict=True) if f.form != "strata"}
        cell = tuple((f.name, f.levels()[k]) for f, (k, _) in zip(cells, combo, strict=True))
        for i, (drawn, seed) in enumerate(situations[b]):
            spec = _run_spec(sweep, task, {**grid, **drawn}, seed)
            key = trial_key(spec, name)
            if key in seen:
                raise SweepSpecError(
                    f"trials {seen[key]} and {len(trials)} are the same run (a repeated grid "
                    f"value?); cell {cell_label(cell)}",
                    file=str(sweep.file),
                    field="factors",
                )
            seen[key] = len(trials)
            trials.append(Trial(len(trials), key, cell, b, i, spec))
    return trials


def _run_spec(sweep: SweepSpec, task: Task, values: Mapping[str, Any], seed: int) -> RunSpec:
    """The RunSpec of one trial: ``run:`` with the factor values over it, in ``seed``. A
    float field or param given as a whole number is a float: one run, one spelling, one
    key."""
    fields: dict[str, Any] = {
        k: dict(v) if k in MAPPING_FIELDS else v for k, v in sweep.run.items()
    }
    for name, value in values.items():
        head, _, sub = name.partition(".")
        if sub:
            fields.setdefault(head, {})[sub] = value
        else:
            fields[head] = value
    params = fields.get("params", {})
    for k, v in params.items():
        decl = task.params.get(k)
        if decl is not None and decl.type == "float" and type(v) is int:
            params[k] = float(v)
    for k, kind in SCALAR_FIELDS.items():
        if kind is float and type(fields.get(k)) is int:
            fields[k] = float(fields[k])
    removals = fields.get("remove_at_s", {})
    for k, v in removals.items():
        removals[k] = float(v) if type(v) is int else v
    return RunSpec(task=sweep.task, seed=seed, **fields)
