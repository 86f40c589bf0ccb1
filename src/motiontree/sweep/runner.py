"""Running a sweep: the trials not stored yet, on a backend, stored in batches as they come.

:func:`run_sweep` loads the task, lists the trials (:func:`~motiontree.sweep.design.
sweep_trials`), builds one run of each distinct setup here first (a bad tree param or scene
override fails now, with its own error, not in a worker), skips the trials the results
directory already holds, and maps the rest over the backend with a progress bar (tqdm: done,
rate, ETA). Finished trials are written every ``batch_size`` rows or ``flush_s`` seconds,
each batch one Parquet part written whole. Ctrl-C stops the sweep: what finished is stored,
what was running is dropped, and the same call again resumes.

A trial whose run raises is stored as a row with ``error`` set (``failure_mode: error``):
one bad situation does not lose a thousand good ones.

Example::

    done = run_sweep(load_sweep("src/motiontree/tasks/piston/table2.yaml"), out="out/t2")
    done.table.num_rows, done.ran, done.skipped
"""

from __future__ import annotations

import functools
import json
import sys
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.compute as pc
import yaml

from motiontree.runtime.run import Run, RunResult, RunSpec, run_task, task_path
from motiontree.runtime.task import load_task
from motiontree.runtime.task_model import Task
from motiontree.sweep.backends import LocalBackend
from motiontree.sweep.checks import check_sweep
from motiontree.sweep.design import Trial, sweep_trials
from motiontree.sweep.results import (
    SweepResultsError,
    code_version,
    results_schema,
    rows_table,
    source_of,
    trial_row,
)
from motiontree.sweep.spec import MAPPING_FIELDS, SweepSpec
from motiontree.sweep.store import ResultStore, read_results

Execute = Callable[[RunSpec], RunResult]


@dataclass
class SweepRun:
    """What :func:`run_sweep` did: every stored row (``table``, earlier runs' too), how many
    trials it ran and skipped, whether it was stopped, its wall time (the backend's start-up
    apart)."""

    sweep: SweepSpec
    table: pa.Table
    total: int
    ran: int
    skipped: int
    interrupted: bool
    wall_s: float
    startup_s: float
    backend: str
    workers: int
    out: Path | None

    @property
    def complete(self) -> bool:
        return self.table.num_rows >= self.total and not self.interrupted

    def throughput(self) -> float:
        """Trials run per second of wall time (start-up excluded)."""
        return self.ran / self.wall_s if self.wall_s > 0 else 0.0


def execute_trial(trial: Trial, *, sweep_name: str, execute: Execute = run_task) -> dict[str, Any]:
    """Run one trial and make its row (in the worker): a raised error is the row's
    ``error`` (``TypeName: message``)."""
    t0 = time.perf_counter()
    try:
        result = execute(trial.spec)
    except Exception as e:
        return trial_row(trial, sweep_name, None, error=f"{type(e).__name__}: {e}")
    return trial_row(trial, sweep_name, result, trial_s=time.perf_counter() - t0)


def check_setups(trials: Sequence[Trial], task: Task, sweep: SweepSpec) -> int:
    """Build (not run) one run of every distinct setup — robot, variant, tree params, scene,
    fault, tick rate, removals — so an error in them is raised here, before any worker
    starts (~30 ms each). A drawn tree or scene factor is built at both ends of its range.
    Returns the number built."""
    drawn = {f.name for f in sweep.factors if f.sampled and f.name.split(".")[0] in MAPPING_FIELDS}
    seen: set[str] = set()
    chosen: list[RunSpec] = []
    for t in trials:
        s = t.spec
        key = json.dumps(
            [
                s.robot, s.variant, s.fault, s.tick_hz,
                *({k: v for k, v in getattr(s, m).items() if f"{m}.{k}" not in drawn}
                  for m in ("tree_params", "scene", "remove_at_s")),
            ],
            sort_keys=True,
            default=str,
        )  # fmt: skip
        if key not in seen:
            seen.add(key)
            chosen.append(s)
    for name in sorted(drawn):
        head, _, sub = name.partition(".")
        values = sorted(trials, key=lambda t: getattr(t.spec, head)[sub])
        chosen.extend((values[0].spec, values[-1].spec))
    for spec in chosen:
        Run(spec, task=task)
    return len(chosen)


def sweep_document(sweep: SweepSpec) -> dict[str, Any]:
    """``sweep`` as the YAML mapping it reads from (the copy kept beside its results)."""
    factors: dict[str, Any] = {}
    for f in sweep.factors:
        if f.form in ("values", "linspace"):
            factors[f.name] = {"values": list(f.values)}
        elif f.form == "uniform":
            factors[f.name] = {"uniform": [f.low, f.high]}
        else:
            factors[f.name] = {"strata": list(f.edges)}
    rep = sweep.report
    report: dict[str, Any] = {}
    if rep.rows is not None:
        report["table"] = {"rows": rep.rows, "columns": rep.columns}
    if rep.map is not None:
        m = rep.map
        report["map"] = {
            "x": m.x, "y": m.y, "polar": m.polar, "x_bins": m.x_bins, "y_bins": m.y_bins,
            **({"panels": m.panels} if m.panels is not None else {}),
        }  # fmt: skip
    return {
        "sweep": sweep.name,
        "description": sweep.description,
        "task": sweep.task,
        "seed": sweep.seed,
        "trials_per_cell": sweep.trials_per_cell,
        "design": sweep.design,
        "run": {k: dict(v) if k in MAPPING_FIELDS else v for k, v in sweep.run.items()},
        "factors": factors,
        "outputs": list(sweep.outputs),
        "report": report,
    }


def _bar(progress: bool, total: int, done: int, name: str) -> Any:
    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=done,
        desc=name,
        unit="trial",
        file=sys.stderr,
        disable=not progress,
        dynamic_ncols=True,
    )


def run_sweep(
    sweep: SweepSpec,
    *,
    out: str | Path | None = None,
    backend: Any = None,
    progress: bool = True,
    batch_size: int = 100,
    flush_s: float = 60.0,
    execute: Execute = run_task,
    on_result: Callable[[Mapping[str, Any]], None] | None = None,
    reuse: str = "same-code",
) -> SweepRun:
    """Run the trials of ``sweep`` that ``out`` does not hold yet (module docstring).

    ``out``: the results directory (None: keep the rows in memory only); ``backend``: a
    :class:`LocalBackend` (default, 2 workers) or :class:`RayBackend`, started here if it
    is not, closed here only if made here; ``execute``: what runs a RunSpec in the worker
    (:func:`~motiontree.runtime.run_task`; a picklable stand-in for tests);
    ``on_result(row)``: called in this process for every finished trial; ``reuse``: when
    ``out`` holds trials of this sweep that other code ran (another source hash,
    :func:`~motiontree.sweep.results.source_of`: a physics, tree or task change),
    ``"same-code"`` (default) refuses to mix them with this code's — write to another
    directory — and ``"any"`` takes them as done. ``table`` holds this sweep's trials only,
    whatever else the directory holds (another robot's Table II, say)."""
    if reuse not in ("same-code", "any"):
        raise ValueError(f"reuse is 'same-code' or 'any', got {reuse!r}")
    task = check_sweep(sweep, load_task(task_path(sweep.task)))
    code_version()  # of the code loaded now: local workers (forked) inherit it
    trials = sweep_trials(sweep, task=task)
    check_setups(trials, task, sweep)
    schema = results_schema(sweep, task, trials)
    own = backend is None
    backend = backend if backend is not None else LocalBackend(2)
    store = None
    if out is not None:
        text = yaml.safe_dump(sweep_document(sweep), sort_keys=False, allow_unicode=True)
        store = ResultStore(out, schema, spec_text=text)
    keys = {t.key for t in trials}
    sink = _Sink(store, schema, batch_size, flush_s, keys=keys)
    try:
        stored = _stored(store, keys, reuse)
        todo = [t for t in trials if t.key not in stored]
        startup_s = backend.start() if todo else 0.0
        workers = backend.workers
        bar = _bar(progress, len(trials), len(trials) - len(todo), sweep.name)
        fn = functools.partial(execute_trial, sweep_name=sweep.name, execute=execute)
        t0 = time.perf_counter()
        try:
            ran, interrupted = _drain(backend.map_unordered(fn, todo), sink, bar, on_result)
        finally:
            sink.flush()  # everything that finished is kept, also on a stop or an error
            wall = time.perf_counter() - t0
            bar.close()
    finally:
        if store is not None:
            store.close()
        if own:
            backend.close()
    return SweepRun(
        sweep=sweep,
        table=sink.table(),
        total=len(trials),
        ran=ran,
        skipped=len(trials) - len(todo),
        interrupted=interrupted,
        wall_s=wall,
        startup_s=startup_s,
        backend=backend.name,
        workers=workers,
        out=store.path if store is not None else None,
    )


def _stored(store: ResultStore | None, keys: set[str], reuse: str) -> set[str]:
    """The trials of this sweep (``keys``) that ``store`` holds; refused when other code
    ran some of them and ``reuse`` is not ``"any"`` (:func:`run_sweep`)."""
    if store is None:
        return set()
    sources = store.stored_sources()
    here = source_of(code_version())
    done = keys & sources.keys()
    other = Counter(sources[k] for k in done if sources[k] != here)
    if other and reuse != "any":
        versions = ", ".join(f"{n} by {v}" for v, n in sorted(other.items()))
        raise SweepResultsError(
            f"holds {sum(other.values())} of this sweep's trials run by other code ({versions}; "
            f"this is {here}): write to another directory, or reuse them (--reuse any)",
            path=str(store.path),
        )
    return done


def _drain(
    results: Any, sink: _Sink, bar: Any, on_result: Callable[[Mapping[str, Any]], None] | None
) -> tuple[int, bool]:
    """Take the rows as they come until the last, or Ctrl-C; returns (rows, stopped)."""
    ran = ok = 0
    try:
        for row in results:
            sink.add(row)
            ran += 1
            ok += bool(row.get("success"))
            bar.update(1)
            bar.set_postfix(success=f"{ok}/{ran}", refresh=False)
            if on_result is not None:
                on_result(row)
    except KeyboardInterrupt:
        return ran, True
    finally:
        results.close()  # cancels what has not finished
    return ran, False


class _Sink:
    """Where finished rows go: the store, a part every ``batch_size`` rows or ``flush_s``
    seconds; or memory, without a store."""

    def __init__(
        self,
        store: ResultStore | None,
        schema: pa.Schema,
        batch_size: int,
        flush_s: float,
        *,
        keys: set[str],
    ) -> None:
        self.store, self.schema = store, schema
        self.keys = keys
        self.batch_size, self.flush_s = batch_size, flush_s
        self.buffer: list[dict[str, Any]] = []
        self.kept: list[dict[str, Any]] = []
        self.last = time.perf_counter()

    def add(self, row: dict[str, Any]) -> None:
        self.buffer.append(row)
        if len(self.buffer) >= self.batch_size or time.perf_counter() - self.last >= self.flush_s:
            self.flush()

    def flush(self) -> None:
        if self.store is not None:
            self.store.write(self.buffer)
        else:
            self.kept.extend(self.buffer)
        self.buffer, self.last = [], time.perf_counter()

    def table(self) -> pa.Table:
        """This sweep's rows (stored by earlier runs too; not another sweep's that share
        the directory), or the rows kept in memory."""
        if self.store is None:
            return rows_table(self.kept, self.schema).sort_by("index")
        if not self.store.parts():
            return self.schema.empty_table()
        table = read_results(self.store.path)
        mine = pc.is_in(table.column("trial_key"), value_set=pa.array(sorted(self.keys)))
        return table.filter(mine)
