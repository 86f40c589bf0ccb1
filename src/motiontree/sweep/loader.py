"""Reading sweep specs: YAML with line marks into a :class:`~motiontree.sweep.spec.SweepSpec`.

Validated like a task file: every problem is a :class:`~motiontree.sweep.spec.SweepSpecError`
naming file, line and field, all of them at once — the file's structure here, the values
against the task's declared params, variants, robots and faults in
:mod:`motiontree.sweep.checks`, reported together in line order.

Example::

    sweep = load_sweep("src/motiontree/tasks/piston/table2.yaml")
"""

from __future__ import annotations

import functools
import itertools
from pathlib import Path
from typing import Any

import yaml

from motiontree.runtime.run import shipped_tasks
from motiontree.runtime.task import FieldReader, plain
from motiontree.sweep.checks import check_sweep
from motiontree.sweep.spec import (
    DESIGNS,
    GRID_FORMS,
    MAPPING_FIELDS,
    OUTPUTS,
    SAMPLED_FORMS,
    SCALAR_FIELDS,
    TOP_KEYS,
    Factor,
    MapDecl,
    ReportDecl,
    SweepSpec,
    SweepSpecError,
    level_label,
    raise_errors,
)
from motiontree.tree.yaml_marks import (
    DuplicateKeyError,
    LocDict,
    LocList,
    load_yaml,
    read_text_file,
    yaml_error_line,
    yaml_error_reason,
)

MAX_SWEEP_FILE_BYTES = 1024 * 1024


class _SweepReader(FieldReader):
    """The task file's typed reads, raising :class:`SweepSpecError`."""

    def err(self, reason: str, line: int, fld: str) -> None:
        self.errors.append(SweepSpecError(reason, file=self.file, line=line, field=fld))


def _line(m: Any, key: str | None = None) -> int:
    if key is not None and isinstance(m, LocDict):
        return m.line_of(key)
    return int(getattr(m, "line", 0) or 0)


def load_sweep(path: str | Path, *, check: bool = True) -> SweepSpec:
    """Read and validate a sweep spec; ``check=False`` skips the checks against the task
    (a report reading the copy kept beside the results, where the task may not be)."""
    p = Path(path)
    error = functools.partial(SweepSpecError, file=str(p))
    text = read_text_file(p, MAX_SWEEP_FILE_BYTES, "sweep spec", error)
    return parse_sweep(text, file=p, check=check)


def parse_sweep(text: str, *, file: Path, check: bool = True) -> SweepSpec:
    """:func:`load_sweep` for text in memory (``file`` locates a relative task file)."""
    f = str(file)
    try:
        doc = load_yaml(text)
    except DuplicateKeyError as e:
        raise SweepSpecError(str(e), file=f, line=e.line, field=e.key) from None
    except yaml.YAMLError as e:
        raise SweepSpecError(
            f"YAML syntax: {yaml_error_reason(e)}", file=f, line=yaml_error_line(e, text)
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
    raise_errors(sorted(errors, key=lambda e: e.line))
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
