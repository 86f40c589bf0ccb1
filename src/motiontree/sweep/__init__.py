"""motiontree.sweep — robustness sweeps: specs, local and Ray backends, result tables, reports.

A sweep spec (YAML, :func:`load_sweep`) says which trials of a task to run — factors over
its params, tree params, scene params, robots and variants, on grids or drawn (uniformly,
stratified, or by a low-discrepancy sequence) — and :func:`run_sweep` runs them on a
backend (:class:`LocalBackend` processes, or :class:`RayBackend` on a Ray cluster),
storing one row per trial in a Parquet dataset (:func:`read_results`). The report
(:mod:`motiontree.sweep.report`) gives the success rate of every cell with its 95 %
confidence interval, a regime map and the failure modes. docs/sweeps.md tells the whole.

Example::

    sweep = load_sweep("src/motiontree/tasks/piston/table2.yaml")
    done = run_sweep(sweep.replace(trials_per_cell=2), out="out/sweeps/t2")
    print(cell_table(done.table, sweep))
"""

from motiontree.sweep.backends import LocalBackend, RayBackend, SweepBackendError, make_backend
from motiontree.sweep.checks import check_sweep
from motiontree.sweep.design import Trial, sweep_trials, trial_key
from motiontree.sweep.loader import load_sweep
from motiontree.sweep.report import CellStats, cell_stats, cell_table
from motiontree.sweep.results import SweepResultsError, code_version
from motiontree.sweep.runner import SweepRun, run_sweep
from motiontree.sweep.spec import Factor, SweepSpec, SweepSpecError
from motiontree.sweep.store import read_results

__all__ = [
    "CellStats",
    "Factor",
    "LocalBackend",
    "RayBackend",
    "SweepBackendError",
    "SweepResultsError",
    "SweepRun",
    "SweepSpec",
    "SweepSpecError",
    "Trial",
    "cell_stats",
    "cell_table",
    "check_sweep",
    "code_version",
    "load_sweep",
    "make_backend",
    "read_results",
    "run_sweep",
    "sweep_trials",
    "trial_key",
]
