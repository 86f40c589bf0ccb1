"""Sweep specs: which trials of a task to run, as plain, frozen data (docs/sweeps.md).

A sweep spec (YAML) names a task (a shipped task or a task file), what every trial shares
(``run:``, the fields of a :class:`~motiontree.runtime.RunSpec`), the factors that vary, how
the drawn ones are drawn (``design:``), the seed, ``trials_per_cell`` and the outputs to
keep. A factor is a grid (``[A, B, C]``, ``{values: [...]}``, ``{linspace: [lo, hi, n]}``),
a uniform draw (``{uniform: [lo, hi]}``) or a stratified draw (``{strata: [e0, e1, ...]}``:
uniform within each stratum, each stratum its own cell). The *cells* are the combinations of
the grid values and strata; every cell runs ``trials_per_cell`` situations.

Reading a spec is :mod:`motiontree.sweep.loader`, checking it against its task
:mod:`motiontree.sweep.checks`; the trials it gives :mod:`motiontree.sweep.design`.

Example::

    sweep = load_sweep("src/motiontree/tasks/piston/table2.yaml")
    [f.name for f in sweep.factors], sweep.trials_per_cell
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from motiontree.runtime.task import TaskFileError

DESIGNS = ("random", "sobol", "halton", "lhs")
"""How the sampled factors are drawn: independent uniform draws, or a low-discrepancy
sequence of :mod:`scipy.stats.qmc` (Sobol', Halton, Latin hypercube)."""
SCALAR_FIELDS: dict[str, type] = {
    "robot": str,
    "variant": str,
    "time_limit_s": float,
    "tick_hz": float,
    "fault": str,
    "fault_at_s": float,
}
"""The RunSpec fields a sweep may set or vary as a whole."""
MAPPING_FIELDS = ("params", "tree_params", "scene", "remove_at_s")
"""The RunSpec fields set or varied per entry: ``params.misalignment_mm`` (a task param),
``tree_params.force_threshold_n`` (a tree param), ``scene.bore_diameter_m`` (a scene
param), ``remove_at_s.table`` (a body taken out of the physics)."""
GRID_FORMS = ("values", "linspace")
SAMPLED_FORMS = ("uniform", "strata")
OUTPUTS = (
    "task", "robot", "variant", "time_s", "outcome", "ended", "tree_status", "skills",
    "activations", "sim_time_s", "max_force_n", "max_force_tick_n", "max_contact_force_n",
    "max_over_force_periods", "safety_events", "events", "metrics", "placement", "params",
    "timing",
)  # fmt: skip
"""The result fields ``outputs:`` may choose from (default: all). The trial key, the cell,
the spec, ``success`` and ``failure_mode`` are always kept."""
TOP_KEYS = (
    "sweep", "description", "task", "seed", "trials_per_cell", "design", "run", "factors",
    "report", "outputs",
)  # fmt: skip


class SweepSpecError(TaskFileError):
    """A sweep spec is wrong: ``str()`` gives ``file:line: field: reason``, one per line
    when there are several (``errors``)."""


@dataclass(frozen=True)
class Factor:
    """One thing a sweep varies: a RunSpec field (``variant``) or entry
    (``params.misalignment_mm``), on a grid or drawn.

    ``values`` are the grid's values; ``low``/``high`` the range of a uniform draw;
    ``edges`` the stratum edges of a stratified one (stratum ``k`` is ``[edges[k],
    edges[k+1]]``)."""

    name: str
    form: str
    values: tuple[Any, ...] = ()
    low: float | None = None
    high: float | None = None
    edges: tuple[float, ...] = ()
    line: int = 0

    @property
    def sampled(self) -> bool:
        return self.form in SAMPLED_FORMS

    @property
    def defines_cells(self) -> bool:
        """Grid values and strata are cells; a plain uniform draw is not."""
        return self.form != "uniform"

    def strata(self) -> list[tuple[float, float]]:
        return list(zip(self.edges[:-1], self.edges[1:], strict=True))

    def levels(self) -> list[str]:
        """The labels of its cells: each grid value, or each stratum ``lo-hi``."""
        if self.form == "strata":
            return [f"{lo:g}-{hi:g}" for lo, hi in self.strata()]
        return [level_label(v) for v in self.values]

    def range(self) -> tuple[float, float]:
        """The span of its values (a sampled factor's range, a numeric grid's extremes)."""
        if self.form == "uniform":
            return float(self.low), float(self.high)  # type: ignore[arg-type]
        if self.form == "strata":
            return self.edges[0], self.edges[-1]
        nums = [float(v) for v in self.values]
        return min(nums), max(nums)


def level_label(value: Any) -> str:
    """How a grid value is named in a cell: numbers as ``%g``, the rest as text."""
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


@dataclass(frozen=True)
class MapDecl:
    """The regime map of a report: the success rate over ``x`` × ``y`` (binned; a grid
    factor's bins are its values), one panel per level of ``panels``; ``polar``: ``y`` is a
    direction in degrees and ``x`` the radius."""

    x: str
    y: str
    panels: str | None = None
    polar: bool = False
    x_bins: int = 10
    y_bins: int = 8


@dataclass(frozen=True)
class ReportDecl:
    """How ``motiontree sweep report`` lays out the cells: a pivot (``rows`` × ``columns``,
    two cell factors) and a regime map."""

    rows: str | None = None
    columns: str | None = None
    map: MapDecl | None = None


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep (module docstring). Plain, frozen data: the same spec gives the same
    trials (:func:`motiontree.sweep.design.sweep_trials`)."""

    name: str
    file: Path
    task: str
    """A shipped task's name, or a task file's absolute path (what a worker loads)."""
    seed: int = 0
    trials_per_cell: int = 1
    design: str = "random"
    run: Mapping[str, Any] = field(default_factory=dict)
    """What every trial shares: RunSpec fields (``robot``, ``time_limit_s``, ...) and
    mappings (``params``, ``tree_params``, ``scene``, ``remove_at_s``)."""
    factors: tuple[Factor, ...] = ()
    outputs: tuple[str, ...] = OUTPUTS
    report: ReportDecl = field(default_factory=ReportDecl)
    description: str = ""
    lines: Mapping[str, int] = field(default_factory=dict)
    """Field -> its line in the file, for the errors of later checks."""

    def factor(self, name: str) -> Factor:
        return next(f for f in self.factors if f.name == name)

    def cell_factors(self) -> tuple[Factor, ...]:
        return tuple(f for f in self.factors if f.defines_cells)

    def replace(self, **changes: Any) -> SweepSpec:
        """A copy with ``changes`` (``trials_per_cell``, ``seed``, ``run``, ...): check it
        again with :func:`check_sweep`."""
        return replace(self, **changes)


def raise_errors(errors: Sequence[TaskFileError]) -> None:
    """Raise the one error, or all of them as one :class:`SweepSpecError`; nothing for none."""
    if errors:
        raise errors[0] if len(errors) == 1 else SweepSpecError.many(errors)
