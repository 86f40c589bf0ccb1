"""Sweep specs: which trials of a task to run, as data (docs/sweeps.md).

A sweep spec (YAML) names a task (a shipped task or a task file), what every trial shares
(``run:``, the fields of a :class:`~motiontree.runtime.RunSpec`), the factors that vary, how
the sampled ones are drawn (``design:``), the seed, ``trials_per_cell`` and the outputs to
keep. A factor is a grid (``[A, B, C]``, ``{values: [...]}``, ``{linspace: [lo, hi, n]}``),
a uniform draw (``{uniform: [lo, hi]}``) or a stratified draw (``{strata: [e0, e1, ...]}``:
uniform within each stratum, each stratum its own cell). The *cells* are the combinations of
the grid values and strata; every cell runs ``trials_per_cell`` situations.

It is validated when loaded like a task file: every problem is a :class:`SweepSpecError`
naming file, line and field, all of them at once; factor values are checked against the
task's declared params, variants, robots and faults.

Example::

    sweep = load_sweep("src/motiontree/tasks/piston/table2.yaml")
    [f.name for f in sweep.factors], sweep.trials_per_cell
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from motiontree.runtime.run import shipped_tasks, task_path
from motiontree.runtime.task import (
    ParamDecl,
    Task,
    TaskFileError,
    _Reader,
    load_task,
    plain,
)
from motiontree.safety import check_fault
from motiontree.tree.yaml_marks import DuplicateKeyError, LocDict, LocList, load_yaml

MAX_SWEEP_FILE_BYTES = 1024 * 1024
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


# ----------------------------------------------------------------------------- reading
class _SweepReader(_Reader):
    """The task file's typed reads, raising :class:`SweepSpecError`."""

    def err(self, reason: str, line: int, fld: str) -> None:
        self.errors.append(SweepSpecError(reason, file=self.file, line=line, field=fld))


def _line(m: Any, key: str | None = None) -> int:
    if key is not None and isinstance(m, LocDict):
        return m.line_of(key)
    return int(getattr(m, "line", 0) or 0)


def _raise(errors: Sequence[TaskFileError]) -> None:
    if errors:
        raise errors[0] if len(errors) == 1 else SweepSpecError.many(errors)


def load_sweep(path: str | Path, *, check: bool = True) -> SweepSpec:
    """Read and validate a sweep spec; ``check=False`` skips the checks against the task
    (a report reading the copy kept beside the results, where the task may not be)."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_SWEEP_FILE_BYTES:
            raise SweepSpecError(
                f"sweep spec is {size} bytes, more than {MAX_SWEEP_FILE_BYTES}", file=str(p)
            )
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise SweepSpecError(f"cannot read sweep spec: {e.strerror}", file=str(p)) from None
    except UnicodeDecodeError as e:
        raise SweepSpecError(f"not UTF-8 text: {e.reason} at byte {e.start}", file=str(p)) from None
    return parse_sweep(text, file=p, check=check)


def parse_sweep(text: str, *, file: Path, check: bool = True) -> SweepSpec:
    """:func:`load_sweep` for text in memory (``file`` locates a relative task file)."""
    f = str(file)
    try:
        doc = load_yaml(text)
    except DuplicateKeyError as e:
        raise SweepSpecError(str(e), file=f, line=e.line, field=e.key) from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        line = mark.line + 1 if mark is not None else 0
        raise SweepSpecError(
            f"YAML syntax: {getattr(e, 'problem', None) or e}", file=f, line=line
        ) from None
    if not isinstance(doc, dict):
        raise SweepSpecError("a sweep spec is a mapping (sweep:, task:, factors:, ...)", file=f)
    r = _SweepReader(f)
    r.keys(doc, TOP_KEYS, "")
    sweep = _build(doc, r, file)  # type: ignore[arg-type]  # a LocDict from load_yaml
    errors = list(r.errors)
    if check and sweep.task != "?":
        try:
            check_sweep(sweep)
        except SweepSpecError as e:  # reported with the file's other mistakes, in line order
            errors.extend(e.errors)
    _raise(sorted(errors, key=lambda e: e.line))
    return sweep


def _build(doc: LocDict, r: _SweepReader, file: Path) -> SweepSpec:
    name = r.text(doc, "sweep", "", None)
    if name is None:
        r.err("missing (the sweep's name)", _line(doc), "sweep")
    task = r.text(doc, "task", "", None)
    if task is None:
        r.err("missing (a shipped task's name or a task file)", _line(doc), "task")
    elif task not in shipped_tasks():
        task = str((file.parent / task).resolve())
    lines: dict[str, int] = {k: _line(doc, k) for k in doc}
    run = _run(doc, r, lines)
    factors = _factors(doc, r)
    for fac in factors:
        head, _, sub = fac.name.partition(".")
        if head in run and (not sub or sub in (run[head] or {})):
            r.err(
                "also set in run:; a field is either fixed or a factor",
                fac.line,
                f"factors.{fac.name}",
            )
    return SweepSpec(
        name=name or "?",
        file=file,
        task=task or "?",
        seed=_count(r, doc, "seed", 0, minimum=0),
        trials_per_cell=_count(r, doc, "trials_per_cell", 1, minimum=1),
        design=r.text(doc, "design", "", "random", choices=DESIGNS),
        run=run,
        factors=factors,
        outputs=_outputs(doc, r),
        report=_report(doc, r, lines),
        description=str(doc.get("description", "")),
        lines=lines,
    )


def _count(r: _SweepReader, m: Any, key: str, default: int, *, minimum: int) -> int:
    v = m.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
        r.err(f"expected an integer >= {minimum}, got {v!r}", _line(m, key), key)
        return default
    return v


def _scalar(r: _SweepReader, value: Any, kind: type, line: int, fld: str) -> Any:
    """A value of a scalar RunSpec field (numbers become floats: one spelling, one key)."""
    if value is None and kind is str:
        return None
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            r.err(f"expected a number, got {value!r}", line, fld)
            return None
        return float(value)
    if not isinstance(value, str) or not value:
        r.err(f"expected a name, got {value!r}", line, fld)
        return None
    return value


def _run(doc: LocDict, r: _SweepReader, lines: dict[str, int]) -> dict[str, Any]:
    sec = r.section(doc, "run", "run")
    r.keys(sec, (*SCALAR_FIELDS, *MAPPING_FIELDS), "run")
    out: dict[str, Any] = {}
    for key, value in sec.items():
        fld = f"run.{key}"
        lines[fld] = _line(sec, key)
        if key in SCALAR_FIELDS:
            out[key] = _scalar(r, value, SCALAR_FIELDS[key], lines[fld], fld)
        elif key in MAPPING_FIELDS:
            if not isinstance(value, dict):
                r.err("must be a mapping NAME: VALUE", lines[fld], fld)
                continue
            for k in value:
                lines[f"{fld}.{k}"] = _line(value, str(k))
            out[key] = plain(value)
    return out


def _factors(doc: LocDict, r: _SweepReader) -> tuple[Factor, ...]:
    sec = r.section(doc, "factors", "factors")
    out = []
    for name, spec in sec.items():
        fld = f"factors.{name}"
        ln = _line(sec, str(name))
        head, _, sub = str(name).partition(".")
        if not (
            (head in SCALAR_FIELDS and not sub)
            or (head in MAPPING_FIELDS and (sub.isidentifier() or (head == "remove_at_s" and sub)))
        ):
            r.err(
                f"a factor is one of {sorted(SCALAR_FIELDS)} or MAPPING.NAME with MAPPING one "
                f"of {list(MAPPING_FIELDS)} (params.misalignment_mm), got {name!r}",
                ln,
                fld,
            )
            continue
        factor = _factor(r, str(name), spec, ln, fld)
        if factor is not None:
            out.append(factor)
    return tuple(out)


def _numbers(r: _SweepReader, v: Any, ln: int, fld: str) -> list[float] | None:
    if not isinstance(v, list) or not v:
        r.err(f"expected a list of numbers, got {v!r}", ln, fld)
        return None
    for i, x in enumerate(v):
        if isinstance(x, bool) or not isinstance(x, int | float):
            r.err(f"expected a number, got {x!r}", ln, f"{fld}[{i}]")
            return None
    return [float(x) for x in v]


def _factor(r: _SweepReader, name: str, spec: Any, ln: int, fld: str) -> Factor | None:
    if isinstance(spec, LocList):
        spec_d: Any = {"values": spec}
    else:
        spec_d = spec if isinstance(spec, dict) else None
    forms = [k for k in (*GRID_FORMS, *SAMPLED_FORMS) if isinstance(spec_d, dict) and k in spec_d]
    if len(forms) != 1:
        got = sorted(spec_d) if isinstance(spec_d, dict) else spec
        r.err(
            "a factor is a list of values or one of {values: [...]}, {linspace: [lo, hi, n]}, "
            f"{{uniform: [lo, hi]}}, {{strata: [e0, e1, ...]}}; got {got!r}",
            ln,
            fld,
        )
        return None
    if spec_d is spec:
        r.keys(spec, (*GRID_FORMS, *SAMPLED_FORMS), fld)
    form = forms[0]
    v = spec_d[form]
    vln = _line(spec_d, form) or ln
    vfld = f"{fld}.{form}" if isinstance(spec, dict) else fld
    if form == "values":
        if not isinstance(v, list) or not v:
            r.err(f"expected a non-empty list of values, got {v!r}", vln, vfld)
            return None
        values = plain(v)
        dupes = sorted({level_label(x) for x in values if values.count(x) > 1})
        if dupes:
            r.err(f"repeated values {dupes}: each value is one cell", vln, vfld)
        return Factor(name, form, values=tuple(values), line=ln)
    nums = _numbers(r, v, vln, vfld)
    if nums is None:
        return None
    if form == "linspace":
        n = v[2] if len(v) == 3 else None
        if len(v) != 3 or isinstance(n, bool) or not isinstance(n, int) or n < 1:
            r.err(f"expected [lo, hi, n] with n an integer >= 1, got {v!r}", vln, vfld)
            return None
        grid = (
            [nums[0]] if n == 1 else [nums[0] + (nums[1] - nums[0]) * k / (n - 1) for k in range(n)]
        )
        return Factor(name, form, values=tuple(grid), line=ln)
    if form == "uniform":
        if len(nums) != 2 or not nums[0] < nums[1]:
            r.err(f"expected [lo, hi] with lo < hi, got {v!r}", vln, vfld)
            return None
        return Factor(name, form, low=nums[0], high=nums[1], line=ln)
    if len(nums) < 2 or any(not a < b for a, b in itertools.pairwise(nums)):
        r.err(f"expected >= 2 increasing stratum edges, got {v!r}", vln, vfld)
        return None
    return Factor(name, form, edges=tuple(nums), line=ln)


def _outputs(doc: LocDict, r: _SweepReader) -> tuple[str, ...]:
    v = doc.get("outputs", "all")
    if v == "all":
        return OUTPUTS
    if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
        r.err(
            f"expected 'all' or a list of result fields, got {v!r}",
            _line(doc, "outputs"),
            "outputs",
        )
        return OUTPUTS
    for i, x in enumerate(v):
        if x not in OUTPUTS:
            r.err(
                f"unknown result field {x!r}; known: {', '.join(OUTPUTS)} (the trial key, the "
                "cell, the spec, success and failure_mode are always kept)",
                v.line_of(i) if isinstance(v, LocList) else _line(doc, "outputs"),
                f"outputs[{i}]",
            )
    return tuple(x for x in v if x in OUTPUTS)


def _report(doc: LocDict, r: _SweepReader, lines: dict[str, int]) -> ReportDecl:
    sec = r.section(doc, "report", "report")
    r.keys(sec, ("table", "map"), "report")
    table = r.section(sec, "table", "report.table")
    for part in ("table", "map"):
        m = sec.get(part)
        if isinstance(m, LocDict):
            lines.update({f"report.{part}.{k}": m.line_of(k) for k in m})
    r.keys(table, ("rows", "columns"), "report.table")
    rows = r.text(table, "rows", "report.table")
    columns = r.text(table, "columns", "report.table")
    if (rows is None) != (columns is None):
        r.err("give both rows and columns (two cell factors)", _line(table), "report.table")
    m = sec.get("map")
    map_decl = None
    if m is not None:
        mm = r.section(sec, "map", "report.map")
        r.keys(mm, ("x", "y", "panels", "polar", "x_bins", "y_bins"), "report.map")
        x, y = r.text(mm, "x", "report.map"), r.text(mm, "y", "report.map")
        if x is None or y is None:
            r.err("give x and y (two factors)", _line(mm), "report.map")
        else:
            map_decl = MapDecl(
                x,
                y,
                r.text(mm, "panels", "report.map"),
                r.flag(mm, "polar", "report.map", False),
                _count(r, mm, "x_bins", 10, minimum=1),
                _count(r, mm, "y_bins", 8, minimum=1),
            )
    return ReportDecl(rows, columns, map_decl)


# ----------------------------------------------------------------------------- checking
def check_sweep(sweep: SweepSpec, task: Task | None = None) -> Task:
    """Check ``sweep`` against its task (loaded unless given): the params it sets are
    declared and in range, its variants, robots and faults exist, the report names its
    factors, a Sobol' design has a power of 2 trials per cell. Returns the task."""
    f = str(sweep.file)
    errors: list[TaskFileError] = []

    def err(reason: str, fld: str, line: int | None = None) -> None:
        ln = line if line is not None else sweep.lines.get(fld, 0)
        errors.append(SweepSpecError(reason, file=f, line=ln, field=fld))

    if task is None:
        try:
            task = load_task(task_path(sweep.task))
        except TaskFileError as e:
            raise SweepSpecError(
                f"task: {e.reason}", file=f, line=sweep.lines.get("task", 0), field="task"
            ) from None
    for key in ("seed", "trials_per_cell"):
        v, least = getattr(sweep, key), 0 if key == "seed" else 1
        if isinstance(v, bool) or not isinstance(v, int) or v < least:
            err(f"expected an integer >= {least}, got {v!r}", key)
    for key, value in sweep.run.items():
        if key in MAPPING_FIELDS:
            for sub, x in (value or {}).items():
                _check_value(task, f"{key}.{sub}", x, f"run.{key}.{sub}", sweep, err)
        else:
            _check_value(task, key, value, f"run.{key}", sweep, err)
    for fac in sweep.factors:
        fld = f"factors.{fac.name}"
        head, _, sub = fac.name.partition(".")
        if head == "params" and sub not in task.params:
            err(f"unknown task param {sub!r}; declared: {sorted(task.params)}", fld, fac.line)
            continue
        if fac.sampled and not _numeric(task, fac.name):
            err("a drawn factor needs a numeric field (a float param, a time, ...)", fld, fac.line)
            continue
        values = fac.values if not fac.sampled else fac.range()
        for x in values:
            _check_value(task, fac.name, x, fld, sweep, err, line=fac.line)
    sampled = [fc for fc in sweep.factors if fc.sampled]
    if sweep.design != "random" and not sampled:
        err(
            f"a {sweep.design} design draws factors: give {{uniform: ...}} or {{strata: ...}}",
            "design",
        )
    n = sweep.trials_per_cell
    if sweep.design == "sobol" and isinstance(n, int) and n > 0 and n & (n - 1):
        err(
            f"a Sobol' sequence keeps its balance only for a power of 2 trials_per_cell, got "
            f"{n}; use {1 << (n - 1).bit_length()} or the halton or lhs design",
            "trials_per_cell",
        )
    _check_report(sweep, err)
    _raise(errors)
    return task


def _numeric(task: Task, name: str) -> bool:
    head, _, sub = name.partition(".")
    if head == "params":
        decl = task.params.get(sub)
        return decl is not None and decl.type == "float"
    return head in ("time_limit_s", "fault_at_s", "tree_params", "scene", "remove_at_s")


def _check_value(
    task: Task, name: str, value: Any, fld: str, sweep: SweepSpec, err: Any, line: int | None = None
) -> None:
    head, _, sub = name.partition(".")
    if head == "params":
        decl: ParamDecl | None = task.params.get(sub)
        if decl is None:
            err(f"unknown task param {sub!r}; declared: {sorted(task.params)}", fld, line)
            return
        bad = decl.check(value)
        if bad:
            err(bad, fld, line)
    elif head == "robot" and value is not None and value not in task.robots:
        err(f"task {task.name!r} runs on {sorted(task.robots)}, not {value!r}", fld, line)
    elif head == "variant" and value is not None and value not in task.tree.variants:
        err(
            f"task {task.name!r} has the variants {sorted(task.tree.variants)}, not {value!r}",
            fld,
            line,
        )
    elif head in ("time_limit_s", "tick_hz", "fault_at_s") and value is not None:
        ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
        least = ">= 0" if head == "fault_at_s" else "> 0"
        if not (ok and (value >= 0 if head == "fault_at_s" else value > 0)):
            err(f"must be a finite number {least}, got {value!r}", fld, line)
    elif head == "fault" and value is not None:
        wrong = check_fault(value, 1.0)
        if wrong is not None:
            err(wrong[1], fld, line)
    elif head == "remove_at_s":
        ok = isinstance(value, int | float) and not isinstance(value, bool) and value >= 0
        if not ok:
            err(f"expected a time >= 0 s, got {value!r}", fld, line)


def _check_report(sweep: SweepSpec, err: Any) -> None:
    names = {f.name for f in sweep.factors}
    cells = {f.name for f in sweep.cell_factors()}
    rep = sweep.report
    for key, v in (("rows", rep.rows), ("columns", rep.columns)):
        if v is not None and v not in cells:
            err(
                f"{v!r} is no cell factor (a grid or strata factor); cell factors: {sorted(cells)}",
                f"report.table.{key}",
            )
    if rep.map is not None:
        for key in ("x", "y"):
            v = getattr(rep.map, key)
            if v not in names:
                err(f"{v!r} is no factor; factors: {sorted(names)}", f"report.map.{key}")
            elif not sweep.factor(v).sampled and not all(
                isinstance(x, int | float) and not isinstance(x, bool)
                for x in sweep.factor(v).values
            ):
                err(f"{v!r} must be numeric to be an axis", f"report.map.{key}")
        if rep.map.panels is not None and rep.map.panels not in cells:
            err(
                f"{rep.map.panels!r} is no cell factor; cell factors: {sorted(cells)}",
                "report.map.panels",
            )
