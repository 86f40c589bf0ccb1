"""Sweep results as a table: one row per trial, its columns and their types (pyarrow).

The columns (docs/sweeps.md, "Reading the results"):

* the trial: ``trial_key`` (:func:`~motiontree.sweep.design.trial_key`), ``index``,
  ``sweep``, ``cell`` and ``cell.<factor>`` (its level), ``stratum``, ``situation``,
  ``code_version``, ``host``, ``error`` (null unless the run raised);
* the spec: ``spec.<field>``, its mappings per entry (``spec.params.misalignment_mm``);
* the result (:class:`~motiontree.runtime.RunResult`): ``success``, ``time_s``, ...,
  its mappings per entry (``metrics.head_depth_m``, ``params.direction_deg``,
  ``timing.wall_time_s``, ``activations.Shake``, ``placement.block`` a list of 3 floats),
  ``skills`` a list, ``safety_events`` and ``events`` as JSON text.

Every row of a sweep has the same schema (:func:`results_schema`, from the spec and the
task's declarations), so its Parquet files (:mod:`motiontree.sweep.store`) read as one
table.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.metadata
import json
import shutil
import socket
import subprocess
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, fields
from pathlib import Path
from typing import Any

import pyarrow as pa

from motiontree._errors import TransportableError
from motiontree.runtime.run import TIMING_KEYS as RUN_TIMING_KEYS
from motiontree.runtime.run import RunResult, RunSpec
from motiontree.runtime.task_model import Task
from motiontree.sweep.design import Trial
from motiontree.sweep.spec import MAPPING_FIELDS, SweepSpec

JSON_FIELDS = ("safety_events", "events")
RESULT_TYPES: dict[str, pa.DataType] = {
    "task": pa.string(),
    "robot": pa.string(),
    "variant": pa.string(),
    "success": pa.bool_(),
    "time_s": pa.float64(),
    "outcome": pa.string(),
    "ended": pa.string(),
    "failure_mode": pa.string(),
    "tree_status": pa.string(),
    "skills": pa.list_(pa.string()),
    "sim_time_s": pa.float64(),
    "max_force_n": pa.float64(),
    "max_force_tick_n": pa.float64(),
    "max_contact_force_n": pa.float64(),
    "max_over_force_periods": pa.int64(),
    "safety_events": pa.string(),
    "events": pa.string(),
}
"""The scalar result fields; the mappings (activations, metrics, placement, params, timing)
get a column per entry."""
RESULT_MAPPINGS = ("activations", "metrics", "placement", "params", "timing")
TIMING_KEYS = (*RUN_TIMING_KEYS, "trial_s")
"""``RunResult.timing`` and ``trial_s``, the worker's wall time for the whole trial (build
and run), s."""
ALWAYS = ("success", "failure_mode")
PARAM_TYPES = {"float": pa.float64(), "int": pa.int64(), "bool": pa.bool_(), "str": pa.string()}


class SweepResultsError(TransportableError, RuntimeError):
    """A results directory cannot be used: names it and says why."""

    def __init__(self, reason: str, *, path: str) -> None:
        self.reason = reason
        self.path = path
        super().__init__(f"{path}: {reason}")


# ----------------------------------------------------------------------------- the schema
def _type_of(values: Iterable[Any]) -> pa.DataType:
    """A column's type from its values: bool, int64, float64 (ints and floats), string;
    anything else (lists, mappings, a mix) is JSON text."""
    kinds = {type(v) for v in values if v is not None}
    if not kinds:
        return pa.float64()
    if kinds == {bool}:
        return pa.bool_()
    if kinds == {int}:
        return pa.int64()
    if kinds <= {int, float}:
        return pa.float64()
    return pa.string()  # text, or JSON of anything else


def _spec_columns(trials: Sequence[Trial], task: Task) -> list[tuple[str, pa.DataType]]:
    out: list[tuple[str, pa.DataType]] = [
        ("spec.task", pa.string()),
        ("spec.robot", pa.string()),
        ("spec.variant", pa.string()),
        ("spec.seed", pa.int64()),
        ("spec.time_limit_s", pa.float64()),
        ("spec.tick_hz", pa.float64()),
        ("spec.fault", pa.string()),
        ("spec.fault_at_s", pa.float64()),
    ]
    for mapping in MAPPING_FIELDS:
        keys: dict[str, list[Any]] = {}
        for t in trials:
            for k, v in getattr(t.spec, mapping).items():
                keys.setdefault(k, []).append(v)
        for k, values in keys.items():
            decl = task.params.get(k) if mapping == "params" else None
            typ = PARAM_TYPES[decl.type] if decl is not None else _type_of(values)
            out.append((f"spec.{mapping}.{k}", typ))
    return out


def results_schema(sweep: SweepSpec, task: Task, trials: Sequence[Trial]) -> pa.Schema:
    """The columns of ``sweep``'s results (module docstring): the trial, its spec, the
    outputs the spec keeps. Mappings get one column per entry the task declares."""
    cols: list[tuple[str, pa.DataType]] = [
        ("trial_key", pa.string()),
        ("index", pa.int64()),
        ("sweep", pa.string()),
        ("cell", pa.string()),
        *((f"cell.{f.name}", pa.string()) for f in sweep.cell_factors()),
        ("stratum", pa.int64()),
        ("situation", pa.int64()),
        ("code_version", pa.string()),
        ("host", pa.string()),
        ("error", pa.string()),
        *_spec_columns(trials, task),
    ]
    keep = set(sweep.outputs) | set(ALWAYS)
    for name, typ in RESULT_TYPES.items():
        if name in keep:
            cols.append((name, typ))
    entries: dict[str, list[tuple[str, pa.DataType]]] = {
        "activations": [(s, pa.int64()) for s in task.report_skills],
        "metrics": [(m.name, pa.float64()) for m in task.judge.metrics],
        "placement": [(p.body, pa.list_(pa.float64())) for p in task.placement],
        "params": [(n, PARAM_TYPES[d.type]) for n, d in task.params.items()],
        "timing": [(k, pa.float64()) for k in TIMING_KEYS],
    }
    for mapping in RESULT_MAPPINGS:
        if mapping in keep:
            cols.extend((f"{mapping}.{k}", typ) for k, typ in entries[mapping])
    return pa.schema(cols)


# ----------------------------------------------------------------------------- one row
SOURCE_SUFFIXES = (".py", ".yaml", ".ttl", ".xml", ".c", ".h")
"""What the source hash of :func:`code_version` covers (the compiled 1 kHz kernel's C too)."""


def source_of(version: str) -> str:
    """The part of a :func:`code_version` that says what ran — the package version and
    the hash of its source files — without ``git describe``, which changes with every
    commit (a docs-only one too) and with a dirty work tree."""
    return version.split(" (git ", 1)[0]


@functools.cache
def code_version() -> str:
    """The motiontree that runs here: its version, a hash of its source files (``.py``,
    ``.yaml``, ...), and ``git describe`` where the source is a git checkout. Computed once
    per process — by a sweep before its local workers fork, by a Ray worker when it first
    imports this module's code — so a source edited during a sweep does not relabel it."""
    import motiontree

    pkg = Path(motiontree.__file__).resolve().parent
    h = hashlib.sha256()
    for p in sorted(pkg.rglob("*")):
        if p.suffix in SOURCE_SUFFIXES and "__pycache__" not in p.parts:
            h.update(p.relative_to(pkg).as_posix().encode())
            h.update(p.read_bytes())
    try:
        version = importlib.metadata.version("motiontree")
    except importlib.metadata.PackageNotFoundError:
        version = motiontree.__version__
    out = f"{version}+src.{h.hexdigest()[:12]}"
    git_exe = shutil.which("git")
    if git_exe is None:
        return out
    try:
        git = subprocess.run(  # noqa: S603 - git's own path, fixed arguments
            [git_exe, "describe", "--always", "--dirty", "--tags"],
            cwd=pkg,
            capture_output=True,
            text=True,
            timeout=10,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return out
    desc = git.stdout.strip()
    return f"{out} (git {desc})" if git.returncode == 0 and desc else out


def _json(v: Any) -> str:
    return json.dumps(
        v, sort_keys=True, default=lambda o: o.item() if hasattr(o, "item") else str(o)
    )


def _plain(v: Any, typ: pa.DataType) -> Any:
    """A value for a typed column (a non-scalar one in a string column is JSON)."""
    if v is None:
        return None
    if pa.types.is_string(typ) and not isinstance(v, str):
        return _json(v)
    if pa.types.is_floating(typ) and isinstance(v, int | float):
        return float(v)
    return v


def spec_entries(spec: RunSpec) -> dict[str, Any]:
    """The ``spec.*`` columns of a RunSpec."""
    out: dict[str, Any] = {}
    for k, v in asdict(spec).items():
        if k in MAPPING_FIELDS:
            out.update({f"spec.{k}.{sub}": x for sub, x in (v or {}).items()})
        else:
            out[f"spec.{k}"] = v
    return out


def trial_row(
    trial: Trial,
    sweep_name: str,
    result: RunResult | None,
    *,
    error: str | None = None,
    trial_s: float | None = None,
) -> dict[str, Any]:
    """One row: the trial, its spec, and the result (``None`` with ``error`` when the run
    raised: the result's columns are null, ``ended`` and ``failure_mode`` are ``error``)."""
    row: dict[str, Any] = {
        "trial_key": trial.key,
        "index": trial.index,
        "sweep": sweep_name,
        "cell": trial.cell_label,
        **{f"cell.{k}": v for k, v in trial.cell},
        "stratum": trial.stratum,
        "situation": trial.situation,
        "code_version": code_version(),
        "host": socket.gethostname(),
        "error": error,
        **spec_entries(trial.spec),
    }
    if result is None:
        row.update(success=False, ended="error", failure_mode="error")
        return row
    d = asdict(result)
    for name in RESULT_TYPES:
        row[name] = d[name]
    for mapping in RESULT_MAPPINGS:
        entries = dict(d[mapping])
        if mapping == "timing" and trial_s is not None:
            entries["trial_s"] = trial_s
        row.update({f"{mapping}.{k}": v for k, v in entries.items()})
    return row


def result_fields() -> tuple[str, ...]:
    """The fields of a RunResult a row stores (all but ``spec``, stored as ``spec.*``)."""
    return tuple(f.name for f in fields(RunResult) if f.name != "spec")


def rows_table(rows: Sequence[Mapping[str, Any]], schema: pa.Schema) -> pa.Table:
    """``rows`` as a table of ``schema``; a row entry the schema lacks is an error (a result
    the task's declarations did not announce), not a silently dropped value."""
    names = set(schema.names)
    for r in rows:
        extra = sorted(
            k
            for k, v in r.items()
            if k not in names and not _dropped_output(k, schema) and v is not None
        )
        if extra:
            raise SweepResultsError(
                f"row entries without a column: {extra}", path=str(r.get("trial_key"))
            )
    cols = {
        f.name: pa.array([_plain(_get(r, f.name), f.type) for r in rows], type=f.type)
        for f in schema
    }
    return pa.table(cols, schema=schema)


def _get(row: Mapping[str, Any], name: str) -> Any:
    """A row's entry; a skill a run never activated was activated 0 times."""
    if name.startswith("activations.") and row.get("ended") not in (None, "error"):
        return row.get(name, 0)
    return row.get(name)


def _dropped_output(key: str, schema: pa.Schema) -> bool:
    """An entry of a result field the spec's ``outputs`` leaves out."""
    head = key.split(".", 1)[0]
    return (head in RESULT_TYPES or head in RESULT_MAPPINGS) and not any(
        n == head or n.startswith(head + ".") for n in schema.names
    )
