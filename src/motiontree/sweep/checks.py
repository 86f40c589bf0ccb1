"""Checking a sweep spec against its task: declared params in range, variants, robots,
faults; a report naming the sweep's factors; a design's needs.

Every problem is a :class:`~motiontree.sweep.spec.SweepSpecError` at the line of the field
that holds it (``SweepSpec.lines``), all of them at once.
"""

from __future__ import annotations

import math
from typing import Any

from motiontree.runtime.run import task_path
from motiontree.runtime.task import TaskFileError, load_task
from motiontree.runtime.task_model import ParamDecl, Task
from motiontree.safety import check_fault
from motiontree.sweep.spec import MAPPING_FIELDS, SweepSpec, SweepSpecError, raise_errors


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
    raise_errors(errors)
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
