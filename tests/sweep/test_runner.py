"""Running a sweep: one row per trial, resumable, nothing half-written, errors early."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest

from motiontree.runtime import Run, RunSpec
from motiontree.sweep import (
    LocalBackend,
    SweepResultsError,
    load_sweep,
    read_results,
    run_sweep,
    trial_key,
)
from motiontree.sweep.results import RESULT_MAPPINGS, RESULT_TYPES, result_fields
from motiontree.sweep.store import ResultStore
from motiontree.tree import TreeDefinitionError
from tests.sweep.fakes import ROOT, below_2mm, raises_in_a, tiny_sweep

WALL = {"host", "code_version"}


def _outside_timing(row: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in row.items() if not k.startswith("timing.") and k not in WALL}


def test_a_row_per_trial_with_every_spec_and_result_field(tmp_path: Path) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path))
    done = run_sweep(sweep, out=tmp_path / "out", backend=LocalBackend(1), progress=False)
    table = done.table
    assert done.complete and (done.total, done.ran, done.skipped) == (8, 8, 0)
    assert table.num_rows == 8 and len(set(table.column("trial_key").to_pylist())) == 8
    names = set(table.column_names)
    for f in result_fields():  # a new RunResult field without a column fails here
        assert f in RESULT_TYPES or f in RESULT_MAPPINGS, f
        assert f in names or any(n.startswith(f + ".") for n in names), f
    for f in ("task", "robot", "variant", "seed", "time_limit_s", "tick_hz", "fault"):
        assert f"spec.{f}" in names
    assert {"spec.params.misalignment_mm", "metrics.head_depth_m", "timing.trial_s"} <= names
    assert table.column("code_version").to_pylist()[0].startswith("0.1.0+src.")
    # the row is the run: the same spec run here gives the same result outside timing
    row = table.to_pylist()[5]
    spec = RunSpec(
        task="piston",
        robot="gantry",
        variant=row["spec.variant"],
        seed=row["spec.seed"],
        params={k: row[f"spec.params.{k}"] for k in ("misalignment_mm", "direction_deg")},
        time_limit_s=0.3,
    )
    again = Run(spec).run()
    assert row["trial_key"] == trial_key(spec, "piston")
    assert (row["success"], row["failure_mode"], row["sim_time_s"]) == (
        again.success,
        again.failure_mode,
        again.sim_time_s,
    )
    assert row["metrics.head_depth_m"] == again.metrics["head_depth_m"]
    assert row["placement.block"] == again.placement["block"]
    assert row["skills"] == again.skills
    assert json.loads(row["safety_events"]) == again.safety_events
    # the documented way to read the results gives the same rows
    plain = pq.read_table(tmp_path / "out").sort_by("index")
    assert plain.to_pylist() == table.to_pylist()


def test_two_local_workers_give_the_rows_of_one(tmp_path: Path) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path))
    one = run_sweep(sweep, backend=LocalBackend(1), progress=False)
    two = run_sweep(sweep, backend=LocalBackend(2), progress=False)
    assert two.workers == 2 and two.out is None
    assert [_outside_timing(r) for r in two.table.to_pylist()] == [
        _outside_timing(r) for r in one.table.to_pylist()
    ]


class _Calls:
    """A picklable-by-reference stand-in counting the specs it ran (in this process)."""

    seen: list[RunSpec] = []  # noqa: RUF012

    @staticmethod
    def execute(spec: RunSpec) -> Any:
        _Calls.seen.append(spec)
        return below_2mm(spec)


def test_a_stopped_sweep_keeps_what_finished_and_resumes_without_duplicates(
    tmp_path: Path,
) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path, trials_per_cell=3))  # 12 trials
    out = tmp_path / "out"
    done: list[str] = []

    def ctrl_c_after_5(row: Any) -> None:
        done.append(row["trial_key"])
        if len(done) == 5:
            raise KeyboardInterrupt

    _Calls.seen = []
    first = run_sweep(
        sweep,
        out=out,
        backend=LocalBackend(1),
        progress=False,
        batch_size=2,
        execute=_Calls.execute,
        on_result=ctrl_c_after_5,
    )
    assert first.interrupted and not first.complete
    assert first.table.num_rows == 5  # two parts of 2, and the last one written on the stop
    assert sorted(first.table.column("trial_key").to_pylist()) == sorted(done)
    assert not list(out.glob(".*tmp"))
    _Calls.seen = []
    second = run_sweep(
        sweep, out=out, backend=LocalBackend(1), progress=False, execute=_Calls.execute
    )
    assert (second.ran, second.skipped, second.complete) == (7, 5, True)
    keys = second.table.column("trial_key").to_pylist()
    assert len(keys) == len(set(keys)) == 12
    ran_again = {trial_key(s, "piston") for s in _Calls.seen}
    assert len(ran_again) == 7 and not ran_again & set(done)  # the stored ones did not run
    third = run_sweep(sweep, out=out, backend=LocalBackend(1), progress=False)
    assert (third.ran, third.skipped) == (0, 12)


KILLED_DRIVER = """
import os, signal, sys
sys.path.insert(0, {root!r})
from motiontree.sweep import LocalBackend, load_sweep, run_sweep
from tests.sweep.fakes import below_2mm
n = []
def kill_after_5(row):
    n.append(row)
    if len(n) == 5:
        os.kill(os.getpid(), signal.SIGKILL)
run_sweep(load_sweep({spec!r}), out={out!r}, backend=LocalBackend(1), progress=False,
          batch_size=2, execute=below_2mm, on_result=kill_after_5)
"""


def test_a_killed_sweep_leaves_whole_parts_and_a_rerun_completes_it(tmp_path: Path) -> None:
    spec, out = tiny_sweep(tmp_path, trials_per_cell=3), tmp_path / "out"
    code = KILLED_DRIVER.format(root=str(ROOT), spec=str(spec), out=str(out))
    killed = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=120)
    assert killed.returncode == -signal.SIGKILL, killed.stderr.decode()[-2000:]
    stored = read_results(out)
    assert stored.num_rows == 4  # two whole parts; the fifth row died with the process
    again = run_sweep(load_sweep(spec), out=out, backend=LocalBackend(1), progress=False,
                      execute=below_2mm)  # fmt: skip
    assert (again.ran, again.skipped) == (8, 4)
    keys = again.table.column("trial_key").to_pylist()
    assert len(keys) == len(set(keys)) == 12


def test_a_write_that_dies_before_its_rename_leaves_nothing_a_reader_sees(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path))
    run_sweep(sweep, out=tmp_path / "out", backend=LocalBackend(1), progress=False,
              execute=below_2mm, batch_size=4)  # fmt: skip
    table = read_results(tmp_path / "out")
    store = ResultStore(tmp_path / "out", table.schema)

    def dies(*_: Any) -> None:
        raise OSError("killed between the write and the rename")

    monkeypatch.setattr(os, "replace", dies)
    with pytest.raises(OSError, match="killed between"):
        store.write(table.to_pylist()[:2])
    monkeypatch.undo()
    store.close()
    assert len(list((tmp_path / "out").glob(".part-*.tmp"))) == 1
    assert pq.read_table(tmp_path / "out").num_rows == 8 == read_results(tmp_path / "out").num_rows
    ResultStore(tmp_path / "out", table.schema).close()  # the next writer clears it away
    assert not list((tmp_path / "out").glob(".part-*.tmp"))


def test_one_writer_per_directory_and_one_schema_per_dataset(tmp_path: Path) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path))
    out = tmp_path / "out"
    run_sweep(sweep, out=out, backend=LocalBackend(1), progress=False, execute=below_2mm)
    schema = read_results(out).schema
    with (
        ResultStore(out, schema),
        pytest.raises(SweepResultsError, match="another sweep is writing"),
    ):
        ResultStore(out, schema)
    fewer = sweep.replace(outputs=("time_s",))
    with pytest.raises(SweepResultsError, match=r"missing \['activations.Align'"):
        run_sweep(fewer, out=out, backend=LocalBackend(1), progress=False, execute=below_2mm)


def test_a_trial_that_raises_is_a_row_not_a_lost_sweep(tmp_path: Path) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path))
    done = run_sweep(sweep, backend=LocalBackend(1), progress=False, execute=raises_in_a)
    rows = done.table.to_pylist()
    bad = [r for r in rows if r["spec.variant"] == "A"]
    assert len(bad) == 4 and len(rows) == 8
    assert all(r["error"] == "RuntimeError: simulated instability" for r in bad)
    assert all(
        (r["success"], r["failure_mode"], r["ended"]) == (False, "error", "error") for r in bad
    )
    assert all(r["time_s"] is None and r["activations.Insert"] is None for r in bad)
    assert all(r["error"] is None and r["success"] for r in rows if r["spec.variant"] == "C")


def test_a_bad_tree_param_fails_before_any_trial_runs(tmp_path: Path) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path))
    bad = sweep.replace(run={**sweep.run, "tree_params": {"bogus": 1}})
    _Calls.seen = []
    with pytest.raises(TreeDefinitionError, match="unknown tree param 'bogus'"):
        run_sweep(bad, out=tmp_path / "out", progress=False, execute=_Calls.execute)
    assert _Calls.seen == [] and not (tmp_path / "out").exists()


def _blocks_after_the_first(spec: RunSpec) -> Any:
    if spec.variant == "A" and spec.params["misalignment_mm"] < 1.0:
        return below_2mm(spec)
    threading.Event().wait(60.0)  # a long trial: only the stop ends it early
    return below_2mm(spec)


def test_stopping_the_local_pool_ends_its_running_trials(tmp_path: Path) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path, trials_per_cell=1))
    started = time.perf_counter()
    first: list[Any] = []

    def stop(row: Any) -> None:
        first.append(row)
        raise KeyboardInterrupt

    done = run_sweep(sweep, backend=LocalBackend(2), progress=False,
                     execute=_blocks_after_the_first, on_result=stop)  # fmt: skip
    assert done.interrupted and done.table.num_rows == 1 == len(first)
    assert time.perf_counter() - started < 30.0  # not the 60 s the running trials would take


def test_the_table_holds_this_sweeps_trials_only(tmp_path: Path) -> None:
    # Table II of two robots into one directory: the iiwa's run must not report the gantry's
    # trials with its own (it pooled them to 40 a cell before)
    out = tmp_path / "out"
    gantry = load_sweep(tiny_sweep(tmp_path))
    iiwa = gantry.replace(run={**gantry.run, "robot": "iiwa"})
    kw: dict[str, Any] = {"out": out, "backend": LocalBackend(1), "progress": False}
    first = run_sweep(gantry, execute=below_2mm, **kw)
    second = run_sweep(iiwa, execute=below_2mm, **kw)
    assert (first.table.num_rows, second.ran, second.skipped) == (8, 8, 0)
    assert read_results(out).num_rows == 16  # both are kept
    assert second.table.num_rows == 8
    assert set(second.table.column("spec.robot").to_pylist()) == {"iiwa"}
    again = run_sweep(gantry, execute=below_2mm, **kw)
    assert (again.ran, again.skipped, again.table.num_rows) == (0, 8, 8)
    assert set(again.table.column("spec.robot").to_pylist()) == {"gantry"}


def test_trials_other_code_ran_are_not_taken_as_done_unless_asked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import motiontree.sweep.results as results
    import motiontree.sweep.runner as runner

    out = tmp_path / "out"
    sweep = load_sweep(tiny_sweep(tmp_path))
    kw: dict[str, Any] = {"out": out, "backend": LocalBackend(1), "progress": False}
    old = "0.1.0+src.000000000000 (git v0-dirty)"
    monkeypatch.setattr(results, "code_version", lambda: old)
    monkeypatch.setattr(runner, "code_version", lambda: old)
    run_sweep(sweep, execute=below_2mm, **kw)
    # the same source under another commit (git describe differs) is the same code
    same = "0.1.0+src.000000000000 (git v1)"
    monkeypatch.setattr(runner, "code_version", lambda: same)
    assert run_sweep(sweep, execute=below_2mm, **kw).skipped == 8
    new = "0.1.0+src.111111111111 (git v2)"
    monkeypatch.setattr(runner, "code_version", lambda: new)
    with pytest.raises(SweepResultsError, match=r"holds 8 of this sweep's trials run by other"):
        run_sweep(sweep, execute=below_2mm, **kw)
    assert read_results(out).num_rows == 8  # nothing lost, nothing mixed
    reused = run_sweep(sweep, execute=below_2mm, reuse="any", **kw)
    assert (reused.ran, reused.skipped, reused.table.num_rows) == (0, 8, 8)
    with pytest.raises(ValueError, match="reuse"):
        run_sweep(sweep, execute=below_2mm, reuse="some", **kw)


def test_a_stopped_sweep_ends_its_trials_under_an_estop_handler(tmp_path: Path) -> None:
    # a sweep started inside handle_signals (or a recorder's SIGTERM handling): the forked
    # workers inherit the parent's SIGTERM handler, which would turn the SIGTERM that ends
    # a running trial into nothing - the stop then waited the trial's full 60 s
    sweep = load_sweep(tiny_sweep(tmp_path, trials_per_cell=1))
    noted: list[int] = []
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: noted.append(signum))
    try:
        started = time.perf_counter()

        def stop(row: Any) -> None:
            raise KeyboardInterrupt

        done = run_sweep(sweep, backend=LocalBackend(2), progress=False,
                         execute=_blocks_after_the_first, on_result=stop)  # fmt: skip
        assert done.interrupted and done.table.num_rows == 1
        assert time.perf_counter() - started < 30.0
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert noted == []  # the workers' SIGTERM never reached this process
