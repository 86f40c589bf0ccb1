"""The Ray backend on a real local Ray instance (127.0.0.1, 2 CPUs, started once here).

The sweep gives the rows the local backend gives; a Ray worker killed mid-sweep is
replaced by Ray and its trial run again, so every trial is stored exactly once.
"""

from __future__ import annotations

import functools
import json
import os
import signal
import threading
from pathlib import Path
from typing import Any

import pytest

from motiontree.cli import main
from motiontree.sweep import LocalBackend, RayBackend, load_sweep, run_sweep, sweep_trials
from motiontree.sweep.backends import worker_env
from tests.sweep.fakes import ROOT, killed_on_its_first_attempt, tiny_sweep

pytestmark = [
    pytest.mark.xdist_group("ray"),
    pytest.mark.slow,
]  # one Ray instance, in one test process; a Ray start is slow


@pytest.fixture(scope="module")
def backend() -> Any:
    env = worker_env()  # this checkout's src, and the repository root for tests.sweep.fakes
    paths = [str(ROOT), *env.get("PYTHONPATH", "").split(os.pathsep)]
    b = RayBackend(num_cpus=2, runtime_env={"env_vars": {"PYTHONPATH": os.pathsep.join(paths)}})
    b.start()
    yield b
    b.close()
    assert not b.ray_module().is_initialized()


def _outside_timing(row: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in row.items() if not k.startswith("timing.") and k != "host"}


def test_a_ray_sweep_stores_the_rows_a_local_sweep_does(
    backend: RayBackend, tmp_path: Path
) -> None:
    ray = backend.ray_module()  # imported by the backend: a local instance on the loopback only
    assert {n["NodeManagerAddress"] for n in ray.nodes()} == {"127.0.0.1"}
    assert ray.cluster_resources()["CPU"] == 2.0 and backend.workers == 2
    assert backend.startup_s > 0.0
    sweep = load_sweep(tiny_sweep(tmp_path))
    local = run_sweep(sweep, backend=LocalBackend(1), progress=False)
    on_ray = run_sweep(sweep, out=tmp_path / "out", backend=backend, progress=False)
    assert on_ray.backend == "ray" and on_ray.complete and on_ray.ran == 8
    assert [_outside_timing(r) for r in on_ray.table.to_pylist()] == [
        _outside_timing(r) for r in local.table.to_pylist()
    ]
    assert ray.is_initialized()  # a backend it was given is the caller's to close
    again = run_sweep(sweep, out=tmp_path / "out", backend=backend, progress=False)
    assert (again.ran, again.skipped) == (0, 8)


def test_a_killed_ray_worker_is_replaced_and_every_trial_stored_once(
    backend: RayBackend, tmp_path: Path
) -> None:
    sweep = load_sweep(tiny_sweep(tmp_path, trials_per_cell=2, time_limit_s=0.5))
    trials = sweep_trials(sweep)
    fifo, attempts = tmp_path / "victim.pid", tmp_path / "attempts"
    os.mkfifo(fifo)
    killed: list[int] = []

    def kill_the_victim() -> None:
        with fifo.open(encoding="utf-8") as f:  # blocks until the victim's worker writes
            pid = int(f.read())
        os.kill(pid, signal.SIGKILL)
        killed.append(pid)

    killer = threading.Thread(target=kill_the_victim, daemon=True)
    killer.start()
    execute = functools.partial(
        killed_on_its_first_attempt, victim=trials[0].spec, fifo=str(fifo), attempts=str(attempts)
    )
    done = run_sweep(sweep, out=tmp_path / "out", backend=backend, progress=False, execute=execute)
    killer.join(timeout=5.0)
    pids = [int(x) for x in attempts.read_text(encoding="utf-8").split()]
    assert len(pids) == 2 and pids[0] == killed[0] != pids[1]  # killed, then run again
    keys = done.table.column("trial_key").to_pylist()
    assert sorted(keys) == sorted(t.key for t in trials)  # every trial, exactly once
    assert done.complete and done.table.column("error").null_count == len(trials)


def test_the_command_runs_on_ray(
    backend: RayBackend, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tiny_sweep(tmp_path, trials_per_cell=1)
    out = tmp_path / "out"
    args = ["sweep", str(spec), "--backend", "ray", "--out", str(out), "--no-progress"]
    assert main([*args, "--no-plots"]) == 0
    text = capsys.readouterr().out
    assert "ran 4 trial(s), 0 stored before, 4/4 stored" in text and "on ray (2 workers" in text
    assert "| A | 0-1 | 1 |" in text
    assert (
        backend.ray_module().is_initialized()
    )  # the command used the running instance, and left it


def test_table2_runs_on_ray(
    backend: RayBackend, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["table2", "--trials", "1", "--time-limit-s", "0.3", "--backend", "ray"]
    assert main([*args, "--out", str(tmp_path), "--no-progress", "--json"]) == 0
    text = capsys.readouterr().out
    assert "on ray with 2 workers" in text and "| C | 2-5 | 1 | 0 | 0 | 0–79 | timeout 1 |" in text
    assert json.loads(text.strip().splitlines()[-1])["A"] == {"0-1": 0.0, "1-2": 0.0, "2-5": 0.0}
    assert backend.ray_module().is_initialized()
