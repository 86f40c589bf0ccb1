"""``motiontree sweep SPEC.yaml``: run a robustness sweep; ``motiontree sweep report RESULTS``.

A sweep spec (docs/sweeps.md) names a task and the factors to vary; the trials run on the
``local`` backend (``--workers`` processes, the default) or on Ray (``--backend ray``: a
local Ray instance on 127.0.0.1, or the cluster at ``--address``), with a progress bar and
ETA. One row per trial goes into a Parquet dataset (``--out``, default
``out/sweeps/<name>``); running the same spec again skips the trials stored there, so a
stopped sweep (Ctrl-C: the finished trials are kept) resumes. Then the report: the success
rate of every cell with its 95 % binomial confidence interval and failure modes, the regime
map and the failure-mode breakdown as PNGs beside the results.

``motiontree sweep report RESULTS`` prints the report of a results directory again
(``--json``: the cells as one JSON line last). Exit status: 0 done, 2 bad input, 130
stopped by Ctrl-C (results so far kept).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from motiontree.runtime.task import TaskFileError
from motiontree.sim.errors import SimulationError
from motiontree.tree import TreeDefinitionError

BAD_INPUT = 2
INTERRUPTED = 130


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "sweep",
        help="run a robustness sweep (a sweep spec), or report on its results",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("spec", metavar="SPEC.yaml | report", help="a sweep spec, or 'report'")
    p.add_argument("results", nargs="?", metavar="RESULTS", help="(report) a results directory")
    add_backend_arguments(p)
    p.add_argument("--out", default=None, help="results directory (default out/sweeps/NAME)")
    p.add_argument("--seed", type=int, default=None, help="override the spec's seed")
    p.add_argument("--trials-per-cell", type=int, default=None, help="override the spec's")
    p.add_argument("--batch", type=int, default=100, help="rows per Parquet part (default 100)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_reuse_argument(p)
    p.add_argument(
        "--plan", action="store_true", help="only say how many trials and cells, and how many "
        "are stored already"
    )  # fmt: skip
    add_report_arguments(p)
    p.set_defaults(func=handler)


def add_reuse_argument(p: argparse.ArgumentParser) -> None:
    """``--reuse``: every command that stores a sweep's trials (docs/sweeps.md, "Other
    code's trials are not taken as done")."""
    p.add_argument(
        "--reuse",
        choices=("same-code", "any"),
        default="same-code",
        help="stored trials other code ran: refuse them (same-code, default) or take them as "
        "done (any)",
    )


def add_backend_arguments(p: argparse.ArgumentParser) -> None:
    """``--backend``, ``--address``, ``--workers``: every command that runs a sweep."""
    p.add_argument("--backend", choices=("local", "ray"), default="local", help="default local")
    p.add_argument("--address", default=None, help="(ray) an existing cluster's address")
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        help="local: worker processes (default 2); ray without --address: the CPUs of the "
        "local instance (default all)",
    )


def add_report_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--ci",
        choices=("wilson", "clopper-pearson"),
        default="wilson",
        help="the 95 %% binomial interval (default wilson)",
    )
    p.add_argument("--figures", default=None, help="where the PNGs go (default: RESULTS)")
    p.add_argument("--no-plots", action="store_true", help="no regime map / breakdown PNGs")
    p.add_argument("--json", action="store_true", help="print the cells as JSON last")


def handler(args: argparse.Namespace) -> int:
    from motiontree.sweep import SweepBackendError, SweepResultsError

    try:
        if args.spec == "report":
            if args.results is None:
                raise SweepBackendError("give the results directory", field="RESULTS")
            return report(Path(args.results), args)
        if args.results is not None:
            raise SweepBackendError(f"unexpected argument {args.results!r}", field="RESULTS")
        return run(args)
    except (TaskFileError, TreeDefinitionError, SimulationError, SweepResultsError) as e:
        print(f"motiontree sweep: {e}", file=sys.stderr)
        return BAD_INPUT


def run(args: argparse.Namespace) -> int:
    from motiontree.sweep import load_sweep, make_backend, run_sweep

    sweep = load_sweep(args.spec)
    changes: dict[str, Any] = {}
    if args.seed is not None:
        changes["seed"] = args.seed
    if args.trials_per_cell is not None:
        changes["trials_per_cell"] = args.trials_per_cell
    if changes:
        sweep = sweep.replace(**changes)
    backend = make_backend(args.backend, workers=args.workers, address=args.address)
    out = Path(args.out) if args.out else Path("out/sweeps") / sweep.name
    if args.plan:
        return plan(sweep, out)
    try:
        done = run_sweep(
            sweep,
            out=out,
            backend=backend,
            progress=not args.no_progress,
            batch_size=args.batch,
            reuse=args.reuse,
        )
    finally:
        backend.close()  # a local Ray instance it started; nothing for the others
    print(
        f"sweep {sweep.name}: ran {done.ran} trial(s), {done.skipped} stored before, "
        f"{done.table.num_rows}/{done.total} stored in {out}; {done.wall_s:.1f} s wall on "
        f"{done.backend} ({done.workers} workers"
        + (f", start-up {done.startup_s:.1f} s" if done.startup_s else "")
        + ")"
    )
    if done.interrupted:
        print(
            f"stopped: {done.table.num_rows} of {done.total} trials are stored; run the same "
            "command again to run the rest",
            file=sys.stderr,
        )
        return INTERRUPTED
    report(out, args, sweep=sweep, table=done.table)
    return 0


def plan(sweep: Any, out: Path) -> int:
    """Print the sweep's size and what ``out`` holds of it; run nothing."""
    from motiontree.sweep import check_sweep, sweep_trials

    task = check_sweep(sweep)
    trials = sweep_trials(sweep, task=task)
    cells = len({t.cell for t in trials})
    from motiontree.sweep.results import code_version, source_of
    from motiontree.sweep.store import stored_sources

    versions = stored_sources(out)
    mine = [versions[t.key] for t in trials if t.key in versions]
    other = sum(v != source_of(code_version()) for v in mine)
    print(
        f"sweep {sweep.name}: {len(trials)} trials in {cells} cells of {sweep.trials_per_cell}; "
        f"{len(mine)} stored in {out}, {len(trials) - len(mine)} to run"
        + (
            f"; {other} of the stored were run by other code (--reuse any takes them)"
            if other
            else ""
        )
    )
    return 0


def report(path: Path, args: argparse.Namespace, *, sweep: Any = None, table: Any = None) -> int:
    from motiontree.sweep import cell_stats, cell_table, load_sweep, read_results
    from motiontree.sweep.plots import failure_modes, regime_map
    from motiontree.sweep.report import summary_lines
    from motiontree.sweep.store import SPEC_FILE

    table = table if table is not None else read_results(path)
    if sweep is None and (path / SPEC_FILE).is_file():
        sweep = load_sweep(path / SPEC_FILE, check=False)
    print("\n".join(summary_lines(table)) + "\n")
    print(cell_table(table, sweep, method=args.ci))
    if sweep is not None and not args.no_plots and table.num_rows:
        figures = Path(args.figures) if args.figures else path
        written = [failure_modes(table, sweep, figures / "failure_modes.png")]
        if sweep.report.map is not None:
            written.insert(0, regime_map(table, sweep, figures / "regime_map.png"))
        print("\nwrote " + " and ".join(str(p) for p in written))
    if args.json:
        cells = [
            {
                "cell": c.label,
                "levels": c.levels,
                "n": c.n,
                "successes": c.successes,
                "rate": c.rate,
                "ci": [c.ci_low, c.ci_high],
                "failure_modes": dict(c.modes),
            }
            for c in cell_stats(table, method=args.ci)
        ]
        print(json.dumps(cells))
    return 0
