"""``motiontree table2``: the paper's Table II from physics (experiments A, B, C x 3 bins).

Runs the shipped sweep spec ``tasks/piston/table2.yaml`` (``--trials`` seeded trials per
cell) through the sweep machinery — local processes or ``--backend ray`` — with a progress
bar, prints the table with the paper's marks and the 95 % confidence intervals, writes JSON
and Markdown (``--out``, default ``out/table2``; the trials as Parquet in ``OUT/results``,
where a re-run finds them); with ``--json`` the last line printed is
``{"A": {"0-1": rate, "1-2": rate, "2-5": rate}, "B": {...}, "C": {...}}``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from motiontree.commands.run import parse_assignments
from motiontree.commands.sweep import add_reuse_argument
from motiontree.runtime.task import TaskFileError
from motiontree.sim.errors import SimulationError
from motiontree.tree import TreeDefinitionError


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "table2", help="reproduce Table II (success rates) in simulation", description=__doc__
    )
    p.add_argument("--trials", type=int, default=20, help="trials per cell (default 20)")
    p.add_argument("--workers", type=int, default=2, help="worker processes / Ray CPUs (2)")
    p.add_argument("--backend", choices=("local", "ray"), default="local", help="default local")
    p.add_argument("--address", default=None, help="(ray) an existing cluster's address")
    p.add_argument("--robot", choices=("iiwa", "gantry"), default="gantry")
    p.add_argument("--seed", type=int, default=0, help="seed of the whole grid")
    p.add_argument("--time-limit-s", type=float, default=60.0, help="simulated s per trial")
    p.add_argument("--out", default="out/table2", help="directory for table2.json / .md")
    p.add_argument("--json", action="store_true", help="print the rates as JSON last")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_reuse_argument(p)
    p.add_argument("--param", action="append", default=[], metavar="NAME=JSON", help="a tree param")
    p.add_argument(
        "--scene", action="append", default=[], metavar="NAME=JSON", help="a scene param"
    )
    p.set_defaults(func=handler)


def handler(args: argparse.Namespace) -> int:
    from motiontree.sweep import SweepResultsError, cell_table, make_backend
    from motiontree.tasks.piston.table2 import run_table2

    out = Path(args.out)
    backend = None
    try:
        if args.backend == "ray":
            backend = make_backend("ray", workers=args.workers, address=args.address)
        table = run_table2(
            trials=args.trials,
            workers=args.workers,
            robot=args.robot,
            seed=args.seed,
            time_limit_s=args.time_limit_s,
            progress=not args.no_progress,
            tree_params=parse_assignments(args.param, "param"),
            scene=parse_assignments(args.scene, "scene"),
            backend=backend,
            out=out / "results",
            reuse=args.reuse,
        )
    except (TaskFileError, TreeDefinitionError, SimulationError, SweepResultsError) as e:
        print(f"motiontree table2: {e}", file=sys.stderr)
        return 2
    finally:
        if backend is not None:
            backend.close()  # the local Ray instance it started
    done = table.sweep
    if done.interrupted:
        print(
            f"motiontree table2: stopped; {done.table.num_rows} of {done.total} trials are "
            f"stored in {out / 'results'}: run the same command again to run the rest",
            file=sys.stderr,
        )
        return 130
    reused = f", {done.skipped} trials reused from {out / 'results'}" if done.skipped else ""
    md = (
        f"Table II on the {table.robot}, {args.trials} trials per cell, seed {args.seed}, "
        f"{table.wall_time_s:.0f} s wall on {done.backend} with {done.workers} workers"
        f"{reused}\n\n{table.markdown()}\n\n95 % confidence intervals (Wilson):\n\n"
        f"{cell_table(done.table, done.sweep)}\n"
    )
    (out / "table2.md").write_text(md, encoding="utf-8")
    (out / "table2.json").write_text(
        json.dumps(
            {
                "robot": table.robot,
                "trials_per_cell": args.trials,
                "seed": args.seed,
                "wall_time_s": table.wall_time_s,
                "rates": table.rates,
                "counts": table.counts,
                "trials": table.trials,
            },
            indent=1,
        ),
        encoding="utf-8",
    )
    print(md)
    print(f"wrote {out / 'table2.md'} and {out / 'table2.json'}")
    if args.json:
        print(json.dumps(table.rates))
    return 0
